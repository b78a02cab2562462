#include "diffbot/core/discretize.hpp"
#include "diffbot/core/age_predictor.hpp"

#include <gtest/gtest.h>

#include "plant/plant_model.hpp"

namespace diffbot::core {
namespace {

TEST(Discretize, MatrixExponentialOfADiagonalIsTheScalarExponential) {
  Eigen::Matrix<double, 3, 3> a = Eigen::Vector3d(-1.0, 0.5, -3.0).asDiagonal();
  const auto e = matrix_exponential<double, 3>(a);
  EXPECT_NEAR(e(0, 0) / std::exp(-1.0), 1.0, 1e-12);
  EXPECT_NEAR(e(1, 1) / std::exp(0.5), 1.0, 1e-12);
  EXPECT_NEAR(e(2, 2) / std::exp(-3.0), 1.0, 1e-12);
  EXPECT_NEAR(e(0, 1), 0.0, 1e-15);
}

TEST(Discretize, ZohGainsMatchAFineIntegrationOfModel1) {
  // With d = 0 the Coriolis term vanishes and the drive part of model (1) is linear, so one tick of the fine
  // RK4 plant from a unit current (or a unit voltage) gives the ZOH gains independently.
  RobotParams<double> p;
  p.d = 0.0;
  const double T = 0.01;
  const DriveGains<double> g = zoh_drive_gains(p, T);
  sim::PlantModel<double> plant;
  ASSERT_TRUE(plant.configure(p));
  for (int j = 0; j < 2; ++j) {
    sim::PlantState<double> x = sim::PlantState<double>::Zero();
    x(5 + j) = 1.0;
    plant.step(x, Vec2<double>::Zero(), Vec2<double>::Zero(), T, 1000, sim::Integrator::kRk4);
    EXPECT_NEAR(x(3), g.current_to_wheel(0, j), 1e-9);
    EXPECT_NEAR(x(4), g.current_to_wheel(1, j), 1e-9);
    sim::PlantState<double> y = sim::PlantState<double>::Zero();
    Vec2<double> u = Vec2<double>::Zero();
    u(j) = 1.0;
    plant.step(y, u, Vec2<double>::Zero(), T, 1000, sim::Integrator::kRk4);
    EXPECT_NEAR(y(3), g.voltage_to_wheel(0, j), 1e-9);
    EXPECT_NEAR(y(5), g.voltage_to_current(0, j), 1e-9);
    EXPECT_NEAR(y(6), g.voltage_to_current(1, j), 1e-9);
  }
}

TEST(AgePredictor, AdvancesAsTheFinePlantDoesOverAPartOfAStep) {
  // Straight-line drive (d = 0: no Coriolis term), a moving state and a held voltage: the tabulated step over
  // 37 % of a tick against 1000 RK4 substeps of model (1). The table's linear interpolation between 1/16
  // steps costs about 1e-4 of the change.
  RobotParams<double> p;
  p.d = 0.0;
  const double T = 0.01, fraction = 0.37;
  AgePredictor<double> predictor;
  ASSERT_TRUE(predictor.configure(p, T));
  BlockState<double> chi;
  chi.pose = Vec3<double>(1.0, -0.5, 0.3);
  chi.wheel = Vec2<double>(2.0, 1.5);
  chi.current = Vec2<double>(1.2, -0.4);
  const Vec2<double> u(6.0, -3.0);
  const BlockState<double> out = predictor.advance(chi, u, fraction);
  sim::PlantModel<double> plant;
  ASSERT_TRUE(plant.configure(p));
  sim::PlantState<double> x;
  x << chi.pose, chi.wheel, chi.current;
  plant.step(x, u, Vec2<double>::Zero(), fraction * T, 1000, sim::Integrator::kRk4);
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(out.wheel(j), x(3 + j), 1e-3 * std::abs(x(3 + j) - chi.wheel(j))) << j;
    EXPECT_NEAR(out.current(j), x(5 + j), 1e-3 * std::abs(x(5 + j) - chi.current(j))) << j;
  }
  // The pose with the mean of the end speeds (trapezoid): within 1 % of its change.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(out.pose(i), x(i), 1e-2 * std::abs(x(i) - chi.pose(i))) << i;
}

TEST(AgePredictor, NoAgeLeavesTheStateAndAFullAgeIsOneZohStep) {
  RobotParams<double> p;
  AgePredictor<double> predictor;
  ASSERT_TRUE(predictor.configure(p, 0.01));
  BlockState<double> chi;
  chi.pose = Vec3<double>(0.2, 0.1, -0.4);
  chi.wheel = Vec2<double>(-1.0, 3.0);
  chi.current = Vec2<double>(0.5, 2.0);
  const Vec2<double> u(-4.0, 10.0);
  const BlockState<double> same = predictor.advance(chi, u, 0.0);
  EXPECT_EQ(same.wheel, chi.wheel);
  EXPECT_EQ(same.current, chi.current);
  EXPECT_EQ(same.pose, chi.pose);
  // Ages outside [0, T] are held to it: the task's feedback timeout, not the predictor, handles stale data.
  const BlockState<double> full = predictor.advance(chi, u, 1.0);
  const BlockState<double> beyond = predictor.advance(chi, u, 3.0);
  EXPECT_EQ(full.wheel, beyond.wheel);
  const DriveGains<double> g = zoh_drive_gains(p, 0.01);
  const Vec2<double> from_u = g.voltage_to_current * u;
  const BlockState<double> at_rest = predictor.advance(BlockState<double>{}, u, 1.0);
  EXPECT_NEAR(at_rest.current(0), from_u(0), 1e-12);
  EXPECT_NEAR(at_rest.current(1), from_u(1), 1e-12);
}

TEST(Discretize, MatrixExponentialOfAStiffSystemStaysFinite) {
  // A 1 nH armature: the electrical pole decays within a nanosecond, so the step's current part is the static
  // gain 1 / Ra and the exponential must not overflow.
  RobotParams<double> p;
  p.La = 1e-9;
  const DriveGains<double> g = zoh_drive_gains(p, 0.01);
  ASSERT_TRUE(g.voltage_to_current.allFinite());
  EXPECT_GT(g.voltage_to_current(0, 0), 0.0);
  EXPECT_LT(g.voltage_to_current(0, 0), 1.0 / p.Ra + 1e-9);
}

}  // namespace
}  // namespace diffbot::core
