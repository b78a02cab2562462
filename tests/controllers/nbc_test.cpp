// The neural backstepping baseline: no plant parameter, the units learn the block inverses online.

#include "diffbot/core/nbc.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "closed_loop_support.hpp"
#include "diffbot/core/baseline_defaults.hpp"
#include "runner/robot.hpp"
#include "scenario/controller_dispatch.hpp"

namespace diffbot::core {
namespace {

TEST(Nbc, StartsFromItsPriorsOnly) {
  Nbc<double> c;
  ASSERT_TRUE(c.configure(default_nbc_settings<double>()));
  const NbcSettings<double> s = default_nbc_settings<double>();
  EXPECT_EQ(c.pose_weights(0), Nbc<double>::PoseTerms::Constant(s.prior_pose));
  EXPECT_EQ(c.wheel_weights(1)(0), s.prior_wheel);
  EXPECT_EQ(c.wheel_weights(1).tail<4>(), (Eigen::Matrix<double, 4, 1>::Zero()));
  EXPECT_EQ(c.current_weights(0)(0), s.prior_current);
}

TEST(Nbc, LearnsTheKinematicInverseOfTheRobot) {
  // alpha_1j = w^T [a_v, +-a_omega]; the robot's inverse kinematics are w = [1/r, R/r] = [6.67, 5].
  const sim::Scenario s = sim::test::scenario("nbc", {"duration=10"});
  const auto world = sim::in_process_world(s);
  using Robot = sim::Robot<Nbc<double>, sim::InProcessWorld<sim::GaussianNoise>>;
  const auto robot = std::make_unique<Robot>(s, *world, sim::nbc_settings<double>(s));
  robot->run([](const sim::TickRecord&, const Robot::Task&) {});
  const Nbc<double>& c = robot->task().controller();
  for (unsigned j = 0; j < 2; ++j) {
    EXPECT_NEAR(c.pose_weights(j)(0), 1.0 / 0.15, 0.05 / 0.15) << "wheel " << j;
    EXPECT_NEAR(c.pose_weights(j)(1), 0.75 / 0.15, 0.05 * 0.75 / 0.15) << "wheel " << j;
  }
  EXPECT_EQ(c.covariance_resets(), 0u);
}

TEST(Nbc, IgnoresTheNominalParameters) {
  // Nothing of the robot's model reaches NBC: a different nominal set gives the identical run. (The wheel
  // radius and half width are left alone: they are also the geometry of the task's odometry.)
  const sim::RunSummary a = sim::test::run("nbc");
  const sim::RunSummary b = sim::test::run("nbc", {"controller.nominal.Ra=5", "controller.nominal.mc=60",
                                                   "controller.nominal.KT=0.1", "controller.nominal.Ic=20"});
  for (unsigned i = 0; i < 3; ++i) EXPECT_EQ(a.tracking[i].std, b.tracking[i].std);
}

TEST(Nbc, NonFiniteInputGivesZeroVoltsAndInvalid) {
  Nbc<float> c;
  ASSERT_TRUE(c.configure(default_nbc_settings<float>()));
  IoncInput<float> in = sim::test::input_at_rest<float>();
  in.chi.pose(0) = std::numeric_limits<float>::quiet_NaN();
  const IoncOutput<float> out = c.step(in);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.u, Vec2<float>::Zero());
}

TEST(Nbc, InvalidSettingsAreRefused) {
  Nbc<double> c;
  NbcSettings<double> s = default_nbc_settings<double>();
  s.k2(0) = 1.0;
  EXPECT_FALSE(c.configure(s));
  s = default_nbc_settings<double>();
  s.prior_current = 0.0;
  EXPECT_FALSE(c.configure(s));
  s = default_nbc_settings<double>();
  s.floor = 1.5;
  EXPECT_FALSE(c.configure(s));
  s = default_nbc_settings<double>();
  s.ekf_wheel.r = 0.0;
  EXPECT_FALSE(c.configure(s));
}

TEST(Nbc, NoTrainingOnTicksWithoutANewMeasurement) {
  Nbc<double> c;
  ASSERT_TRUE(c.configure(default_nbc_settings<double>()));
  IoncInput<double> in = sim::test::input_at_rest<double>();
  in.reference_twist = {0.2, 0.0};
  for (unsigned i = 0; i < in.reference.size(); ++i) in.reference[i] = Vec3<double>(0.002 * i, 0.0, 0.0);
  (void)c.step(in);
  in.measured = false;
  in.chi.wheel = Vec2<double>(1.0, 1.0);
  in.chi.pose(0) = 0.002;
  const auto before = c.pose_weights(0);
  const IoncOutput<double> out = c.step(in);
  EXPECT_EQ(out.training.skipped, 0);
  EXPECT_EQ(c.pose_weights(0), before);
}

// Measured with the tuned defaults (docs/controller_comparison.md): sigma x 4.7e-5 m, y 1.9e-5 m,
// theta 1.7e-4 rad.
TEST(Nbc, TracksThePaperScenario) {
  const sim::RunSummary m = sim::test::run("nbc");
  sim::test::expect_smooth_and_arrives(m, "nominal");
  // Measured through the firmware task: sigma 2.0e-4 m, 3.5e-5 m, 1.5e-4 rad, means 2.0e-5, -2.7e-5 m,
  // 2.8e-5 rad. The x figure is the start transient (4 mm at 0.15 s, NBC learning from its priors), whose
  // size follows the encoder's resolution: with 800 000 counts per revolution instead of 256 205, sigma_x
  // is 5e-5 m.
  sim::test::expect_tracking_within(m, {2.5e-4, 4.5e-5, 2.5e-4}, {3e-5, 4e-5, 4e-5}, "nominal");
}

TEST(Nbc, UnknownPayloadAndMotorParametersKeepItTracking) {
  const sim::RunSummary payload = sim::test::run("nbc", {"plant.payload=30"});
  sim::test::expect_smooth_and_arrives(payload, "payload");
  sim::test::expect_tracking_within(payload, {7e-5, 3.5e-5, 2.5e-4}, {1e-5, 2e-5, 2e-5}, "payload");
  const sim::RunSummary motor = sim::test::run("nbc", {"plant.Ra=3.25", "plant.KT=0.209"});
  sim::test::expect_smooth_and_arrives(motor, "motor");
  sim::test::expect_tracking_within(motor, {7e-5, 3.5e-5, 2.5e-4}, {1e-5, 2e-5, 2e-5}, "motor");
}

TEST(Nbc, Float32TracksWithinFivePercentOfDouble) {
  sim::test::expect_float_within_five_percent(sim::test::run("nbc"),
                                              sim::test::run("nbc", {"controller.scalar=float"}));
}

TEST(Nbc, TracksOverTheVirtualBusWithLossAndNoise) {
  const sim::RunSummary m =
      sim::test::run_bus("nbc", {"bus.loss=0.1", "noise.wheel_speed=0.01", "noise.current=0.005"});
  // Measured: sigma 1.9e-3 m, 4.4e-4 m, 2.4e-3 rad; mean |du| 1.8 V: the units learn from noisy differences.
  // The x mean is -5.4e-4 m where the voltage takes effect: NBC acts on samples 1 ms old and does not
  // predict them forward, so it lags by about that much of the path. Held to the paper's bar of 1e-3.
  sim::test::expect_smooth_and_arrives(m, "bus", 2.5);
  sim::test::expect_tracking_within(m, {3e-3, 1e-3, 4e-3}, {1e-3, 5e-4, 5e-4}, "bus");
}

}  // namespace
}  // namespace diffbot::core
