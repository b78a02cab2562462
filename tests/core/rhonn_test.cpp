#include "diffbot/core/rhonn.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <random>

#include "plant/plant_model.hpp"

namespace diffbot::core {
namespace {

TEST(Rhonn, KinematicGainIsTJWithMinusOneOverRForTheLeftWheel) {
  const RobotParams<double> p;
  const auto g = nominal_input_gains(p, 0.01, InputGainModel::kEuler);
  const Mat32<double> a = kinematic_gain(g, 0.3);
  const double k = 0.5 * p.r * 0.01;
  EXPECT_DOUBLE_EQ(a(0, 0), k * std::cos(0.3));
  EXPECT_DOUBLE_EQ(a(1, 1), k * std::sin(0.3));
  EXPECT_DOUBLE_EQ(a(2, 0), k / p.R);
  EXPECT_DOUBLE_EQ(a(2, 1),
                   -k / p.R);  // the printed +1/R is a typo: the left wheel turns the robot clockwise
}

TEST(Rhonn, EulerInputGainsAreTheEulerDiscretisation) {
  const RobotParams<double> p;
  const double T = 0.01;
  const auto g = nominal_input_gains(p, T, InputGainModel::kEuler);
  const Mat2<double> expected = T * p.N * p.KT * inertia_matrix(p).inverse();
  EXPECT_NEAR((g.w2 - expected).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(g.w3(0), T / p.La);
  EXPECT_DOUBLE_EQ(g.w3(1), T / p.La);
}

TEST(Rhonn, UntrainedPredictionIsTheKnownStructure) {
  Rhonn<double> nn;
  ASSERT_TRUE(nn.configure(RhonnSettings<double>{}, nominal_input_gains(RobotParams<double>{}, 0.01)));
  BlockState<double> chi;
  chi.pose << 1.0, -0.5, 0.2;
  chi.wheel << 1.5, 1.2;
  chi.current << 0.1, -0.05;
  const Vec2<double> u(2.0, -1.0);
  const auto x = nn.predict(chi, nn.drift(chi, nn.features_of(chi)), u);
  const auto& g = nn.gains();
  EXPECT_NEAR((x.pose - (chi.pose + kinematic_gain(g, 0.2) * chi.wheel)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((x.wheel - (chi.wheel + g.w2 * chi.current)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((x.current - (chi.current + g.w3.cwiseProduct(u))).norm(), 0.0, 1e-15);
}

TEST(Rhonn, TrainingOnThePlantShrinksTheOneStepErrorOfEveryDriveNeuron) {
  // Excite the true plant with a random staircase of voltages and compare the identifier's one-step error
  // in the second half of the run with the error of the untrained (known-structure-only) model.
  const RobotParams<double> p;
  sim::PlantModel<double> plant;
  ASSERT_TRUE(plant.configure(p));
  Rhonn<double> nn;
  ASSERT_TRUE(nn.configure(RhonnSettings<double>{}, nominal_input_gains(p, 0.01, InputGainModel::kEuler)));
  sim::PlantState<double> x = sim::PlantState<double>::Zero();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> volts(-6.0, 6.0);
  Vec2<double> u(0, 0);
  NeuronVector<double> trained = NeuronVector<double>::Zero(), baseline = NeuronVector<double>::Zero();
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    if (k % 50 == 0) u = Vec2<double>(volts(rng), volts(rng));
    BlockState<double> chi{x.segment<3>(0), x.segment<2>(3), x.segment<2>(5)};
    nn.train(chi);
    if (k > n / 2) trained += nn.error().cwiseAbs2();
    const auto f = nn.features_of(chi);
    const auto d = nn.drift(chi, f);
    const auto known = nn.predict(chi, NeuralDrift<double>{chi.pose, chi.wheel, chi.current}, u);
    nn.commit(chi, f, d, u);
    plant.step(x, u, Vec2<double>::Zero(), 0.01, 10, sim::Integrator::kRk4);
    if (k >= n / 2) {
      baseline.segment<3>(0) += (x.segment<3>(0) - known.pose).cwiseAbs2();
      baseline.segment<2>(3) += (x.segment<2>(3) - known.wheel).cwiseAbs2();
      baseline.segment<2>(5) += (x.segment<2>(5) - known.current).cwiseAbs2();
    }
  }
  // The current neurons learn the armature drift almost exactly. The wheel neurons keep the part of the
  // next speed that the voltage of the same tick causes (model (25) has no u in block 2): measured 0.20 and
  // 0.29.
  for (int i = 3; i < 5; ++i) EXPECT_LT(trained(i), 0.4 * baseline(i)) << "neuron " << i + 1;
  for (int i = 5; i < kNeurons; ++i) EXPECT_LT(trained(i), 0.02 * baseline(i)) << "neuron " << i + 1;
  EXPECT_EQ(nn.covariance_resets(), 0u);
  std::printf("one-step error, trained / known structure only:");
  for (int i = 3; i < kNeurons; ++i) std::printf(" %.4f", trained(i) / baseline(i));
  std::printf("\n");
}

TEST(Rhonn, ResetForgetsTheWeights) {
  Rhonn<float> nn;
  ASSERT_TRUE(nn.configure(RhonnSettings<float>{}, nominal_input_gains(RobotParams<float>{}, 0.01f)));
  BlockState<float> chi;
  chi.current << 1.0f, 1.0f;
  const auto f = nn.features_of(chi);
  nn.commit(chi, f, nn.drift(chi, f), Vec2<float>(1.0f, 1.0f));
  chi.current << 0.5f, 0.5f;
  nn.train(chi);
  EXPECT_GT(nn.drive_neuron(2).weights().norm(), 0.0f);
  nn.reset();
  EXPECT_EQ(nn.drive_neuron(2).weights().norm(), 0.0f);
  // No prediction is pending after a reset: training does nothing.
  nn.train(chi);
  EXPECT_EQ(nn.drive_neuron(2).weights().norm(), 0.0f);
}

TEST(Rhonn, RefusesInvalidSettings) {
  Rhonn<double> nn;
  RhonnSettings<double> s;
  s.beta = 0.0;
  EXPECT_FALSE(nn.configure(s, nominal_input_gains(RobotParams<double>{}, 0.01)));
  s = RhonnSettings<double>{};
  s.ekf[4].r = -1.0;
  EXPECT_FALSE(nn.configure(s, nominal_input_gains(RobotParams<double>{}, 0.01)));
}

TEST(Rhonn, PrintedFixedWeightsAreThePapersMatrices) {
  const RobotParams<double> p;
  const auto g = nominal_input_gains(p, 0.01, InputGainModel::kPrinted);
  const Mat32<double> a = kinematic_gain(g, 0.3);
  EXPECT_DOUBLE_EQ(a(0, 0), std::cos(0.3));
  EXPECT_DOUBLE_EQ(a(0, 1), std::cos(0.3));
  EXPECT_DOUBLE_EQ(a(1, 0), std::sin(0.3));
  EXPECT_DOUBLE_EQ(a(2, 0), 1.0 / p.R);
  EXPECT_DOUBLE_EQ(a(2, 1), 1.0 / p.R);  // +1/R as printed
  EXPECT_EQ(g.w2, Mat2<double>::Identity());
  EXPECT_EQ(g.w3, Vec2<double>::Ones());
}

TEST(Rhonn, WithoutTheKnownStructureTheUntrainedDriftIsZero) {
  RhonnSettings<double> s;
  Rhonn<double> ours, printed;
  ASSERT_TRUE(ours.configure(s, nominal_input_gains(RobotParams<double>{}, 0.01)));
  s.known_structure = false;
  ASSERT_TRUE(printed.configure(s, nominal_input_gains(RobotParams<double>{}, 0.01)));
  BlockState<double> chi;
  chi.pose << 1.0, -0.5, 0.2;
  chi.wheel << 1.5, 1.2;
  chi.current << 0.3, -0.2;
  const auto d_ours = ours.drift(chi, ours.features_of(chi));
  const auto d_printed = printed.drift(chi, printed.features_of(chi));
  EXPECT_EQ(d_ours.pose, chi.pose);
  EXPECT_EQ(d_ours.current, chi.current);
  EXPECT_EQ(d_printed.pose, Vec3<double>::Zero());
  EXPECT_EQ(d_printed.wheel, Vec2<double>::Zero());
  EXPECT_EQ(d_printed.current, Vec2<double>::Zero());
}

template <typename S>
Eigen::Matrix<S, Eigen::Dynamic, 1> all_weights(const Rhonn<S>& nn) {
  Eigen::Matrix<S, Eigen::Dynamic, 1> w(3 * kPoseRegressors + 4 * kDriveRegressors);
  for (int i = 0; i < 3; ++i)
    w.template segment<kPoseRegressors>(i * kPoseRegressors) = nn.pose_neuron(i).weights();
  for (int i = 0; i < 4; ++i)
    w.template segment<kDriveRegressors>(3 * kPoseRegressors + i * kDriveRegressors) =
        nn.drive_neuron(i).weights();
  return w;
}

TEST(Rhonn, RandomInitialWeightsComeFromTheSeedWithinTheBound) {
  const auto g = nominal_input_gains(RobotParams<float>{}, 0.01f);
  RhonnSettings<float> s;
  Rhonn<float> zero;
  ASSERT_TRUE(zero.configure(s, g));
  EXPECT_EQ(all_weights(zero).norm(), 0.0f);
  s.random_initial_weights = true;
  s.initial_weight_bound = 0.5f;
  s.weight_seed = 7;
  Rhonn<float> a, b, c;
  ASSERT_TRUE(a.configure(s, g));
  ASSERT_TRUE(b.configure(s, g));
  s.weight_seed = 8;
  ASSERT_TRUE(c.configure(s, g));
  const auto wa = all_weights(a);
  EXPECT_EQ(wa, all_weights(b));  // same seed, same draw
  EXPECT_NE(wa, all_weights(c));  // another seed, another draw
  EXPECT_LE(wa.cwiseAbs().maxCoeff(), 0.5f);
  EXPECT_GT(wa.cwiseAbs().minCoeff(), 0.0f);
  a.reset();
  EXPECT_EQ(all_weights(a), wa);  // every enable starts from the same draw
  s.initial_weight_bound = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(c.configure(s, g));
}

}  // namespace
}  // namespace diffbot::core
