#include "diffbot/core/reference.hpp"

#include <gtest/gtest.h>

#include <limits>

namespace diffbot::core {
namespace {

TEST(Reference, UnicycleStepIsExactForAConstantTwist) {
  // Integrate (35) finely with Euler and compare with one exact step.
  const Vec3<double> start(0.5, -0.2, 0.7);
  for (const Twist<double> tw : {Twist<double>{0.2, 0.0}, Twist<double>{0.2, 0.6}, Twist<double>{-0.1, -1.0},
                                 Twist<double>{0.0, 0.5}}) {
    Vec3<double> fine = start;
    const int n = 100000;
    const double h = 0.05 / n;
    for (int k = 0; k < n; ++k) {
      fine += h * Vec3<double>(tw.v * std::cos(fine(2)), tw.v * std::sin(fine(2)), tw.omega);
    }
    EXPECT_NEAR((unicycle_step(start, tw, 0.05) - fine).norm(), 0.0, 1e-7);
  }
}

TEST(Reference, WheelSpeedLimitKeepsTheTurnRatio) {
  TwistLimits<double> lim;
  lim.wheel_speed_max = 2.0;
  lim.wheel_accel_max = 1e9;
  lim.v_max = 10;
  lim.omega_max = 10;
  const Twist<double> cmd{0.6, 0.4};
  const Twist<double> out = limit_twist(cmd, cmd, lim, 0.01);
  EXPECT_NEAR(out.omega / out.v, cmd.omega / cmd.v, 1e-12);
  EXPECT_NEAR(wheel_speeds(out, lim.r, lim.R).cwiseAbs().maxCoeff(), 2.0, 1e-12);
}

TEST(Reference, AccelerationLimitSpreadsAStepOverSeveralTicks) {
  TwistLimits<double> lim;
  const Twist<double> cmd{0.2, -0.3};
  Twist<double> tw{};
  int ticks = 0;
  while ((std::abs(tw.v - cmd.v) > 1e-12 || std::abs(tw.omega - cmd.omega) > 1e-12) && ticks < 1000) {
    const Twist<double> next = limit_twist(cmd, tw, lim, 0.01);
    const Vec2<double> dnu = wheel_speeds(Twist<double>{next.v - tw.v, next.omega - tw.omega}, lim.r, lim.R);
    EXPECT_LE(dnu.cwiseAbs().maxCoeff(), lim.wheel_accel_max * 0.01 + 1e-12);
    EXPECT_NEAR((next.omega - tw.omega) * cmd.v, (next.v - tw.v) * cmd.omega, 1e-12)
        << "change keeps the ratio";
    tw = next;
    ++ticks;
  }
  EXPECT_GT(ticks, 5);
  EXPECT_LT(ticks, 1000);
}

TEST(Reference, NonFiniteCommandBecomesAStop) {
  TwistLimits<double> lim;
  const Twist<double> moving{0.2, 0.1};
  const Twist<double> out =
      limit_twist(Twist<double>{std::numeric_limits<double>::quiet_NaN(), 0.0}, moving, lim, 0.01);
  EXPECT_TRUE(std::isfinite(out.v) && std::isfinite(out.omega));
  EXPECT_LT(std::abs(out.v), std::abs(moving.v)) << "decelerates towards zero";
}

TEST(Reference, WindowHoldsTheLimitedTwistAndAdvanceMovesOneTick) {
  ReferenceGenerator<float> ref;
  ref.reset(Vec3<float>(1.0f, 2.0f, 0.5f));
  TwistLimits<float> lim;
  ref.update(Twist<float>{0.2f, 0.1f}, lim, 0.01f);
  const auto w = ref.window();
  EXPECT_EQ(w[0], Vec3<float>(1.0f, 2.0f, 0.5f));
  for (unsigned i = 1; i < kReferenceWindow; ++i)
    EXPECT_EQ(w[i], unicycle_step(w[i - 1], ref.twist(), 0.01f));
  ref.advance();
  EXPECT_EQ(ref.pose(), w[1]);
}

TEST(Reference, DisabledLimitsPassTheCommandAsItIs) {
  TwistLimits<double> lim;
  lim.enabled = false;
  const Twist<double> cmd{3.0, -4.0};  // beyond every speed and acceleration limit
  const Twist<double> out = limit_twist(cmd, Twist<double>{}, lim, 0.01);
  EXPECT_EQ(out.v, 3.0);
  EXPECT_EQ(out.omega, -4.0);
  const Twist<double> stop =
      limit_twist(Twist<double>{std::numeric_limits<double>::quiet_NaN(), 0.0}, out, lim, 0.01);
  EXPECT_EQ(stop.v, 0.0);
  EXPECT_EQ(stop.omega, 0.0);
  lim.enabled = true;
  EXPECT_LT(limit_twist(cmd, Twist<double>{}, lim, 0.01).v, 0.1);
}

}  // namespace
}  // namespace diffbot::core
