// The super-twisting baseline: the STA itself, the gain rule, and the closed loop on the paper scenario.

#include "diffbot/core/hosm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "closed_loop_support.hpp"
#include "diffbot/core/baseline_defaults.hpp"

namespace diffbot::core {
namespace {

TEST(SuperTwisting, LevantRuleGivesTheGainsFromTheBound) {
  const SuperTwistingGains<double> g = levant_gains(100.0, 5.0);
  EXPECT_DOUBLE_EQ(g.k1, 15.0);
  EXPECT_DOUBLE_EQ(g.k2, 110.0);
  EXPECT_DOUBLE_EQ(g.v_max, 5.0);
}

/// s_k+1 = s_k + T (w_k + rho(t)), rho = sin(50 t) (|rho_dot| = 50 <= L = 100), for `seconds`.
double perturbed_integrator(double k2_scale, double seconds, double* reached = nullptr) {
  SuperTwistingGains<double> g = levant_gains(100.0, 10.0);
  g.k2 *= k2_scale;
  SuperTwisting<double> sta;
  const double T = 1e-4;
  Vec2<double> s(1.0, -0.5);
  double worst = 0.0;
  for (int k = 0; k * T < seconds; ++k) {
    const double t = k * T;
    const Vec2<double> w = sta.step(s, g, T, true);
    s += T * (w + Vec2<double>::Constant(std::sin(50.0 * t)));
    if (reached != nullptr && *reached < 0.0 && s.cwiseAbs().maxCoeff() < 1e-3) *reached = t;
    if (t > seconds - 0.5) worst = std::max(worst, s.cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(SuperTwisting, RejectsALipschitzPerturbationToOrderTSquared) {
  double reached = -1.0;
  const double worst = perturbed_integrator(1.0, 2.0, &reached);
  EXPECT_GE(reached, 0.0);
  EXPECT_LT(reached, 1.0);  // finite-time convergence from |s| = 1
  EXPECT_LT(worst, 1e-5);   // then |s| = O(T^2) with T = 1e-4, whatever the perturbation does
  // Without the integral term the perturbation is only attenuated, not rejected.
  EXPECT_GT(perturbed_integrator(0.0, 2.0), 10.0 * worst);
}

TEST(SuperTwisting, IntegralTermStaysWithinItsBound) {
  SuperTwisting<float> sta;
  const SuperTwistingGains<float> g = levant_gains(1e4f, 3.0f);
  for (int k = 0; k < 1000; ++k) (void)sta.step(Vec2<float>(1.0f, -1.0f), g, 0.01f, true);
  EXPECT_FLOAT_EQ(sta.integral()(0), -3.0f);
  EXPECT_FLOAT_EQ(sta.integral()(1), 3.0f);
}

TEST(Hosm, NoIntegrationOnTicksWithoutANewMeasurement) {
  Hosm<double> c;
  ASSERT_TRUE(c.configure(default_hosm_settings<double>()));
  IoncInput<double> in = sim::test::input_at_rest<double>();
  in.reference_twist = {0.2, 0.0};
  in.measured = false;
  const IoncOutput<double> a = c.step(in);
  const IoncOutput<double> b = c.step(in);
  EXPECT_TRUE(a.valid && b.valid);
  EXPECT_EQ(a.u, b.u);  // nothing integrated, nothing changed
}

TEST(Hosm, NonFiniteInputGivesZeroVoltsAndInvalid) {
  Hosm<float> c;
  ASSERT_TRUE(c.configure(default_hosm_settings<float>()));
  IoncInput<float> in = sim::test::input_at_rest<float>();
  in.reference[1](2) = std::numeric_limits<float>::infinity();
  const IoncOutput<float> out = c.step(in);
  EXPECT_FALSE(out.valid);
  EXPECT_EQ(out.u, Vec2<float>::Zero());
}

TEST(Hosm, InvalidSettingsAreRefused) {
  Hosm<double> c;
  HosmSettings<double> s = default_hosm_settings<double>();
  s.lambda = 0.0;
  EXPECT_FALSE(c.configure(s));
  s = default_hosm_settings<double>();
  s.wheel_bound = -1.0;
  EXPECT_FALSE(c.configure(s));
  s = default_hosm_settings<double>();
  s.nominal.La = 0.0;
  EXPECT_FALSE(c.configure(s));
}

// Measured with the tuned defaults (docs/controller_comparison.md): sigma x 3.6e-5 m, y 2.7e-6 m,
// theta 7.8e-5 rad.
TEST(Hosm, TracksThePaperScenario) {
  const sim::RunSummary m = sim::test::run("hosm");
  sim::test::expect_smooth_and_arrives(m, "nominal");
  sim::test::expect_tracking_within(m, {6e-5, 5e-6, 1.5e-4}, {1e-5, 1e-5, 1e-5}, "nominal");
}

TEST(Hosm, UnknownPayloadAndMotorParametersKeepItTracking) {
  const sim::RunSummary payload = sim::test::run("hosm", {"plant.payload=30"});
  sim::test::expect_smooth_and_arrives(payload, "payload");
  sim::test::expect_tracking_within(payload, {5e-4, 2e-4, 1.2e-3}, {3e-5, 1e-5, 1e-5}, "payload");
  const sim::RunSummary motor = sim::test::run("hosm", {"plant.Ra=3.25", "plant.KT=0.209"});
  sim::test::expect_smooth_and_arrives(motor, "motor");
  sim::test::expect_tracking_within(motor, {4e-4, 1e-4, 1e-3}, {4e-5, 2e-5, 8e-5}, "motor");
}

TEST(Hosm, Float32TracksWithinFivePercentOfDouble) {
  sim::test::expect_float_within_five_percent(sim::test::run("hosm"),
                                              sim::test::run("hosm", {"controller.scalar=float"}));
}

TEST(Hosm, TracksOverTheVirtualBusWithLossAndNoise) {
  const sim::RunSummary m =
      sim::test::run_bus("hosm", {"bus.loss=0.1", "noise.wheel_speed=0.01", "noise.current=0.005"});
  // Measured: sigma 5.9e-4 m, 2.3e-4 m, 1.1e-3 rad; mean |du| 0.69 V (the STA acts on the noise).
  sim::test::expect_smooth_and_arrives(m, "bus", 1.0);
  sim::test::expect_tracking_within(m, {2e-3, 1e-3, 3e-3}, {5e-4, 5e-4, 5e-4}, "bus");
}

}  // namespace
}  // namespace diffbot::core
