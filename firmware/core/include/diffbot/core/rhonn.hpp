#pragma once
/// Series-parallel RHONN identifier of model (1): seven neurons (24), each trained by its own EKF (17)-(20).
///
/// Each neuron keeps the known part of the Euler-discretised system (2) and its adapted weights learn the
/// unknown rest (why the paper's sigmoid-only neurons are not enough: docs/ionc_design.md, "Identifier
/// structure"):
///
///   x_i,k+1 = chi_i,k + w'_i u_i,k + w_i^T phi_i(chi_k)
///
///   neurons 1-3 (x, y, theta):  phi = [S(x), S(y)],            w' u = w'_1(theta) chi_2
///   neurons 4-5 (nu_1, nu_2):   phi = [S(x), S(y), S(nu_j), S(i_j)],  w' u = (w'_2 chi_3)_j
///   neurons 6-7 (i_1, i_2):     phi = [S(x), S(y), S(nu_j), S(i_j)],  w' u = w'_3,j u_j
///
/// The fixed weights (nominal_input_gains): w'_1 = T J(theta) with the -1/R sign of J. w'_2 (current to
/// wheel speed, both wheels coupled through M) and w'_3 (voltage to current) come from the nominal linear
/// drive, either as the Euler gains T M^-1 N K_T and T / L_a or as the one-tick gains of its exact
/// zero-order-hold discretisation (InputGainModel). IONC uses the Euler gains by default
/// (docs/ionc_design.md, "Fixed weights"). Neurons read the measured plant state chi_k, never their own state
/// (series-parallel).
///
/// The paper as printed (RhonnSettings::known_structure = false, InputGainModel::kPrinted): the neurons are
/// x_i,k+1 = w_i^T phi_i(chi_k) + w'_i u_i,k with w'_1 = [cos cos; sin sin; 1/R 1/R], w'_2 = w'_3 = I, and
/// the weights start at random values drawn from RhonnSettings::weight_seed (docs/reproduction.md).
///
/// All calls: O(1), no allocation, non-blocking.

#include <array>
#include <cmath>
#include <cstdint>

#include "diffbot/core/discretize.hpp"
#include "diffbot/core/ekf.hpp"
#include "diffbot/core/math.hpp"
#include "diffbot/core/robot_params.hpp"
#include "diffbot/core/types.hpp"

namespace diffbot::core {

inline constexpr int kNeurons = 7;
inline constexpr int kPoseRegressors = 2;
inline constexpr int kDriveRegressors = 4;

template <typename S>
using NeuronVector = Eigen::Matrix<S, kNeurons, 1>;

/// Fixed input weights w' of (24)/(25).
template <typename S>
struct InputGains {
  S half_r_T = S(0);             ///< r T / 2
  S inv_R = S(0);                ///< 1 / R
  Mat2<S> w2 = Mat2<S>::Zero();  ///< w'_2: wheel speed change per tick per ampere
  Vec2<S> w3 = Vec2<S>::Zero();  ///< diagonal of w'_3: current change per tick per volt
  S turn_sign = S(-1);           ///< sign of the left wheel's heading entry of w'_1 (J(theta): -1/R)
  /// The reduced current block (reduced_current_gains): the armature current settles within the period, so
  /// the voltage drives the wheels through the static electrical map i = (u - N K_E nu) / R_a.
  bool reduced = false;
  Mat2<S> w2u = Mat2<S>::Zero();  ///< reduced: wheel speed change per tick per volt, T M^-1 N K_T / R_a
  Mat2<S> emf = Mat2<S>::Zero();  ///< reduced: back-EMF braking per tick, -T M^-1 (N K_T)(N K_E) / R_a
  S emf_current = S(0);           ///< reduced: current per wheel speed, -N K_E / R_a [A s/rad]
};

/// How the nominal fixed weights w'_2, w'_3 are derived from the nominal parameters.
enum class InputGainModel : std::uint8_t {
  kZeroOrderHold,  ///< exact ZOH discretisation of the linear drive (nominal_input_gains' default)
  kEuler,          ///< Euler: w'_2 = T M^-1 N K_T, w'_3 = T / L_a (IoncSettings' default)
  /// The paper's printed values: w'_1 = [cos cos; sin sin; 1/R 1/R] (no T r / 2, +1/R), w'_2 = w'_3 = I.
  kPrinted,
};

/// Nominal fixed weights from the nominal robot parameters and the sampling time T.
template <typename S>
[[nodiscard]] InputGains<S> nominal_input_gains(const RobotParams<S>& p, S T,
                                                InputGainModel model = InputGainModel::kZeroOrderHold) {
  InputGains<S> g;
  g.half_r_T = S(0.5) * p.r * T;
  g.inv_R = S(1) / p.R;
  if (model == InputGainModel::kPrinted) {
    g.half_r_T = S(1);
    g.turn_sign = S(1);
    g.w2 = Mat2<S>::Identity();
    g.w3 = Vec2<S>::Ones();
  } else if (model == InputGainModel::kEuler) {
    g.w2 = (T * p.N * p.KT) * inertia_matrix(p).inverse();
    g.w3 = Vec2<S>::Constant(T / p.La);
  } else {
    const DriveGains<S> zoh = zoh_drive_gains(p, T);
    g.w2 = zoh.current_to_wheel;
    g.w3 = zoh.voltage_to_current.diagonal();
  }
  return g;
}

/// The reduced current block (docs/ionc_design.md, "Fast armatures"): when L_a / R_a is short against T the
/// current follows the voltage within the tick, i = (u - N K_E nu) / R_a, and the wheel block (2) takes the
/// voltage as its input: nu_k+1 = nu_k + T M^-1 (N K_T (u - N K_E nu) / R_a - D nu - C nu). w'_3 becomes the
/// static 1 / R_a of the current's prediction.
template <typename S>
[[nodiscard]] InputGains<S> reduced_current_gains(const RobotParams<S>& p, S T) {
  InputGains<S> g = nominal_input_gains(p, T, InputGainModel::kEuler);
  const Mat2<S> m_inverse = inertia_matrix(p).inverse();
  g.reduced = true;
  g.w2u = (T * p.N * p.KT / p.Ra) * m_inverse;
  g.emf = (-T * p.N * p.KT * p.N * p.KE / p.Ra) * m_inverse;
  g.emf_current = -p.N * p.KE / p.Ra;
  g.w3 = Vec2<S>::Constant(S(1) / p.Ra);
  return g;
}

/// The sine and cosine of a heading, computed once for everything evaluated at that heading in a step.
template <typename S>
struct Heading {
  S sin = S(0);
  S cos = S(1);
};

template <typename S>
[[nodiscard]] Heading<S> heading_of(S theta) {
  return {std::sin(theta), std::cos(theta)};
}

/// w'_1(theta) = T J(theta): maps wheel speeds to the pose increment over one tick.  (1), (25)
template <typename S>
[[nodiscard]] Mat32<S> kinematic_gain(const InputGains<S>& g, const Heading<S>& h) {
  const S c = g.half_r_T * h.cos;
  const S s = g.half_r_T * h.sin;
  const S w = g.half_r_T * g.inv_R;
  Mat32<S> a;
  a << c, c, s, s, w, g.turn_sign * w;
  return a;
}

template <typename S>
[[nodiscard]] Mat32<S> kinematic_gain(const InputGains<S>& g, S theta) {
  return kinematic_gain(g, heading_of(theta));
}

/// The six distinct sigmoid values the regressors are built from.  (11), (12)
template <typename S>
struct Features {
  S sx = S(0);
  S sy = S(0);
  Vec2<S> s_wheel = Vec2<S>::Zero();
  Vec2<S> s_current = Vec2<S>::Zero();
};

template <typename S>
[[nodiscard]] Features<S> features(const BlockState<S>& chi, S beta) {
  Features<S> f;
  f.sx = sigmoid(chi.pose(0), beta);
  f.sy = sigmoid(chi.pose(1), beta);
  for (int j = 0; j < 2; ++j) {
    f.s_wheel(j) = sigmoid(chi.wheel(j), beta);
    f.s_current(j) = sigmoid(chi.current(j), beta);
  }
  return f;
}

/// Only the two features the pose neurons read, for the look-ahead at predicted poses.
template <typename S>
[[nodiscard]] Features<S> pose_features(const Vec3<S>& pose, S beta) {
  Features<S> f;
  f.sx = sigmoid(pose(0), beta);
  f.sy = sigmoid(pose(1), beta);
  return f;
}

template <typename S>
[[nodiscard]] Eigen::Matrix<S, kPoseRegressors, 1> pose_regressor(const Features<S>& f) {
  return {f.sx, f.sy};
}

template <typename S>
[[nodiscard]] Eigen::Matrix<S, kDriveRegressors, 1> drive_regressor(const Features<S>& f, int wheel) {
  return {f.sx, f.sy, f.s_wheel(wheel), f.s_current(wheel)};
}

/// Drift terms f_i of the block form (25): known structure plus the learned w_i phi_i.
template <typename S>
struct NeuralDrift {
  Vec3<S> pose = Vec3<S>::Zero();
  Vec2<S> wheel = Vec2<S>::Zero();
  Vec2<S> current = Vec2<S>::Zero();
};

template <typename S>
struct RhonnSettings {
  S T = S(0.01);    ///< sampling time [s]
  S beta = S(1.0);  ///< sigmoid slope of (12)
  /// Per-neuron EKF tuning, defaults from paper section 5.1 (eta = 1).
  std::array<EkfSettings<S>, kNeurons> ekf = {{
      {S(1e8), S(1e4), S(5e5), S(1), S(1e16)},
      {S(1e2), S(5e4), S(5e5), S(1), S(1e16)},
      {S(1e8), S(1e4), S(5e5), S(1), S(1e16)},
      {S(1e2), S(1e1), S(1e1), S(1), S(1e10)},
      {S(1e2), S(1e1), S(1e1), S(1), S(1e10)},
      {S(1e2), S(1e3), S(1e3), S(1), S(1e12)},
      {S(1e2), S(1e3), S(1e3), S(1), S(1e12)},
  }};
  /// Keep the known part chi_i,k of (2) in every neuron (docs/ionc_design.md, "Identifier structure");
  /// false: the neurons of (24) as printed, sigmoid terms and w' u only.
  bool known_structure = true;
  /// false: the EKFs never update, the weights keep their initial values (what learning is worth: the
  /// robot zoo's geometry mode without it). The identification error is still computed and reported.
  bool learning = true;
  /// Initial weights: zero, or (the paper: "initialized in a random way") uniform in
  /// [-initial_weight_bound, initial_weight_bound], drawn from weight_seed on every reset.
  bool random_initial_weights = false;
  S initial_weight_bound = S(1);
  std::uint64_t weight_seed = 0;
};

/// Per-neuron outcome of one training step.
struct RhonnTrainingReport {
  std::uint8_t skipped = 0;  ///< neurons whose update was skipped (non-finite input)
  std::uint8_t resets = 0;   ///< neurons whose covariance was reset this step
};

/// RunTimeStructure: RhonnSettings::known_structure is read at run time (the host's experiments); false: the
/// known structure is compiled in (IONC's product policy) and configure() refuses known_structure = false.
template <typename S, bool RunTimeStructure = true>
class Rhonn {
 public:
  /// Validates and stores the settings and fixed weights, then resets. Returns false on invalid settings.
  [[nodiscard]] bool configure(const RhonnSettings<S>& settings, const InputGains<S>& gains) {
    if (!(settings.T > S(0) && settings.beta > S(0) && std::isfinite(settings.beta))) return false;
    if (!RunTimeStructure && !settings.known_structure) return false;
    if (!(settings.initial_weight_bound >= S(0) && std::isfinite(settings.initial_weight_bound)))
      return false;
    for (int i = 0; i < 3; ++i) {
      if (!pose_[static_cast<unsigned>(i)].configure(settings.ekf[static_cast<unsigned>(i)])) return false;
    }
    for (int i = 0; i < 4; ++i) {
      if (!drive_[static_cast<unsigned>(i)].configure(settings.ekf[static_cast<unsigned>(i + 3)]))
        return false;
    }
    settings_ = settings;
    gains_ = gains;
    reset();
    return true;
  }

  /// Weights to zero (or the seeded random draw), covariances to P0, no pending prediction. Called on every
  /// enable; the same seed gives the same initial weights.
  void reset() {
    for (auto& n : pose_) n.reset();
    for (auto& n : drive_) n.reset();
    if (settings_.random_initial_weights) {
      std::uint64_t state = settings_.weight_seed;
      for (auto& n : pose_) n.set_weights(random_weights<kPoseRegressors>(state));
      for (auto& n : drive_) n.set_weights(random_weights<kDriveRegressors>(state));
    }
    has_prediction_ = false;
    error_.setZero();
  }

  [[nodiscard]] Features<S> features_of(const BlockState<S>& chi) const {
    return features(chi, settings_.beta);
  }
  [[nodiscard]] Features<S> pose_features_of(const Vec3<S>& pose) const {
    return pose_features(pose, settings_.beta);
  }
  [[nodiscard]] S sigmoid_of(S v) const { return sigmoid(v, settings_.beta); }

  /// The pose part f_1 of the drift; reads only sx, sy of the features.
  [[nodiscard]] Vec3<S> pose_drift(const Vec3<S>& pose, const Features<S>& f) const {
    const auto phi_p = pose_regressor(f);
    Vec3<S> d;
    for (int i = 0; i < 3; ++i) d(i) = known(pose(i)) + pose_[static_cast<unsigned>(i)].output(phi_p);
    return d;
  }

  /// The wheel part f_2 of the drift.
  /// Reduced current block: the known part carries the back-EMF's braking too.
  [[nodiscard]] Vec2<S> wheel_drift(const Vec2<S>& wheel, const Features<S>& f) const {
    Vec2<S> d;
    for (int j = 0; j < 2; ++j)
      d(j) = known(wheel(j)) + drive_[static_cast<unsigned>(j)].output(drive_regressor(f, j));
    if (gains_.reduced && known_structure()) d += gains_.emf * wheel;
    return d;
  }

  /// Drift f(chi) of (25) evaluated at any state with the current weights (used for look-ahead as well).
  [[nodiscard]] NeuralDrift<S> drift(const BlockState<S>& chi, const Features<S>& f) const {
    NeuralDrift<S> d;
    d.pose = pose_drift(chi.pose, f);
    d.wheel = wheel_drift(chi.wheel, f);
    for (int j = 0; j < 2; ++j) {
      // Reduced: the current does not carry over a tick; its known part is the back-EMF's share.
      const S carried = gains_.reduced ? known(gains_.emf_current * chi.wheel(j)) : known(chi.current(j));
      d.current(j) = carried + drive_[static_cast<unsigned>(j + 2)].output(drive_regressor(f, j));
    }
    return d;
  }

  /// One-step prediction x_k+1 of (24)/(25) from the measured state and the applied input.
  [[nodiscard]] BlockState<S> predict(const BlockState<S>& chi, const NeuralDrift<S>& d,
                                      const Vec2<S>& u) const {
    return predict(chi, d, u, kinematic_gain(gains_, chi.pose(2)));
  }

  /// The same with w'_1(theta_k) already at hand.
  [[nodiscard]] BlockState<S> predict(const BlockState<S>& chi, const NeuralDrift<S>& d, const Vec2<S>& u,
                                      const Mat32<S>& w1) const {
    BlockState<S> x;
    x.pose = d.pose + w1 * chi.wheel;
    if (gains_.reduced) {
      x.wheel.noalias() = d.wheel + gains_.w2u * u;
    } else {
      x.wheel.noalias() = d.wheel + gains_.w2 * chi.current;
    }
    x.current = d.current + gains_.w3.cwiseProduct(u);
    return x;
  }

  /// Trains every neuron on the new measurement: e_i = chi_i,k - x_i,k against the prediction stored by the
  /// last commit(). Does nothing before the first commit. (17)-(19)
  RhonnTrainingReport train(const BlockState<S>& chi) {
    RhonnTrainingReport report;
    if (!has_prediction_) return report;
    error_.template segment<3>(0) = chi.pose - predicted_.pose;
    error_(2) = wrap_angle(error_(2));
    error_.template segment<2>(3) = chi.wheel - predicted_.wheel;
    error_.template segment<2>(5) = chi.current - predicted_.current;
    if (!settings_.learning) return report;
    const auto phi_p = pose_regressor(last_features_);
    for (int i = 0; i < 3; ++i) count(pose_[static_cast<unsigned>(i)].update(phi_p, error_(i)), report);
    for (int j = 0; j < 2; ++j) {
      const auto phi = drive_regressor(last_features_, j);
      count(drive_[static_cast<unsigned>(j)].update(phi, error_(3 + j)), report);
      count(drive_[static_cast<unsigned>(j + 2)].update(phi, error_(5 + j)), report);
    }
    return report;
  }

  /// Stores the prediction for the next tick from the state, its features and the input actually applied.
  void commit(const BlockState<S>& chi, const Features<S>& f, const NeuralDrift<S>& d,
              const Vec2<S>& u_applied) {
    commit(chi, f, d, u_applied, kinematic_gain(gains_, chi.pose(2)));
  }

  /// The same with w'_1(theta_k) already at hand.
  void commit(const BlockState<S>& chi, const Features<S>& f, const NeuralDrift<S>& d,
              const Vec2<S>& u_applied, const Mat32<S>& w1) {
    predicted_ = predict(chi, d, u_applied, w1);
    last_features_ = f;
    has_prediction_ = true;
  }

  /// The prediction x_k stored by the last commit(); valid when has_prediction().
  [[nodiscard]] const BlockState<S>& prediction() const { return predicted_; }
  [[nodiscard]] bool has_prediction() const { return has_prediction_; }

  /// Identification error e_k of the last train() call, one entry per neuron.  (19)
  [[nodiscard]] const NeuronVector<S>& error() const { return error_; }
  [[nodiscard]] const InputGains<S>& gains() const { return gains_; }
  [[nodiscard]] const RhonnSettings<S>& settings() const { return settings_; }
  [[nodiscard]] std::uint32_t covariance_resets() const {
    std::uint32_t n = 0;
    for (const auto& p : pose_) n += p.resets();
    for (const auto& p : drive_) n += p.resets();
    return n;
  }
  [[nodiscard]] const EkfNeuron<S, kPoseRegressors>& pose_neuron(int i) const {
    return pose_[static_cast<unsigned>(i)];
  }
  /// Drive neurons: 0-1 wheel speeds (neurons 4-5), 2-3 currents (neurons 6-7).
  [[nodiscard]] const EkfNeuron<S, kDriveRegressors>& drive_neuron(int i) const {
    return drive_[static_cast<unsigned>(i)];
  }

 private:
  /// The known-structure term chi_i,k of a neuron, or nothing for the neurons as printed.
  [[nodiscard]] S known(S chi) const { return known_structure() ? chi : S(0); }
  [[nodiscard]] bool known_structure() const {
    if constexpr (RunTimeStructure) {
      return settings_.known_structure;
    } else {
      return true;
    }
  }

  /// L weights uniform in [-bound, bound] from a splitmix64 stream (deterministic, no heap).
  template <int L>
  [[nodiscard]] Eigen::Matrix<S, L, 1> random_weights(std::uint64_t& state) const {
    Eigen::Matrix<S, L, 1> w;
    for (int i = 0; i < L; ++i) {
      state += 0x9e3779b97f4a7c15ULL;
      std::uint64_t z = state;
      z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
      z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
      z ^= z >> 31;
      const S unit = static_cast<S>(z >> 40) / static_cast<S>(1u << 24);  // [0, 1)
      w(i) = settings_.initial_weight_bound * (S(2) * unit - S(1));
    }
    return w;
  }

  static void count(EkfStatus s, RhonnTrainingReport& r) {
    if (s == EkfStatus::kSkipped) ++r.skipped;
    if (s == EkfStatus::kReset) ++r.resets;
  }

  RhonnSettings<S> settings_{};
  InputGains<S> gains_{};
  std::array<EkfNeuron<S, kPoseRegressors>, 3> pose_{};
  std::array<EkfNeuron<S, kDriveRegressors>, 4> drive_{};
  BlockState<S> predicted_{};
  Features<S> last_features_{};
  NeuronVector<S> error_ = NeuronVector<S>::Zero();
  bool has_prediction_ = false;
};

}  // namespace diffbot::core
