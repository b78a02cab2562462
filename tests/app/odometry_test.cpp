#include "diffbot/app/odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace diffbot::app {
namespace {

TEST(Odometry, CountDeltaHandlesTheWrap) {
  EXPECT_EQ(count_delta(5, 65530), 11);
  EXPECT_EQ(count_delta(65530, 5), -11);
  EXPECT_EQ(count_delta(100, 100), 0);
}

TEST(Odometry, SettingsMustResolveTheWheelSpeedLimitInOnePeriod) {
  OdometrySettings<float> s;  // 256 205 counts/rev: 4 893 counts per 10 ms at 12 rad/s
  EXPECT_TRUE(odometry_settings_valid(s, 12.0f, 0.01f));
  s.counts_per_wheel_rev = 1e9f;  // millions of counts per period: the 16-bit count wraps many times
  EXPECT_FALSE(odometry_settings_valid(s, 12.0f, 0.01f));
  s.counts_per_wheel_rev = 2.0f * 3.14159265f * 16384.0f / 0.12f;  // exactly at the bound
  EXPECT_FALSE(odometry_settings_valid(s, 12.0f, 0.01f));
  s.counts_per_wheel_rev = 0.99f * 2.0f * 3.14159265f * 16384.0f / 0.12f;
  EXPECT_TRUE(odometry_settings_valid(s, 12.0f, 0.01f));
  for (float bad : {0.0f, -1.0f, NAN, INFINITY}) {
    OdometrySettings<float> b;
    b.counts_per_wheel_rev = bad;
    EXPECT_FALSE(odometry_settings_valid(b, 12.0f, 0.01f)) << bad;
    b = OdometrySettings<float>{};
    b.r = bad;
    EXPECT_FALSE(odometry_settings_valid(b, 12.0f, 0.01f)) << bad;
    b = OdometrySettings<float>{};
    b.R = bad;
    EXPECT_FALSE(odometry_settings_valid(b, 12.0f, 0.01f)) << bad;
  }
}

TEST(Odometry, EqualCountsDriveStraightByTheArcLength) {
  OdometrySettings<double> s;
  Odometry<double> odo;
  odo.reset({0.0, 0.0, 0.3});
  std::uint16_t c = 0;
  odo.update(c, c, s);
  const int per_tick = 500;
  for (int k = 0; k < 400; ++k) {  // 200 000 counts, wrapping many times
    c = static_cast<std::uint16_t>(c + per_tick);
    odo.update(c, c, s);
  }
  const double dist = 400.0 * per_tick / s.counts_per_wheel_rev * 2.0 * M_PI * s.r;
  EXPECT_NEAR(std::hypot(odo.pose()(0), odo.pose()(1)), dist, 1e-9);
  EXPECT_NEAR(odo.pose()(2), 0.3, 1e-12);
}

TEST(Odometry, OppositeCountsTurnOnTheSpot) {
  OdometrySettings<double> s;
  Odometry<double> odo;
  odo.reset({1.0, 2.0, 0.0});
  std::uint16_t r = 0, l = 0;
  odo.update(r, l, s);
  for (int k = 0; k < 100; ++k) {
    r = static_cast<std::uint16_t>(r + 300);
    l = static_cast<std::uint16_t>(l - 300);
    odo.update(r, l, s);
  }
  const double wheel_arc = 100.0 * 300 / s.counts_per_wheel_rev * 2.0 * M_PI * s.r;
  EXPECT_NEAR(odo.pose()(0), 1.0, 1e-12);
  EXPECT_NEAR(odo.pose()(1), 2.0, 1e-12);
  EXPECT_NEAR(odo.pose()(2), wheel_arc / s.R, 1e-12);
}

TEST(Odometry, ConstantCurvatureIsIntegratedAlongTheArc) {
  // A circle of radius rho: the midpoint rule is exact for constant wheel increments.
  OdometrySettings<double> s;
  Odometry<double> odo;
  odo.reset({0.0, 0.0, 0.0});
  std::uint16_t r = 0, l = 0;
  odo.update(r, l, s);
  const int dr = 600, dl = 400;
  const int n = 1000;
  for (int k = 0; k < n; ++k) {
    r = static_cast<std::uint16_t>(r + dr);
    l = static_cast<std::uint16_t>(l + dl);
    odo.update(r, l, s);
  }
  const double k = 2.0 * M_PI * s.r / s.counts_per_wheel_rev;
  const double ds = 0.5 * k * (dr + dl), dth = k * (dr - dl) / (2 * s.R);
  const double rho = ds / dth, theta = n * dth;
  EXPECT_NEAR(odo.pose()(0), rho * std::sin(theta), 1e-9);
  EXPECT_NEAR(odo.pose()(1), rho * (1 - std::cos(theta)), 1e-9);
}

}  // namespace
}  // namespace diffbot::app
