// The high-order neural unit: prior plus EKF-trained weights, with the control direction projected.

#include "diffbot/core/hon.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace diffbot::core {
namespace {

using Unit = HighOrderUnit<double, 3>;
using Vec = Unit::Vector;

EkfSettings<double> ekf() { return {1e2, 1e-4, 0.0, 1.0, 1e12}; }

TEST(HighOrderUnit, StartsAtItsPriorAndLearnsALinearMap) {
  Unit u;
  ASSERT_TRUE(u.configure(ekf(), Vec(1.0, 0.0, 0.0), 0.1));
  EXPECT_DOUBLE_EQ(u.output(Vec(2.0, 5.0, 1.0)), 2.0);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  const Vec truth(3.0, -2.0, 0.5);
  for (int k = 0; k < 50; ++k) {
    const Vec phi(d(rng), d(rng), 1.0);
    EXPECT_EQ(u.train(phi, truth.dot(phi)), EkfStatus::kUpdated);
  }
  EXPECT_LT((u.weights() - truth).norm(), 1e-6);
}

TEST(HighOrderUnit, ProjectionKeepsTheControlDirectionAboveItsFloor) {
  Unit u;
  ASSERT_TRUE(u.configure(ekf(), Vec(1.0, 0.0, 0.0), 0.2));
  for (int k = 0; k < 20; ++k) (void)u.train(Vec(1.0, 0.0, 0.0), -5.0);  // data asking for a reversed sign
  EXPECT_DOUBLE_EQ(u.weights()(0), 0.2);
  EXPECT_DOUBLE_EQ(u.output(Vec(1.0, 0.0, 0.0)), 0.2);
}

TEST(HighOrderUnit, ResetReturnsToThePrior) {
  Unit u;
  ASSERT_TRUE(u.configure(ekf(), Vec(1.0, 2.0, 0.0), 0.1));
  (void)u.train(Vec(1.0, 1.0, 1.0), 10.0);
  EXPECT_NE(u.weights()(2), 0.0);
  u.reset();
  EXPECT_EQ(u.weights(), Vec(1.0, 2.0, 0.0));
}

TEST(HighOrderUnit, NonFiniteTrainingDataIsSkipped) {
  Unit u;
  ASSERT_TRUE(u.configure(ekf(), Vec(1.0, 0.0, 0.0), 0.1));
  EXPECT_EQ(u.train(Vec(1.0, std::numeric_limits<double>::quiet_NaN(), 0.0), 1.0), EkfStatus::kSkipped);
  EXPECT_EQ(u.train(Vec(1.0, 0.0, 0.0), std::numeric_limits<double>::infinity()), EkfStatus::kSkipped);
  EXPECT_EQ(u.weights(), Vec(1.0, 0.0, 0.0));
}

TEST(HighOrderUnit, InvalidSettingsAreRefused) {
  Unit u;
  EXPECT_FALSE(u.configure(ekf(), Vec(std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0), 0.1));
  EXPECT_FALSE(u.configure({-1.0, 1.0, 0.0, 1.0, 1e12}, Vec::Zero(), 0.1));
}

}  // namespace
}  // namespace diffbot::core
