#pragma once
/// Neural backstepping baseline (NBC) after Alanis, Sanchez, Loukianov, IEEE Trans. Neural Networks 18(4),
/// 2007: backstepping on the block-strict-feedback form of the robot, each virtual control a high-order
/// neural unit (hon.hpp) trained online by its own EKF; no plant parameter is used. The blocks, the units'
/// terms, the training error and the prior: docs/controller_comparison.md, "NBC: how a step computes its
/// control".
///
/// Contract: step() is O(1), allocation-free, non-blocking and never throws; non-finite inputs yield u = 0
/// and valid = false. Call from the control task only.

#include <array>
#include <cmath>
#include <cstdint>

#include "diffbot/core/baseline_support.hpp"
#include "diffbot/core/hon.hpp"

namespace diffbot::core {

inline constexpr int kNbcPoseTerms = 2;
inline constexpr int kNbcWheelTerms = 5;
inline constexpr int kNbcCurrentTerms = 4;

template <typename S>
struct NbcSettings {
  S T = S(0.01);                                 ///< sampling time [s]
  S u_max = S(24);                               ///< supply voltage [V]
  Vec3<S> k1 = Vec3<S>(S(0.9), S(0.9), S(0.9));  ///< K_1: pose error contraction per tick
  Vec2<S> k2 = Vec2<S>(S(0.5), S(0.5));          ///< K_2: wheel-speed error contraction per tick
  Vec2<S> k3 = Vec2<S>(S(0.5), S(0.5));          ///< K_3: current error contraction per tick
  S k_lateral = S(400);                          ///< lateral steering of the heading target [1/m^2]
  /// Prior weights of the demand terms: [rad/s per m/s], [A per rad/s^2], [V per A/s].
  S prior_pose = S(1);
  S prior_wheel = S(0.01);
  S prior_current = S(0.1);
  S floor = S(0.2);  ///< the demand weights stay >= floor x their prior (projection, hon.hpp)
  /// EKF of each block's units: P0, R, Q, eta, trace limit. R is the variance of the training target's
  /// model error ((1e-2)^2 in rad/s, A, V); P0 sets how fast a unit trusts new data.
  EkfSettings<S> ekf_pose{S(1), S(1e-4), S(1e-8), S(1), S(1e12)};
  EkfSettings<S> ekf_wheel{S(1e-3), S(1e-4), S(1e-8), S(1), S(1e12)};
  EkfSettings<S> ekf_current{S(1e-2), S(1e-4), S(1e-8), S(1), S(1e12)};

  template <typename T>
  [[nodiscard]] NbcSettings<T> cast() const {
    auto e = [](const EkfSettings<S>& x) {
      return EkfSettings<T>{T(x.p0), T(x.r), T(x.q), T(x.eta), T(x.trace_limit)};
    };
    NbcSettings<T> o;
    o.T = T(this->T);
    o.u_max = T(u_max);
    o.k1 = k1.template cast<T>();
    o.k2 = k2.template cast<T>();
    o.k3 = k3.template cast<T>();
    o.k_lateral = T(k_lateral);
    o.prior_pose = T(prior_pose);
    o.prior_wheel = T(prior_wheel);
    o.prior_current = T(prior_current);
    o.floor = T(floor);
    o.ekf_pose = e(ekf_pose);
    o.ekf_wheel = e(ekf_wheel);
    o.ekf_current = e(ekf_current);
    return o;
  }
};

template <typename S>
class Nbc {
 public:
  using Scalar = S;
  using Settings = NbcSettings<S>;
  static constexpr const char* kName = "nbc";
  using PoseTerms = Eigen::Matrix<S, kNbcPoseTerms, 1>;
  using WheelTerms = Eigen::Matrix<S, kNbcWheelTerms, 1>;
  using CurrentTerms = Eigen::Matrix<S, kNbcCurrentTerms, 1>;

  /// Validates the settings and sets up the six units. False on invalid settings.
  [[nodiscard]] bool configure(const Settings& s) {
    if (!(s.T > S(0) && s.u_max > S(0) && s.k_lateral >= S(0))) return false;
    if ((s.k1.cwiseAbs().array() >= S(1)).any() || (s.k2.cwiseAbs().array() >= S(1)).any() ||
        (s.k3.cwiseAbs().array() >= S(1)).any())
      return false;
    if (!(s.prior_pose > S(0) && s.prior_wheel > S(0) && s.prior_current > S(0))) return false;
    if (!(s.floor > S(0) && s.floor <= S(1))) return false;
    PoseTerms p1 = PoseTerms::Zero();
    p1.setConstant(s.prior_pose);
    WheelTerms p2 = WheelTerms::Zero();
    p2(0) = s.prior_wheel;
    CurrentTerms p3 = CurrentTerms::Zero();
    p3(0) = s.prior_current;
    for (unsigned j = 0; j < 2; ++j) {
      if (!pose_[j].configure(s.ekf_pose, p1, s.floor * s.prior_pose) ||
          !wheel_[j].configure(s.ekf_wheel, p2, s.floor * s.prior_wheel) ||
          !current_[j].configure(s.ekf_current, p3, s.floor * s.prior_current))
        return false;
    }
    settings_ = s;
    reset();
    return true;
  }

  /// Adapted weights to zero (priors kept), covariances to P0, no history.
  void reset() {
    for (unsigned j = 0; j < 2; ++j) {
      pose_[j].reset();
      wheel_[j].reset();
      current_[j].reset();
    }
    have_previous_ = false;
  }

  IoncOutput<S> step(const IoncInput<S>& in) {
    IoncOutput<S> out;
    if (!tracking_input_finite(in)) {
      have_previous_ = false;
      return out;
    }
    const Settings& s = settings_;
    const BlockState<S>& chi = in.chi;
    if (have_previous_ && in.measured) out.training = train(chi);

    // Block 1 now; the pose one tick ahead is what the wheel speeds now achieve in the units' own model.
    const auto& ref = in.reference;
    const Vec3<S> pose_next = predict_pose(chi.pose, chi.wheel);
    Vec3<S> z1;
    const Vec2<S> wheel_des = pose_law(chi.pose, ref[0], ref[1], in.reference_twist.v, &z1);
    const Vec2<S> wheel_des_next = pose_law(pose_next, ref[1], ref[2], in.reference_twist.v, nullptr);

    // Block 2 now and one tick ahead, at the wheel speeds the currents now achieve.
    const Vec2<S> z2 = chi.wheel - wheel_des;
    const Vec2<S> b = (wheel_des_next + s.k2.cwiseProduct(z2) - chi.wheel) / s.T;
    const Vec2<S> current_des = wheel_unit_outputs(b, chi.wheel);
    const Vec2<S> wheel_next = predict_wheel(chi.wheel, chi.current);
    const Vec3<S> pose_next2 = predict_pose(pose_next, wheel_next);
    const Vec2<S> wheel_des_next2 = pose_law(pose_next2, ref[2], ref[3], in.reference_twist.v, nullptr);
    const Vec2<S> b_next =
        (wheel_des_next2 + s.k2.cwiseProduct(wheel_next - wheel_des_next) - wheel_next) / s.T;
    const Vec2<S> current_des_next = wheel_unit_outputs(b_next, wheel_next);

    // Block 3: the voltage.
    const Vec2<S> z3 = chi.current - current_des;
    const Vec2<S> c = (current_des_next + s.k3.cwiseProduct(z3) - chi.current) / s.T;
    Vec2<S> u;
    for (unsigned j = 0; j < 2; ++j)
      u(static_cast<int>(j)) = current_[j].output(current_terms(c(static_cast<int>(j)), chi, j));

    saturate_into(out, u, s.u_max);
    out.wheel_desired = wheel_des;
    out.current_desired = current_des;
    out.z1 = z1;
    out.z2 = z2;
    out.z3 = z3;
    previous_ = chi;
    previous_u_ = out.u;
    have_previous_ = in.measured;
    return out;
  }

  [[nodiscard]] const Settings& settings() const { return settings_; }
  [[nodiscard]] PoseTerms pose_weights(unsigned wheel) const { return pose_[wheel & 1u].weights(); }
  [[nodiscard]] WheelTerms wheel_weights(unsigned wheel) const { return wheel_[wheel & 1u].weights(); }
  [[nodiscard]] CurrentTerms current_weights(unsigned wheel) const { return current_[wheel & 1u].weights(); }
  [[nodiscard]] std::uint32_t covariance_resets() const {
    std::uint32_t n = 0;
    for (unsigned j = 0; j < 2; ++j) n += pose_[j].resets() + wheel_[j].resets() + current_[j].resets();
    return n;
  }

 private:
  static S wheel_sign(unsigned j) { return j == 0 ? S(1) : S(-1); }

  /// Block 1's demand: the change from `pose` to `target` per second, in the robot frame (v, omega).
  [[nodiscard]] Vec2<S> pose_demand(const Vec3<S>& pose, const Vec3<S>& target) const {
    const S c = std::cos(pose(2));
    const S sn = std::sin(pose(2));
    const S dx = target(0) - pose(0);
    const S dy = target(1) - pose(1);
    return Vec2<S>(c * dx + sn * dy, wrap_angle(target(2) - pose(2))) / settings_.T;
  }

  /// alpha_1 for the pose `pose` against the reference pair (ref_now, ref_next); z1 receives the error.
  [[nodiscard]] Vec2<S> pose_law(const Vec3<S>& pose, const Vec3<S>& ref_now, const Vec3<S>& ref_next, S v_r,
                                 Vec3<S>* z1_out) const {
    const Settings& s = settings_;
    const Vec3<S> z1 = pose_error(pose, ref_now);
    Vec3<S> target = ref_next + s.k1.cwiseProduct(z1);
    target(2) -= s.T * s.k_lateral * v_r * lateral_error(z1, ref_now(2));
    if (z1_out != nullptr) *z1_out = z1;
    return pose_unit_outputs(pose_demand(pose, target));
  }

  /// The pose one tick ahead under wheel speeds nu: the block-1 units solved for the twist they map to nu.
  /// Falls back to holding the pose when the units' demand weights are singular.
  [[nodiscard]] Vec3<S> predict_pose(const Vec3<S>& pose, const Vec2<S>& nu) const {
    Mat2<S> a;
    for (unsigned j = 0; j < 2; ++j) {
      const PoseTerms w = pose_[j].weights();
      a(static_cast<int>(j), 0) = w(0);
      a(static_cast<int>(j), 1) = wheel_sign(j) * w(1);
    }
    const S det = a.determinant();
    if (!(std::abs(det) > S(1e-6)) || !std::isfinite(det)) return pose;
    const Vec2<S> twist = a.inverse() * nu;
    const S T = settings_.T;
    return {pose(0) + T * twist(0) * std::cos(pose(2)), pose(1) + T * twist(0) * std::sin(pose(2)),
            pose(2) + T * twist(1)};
  }

  /// The wheel speeds one tick ahead under currents i: the block-2 units solved for the accelerations.
  [[nodiscard]] Vec2<S> predict_wheel(const Vec2<S>& nu, const Vec2<S>& i) const {
    Mat2<S> a;
    Vec2<S> rest;
    for (unsigned j = 0; j < 2; ++j) {
      const int jj = static_cast<int>(j);
      const WheelTerms w = wheel_[j].weights();
      a(jj, jj) = w(0);
      a(jj, 1 - jj) = w(1);
      rest(jj) = w.dot(wheel_terms(Vec2<S>::Zero(), nu, j));
    }
    const S det = a.determinant();
    if (!(std::abs(det) > S(1e-12)) || !std::isfinite(det)) return nu;
    return nu + settings_.T * (a.inverse() * (i - rest));
  }

  static PoseTerms pose_terms(const Vec2<S>& a, unsigned j) { return {a(0), wheel_sign(j) * a(1)}; }

  static WheelTerms wheel_terms(const Vec2<S>& b, const Vec2<S>& nu, unsigned j) {
    const int jj = static_cast<int>(j);
    const int o = 1 - jj;
    return (WheelTerms() << b(jj), b(o), nu(jj), wheel_sign(j) * (nu(0) - nu(1)) * nu(o), S(1)).finished();
  }

  static CurrentTerms current_terms(S c, const BlockState<S>& chi, unsigned j) {
    const int jj = static_cast<int>(j);
    return {c, chi.current(jj), chi.wheel(jj), S(1)};
  }

  [[nodiscard]] Vec2<S> pose_unit_outputs(const Vec2<S>& a) const {
    return {pose_[0].output(pose_terms(a, 0)), pose_[1].output(pose_terms(a, 1))};
  }

  [[nodiscard]] Vec2<S> wheel_unit_outputs(const Vec2<S>& b, const Vec2<S>& nu) const {
    return {wheel_[0].output(wheel_terms(b, nu, 0)), wheel_[1].output(wheel_terms(b, nu, 1))};
  }

  /// Trains every unit on what the last tick achieved (see the header comment).
  RhonnTrainingReport train(const BlockState<S>& chi) {
    RhonnTrainingReport report;
    const BlockState<S>& p = previous_;
    const S T = settings_.T;
    const Vec2<S> achieved_twist = pose_demand(p.pose, chi.pose);
    const Vec2<S> achieved_accel = (chi.wheel - p.wheel) / T;
    for (unsigned j = 0; j < 2; ++j) {
      const int jj = static_cast<int>(j);
      // The pose and the wheel speeds move with the tick's average wheel speed and current.
      const S mean_wheel = S(0.5) * (p.wheel(jj) + chi.wheel(jj));
      const S mean_current = S(0.5) * (p.current(jj) + chi.current(jj));
      count(pose_[j].train(pose_terms(achieved_twist, j), mean_wheel), report);
      count(wheel_[j].train(wheel_terms(achieved_accel, p.wheel, j), mean_current), report);
      const S achieved_rate = (chi.current(jj) - p.current(jj)) / T;
      count(current_[j].train(current_terms(achieved_rate, p, j), previous_u_(jj)), report);
    }
    return report;
  }

  static void count(EkfStatus st, RhonnTrainingReport& r) {
    if (st == EkfStatus::kSkipped) ++r.skipped;
    if (st == EkfStatus::kReset) ++r.resets;
  }

  Settings settings_{};
  std::array<HighOrderUnit<S, kNbcPoseTerms>, 2> pose_{};
  std::array<HighOrderUnit<S, kNbcWheelTerms>, 2> wheel_{};
  std::array<HighOrderUnit<S, kNbcCurrentTerms>, 2> current_{};
  BlockState<S> previous_{};
  Vec2<S> previous_u_ = Vec2<S>::Zero();
  bool have_previous_ = false;
};

}  // namespace diffbot::core
