#include "diffbot/core/block_control.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "diffbot/core/rhonn.hpp"

namespace diffbot::core {
namespace {

const InputGains<double> kGains = nominal_input_gains(RobotParams<double>{}, 0.01, InputGainModel::kEuler);

TEST(BlockControl, PseudoInverseIsALeftInverseAndMatchesTheClosedForm) {
  for (double theta : {0.0, 0.4, -2.0, 3.1}) {
    const Mat32<double> a = kinematic_gain(kGains, theta);
    const Mat23<double> pinv = pseudo_inverse(a);
    EXPECT_NEAR((pinv * a - Mat2<double>::Identity()).norm(), 0.0, 1e-9);
    // Closed form: nu_1,2 = (c dx + s dy +- R dtheta) / (r T).
    const Vec3<double> delta(0.003, -0.001, 0.0005);
    const double rT = 0.15 * 0.01, R = 0.75;
    const double along = std::cos(theta) * delta(0) + std::sin(theta) * delta(1);
    const Vec2<double> nu = pinv * delta;
    EXPECT_NEAR(nu(0), (along + R * delta(2)) / rT, 1e-9);
    EXPECT_NEAR(nu(1), (along - R * delta(2)) / rT, 1e-9);
  }
}

TEST(BlockControl, DesiredWheelSpeedReachesAnAlongHeadingTargetInOneStep) {
  const double T = 0.01;
  BlockGains<double> k;
  const Vec3<double> pose(1.0, 2.0, 0.3);
  const Vec3<double> ref_now = pose;  // z1 = 0
  const Vec3<double> ref_next(1.0 + 0.002 * std::cos(0.3), 2.0 + 0.002 * std::sin(0.3), 0.301);
  const Mat32<double> w1 = kinematic_gain(kGains, pose(2));
  const Vec2<double> nu = desired_wheel_speed<double>(pose, w1, pose, ref_now, ref_next, 0.2, T, k);
  const Vec3<double> reached = pose + w1 * nu;  // the model with zero learned drift  (26)
  EXPECT_NEAR((reached - ref_next).norm(), 0.0, 1e-12);
}

TEST(BlockControl, LateralSteeringTurnsTowardsTheReference) {
  const double T = 0.01;
  BlockGains<double> k;
  k.k_lateral = 400.0;
  const Vec3<double> ref(0.0, 0.0, 0.0);
  const Vec3<double> left_of_ref(0.0, 0.01, 0.0);  // robot 1 cm left of a reference heading +x
  const Mat32<double> w1 = kinematic_gain(kGains, 0.0);
  const Vec2<double> nu = desired_wheel_speed<double>(left_of_ref, w1, left_of_ref, ref, ref, 0.2, T, k);
  EXPECT_LT(nu(0) - nu(1), 0.0) << "driving forward, a robot left of its reference must turn right";
  const Vec2<double> back = desired_wheel_speed<double>(left_of_ref, w1, left_of_ref, ref, ref, -0.2, T, k);
  EXPECT_GT(back(0) - back(1), 0.0) << "reversing, it must turn the other way";
  k.k_lateral = 0.0;
  const Vec2<double> none = desired_wheel_speed<double>(left_of_ref, w1, left_of_ref, ref, ref, 0.2, T, k);
  EXPECT_NEAR(none(0) - none(1), 0.0, 1e-12) << "without it, (w'1)^+ ignores the lateral error";
}

TEST(BlockControl, LateralErrorIsMeasuredInTheReferenceFrame) {
  EXPECT_NEAR(lateral_error<double>({0.0, 0.01, 0.0}, 0.0), 0.01, 1e-15);
  EXPECT_NEAR(lateral_error<double>({-0.01, 0.0, 0.0}, kPi<double> / 2), 0.01, 1e-15);
  EXPECT_NEAR(lateral_error<double>({0.01, 0.0, 0.0}, 0.0), 0.0, 1e-15);
}

TEST(BlockControl, DesiredCurrentInvertsTheVelocityBlock) {
  BlockGains<double> k;
  const Vec2<double> f2(1.0, 1.1);
  const Vec2<double> wheel(1.0, 1.1);
  const Vec2<double> des_now(1.2, 1.0), des_next(1.25, 1.02);
  const Vec2<double> i = desired_current<double>(f2, kGains.w2.inverse(), wheel, des_now, des_next, k);
  const Vec2<double> next = f2 + kGains.w2 * i;  // (28)
  const Vec2<double> target = des_next + k.k2.cwiseProduct(wheel - des_now);
  EXPECT_NEAR((next - target).norm(), 0.0, 1e-12);
}

TEST(BlockControl, HeadingErrorIsWrapped) {
  const Vec3<double> z = pose_error<double>({0, 0, 3.1}, {0, 0, -3.1});
  EXPECT_NEAR(z(2), 6.2 - 2 * kPi<double>, 1e-12);
}

TEST(BlockControl, PseudoInverseOfTheRankOnePrintedGainIsTheMoorePenroseInverse) {
  // The printed w'_1 has two equal columns: A A^+ A = A and A^+ A A^+ = A^+ still hold, and it is finite.
  Mat32<float> a;
  a << std::cos(0.4f), std::cos(0.4f), std::sin(0.4f), std::sin(0.4f), 1.0f / 0.75f, 1.0f / 0.75f;
  const Mat23<float> p = pseudo_inverse(a);
  ASSERT_TRUE(p.allFinite());
  EXPECT_LT((a * p * a - a).norm(), 1e-5f);
  EXPECT_LT((p * a * p - p).norm(), 1e-5f);
  EXPECT_EQ(pseudo_inverse(Mat32<float>::Zero().eval()), Mat23<float>::Zero());
}

}  // namespace
}  // namespace diffbot::core
