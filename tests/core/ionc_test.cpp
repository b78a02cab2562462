#include "diffbot/core/ionc.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "diffbot/core/defaults.hpp"
#include "plant/plant_model.hpp"

namespace diffbot::core {
namespace {

template <typename S>
class IoncTyped : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(IoncTyped, Scalars);

template <typename S>
IoncInput<S> straight_input(const BlockState<S>& chi, const Vec3<S>& ref0, S v, S T) {
  IoncInput<S> in;
  in.chi = chi;
  in.reference_twist = Twist<S>{v, S(0)};
  in.reference[0] = ref0;
  for (unsigned i = 1; i < kReferenceWindow; ++i)
    in.reference[i] = unicycle_step(in.reference[i - 1], in.reference_twist, T);
  return in;
}

TYPED_TEST(IoncTyped, TracksAStraightReferenceOnThePlant) {
  using S = TypeParam;
  Ionc<S> c;
  ASSERT_TRUE(c.configure(default_ionc_settings<S>()));
  sim::PlantModel<double> plant;
  ASSERT_TRUE(plant.configure(RobotParams<double>{}));
  sim::PlantState<double> x = sim::PlantState<double>::Zero();
  ReferenceGenerator<S> ref;
  ref.reset(Vec3<S>::Zero());
  const S T = S(0.01);
  double worst = 0.0;
  for (int k = 0; k < 500; ++k) {
    ref.update(Twist<S>{S(0.2), S(0)}, TwistLimits<S>{}, T);
    BlockState<S> chi{x.segment<3>(0).cast<S>(), x.segment<2>(3).cast<S>(), x.segment<2>(5).cast<S>()};
    IoncInput<S> in;
    in.chi = chi;
    in.reference = ref.window();
    in.reference_twist = ref.twist();
    const auto out = c.step(in);
    ASSERT_TRUE(out.valid);
    if (k > 100) worst = std::max(worst, (x.segment<3>(0) - ref.pose().template cast<double>()).norm());
    plant.step(x, out.u.template cast<double>(), Vec2<double>::Zero(), 0.01, 10, sim::Integrator::kRk4);
    ref.advance();
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_NEAR(x(0), 0.2 * 5.0, 0.02);
}

TYPED_TEST(IoncTyped, NonFiniteInputGivesZeroVoltsAndInvalid) {
  using S = TypeParam;
  Ionc<S> c;
  ASSERT_TRUE(c.configure(default_ionc_settings<S>()));
  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  for (int field = 0; field < 5; ++field) {
    auto in = straight_input<S>(BlockState<S>{}, Vec3<S>::Zero(), S(0.2), S(0.01));
    if (field == 0) in.chi.pose(1) = nan;
    if (field == 1) in.chi.wheel(0) = inf;
    if (field == 2) in.chi.current(1) = -inf;
    if (field == 3) in.reference[2](2) = nan;
    if (field == 4) in.reference_twist.omega = nan;
    const auto out = c.step(in);
    EXPECT_FALSE(out.valid) << "field " << field;
    EXPECT_EQ(out.u, Vec2<S>::Zero()) << "field " << field;
  }
}

TYPED_TEST(IoncTyped, VoltageIsSaturatedToTheSupplyAndFlagged) {
  using S = TypeParam;
  auto s = default_ionc_settings<S>();
  s.u_max = S(1);
  Ionc<S> c;
  ASSERT_TRUE(c.configure(s));
  // A reference far ahead demands more than 1 V.
  const auto out = c.step(straight_input<S>(BlockState<S>{}, Vec3<S>(S(-0.5), S(0), S(0)), S(0.5), S(0.01)));
  EXPECT_TRUE(out.valid);
  EXPECT_TRUE(out.saturated);
  EXPECT_LE(out.u.cwiseAbs().maxCoeff(), S(1));
  EXPECT_GT(out.u_unsaturated.cwiseAbs().maxCoeff(), S(1));
}

TYPED_TEST(IoncTyped, ResetReturnsTheIdentifierToItsInitialState) {
  using S = TypeParam;
  Ionc<S> c;
  ASSERT_TRUE(c.configure(default_ionc_settings<S>()));
  BlockState<S> chi;
  for (int k = 0; k < 5; ++k) {
    chi.current(0) = S(0.1) * S(k);
    c.step(straight_input<S>(chi, Vec3<S>::Zero(), S(0.2), S(0.01)));
  }
  EXPECT_GT(c.identifier().drive_neuron(2).weights().norm(), S(0));
  c.reset();
  EXPECT_EQ(c.identifier().drive_neuron(2).weights().norm(), S(0));
  EXPECT_FALSE(c.step(straight_input<S>(chi, Vec3<S>::Zero(), S(0.2), S(0.01))).clf_valid);
}

TEST(Ionc, RefusesGainsOutsideTheUnitInterval) {
  Ionc<double> c;
  auto s = default_ionc_settings<double>();
  s.gains.k1(2) = 1.0;
  EXPECT_FALSE(c.configure(s));
  s = default_ionc_settings<double>();
  s.gains.k2(0) = -1.5;
  EXPECT_FALSE(c.configure(s));
  s = default_ionc_settings<double>();
  s.law.R = -Mat2<double>::Identity();
  EXPECT_FALSE(c.configure(s));
  s = default_ionc_settings<double>();
  s.u_max = 0.0;
  EXPECT_FALSE(c.configure(s));
  EXPECT_TRUE(c.configure(default_ionc_settings<double>()));
}

TYPED_TEST(IoncTyped, PaperStructureOverridesTheIdentifierTheLawAndTheLateralTerm) {
  using S = TypeParam;
  auto s = default_ionc_settings<S>();
  s.structure = IoncStructure::kPaper;
  s.rhonn.weight_seed = 3;
  const IoncSettings<S> e = effective_ionc_settings(s);
  EXPECT_FALSE(e.rhonn.known_structure);
  EXPECT_TRUE(e.rhonn.random_initial_weights);
  EXPECT_EQ(e.input_gains, InputGainModel::kPrinted);
  EXPECT_FALSE(e.feedforward);
  EXPECT_EQ(e.gains.k_lateral, S(0));
  EXPECT_EQ(e.gains.k1, s.gains.k1);  // the rest as given
  const IoncSettings<S> ours = effective_ionc_settings(default_ionc_settings<S>());
  EXPECT_TRUE(ours.rhonn.known_structure);
  EXPECT_EQ(ours.gains.k_lateral, default_ionc_settings<S>().gains.k_lateral);

  IoncSettings<S> bad = s;
  bad.structure = static_cast<IoncStructure>(7);
  Ionc<S, IoncExperiment> refused;
  EXPECT_FALSE(refused.configure(bad));
  Ionc<S> product;
  EXPECT_FALSE(product.configure(s)) << "the product policy does not run the paper's structure";

  // On the plant it runs without a non-finite voltage, whatever it tracks.
  Ionc<S, IoncExperiment> c;
  ASSERT_TRUE(c.configure(s));
  EXPECT_GT(c.identifier().pose_neuron(0).weights().norm(), S(0));  // the random draw
  sim::PlantModel<double> plant;
  ASSERT_TRUE(plant.configure(RobotParams<double>{}));
  sim::PlantState<double> x = sim::PlantState<double>::Zero();
  ReferenceGenerator<S> ref;
  ref.reset(Vec3<S>::Zero());
  for (int k = 0; k < 300; ++k) {
    ref.update(Twist<S>{S(0.2), S(-0.1)}, TwistLimits<S>{}, S(0.01));
    IoncInput<S> in;
    in.chi = {x.segment<3>(0).cast<S>(), x.segment<2>(3).cast<S>(), x.segment<2>(5).cast<S>()};
    in.reference = ref.window();
    in.reference_twist = ref.twist();
    const auto out = c.step(in);
    ASSERT_TRUE(out.valid) << k;
    ASSERT_TRUE(out.u.allFinite()) << k;
    plant.step(x, out.u.template cast<double>(), Vec2<double>::Zero(), 0.01, 10, sim::Integrator::kRk4);
    ref.advance();
  }
  EXPECT_TRUE(x.allFinite());
}

/// A few ticks on a moving, turning state so that the identifier has learned something; returns the last
/// output and leaves `last` as the last input.
template <class C>
IoncOutput<double> run_ticks(C& c, IoncInput<double>& last) {
  IoncOutput<double> out;
  for (int k = 0; k < 6; ++k) {
    BlockState<double> chi;
    chi.pose << 0.002 * k, -0.001 * k, -0.01 * k;
    chi.wheel << 1.0 + 0.1 * k, 0.8 + 0.05 * k;
    chi.current << 0.3 - 0.02 * k, 0.2 + 0.03 * k;
    last = straight_input<double>(chi, Vec3<double>(0.002 * k, 0.0, 0.0), 0.2, 0.01);
    last.reference_twist.omega = -0.3;
    for (unsigned i = 1; i < kReferenceWindow; ++i)
      last.reference[i] = unicycle_step(last.reference[i - 1], last.reference_twist, 0.01);
    out = c.step(last);
  }
  return out;
}

IoncSettings<double> switch_test_settings() {
  auto s = default_ionc_settings<double>();
  s.predict_to_actuation = false;  // the law on the measured state itself
  return s;
}

TEST(IoncSwitches, LookAheadHoldTakesTheNextDesiredCurrentAsThePresentOne) {
  for (const LookAhead mode : {LookAhead::kHold, LookAhead::kPredict}) {
    auto s = switch_test_settings();
    s.look_ahead = mode;
    Ionc<double, IoncExperiment> c;
    ASSERT_TRUE(c.configure(s));
    IoncInput<double> in;
    const auto out = run_ticks(c, in);
    const auto& nn = c.identifier();
    const NeuralDrift<double> d = nn.drift(in.chi, nn.features_of(in.chi));
    const Mat2<double> g3 = nn.gains().w3.asDiagonal();
    // Feedforward with chi_3delta,k+1 = chi_3delta,k: u = -(learned drift) / w'_3 + (33) on z_3.
    const Vec2<double> held = -(d.current - in.chi.current).cwiseQuotient(nn.gains().w3) +
                              inverse_optimal_law<double>(out.z3, g3, s.law);
    if (mode == LookAhead::kHold)
      EXPECT_LT((out.u_unsaturated - held).norm(), 1e-9);
    else
      EXPECT_GT((out.u_unsaturated - held).norm(), 1e-3)
          << "the predicted look-ahead adds its own feedforward";
  }
}

TEST(IoncSwitches, WithoutFeedforwardTheLawActsOnTheWholeVoltage) {
  auto s = switch_test_settings();
  s.look_ahead = LookAhead::kHold;  // chi_3delta,k+1 = chi_3delta,k, readable from the output
  s.feedforward = false;
  Ionc<double, IoncExperiment> c;
  ASSERT_TRUE(c.configure(s));
  IoncInput<double> in;
  const auto out = run_ticks(c, in);
  const auto& nn = c.identifier();
  const NeuralDrift<double> d = nn.drift(in.chi, nn.features_of(in.chi));
  // (33) literally: f = w_3 phi_3 (with the known structure) - chi_3delta,k+1, g = w'_3.
  const Vec2<double> literal =
      inverse_optimal_law<double>(d.current - out.current_desired, nn.gains().w3.asDiagonal(), s.law);
  EXPECT_LT((out.u_unsaturated - literal).norm(), 1e-9);
  s.feedforward = true;
  Ionc<double, IoncExperiment> ff;
  ASSERT_TRUE(ff.configure(s));
  IoncInput<double> in_ff;
  EXPECT_GT((run_ticks(ff, in_ff).u_unsaturated - literal).norm(), 1e-3);
}

TEST(IoncSwitches, TwistAheadIntegratesTheLookAheadWithThePredictedTwists) {
  const auto u_of = [](bool twist_ahead, bool has, double v_ahead) {
    auto s = switch_test_settings();
    s.twist_ahead = twist_ahead;
    Ionc<double, IoncExperiment> c;
    EXPECT_TRUE(c.configure(s));
    BlockState<double> chi;
    chi.wheel << 0.5, 0.5;
    auto in = straight_input<double>(chi, Vec3<double>::Zero(), 0.1, 0.01);
    in.has_twist_ahead = has;
    in.twist_ahead = {Twist<double>{v_ahead, 0.0}, Twist<double>{v_ahead, 0.0}};
    return c.step(in).u_unsaturated;
  };
  const Vec2<double> held = u_of(false, false, 0.0);
  EXPECT_EQ(u_of(false, true, 0.3), held) << "off: the predicted twists are ignored";
  EXPECT_EQ(u_of(true, true, 0.1), held) << "the predicted twists equal to the held one: the same window";
  EXPECT_GT((u_of(true, true, 0.3) - held).norm(), 1e-6) << "a ramping twist moves chi_1delta,k+2, k+3";
}

TEST(IoncPolicy, TheProductRefusesEveryExperimentTheExperimentPolicyRuns) {
  using Change = void (*)(IoncSettings<double>&);
  const Change experiments[] = {
      [](IoncSettings<double>& s) { s.feedforward = false; },
      [](IoncSettings<double>& s) { s.look_ahead = LookAhead::kHold; },
      [](IoncSettings<double>& s) { s.twist_ahead = false; },
      [](IoncSettings<double>& s) { s.predict_to_actuation = false; },
      [](IoncSettings<double>& s) { s.structure = IoncStructure::kPaper; },
      [](IoncSettings<double>& s) { s.rhonn.known_structure = false; },
      [](IoncSettings<double>& s) { s.rhonn.random_initial_weights = true; },
      [](IoncSettings<double>& s) { s.input_gains = InputGainModel::kPrinted; },
  };
  for (const Change change : experiments) {
    auto s = default_ionc_settings<double>();
    change(s);
    EXPECT_FALSE(ionc_product_switches(s));
    Ionc<double> product;
    EXPECT_FALSE(product.configure(s));
    Ionc<double, IoncExperiment> experiment;
    EXPECT_TRUE(experiment.configure(s));
  }
  // Robot configuration and gains stay run-time in the product.
  auto s = default_ionc_settings<double>();
  s.current_block = CurrentBlock::kFull;
  s.gains.k_lateral = 0.0;
  s.input_gains = InputGainModel::kZeroOrderHold;
  EXPECT_TRUE(ionc_product_switches(s));
  Ionc<double> product;
  EXPECT_TRUE(product.configure(s));
}

TEST(IoncPolicy, BothPoliciesGiveTheSameBitsAtTheProductsSwitches) {
  const auto s = default_ionc_settings<double>();
  Ionc<double> product;
  Ionc<double, IoncExperiment> experiment;
  ASSERT_TRUE(product.configure(s));
  ASSERT_TRUE(experiment.configure(s));
  IoncInput<double> in_p, in_e;
  const auto a = run_ticks(product, in_p);
  const auto b = run_ticks(experiment, in_e);
  EXPECT_EQ(a.u_unsaturated, b.u_unsaturated);
  EXPECT_EQ(a.current_desired, b.current_desired);
}

}  // namespace
}  // namespace diffbot::core
