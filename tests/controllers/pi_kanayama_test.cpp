// The classical baseline: Kanayama's law over IMC-tuned PI wheel loops.

#include "diffbot/core/pi_kanayama.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "closed_loop_support.hpp"
#include "diffbot/core/baseline_defaults.hpp"

namespace diffbot::core {
namespace {

PiKanayama<double> configured(const PiKanayamaSettings<double>& s = default_pi_settings<double>()) {
  PiKanayama<double> c;
  EXPECT_TRUE(c.configure(s));
  return c;
}

TEST(PiKanayama, GainsAreTheImcRuleOnTheNominalFirstOrderWheel) {
  const PiKanayamaSettings<double> s = default_pi_settings<double>();
  const PiKanayama<double> c = configured(s);
  const RobotParams<double> p;
  const double damping = p.d11 + p.N * p.KT * p.N * p.KE / p.Ra;  // viscous + back-EMF
  const double tau = inertia_matrix(p)(0, 0) / damping;
  const double gain = (p.N * p.KT / p.Ra) / damping;
  EXPECT_NEAR(c.wheel_time_constant(), tau, 1e-12);
  EXPECT_NEAR(c.wheel_gain(), gain, 1e-12);
  EXPECT_NEAR(c.proportional_gain(), tau / (gain * s.lambda), 1e-9);
  EXPECT_NEAR(c.integral_gain(), 1.0 / (gain * s.lambda), 1e-9);
  EXPECT_NEAR(tau, 0.0437, 1e-4);  // 44 ms: the robot's wheels with the back-EMF damping
}

TEST(PiKanayama, OnTheReferenceItCommandsTheReferenceWheelSpeeds) {
  PiKanayama<double> c = configured();
  IoncInput<double> in = sim::test::input_at_rest<double>();
  in.reference_twist = {0.2, 0.1};
  const IoncOutput<double> out = c.step(in);
  ASSERT_TRUE(out.valid);
  EXPECT_NEAR(out.wheel_desired(0), (0.2 + 0.75 * 0.1) / 0.15, 1e-12);
  EXPECT_NEAR(out.wheel_desired(1), (0.2 - 0.75 * 0.1) / 0.15, 1e-12);
}

TEST(PiKanayama, LateralErrorTurnsTheRobotTowardThePath) {
  PiKanayama<double> c = configured();
  IoncInput<double> in = sim::test::input_at_rest<double>();
  in.reference_twist = {0.2, 0.0};
  for (auto& r : in.reference) r = Vec3<double>(0.0, 0.01, 0.0);  // the path is 1 cm to the robot's left
  const IoncOutput<double> out = c.step(in);
  EXPECT_GT(out.wheel_desired(0), out.wheel_desired(1));  // right wheel faster: turn left
}

TEST(PiKanayama, BackCalculationKeepsTheIntegratorFromWindingUp) {
  PiKanayamaSettings<double> s = default_pi_settings<double>();
  s.u_max = 2.0;
  PiKanayama<double> c = configured(s);
  IoncInput<double> in = sim::test::input_at_rest<double>();
  in.reference_twist = {0.5, 0.0};  // needs about 4.4 V at standstill; the supply gives 2 V
  IoncOutput<double> out;
  double early = 0.0;
  for (int k = 0; k < 2000; ++k) {
    out = c.step(in);
    if (k == 200) early = out.u_unsaturated(0);
  }
  EXPECT_TRUE(out.saturated);
  // The integrator settles where sat(u) - u balances K_i e: no growth over 18 s of saturation (a plain
  // integrator would have added K_i T e = 1.5 V per tick).
  EXPECT_NEAR(out.u_unsaturated(0), early, 1e-9);
  EXPECT_NEAR(out.u_unsaturated(0), s.u_max + c.proportional_gain() * 0.5 / 0.15, 1e-6);
  // Back within the supply, the loop leaves saturation within a few ticks.
  in.reference_twist = {0.05, 0.0};
  in.chi.wheel = Vec2<double>::Constant(0.05 / 0.15);
  int ticks = 0;
  for (out = c.step(in); out.saturated && ticks < 100; out = c.step(in)) ++ticks;
  EXPECT_LT(ticks, 10);
}

TEST(PiKanayama, NonFiniteInputGivesZeroVoltsAndInvalid) {
  PiKanayama<float> c;
  ASSERT_TRUE(c.configure(default_pi_settings<float>()));
  IoncInput<float> in = sim::test::input_at_rest<float>();
  in.chi.wheel(0) = std::numeric_limits<float>::quiet_NaN();
  const IoncOutput<float> out = c.step(in);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.u, Vec2<float>::Zero());
}

TEST(PiKanayama, InvalidSettingsAreRefused) {
  PiKanayama<double> c;
  PiKanayamaSettings<double> s = default_pi_settings<double>();
  s.lambda = 0.0;
  EXPECT_FALSE(c.configure(s));
  s = default_pi_settings<double>();
  s.nominal.Ra = -1.0;
  EXPECT_FALSE(c.configure(s));
  s = default_pi_settings<double>();
  s.k_y = -1.0;
  EXPECT_FALSE(c.configure(s));
}

// Measured with the tuned defaults (docs/controller_comparison.md): sigma x 6.1e-5 m, y 6.0e-6 m,
// theta 1.6e-4 rad.
TEST(PiKanayama, TracksThePaperScenario) {
  const sim::RunSummary m = sim::test::run("pi");
  sim::test::expect_smooth_and_arrives(m, "nominal");
  sim::test::expect_tracking_within(m, {1e-4, 1.5e-5, 3e-4}, {1e-5, 1e-5, 5e-5}, "nominal");
}

TEST(PiKanayama, UnknownPayloadAndMotorParametersKeepItTracking) {
  const sim::RunSummary payload = sim::test::run("pi", {"plant.payload=30"});
  sim::test::expect_smooth_and_arrives(payload, "payload");
  sim::test::expect_tracking_within(payload, {2e-4, 3e-5, 7e-4}, {1e-5, 1e-5, 5e-5}, "payload");
  const sim::RunSummary motor = sim::test::run("pi", {"plant.Ra=3.25", "plant.KT=0.209"});
  sim::test::expect_smooth_and_arrives(motor, "motor");
  sim::test::expect_tracking_within(motor, {1e-4, 1.5e-5, 3e-4}, {1e-5, 1e-5, 5e-5}, "motor");
}

TEST(PiKanayama, Float32TracksWithinFivePercentOfDouble) {
  sim::test::expect_float_within_five_percent(sim::test::run("pi"),
                                              sim::test::run("pi", {"controller.scalar=float"}));
}

TEST(PiKanayama, TracksOverTheVirtualBusWithLossAndNoise) {
  const sim::RunSummary m =
      sim::test::run_bus("pi", {"bus.loss=0.1", "noise.wheel_speed=0.01", "noise.current=0.005"});
  sim::test::expect_smooth_and_arrives(m, "bus");
  sim::test::expect_tracking_within(m, {2e-3, 1e-3, 2e-3}, {5e-4, 5e-4, 5e-4}, "bus");
}

}  // namespace
}  // namespace diffbot::core
