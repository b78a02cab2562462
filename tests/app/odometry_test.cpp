#include "diffbot/app/odometry.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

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

// A coarse encoder (48 counts per wheel turn) on a wheel that speeds up and slows down: the true angle,
// its encoder reading and its speed, sampled every 10 ms.
struct CoarseWheel {
  static constexpr double kCounts = 48.0;
  static constexpr double kT = 0.01;
  double angle(int k) const { return 3.0 * k * kT + 0.4 * std::sin(0.7 * k * kT); }
  double speed(int k) const { return 3.0 + 0.28 * std::cos(0.7 * k * kT); }
  std::uint16_t count(int k) const {
    return static_cast<std::uint16_t>(static_cast<std::int64_t>(std::floor(angle(k) / (2 * M_PI) * kCounts)) &
                                      0xFFFF);
  }
};

// Straight ahead on two equal wheels: the odometry's x against the wheel's true travel r * angle. Where
// in its first count the wheel starts is unknown, a constant offset of the whole run: what counts is the
// error's spread (largest minus smallest) over the second half of the run.
template <typename S>
double error_spread(double speed_scale, bool with_speed, int ticks) {
  const CoarseWheel w;
  OdometrySettings<S> s;
  s.counts_per_wheel_rev = S(CoarseWheel::kCounts);
  s.r = S(0.1);
  Odometry<S> odo;
  odo.reset(core::Vec3<S>::Zero());
  double lo = INFINITY, hi = -INFINITY;
  for (int k = 0; k <= ticks; ++k) {
    const S v = with_speed ? S(speed_scale * w.speed(k)) : std::numeric_limits<S>::quiet_NaN();
    odo.update(w.count(k), w.count(k), core::Vec2<S>{v, v}, S(CoarseWheel::kT), s);
    const double e = double(odo.pose()(0)) - 0.1 * (w.angle(k) - w.angle(0));
    if (k >= ticks / 2) lo = std::min(lo, e), hi = std::max(hi, e);
  }
  return hi - lo;
}

TEST(Odometry, TheWheelSpeedResolvesACoarseEncoderWithinItsCount) {
  const double count = 2 * M_PI * 0.1 / CoarseWheel::kCounts;  // 13 mm of travel per count
  const double counts_only = error_spread<double>(1.0, false, 3000);
  const double resolved = error_spread<double>(1.0, true, 3000);
  EXPECT_GT(counts_only, 0.8 * count) << "the counts alone are a count off at worst";
  EXPECT_LT(counts_only, 1.0 * count + 1e-9);
  EXPECT_LT(resolved, 0.02 * count) << "the speed's integral, inside the count read";
  EXPECT_LT(error_spread<float>(1.0, true, 3000), 0.02 * count) << "float32, 30 s";
}

TEST(Odometry, AWrongWheelSpeedIsNeverWorseThanTheCounts) {
  const double count = 2 * M_PI * 0.1 / CoarseWheel::kCounts;
  // Kept inside the count read: a spread of at most one count, as the counts alone.
  for (double scale : {0.0, 0.7, 1.3, -1.0, 5.0}) {
    EXPECT_LE(error_spread<double>(scale, true, 3000), 1.0 * count + 1e-9) << "speed x " << scale;
  }
}

TEST(Odometry, TheSpeedRefinesOnlyACountCoarserThanItsIntegralsError) {
  OdometrySettings<float> paper;  // 256 205 counts per turn: a count is 25 urad
  EXPECT_FALSE(sub_count_helps(paper, 20.0f, 0.01f)) << "the integral is 5e-4 rad off at 20 rad/s^2";
  OdometrySettings<float> coarse;
  coarse.counts_per_wheel_rev = 48.0f * 40.0f;  // 3.3 mrad per count
  EXPECT_TRUE(sub_count_helps(coarse, 5.5f, 0.01f));
  EXPECT_FALSE(sub_count_helps(coarse, 200.0f, 0.01f)) << "5 mrad at 200 rad/s^2";
  coarse.sub_count = false;
  EXPECT_FALSE(sub_count_helps(coarse, 5.5f, 0.01f)) << "switched off";
  coarse.sub_count = true;
  EXPECT_FALSE(sub_count_helps(coarse, NAN, 0.01f));
}

TEST(Odometry, NoWheelSpeedOrNoIntervalIsTheCountsAlone) {
  const CoarseWheel w;
  OdometrySettings<double> s;
  s.counts_per_wheel_rev = CoarseWheel::kCounts;
  Odometry<double> plain, no_speed, no_interval;
  for (Odometry<double>* o : {&plain, &no_speed, &no_interval}) o->reset({0.0, 0.0, 0.0});
  for (int k = 0; k < 500; ++k) {
    const auto r = w.count(k), l = static_cast<std::uint16_t>(w.count(k) / 2);
    plain.update(r, l, s);
    no_speed.update(r, l, core::Vec2<double>{NAN, INFINITY}, 0.01, s);
    no_interval.update(r, l, core::Vec2<double>{3.0, 1.5}, k % 2 ? NAN : 0.0, s);
  }
  EXPECT_NE(plain.pose()(2), 0.0);
  EXPECT_EQ(plain.pose(), no_speed.pose()) << "bit for bit";
  EXPECT_EQ(plain.pose(), no_interval.pose()) << "bit for bit";
}

}  // namespace
}  // namespace diffbot::app
