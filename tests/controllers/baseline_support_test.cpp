// What the baselines share: input validation, the reference-frame error and the output saturation.

#include "diffbot/core/baseline_support.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "closed_loop_support.hpp"

namespace diffbot::core {
namespace {

TEST(BaselineSupport, ReferenceFrameErrorIsAlongLeftAndHeadingOfTheReference) {
  // Reference at the origin heading +90 deg; the robot 0.2 m ahead of it (+y) and 0.1 m to its left (-x).
  const Vec3<double> ref(0.0, 0.0, kPi<double> / 2);
  const FrameError<double> e = reference_frame_error(Vec3<double>(-0.1, 0.2, kPi<double> / 2 + 0.05), ref);
  EXPECT_NEAR(e.along, 0.2, 1e-12);
  EXPECT_NEAR(e.lateral, 0.1, 1e-12);
  EXPECT_NEAR(e.heading, 0.05, 1e-12);
}

TEST(BaselineSupport, HeadingErrorIsWrappedAcrossPi) {
  const FrameError<double> e = reference_frame_error(Vec3<double>(0.0, 0.0, kPi<double> - 0.01),
                                                     Vec3<double>(0.0, 0.0, -kPi<double> + 0.01));
  EXPECT_NEAR(e.heading, -0.02, 1e-12);
}

TEST(BaselineSupport, AnyNonFiniteInputIsRejected) {
  IoncInput<float> ok = sim::test::input_at_rest<float>();
  EXPECT_TRUE(tracking_input_finite(ok));
  IoncInput<float> bad_reference = sim::test::input_at_rest<float>();
  bad_reference.reference[3](1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(tracking_input_finite(bad_reference));
  IoncInput<float> bad_twist = sim::test::input_at_rest<float>();
  bad_twist.reference_twist.omega = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(tracking_input_finite(bad_twist));
  IoncInput<float> bad_current = sim::test::input_at_rest<float>();
  bad_current.chi.current(1) = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(tracking_input_finite(bad_current));
}

TEST(BaselineSupport, SaturationClampsEachWheelAndFlagsIt) {
  IoncOutput<double> out;
  saturate_into(out, Vec2<double>(30.0, -3.0), 24.0);
  EXPECT_TRUE(out.valid);
  EXPECT_TRUE(out.saturated);
  EXPECT_DOUBLE_EQ(out.u(0), 24.0);
  EXPECT_DOUBLE_EQ(out.u(1), -3.0);
  EXPECT_DOUBLE_EQ(out.u_unsaturated(0), 30.0);
  saturate_into(out, Vec2<double>(1.0, -2.0), 24.0);
  EXPECT_FALSE(out.saturated);
}

TEST(BaselineSupport, SignOfZeroIsZero) {
  EXPECT_EQ(sign_of(0.0f), 0.0f);
  EXPECT_EQ(sign_of(-2.0), -1.0);
  EXPECT_EQ(sign_of(1e-30), 1.0);
}

}  // namespace
}  // namespace diffbot::core
