#pragma once
/// Inverse optimal neural controller (IONC): the RHONN identifier (24) trained by EKF (17)-(20), the block
/// transform (25)-(32) and the inverse optimal law (33) on the current block. What each step computes and why
/// (the one-step-ahead desired values, the reference look-ahead, the tracking form of (33), the sample age,
/// the paper as printed): docs/ionc_design.md, "How a step computes its control"; the choices the paper
/// leaves open and the measurements behind them: the rest of that page.
///
/// Contract: step() is O(1), allocation-free, non-blocking and never throws; non-finite inputs yield u = 0
/// and valid = false. Call from the control task only.
///
/// Experiment switches and the policy (docs/ionc_design.md, "Experiment switches"). The switches that exist
/// for the host's experiments (the ablation, diffbot-sim --ablation) are feedforward, look_ahead,
/// twist_ahead, predict_to_actuation, structure, rhonn.known_structure, rhonn.random_initial_weights and
/// input_gains = kPrinted. Ionc<S, IoncProduct> (the default, flashed) runs them at our defaults, fixed at
/// compile time, so its step has no branch on them, and configure() refuses settings that ask for another
/// value (ionc_product_switches()). Ionc<S, IoncExperiment> reads them from the settings at run time. What
/// depends on the robot or is a tuning value stays run-time in both: the gains (k_lateral included), the
/// law's weights, u_max, the current block (auto/full/reduced) with its thresholds, the identifier's tuning
/// and learning, and input_gains Euler or ZOH (read only by configure()).

#include <array>
#include <cstdint>

#include "diffbot/core/age_predictor.hpp"
#include "diffbot/core/block_control.hpp"
#include "diffbot/core/inverse_optimal.hpp"
#include "diffbot/core/reference.hpp"
#include "diffbot/core/rhonn.hpp"

namespace diffbot::core {

enum class LookAhead : std::uint8_t { kPredict, kHold };

/// kOurs: the settings as given. kPaper: the controller of the paper as printed (see the file comment).
enum class IoncStructure : std::uint8_t { kOurs, kPaper };

/// How the current block of model (1) enters the controller.
enum class CurrentBlock : std::uint8_t { kAuto, kFull, kReduced };

/// True when IONC with these settings runs the reduced current block.
template <typename S>
[[nodiscard]] bool uses_reduced_current_block(CurrentBlock b, const RobotParams<S>& nominal, S T, S below) {
  if (b == CurrentBlock::kAuto) return nominal.La / nominal.Ra <= below * T;
  return b == CurrentBlock::kReduced;
}

template <typename S>
struct IoncSettings {
  S T = S(0.01);                   ///< sampling time [s]
  RobotParams<S> nominal{};        ///< nominal parameters, used only for the fixed weights w'
  RhonnSettings<S> rhonn{};        ///< identifier tuning
  BlockGains<S> gains{};           ///< K1, K2, lateral steering
  InverseOptimalWeights<S> law{};  ///< P, R of (33)
  S u_max = S(24);                 ///< supply voltage: |u_j| <= u_max [V]
  bool feedforward = true;         ///< tracking form of (33), see above
  LookAhead look_ahead = LookAhead::kPredict;
  bool twist_ahead = true;  ///< reference look-ahead from IoncInput::twist_ahead, see above
  /// Fixed weights w'_2, w'_3: Euler, because with the exact ZOH gains the current loop chatters at the
  /// start (docs/ionc_design.md, "Fixed weights").
  InputGainModel input_gains = InputGainModel::kEuler;
  bool predict_to_actuation = true;  ///< move the sample forward by its age, see above
  IoncStructure structure = IoncStructure::kOurs;
  /// The current block (docs/ionc_design.md, "Fast armatures"): full, the paper's three blocks; reduced, the
  /// wheel block takes the voltage through the static electrical map; auto, reduced when the nominal
  /// armature time constant L_a / R_a is at most reduced_below times T.
  CurrentBlock current_block = CurrentBlock::kAuto;
  S reduced_below = S(0.5);
  /// Reduced block: the law's input weight R of (33) is reduced_weight * 1/2 g^T P g, so the law contracts
  /// the wheel-speed error by reduced_weight / (1 + reduced_weight) per tick on any robot.
  S reduced_weight = S(50);
};

/// The settings IONC runs with: as given, or with the paper's printed identifier and law (kPaper).
template <typename S>
[[nodiscard]] IoncSettings<S> effective_ionc_settings(const IoncSettings<S>& given) {
  IoncSettings<S> s = given;
  if (s.structure == IoncStructure::kPaper) {
    s.rhonn.known_structure = false;
    s.rhonn.random_initial_weights = true;
    s.input_gains = InputGainModel::kPrinted;
    s.feedforward = false;
    s.gains.k_lateral = S(0);
  }
  return s;
}

/// The flashed controller: the experiment switches fixed at our defaults (see the file comment).
struct IoncProduct {
  static constexpr bool kRunTimeSwitches = false;
  static constexpr bool kFeedforward = true;
  static constexpr LookAhead kLookAhead = LookAhead::kPredict;
  static constexpr bool kTwistAhead = true;
  static constexpr bool kPredictToActuation = true;
};

/// The host's experiments: every switch read from IoncSettings at run time.
struct IoncExperiment {
  static constexpr bool kRunTimeSwitches = true;
};

/// True when the settings ask for no experiment: every switch at the value IoncProduct runs.
template <typename S>
[[nodiscard]] bool ionc_product_switches(const IoncSettings<S>& s) {
  return s.feedforward == IoncProduct::kFeedforward && s.look_ahead == IoncProduct::kLookAhead &&
         s.twist_ahead == IoncProduct::kTwistAhead &&
         s.predict_to_actuation == IoncProduct::kPredictToActuation && s.structure == IoncStructure::kOurs &&
         s.rhonn.known_structure && !s.rhonn.random_initial_weights &&
         s.input_gains != InputGainModel::kPrinted;
}

template <typename S>
struct IoncInput {
  BlockState<S> chi{};                                ///< measured plant state chi_k
  std::array<Vec3<S>, kReferenceWindow> reference{};  ///< chi_1delta,k .. chi_1delta,k+3
  Twist<S> reference_twist{};                         ///< (v_r, omega_r) the window was integrated with
  /// The reference twists of k+1 and k+2 for the planner's command held (ReferenceGenerator::twist_ahead);
  /// read only when has_twist_ahead. Without them the look-ahead holds reference_twist.
  std::array<Twist<S>, 2> twist_ahead{};
  bool has_twist_ahead = false;
  /// false: no new measurement this tick (feedback frames lost). The identifier's one-step prediction then
  /// stands in for the state and nothing is trained, instead of acting on stale values.
  bool measured = true;
  /// [s] from the sampling of chi to the moment this tick's voltage takes effect; 0: at once.
  S sample_age = S(0);
};

template <typename S>
struct IoncOutput {
  Vec2<S> u = Vec2<S>::Zero();                ///< voltages to apply, saturated to +-u_max [V]
  Vec2<S> u_unsaturated = Vec2<S>::Zero();    ///< the law's voltages before saturation [V]
  bool saturated = false;                     ///< at least one wheel at the supply limit
  bool valid = false;                         ///< false: input rejected, u = 0
  Vec2<S> wheel_desired = Vec2<S>::Zero();    ///< chi_2delta,k [rad/s]
  Vec2<S> current_desired = Vec2<S>::Zero();  ///< chi_3delta,k [A]
  Vec3<S> z1 = Vec3<S>::Zero();
  Vec2<S> z2 = Vec2<S>::Zero();
  Vec2<S> z3 = Vec2<S>::Zero();
  S clf_margin = S(0);  ///< V_bar of the previous tick's action, measured on this tick's state (<= 0 wanted)
  bool clf_valid = false;
  NeuronVector<S> identification_error = NeuronVector<S>::Zero();  ///< e_k per neuron (19)
  RhonnTrainingReport training{};
};

template <typename S, class Policy = IoncProduct>
class Ionc {
 public:
  using Scalar = S;
  using Settings = IoncSettings<S>;
  using Identifier = Rhonn<S, Policy::kRunTimeSwitches>;
  static constexpr const char* kName = "ionc";
  /// true: the experiment switches are read from the settings (IoncExperiment).
  static constexpr bool kRunTimeSwitches = Policy::kRunTimeSwitches;

  /// Validates the settings, derives the fixed weights and resets. Returns false on invalid settings, and
  /// under IoncProduct on settings that ask for an experiment (ionc_product_switches()).
  [[nodiscard]] bool configure(const IoncSettings<S>& given) {
    if (!kRunTimeSwitches && !ionc_product_switches(given)) return false;
    if (given.structure != IoncStructure::kOurs && given.structure != IoncStructure::kPaper) return false;
    if (given.input_gains != InputGainModel::kEuler && given.input_gains != InputGainModel::kZeroOrderHold &&
        given.input_gains != InputGainModel::kPrinted)
      return false;
    const IoncSettings<S> s = effective_ionc_settings(given);
    if (!(s.T > S(0) && s.u_max > S(0))) return false;
    if (!(std::isfinite(s.gains.k_lateral) && s.gains.k_lateral >= S(0))) return false;
    if ((s.gains.k1.cwiseAbs().array() >= S(1)).any() || (s.gains.k2.cwiseAbs().array() >= S(1)).any())
      return false;
    if (!(s.law.P.determinant() > S(0) && s.law.P(0, 0) > S(0)) ||
        !(s.law.R.determinant() > S(0) && s.law.R(0, 0) > S(0)))
      return false;
    if (s.current_block != CurrentBlock::kAuto && s.current_block != CurrentBlock::kFull &&
        s.current_block != CurrentBlock::kReduced)
      return false;
    if (!(s.reduced_below > S(0)) || !(s.reduced_weight > S(0)) || !std::isfinite(s.reduced_weight))
      return false;
    const bool reduced = s.structure == IoncStructure::kOurs &&
                         uses_reduced_current_block(s.current_block, s.nominal, s.T, s.reduced_below);
    const InputGains<S> g =
        reduced ? reduced_current_gains(s.nominal, s.T) : nominal_input_gains(s.nominal, s.T, s.input_gains);
    if (!g.w2.allFinite() || !(g.w3.array() > S(0)).all() || !(std::abs(g.w2.determinant()) > S(0)))
      return false;
    if (reduced && !(std::abs(g.w2u.determinant()) > S(0) && g.emf.allFinite())) return false;
    RhonnSettings<S> rs = s.rhonn;
    rs.T = s.T;
    if (!rhonn_.configure(rs, g)) return false;
    if (!predictor_.configure(s.nominal, s.T)) return false;
    settings_ = s;
    w2_inverse_ = g.w2.inverse();
    g3_ = g.w3.asDiagonal();
    reduced_ = reduced;
    if (reduced) {
      w2u_inverse_ = g.w2u.inverse();
      reduced_law_.P = s.law.P;
      reduced_law_.R = s.reduced_weight * S(0.5) * (g.w2u.transpose() * s.law.P * g.w2u);
    }
    reset();
    return true;
  }

  /// Defined state on enable: identifier weights zero, covariances P0, no history.
  void reset() {
    rhonn_.reset();
    have_previous_ = false;
  }

  IoncOutput<S> step(const IoncInput<S>& in) {
    IoncOutput<S> out;
    if (!input_finite(in)) {
      have_previous_ = false;
      return out;  // u = 0, valid = false
    }
    const bool substitute = !in.measured && rhonn_.has_prediction();
    const S T = settings_.T;
    const bool predict = !substitute && predict_to_actuation() && have_previous_;
    // The state the step acts on, and the sine and cosine of its heading, computed once for w'_1 below.
    BlockState<S> chi;
    Heading<S> heading;
    if (substitute) {
      chi = rhonn_.prediction();
      heading = heading_of(chi.pose(2));
    } else if (predict) {
      const Heading<S> measured = heading_of(in.chi.pose(2));
      chi = predictor_.advance(in.chi, measured, prev_u_, sample_fraction(in.sample_age, T));
      // A sample of age 0 keeps its heading (the same value): its sine and cosine are already at hand.
      heading = same_value(chi.pose(2), in.chi.pose(2)) ? measured : heading_of(chi.pose(2));
    } else {
      chi = in.chi;
      heading = heading_of(chi.pose(2));
    }
    if (!substitute) {
      out.training = rhonn_.train(chi);
      out.identification_error = rhonn_.error();
    }
    const std::array<Vec3<S>, kReferenceWindow> ref = reference_ahead(in, T);
    const BlockGains<S>& k = settings_.gains;
    const InputGains<S>& g = rhonn_.gains();

    const Features<S> f = rhonn_.features_of(chi);
    const NeuralDrift<S> d = rhonn_.drift(chi, f);
    const Mat32<S> w1 = kinematic_gain(g, heading);

    // Block 1 now, and at the predicted pose one tick ahead.  (27)
    const Vec2<S> wheel_des =
        desired_wheel_speed(d.pose, w1, chi.pose, ref[0], ref[1], in.reference_twist.v, T, k);
    BlockState<S> next;
    next.pose = d.pose + w1 * chi.wheel;
    next.wheel = d.wheel + g.w2 * chi.current;
    Features<S> f_next = rhonn_.pose_features_of(next.pose);  // block 1 ahead reads only S(x), S(y)
    const Vec3<S> f1_next = rhonn_.pose_drift(next.pose, f_next);
    const Mat32<S> w1_next = kinematic_gain(g, next.pose(2));
    const Vec2<S> wheel_des_next =
        desired_wheel_speed(f1_next, w1_next, next.pose, ref[1], ref[2], in.reference_twist.v, T, k);

    if (reduced_) return step_reduced(in, chi, d, f, w1, wheel_des, wheel_des_next, substitute, out);

    // Block 2 now.  (29)
    const Vec2<S> current_des =
        desired_current(d.wheel, w2_inverse_, chi.wheel, wheel_des, wheel_des_next, k);

    // Block 2 one tick ahead.
    const Vec2<S> current_des_next =
        look_ahead() == LookAhead::kPredict
            ? desired_current_ahead(next, f_next, f1_next, w1_next, current_des, wheel_des_next, ref, in)
            : current_des;

    // Block 3: inverse optimal law (33).
    const Vec2<S> z3 = chi.current - current_des;
    Vec2<S> u_eq = Vec2<S>::Zero();
    Vec2<S> u_bar;
    current_law(z3, d.current, chi.current, current_des, current_des_next, u_eq, u_bar);
    // Written out rather than through finish(): on the Cortex-M4F the shared tail cost 160-240 instructions
    // per step (tests/mcu/bench_mcu_tick.sh).
    const Vec2<S> u = u_eq + u_bar;

    if (have_previous_ && !substitute) {
      const Vec2<S> z_now = chi.current - prev_current_des_next_;
      out.clf_margin = clf_margin(z_now, prev_z3_, prev_u_bar_, settings_.law);
      out.clf_valid = true;
    }

    out.u_unsaturated = u;
    for (int j = 0; j < 2; ++j) out.u(j) = clamp(u(j), -settings_.u_max, settings_.u_max);
    out.saturated = (out.u.array().abs() >= settings_.u_max).any();
    out.valid = true;
    out.wheel_desired = wheel_des;
    out.current_desired = current_des;
    out.z1 = pose_error(chi.pose, ref[0]);
    out.z2 = chi.wheel - wheel_des;
    out.z3 = z3;

    rhonn_.commit(chi, f, d, out.u, w1);
    remember(current_des_next, z3, out.u, u_eq);
    return out;
  }

  [[nodiscard]] const Identifier& identifier() const { return rhonn_; }
  [[nodiscard]] const IoncSettings<S>& settings() const { return settings_; }
  /// True when the reduced current block runs (docs/ionc_design.md, "Fast armatures").
  [[nodiscard]] bool reduced_current_block() const { return reduced_; }

 private:
  // The experiment switches: the settings' values under IoncExperiment, constants under IoncProduct.
  [[nodiscard]] bool feedforward() const {
    if constexpr (kRunTimeSwitches) {
      return settings_.feedforward;
    } else {
      return Policy::kFeedforward;
    }
  }
  [[nodiscard]] LookAhead look_ahead() const {
    if constexpr (kRunTimeSwitches) {
      return settings_.look_ahead;
    } else {
      return Policy::kLookAhead;
    }
  }
  [[nodiscard]] bool twist_ahead() const {
    if constexpr (kRunTimeSwitches) {
      return settings_.twist_ahead;
    } else {
      return Policy::kTwistAhead;
    }
  }
  [[nodiscard]] bool predict_to_actuation() const {
    if constexpr (kRunTimeSwitches) {
      return settings_.predict_to_actuation;
    } else {
      return Policy::kPredictToActuation;
    }
  }

  /// The current block's input: the feedforward u_eq that takes the neural model's current to its desired
  /// value one tick ahead, and the law's u_bar on the error z3 (without feedforward, the law on the model's
  /// drift against that value).
  void current_law(const Vec2<S>& z3, const Vec2<S>& drift, const Vec2<S>& current,
                   const Vec2<S>& current_des, const Vec2<S>& current_des_next, Vec2<S>& u_eq,
                   Vec2<S>& u_bar) const {
    if (feedforward()) {
      const Vec2<S> learned = drift - current;
      u_eq = (current_des_next - current_des - learned).cwiseQuotient(rhonn_.gains().w3);
      u_bar = inverse_optimal_law<S>(z3, g3_, settings_.law);
    } else {
      u_bar = inverse_optimal_law<S>(drift - current_des_next, g3_, settings_.law);
    }
  }

  /// Block 2 one tick ahead: the desired current at the predicted next state (`next`, its pose features
  /// f_next, pose drift f1_next and kinematic gain w1_next), with the current at today's desired value.
  Vec2<S> desired_current_ahead(BlockState<S>& next, Features<S>& f_next, const Vec3<S>& f1_next,
                                const Mat32<S>& w1_next, const Vec2<S>& current_des,
                                const Vec2<S>& wheel_des_next,
                                const std::array<Vec3<S>, kReferenceWindow>& ref, const IoncInput<S>& in) {
    const InputGains<S>& g = rhonn_.gains();
    const BlockGains<S>& k = settings_.gains;
    next.current = current_des;
    for (int j = 0; j < 2; ++j) {
      f_next.s_wheel(j) = rhonn_.sigmoid_of(next.wheel(j));
      f_next.s_current(j) = rhonn_.sigmoid_of(next.current(j));
    }
    const Vec2<S> f2_next = rhonn_.wheel_drift(next.wheel, f_next);
    const Vec3<S> pose_next2 = f1_next + w1_next * next.wheel;
    const Vec3<S> f1_next2 = rhonn_.pose_drift(pose_next2, rhonn_.pose_features_of(pose_next2));
    const Mat32<S> w1_next2 = kinematic_gain(g, pose_next2(2));
    const Vec2<S> wheel_des_next2 = desired_wheel_speed(f1_next2, w1_next2, pose_next2, ref[2], ref[3],
                                                        in.reference_twist.v, settings_.T, k);
    return desired_current(f2_next, w2_inverse_, next.wheel, wheel_des_next, wheel_des_next2, k);
  }

  /// The reduced current block: the inverse optimal law (33) on the wheel block, whose input is the voltage.
  IoncOutput<S>& step_reduced(const IoncInput<S>& in, const BlockState<S>& chi, const NeuralDrift<S>& d,
                              const Features<S>& f, const Mat32<S>& w1, const Vec2<S>& wheel_des,
                              const Vec2<S>& wheel_des_next, bool substitute, IoncOutput<S>& out) {
    const InputGains<S>& g = rhonn_.gains();
    const Vec2<S> z2 = chi.wheel - wheel_des;
    Vec2<S> u_eq = Vec2<S>::Zero();
    Vec2<S> u_bar;
    if (feedforward()) {
      const Vec2<S> drift = d.wheel - chi.wheel;  // back-EMF braking and the learned rest, one tick
      u_eq = w2u_inverse_ * (wheel_des_next - wheel_des - drift);
      u_bar = inverse_optimal_law<S>(z2, g.w2u, reduced_law_);
    } else {
      u_bar = inverse_optimal_law<S>(d.wheel - wheel_des_next, g.w2u, reduced_law_);
    }
    finish(out, u_eq, u_bar, chi.wheel, z2, wheel_des_next, reduced_law_, substitute);
    out.wheel_desired = wheel_des;
    out.current_desired = g.w3.cwiseProduct(out.u) + g.emf_current * chi.wheel;  // the static map's current
    out.z1 = pose_error(chi.pose, in.reference[0]);
    out.z2 = z2;
    out.z3 = chi.current - out.current_desired;
    rhonn_.commit(chi, f, d, out.u, w1);
    return out;
  }

  /// The reduced block's tail: the CLF monitor on the wheel block (state x, error z, its desired value one
  /// tick ahead), the saturated voltage, and the history for the next tick. step() writes the same out.
  void finish(IoncOutput<S>& out, const Vec2<S>& u_eq, const Vec2<S>& u_bar, const Vec2<S>& x,
              const Vec2<S>& z, const Vec2<S>& desired_next, const InverseOptimalWeights<S>& law,
              bool substitute) {
    const Vec2<S> u = u_eq + u_bar;
    if (have_previous_ && !substitute) {
      const Vec2<S> z_now = x - prev_current_des_next_;
      out.clf_margin = clf_margin(z_now, prev_z3_, prev_u_bar_, law);
      out.clf_valid = true;
    }
    out.u_unsaturated = u;
    for (int j = 0; j < 2; ++j) out.u(j) = clamp(u(j), -settings_.u_max, settings_.u_max);
    out.saturated = (out.u.array().abs() >= settings_.u_max).any();
    out.valid = true;
    remember(desired_next, z, out.u, u_eq);
  }

  /// The history for the next tick's CLF monitor and prediction: the block's desired value one tick ahead,
  /// its error now, and the applied input with the part of it the law chose.
  void remember(const Vec2<S>& desired_next, const Vec2<S>& z, const Vec2<S>& u, const Vec2<S>& u_eq) {
    prev_current_des_next_ = desired_next;
    prev_z3_ = z;
    prev_u_bar_ = u - u_eq;
    prev_u_ = u;
    have_previous_ = true;
  }

  /// The reference window chi_1delta,k..k+3, with k+2 and k+3 integrated from the predicted twists of k+1 and
  /// k+2 when the input has them and twist_ahead is on (see the file comment).
  std::array<Vec3<S>, kReferenceWindow> reference_ahead(const IoncInput<S>& in, S T) const {
    std::array<Vec3<S>, kReferenceWindow> ref = in.reference;
    if (twist_ahead() && in.has_twist_ahead) {
      for (std::size_t i = 2; i < kReferenceWindow; ++i)
        ref[i] = unicycle_step(ref[i - 1], in.twist_ahead[i - 2], T);
    }
    return ref;
  }

  /// a and b the same value, the sign of a zero included (so their sine is the same bits).
  static bool same_value(S a, S b) { return a == b && std::signbit(a) == std::signbit(b); }

  /// The sample age as a fraction of the period, within [0, 1]: an older sample is predicted over one step
  /// only (the feedback timeout of the task handles stale feedback).
  static S sample_fraction(S age, S T) { return clamp(age / T, S(0), S(1)); }

  static bool input_finite(const IoncInput<S>& in) {
    if (!in.chi.pose.allFinite() || !in.chi.wheel.allFinite() || !in.chi.current.allFinite()) return false;
    for (const auto& p : in.reference) {
      if (!p.allFinite()) return false;
    }
    if (in.has_twist_ahead) {
      for (const auto& t : in.twist_ahead) {
        if (!std::isfinite(t.v) || !std::isfinite(t.omega)) return false;
      }
    }
    return std::isfinite(in.reference_twist.v) && std::isfinite(in.reference_twist.omega) &&
           std::isfinite(in.sample_age);
  }

  IoncSettings<S> settings_{};
  Identifier rhonn_{};
  AgePredictor<S> predictor_{};
  Mat2<S> w2_inverse_ = Mat2<S>::Identity();
  Mat2<S> g3_ = Mat2<S>::Identity();
  bool reduced_ = false;  ///< the reduced current block (chosen at configure)
  Mat2<S> w2u_inverse_ = Mat2<S>::Identity();
  InverseOptimalWeights<S> reduced_law_{};
  Vec2<S> prev_current_des_next_ = Vec2<S>::Zero();
  Vec2<S> prev_z3_ = Vec2<S>::Zero();
  Vec2<S> prev_u_bar_ = Vec2<S>::Zero();
  Vec2<S> prev_u_ = Vec2<S>::Zero();
  bool have_previous_ = false;
};

}  // namespace diffbot::core
