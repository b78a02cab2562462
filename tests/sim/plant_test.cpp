#include "plant/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace diffbot::sim {
namespace {

Plant make_plant(Integrator integrator = Integrator::kRk4, int substeps = 10) {
  PlantConfig c;
  c.integrator = integrator;
  c.substeps = substeps;
  return Plant(c);
}

TEST(Plant, EqualVoltagesReachTheAnalyticSteadyState) {
  // Straight motion: theta_dot = 0, so C = 0 and the steady state solves
  //   0 = -d nu + N K_T i,   0 = u - R_a i - N K_E nu.
  Plant plant = make_plant();
  const core::RobotParams<double> p;
  const double u = 6.0;
  for (int k = 0; k < 300; ++k) plant.step({u, u}, {0, 0}, 0.01);
  const double nu = u / (p.Ra * p.d11 / (p.N * p.KT) + p.N * p.KE);
  const double i = p.d11 * nu / (p.N * p.KT);
  EXPECT_NEAR(plant.state()(3), nu, 1e-6);
  EXPECT_NEAR(plant.state()(4), nu, 1e-6);
  EXPECT_NEAR(plant.state()(5), i, 1e-8);
  EXPECT_NEAR(plant.state()(6), i, 1e-8);
}

TEST(Plant, EqualVoltagesDriveStraight) {
  Plant plant = make_plant();
  State7 x0 = State7::Zero();
  x0(2) = 0.4;
  plant.set_state(x0);
  for (int k = 0; k < 500; ++k) plant.step({3.0, 3.0}, {0, 0}, 0.01);
  const auto& x = plant.state();
  EXPECT_NEAR(x(2), 0.4, 1e-12);
  EXPECT_NEAR(std::atan2(x(1), x(0)), 0.4, 1e-9);
  EXPECT_GT(std::hypot(x(0), x(1)), 1.0);
}

TEST(Plant, OppositeVoltagesTurnOnTheSpotWhenTheCentreOfMassIsOnTheAxle) {
  PlantConfig c;
  c.robot.d = 0.0;  // C = 0: nothing couples the rotation into the translation
  Plant plant(c);
  for (int k = 0; k < 500; ++k) plant.step({3.0, -3.0}, {0, 0}, 0.01);
  const auto& x = plant.state();
  EXPECT_NEAR(x(0), 0.0, 1e-12);
  EXPECT_NEAR(x(1), 0.0, 1e-12);
  EXPECT_GT(x(2), 0.5);  // right wheel forward, left back: counter-clockwise
  EXPECT_NEAR(x(3), -x(4), 1e-9);
}

TEST(Plant, OppositeVoltagesTurnNearlyOnTheSpotWithTheOffsetCentreOfMass) {
  // With d = 0.3 m the Coriolis term C chi_2 = c theta_dot [nu_2, -nu_1] is a common-mode torque when
  // nu_2 = -nu_1 (the body's centripetal force), so the axle drifts slightly while the robot spins.
  Plant plant = make_plant();
  for (int k = 0; k < 500; ++k) plant.step({3.0, -3.0}, {0, 0}, 0.01);
  const auto& x = plant.state();
  EXPECT_GT(x(2), 0.5);
  EXPECT_LT(std::hypot(x(0), x(1)), 0.02);
  EXPECT_GT(std::hypot(x(0), x(1)), 1e-4);
}

TEST(Plant, SwappingTheWheelsMirrorsThePath) {
  Plant a = make_plant(), b = make_plant();
  for (int k = 0; k < 400; ++k) {
    const double u1 = 4.0 + std::sin(0.05 * k), u2 = 2.0 + std::cos(0.03 * k);
    a.step({u1, u2}, {0.1, -0.2}, 0.01);
    b.step({u2, u1}, {-0.2, 0.1}, 0.01);
  }
  const auto& xa = a.state();
  const auto& xb = b.state();
  EXPECT_NEAR(xa(0), xb(0), 1e-9);
  EXPECT_NEAR(xa(1), -xb(1), 1e-9);
  EXPECT_NEAR(xa(2), -xb(2), 1e-9);
  EXPECT_NEAR(xa(3), xb(4), 1e-9);
  EXPECT_NEAR(xa(5), xb(6), 1e-9);
}

double error_with_substeps(Integrator integrator, int substeps, const State7& reference) {
  Plant p = make_plant(integrator, substeps);
  for (int k = 0; k < 100; ++k) p.step({5.0 + 3.0 * std::sin(0.1 * k), 2.0}, {0, 0}, 0.01);
  return (p.state() - reference).norm();
}

TEST(Plant, Rk4ConvergesAtFourthOrderAndEulerAtFirst) {
  Plant fine = make_plant(Integrator::kRk4, 2000);
  for (int k = 0; k < 100; ++k) fine.step({5.0 + 3.0 * std::sin(0.1 * k), 2.0}, {0, 0}, 0.01);
  const State7 ref = fine.state();
  const double rk4_coarse = error_with_substeps(Integrator::kRk4, 2, ref);
  const double rk4_half = error_with_substeps(Integrator::kRk4, 4, ref);
  EXPECT_NEAR(std::log2(rk4_coarse / rk4_half), 4.0, 0.3);
  const double euler_coarse = error_with_substeps(Integrator::kEuler, 20, ref);
  const double euler_half = error_with_substeps(Integrator::kEuler, 40, ref);
  EXPECT_NEAR(std::log2(euler_coarse / euler_half), 1.0, 0.15);
}

TEST(Plant, VoltageIsSaturatedAndNonFiniteCommandsBecomeZero) {
  Plant p = make_plant();
  p.step({100.0, -100.0}, {0, 0}, 0.01);
  EXPECT_EQ(p.applied_input(), Vec2(24.0, -24.0));
  p.step({std::nan(""), 1.0}, {0, 0}, 0.01);
  EXPECT_EQ(p.applied_input(), Vec2(0.0, 0.0));
}

TEST(Plant, DisturbanceTorqueSlowsTheWheels) {
  Plant free_plant = make_plant(), loaded = make_plant();
  for (int k = 0; k < 200; ++k) {
    free_plant.step({6.0, 6.0}, {0, 0}, 0.01);
    loaded.step({6.0, 6.0}, {1.0, 1.0}, 0.01);
  }
  EXPECT_LT(loaded.state()(3), free_plant.state()(3));
}

TEST(Plant, PayloadAddsMassAndInertiaInProportion) {
  PlantConfig c;
  c.payload = 30.0;
  const Plant p(c);
  EXPECT_DOUBLE_EQ(p.params().mc, 60.0);
  EXPECT_DOUBLE_EQ(p.params().Ic, 31.25);
}

TEST(Plant, RejectsInvalidConfiguration) {
  PlantConfig c;
  c.substeps = 0;
  EXPECT_THROW(Plant{c}, std::invalid_argument);
  c = PlantConfig{};
  c.robot.La = 0.0;
  EXPECT_THROW(Plant{c}, std::invalid_argument);
}

/// A small robot's DC gear motors with armature time constant La/Ra = `tau_e` (1.6 kg, 0.033 m wheels).
PlantConfig small_robot(double tau_e) {
  PlantConfig c;
  core::RobotParams<double>& p = c.robot;
  p.R = 0.08;
  p.d = 0.01;
  p.r = 0.033;
  p.mc = 1.4;
  p.mw = 0.1;
  p.Ic = 0.006;
  p.Iw = 2e-5;
  p.Im = 1e-5;
  p.Ra = 2.0;
  p.La = tau_e * p.Ra;
  p.KE = p.KT = 0.008;
  p.N = 30;
  p.d11 = p.d22 = 1e-4;
  c.u_max = 12.0;
  return c;
}

/// Position after 1 s of a voltage step (unequal wheels: it turns as it goes).
Eigen::Vector2d step_response_position(PlantConfig c) {
  Plant p(c);
  for (int k = 0; k < 100; ++k) p.step({9.0, 6.0}, {0, 0}, 0.01);
  return p.state().head<2>();
}

TEST(Plant, FastAndSlowArmaturesIntegrateWithin1umOfAHundredTimesFinerStep) {
  for (const double tau_e : {0.1e-3, 50e-3}) {
    PlantConfig c = small_robot(tau_e);
    const int steps = Plant(c).steps_per_period(0.01);
    const Eigen::Vector2d x = step_response_position(c);
    ASSERT_TRUE(x.allFinite()) << "La/Ra " << tau_e;
    c.substeps = 100 * steps;
    const Eigen::Vector2d fine = step_response_position(c);
    std::printf("La/Ra %g s: %d steps per period, %.3g m from the finer integration\n", tau_e, steps,
                (x - fine).norm());
    EXPECT_LT((x - fine).norm(), 1e-6) << "La/Ra " << tau_e << " s, " << steps << " steps per period";
    EXPECT_GT(x.norm(), 0.1) << "it drove";
  }
}

TEST(Plant, StepCountFollowsTheFastestModeAndKeepsThePapersRobotAtTheAskedCount) {
  EXPECT_EQ(make_plant().steps_per_period(0.01), 10) << "the paper's robot (La/Ra 19 ms): as asked";
  const Plant fast(small_robot(0.1e-3));
  EXPECT_GT(fast.fastest_rate(), 0.9 / 0.1e-3) << "about the armature's own pole";
  EXPECT_GE(fast.steps_per_period(0.01),
            static_cast<int>(0.01 * fast.fastest_rate() / PlantModel<double>::kMaxStepPerTimeConstant));
  // The step that diverged at a fixed 10 substeps: La/Ra 0.3 ms.
  PlantConfig c = small_robot(0.3e-3);
  c.substeps = 10;
  EXPECT_TRUE(step_response_position(c).allFinite());
}

TEST(Plant, CoulombFrictionSlowsTheWheelsAndMotorMismatchTurnsOnEqualVoltages) {
  PlantConfig ideal = small_robot(1e-3);
  PlantConfig rubbing = ideal;
  rubbing.imperfections.coulomb = 0.01;
  PlantConfig mismatched = ideal;
  mismatched.imperfections.motor_scale = Vec2(1.03, 0.97);
  Plant a(ideal), b(rubbing), c(mismatched);
  for (int k = 0; k < 200; ++k) {
    a.step({6.0, 6.0}, {0, 0}, 0.01);
    b.step({6.0, 6.0}, {0, 0}, 0.01);
    c.step({6.0, 6.0}, {0, 0}, 0.01);
  }
  EXPECT_LT(b.state()(3), a.state()(3) - 0.1) << "friction costs speed";
  EXPECT_NEAR(a.state()(2), 0.0, 1e-12) << "the ideal robot drives straight";
  EXPECT_GT(std::abs(c.state()(2)), 0.01) << "a 3 % mismatch turns the robot";
  PlantConfig bad = ideal;
  bad.imperfections.motor_scale = Vec2(0.0, 1.0);
  EXPECT_THROW(Plant{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace diffbot::sim
