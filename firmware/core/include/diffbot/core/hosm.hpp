#pragma once
/// High-order sliding-mode baseline (HOSM): a discrete-time super-twisting algorithm (STA) on the same blocks
/// as IONC, in two stages, each with the nominal model's equivalent control. Equations, sources and the gain
/// rule: docs/controller_comparison.md.
///
/// Wheel stage (pose and wheel-speed blocks). With the pose error in the reference frame (along, lateral,
/// heading), the steered heading error eps = e_theta + c_lat v_r e_lat and the wheel-frame pose error
/// zeta_j = (e_along +- R eps) / r, the sliding variable per wheel is
///   s_2 = z_2 + lambda zeta,   z_2 = nu - nu_r   (nu_r: wheel speeds of the reference twist).
/// The wanted wheel acceleration a = dnu_r/dt - lambda zeta_dot + w_2, with w_2 the STA output on s_2, makes
/// s_2_dot = w_2 on the nominal model; the nominal inverse of the wheel block gives the desired currents
///   chi_3delta = (N K_T)^-1 (M a + D nu + C(theta_dot) nu).
/// Current stage. s_3 = z_3 = i - chi_3delta and u = R_a i + N K_E nu + L_a (dchi_3delta/dt + w_3), w_3 the
/// STA output on s_3, so that s_3_dot = w_3 on the nominal model.
///
/// STA (Levant 1993), discretised by Euler with the sampling time T:
///   w = -k_1 |s|^(1/2) sign(s) + v,   v <- v - T k_2 sign(s),   |v| <= v_max (anti-windup).
/// Gains from Levant's rule for a perturbation whose derivative is bounded by L: k_1 = 1.5 sqrt(L),
/// k_2 = 1.1 L; each stage has its own bound L (wheel_bound, current_bound).
///
/// Contract: step() is O(1), allocation-free, non-blocking and never throws; non-finite inputs yield u = 0
/// and valid = false. Call from the control task only.

#include <cmath>

#include "diffbot/core/baseline_support.hpp"
#include "diffbot/core/reference.hpp"
#include "diffbot/core/robot_params.hpp"

namespace diffbot::core {

/// Gains of one super-twisting stage; `levant` derives them from the perturbation-derivative bound L.
template <typename S>
struct SuperTwistingGains {
  S k1 = S(0);
  S k2 = S(0);
  S v_max = S(0);  ///< bound on the integral term (anti-windup)
};

/// Levant's rule: k_1 = 1.5 sqrt(L), k_2 = 1.1 L.
template <typename S>
[[nodiscard]] SuperTwistingGains<S> levant_gains(S bound, S v_max) {
  return {S(1.5) * std::sqrt(bound), S(1.1) * bound, v_max};
}

/// Two independent super-twisting channels (one per wheel).
template <typename S>
class SuperTwisting {
 public:
  void reset() { v_.setZero(); }

  /// w = -k_1 |s|^(1/2) sign(s) + v, then v <- v - T k_2 sign(s) when `integrate`.
  Vec2<S> step(const Vec2<S>& s, const SuperTwistingGains<S>& g, S T, bool integrate) {
    Vec2<S> w;
    for (int j = 0; j < 2; ++j) {
      const S sg = sign_of(s(j));
      w(j) = -g.k1 * std::sqrt(std::abs(s(j))) * sg + v_(j);
      if (integrate) v_(j) = clamp(v_(j) - T * g.k2 * sg, -g.v_max, g.v_max);
    }
    return w;
  }

  [[nodiscard]] const Vec2<S>& integral() const { return v_; }

 private:
  Vec2<S> v_ = Vec2<S>::Zero();
};

template <typename S>
struct HosmSettings {
  S T = S(0.01);             ///< sampling time [s]
  S u_max = S(24);           ///< supply voltage [V]
  RobotParams<S> nominal{};  ///< nominal parameters of the equivalent controls
  S lambda = S(10);          ///< slope of the wheel-frame sliding surface [1/s]
  S k_lateral = S(250);      ///< c_lat: heading steering by the lateral error [s/m^2]
  S wheel_bound = S(100);    ///< L of the wheel stage [rad/s^3]
  S current_bound = S(100);  ///< L of the current stage [A/s^3]
  S wheel_v_max = S(50);     ///< |v| of the wheel stage [rad/s^2]
  S current_v_max = S(100);  ///< |v| of the current stage [A/s]

  template <typename T>
  [[nodiscard]] HosmSettings<T> cast() const {
    return {T(this->T),       T(u_max),       nominal.template cast<T>(),
            T(lambda),        T(k_lateral),   T(wheel_bound),
            T(current_bound), T(wheel_v_max), T(current_v_max)};
  }
};

template <typename S>
class Hosm {
 public:
  using Scalar = S;
  using Settings = HosmSettings<S>;
  static constexpr const char* kName = "hosm";

  /// Validates the settings, derives the STA gains (Levant's rule) and the nominal inverses. False on invalid
  /// settings.
  [[nodiscard]] bool configure(const Settings& s) {
    if (!(s.T > S(0) && s.u_max > S(0) && s.lambda > S(0) && s.k_lateral >= S(0))) return false;
    if (!(s.wheel_bound >= S(0) && s.current_bound >= S(0) && s.wheel_v_max >= S(0) &&
          s.current_v_max >= S(0)))
      return false;
    const RobotParams<S>& p = s.nominal;
    if (!(p.r > S(0) && p.R > S(0) && p.La > S(0) && p.N * p.KT > S(0))) return false;
    inertia_ = inertia_matrix(p);
    if (!(inertia_.determinant() > S(0))) return false;
    coriolis_ = coriolis_coefficient(p);
    wheel_gains_ = levant_gains(s.wheel_bound, s.wheel_v_max);
    current_gains_ = levant_gains(s.current_bound, s.current_v_max);
    settings_ = s;
    reset();
    return true;
  }

  /// Integral terms to zero, no history.
  void reset() {
    wheel_sta_.reset();
    current_sta_.reset();
    previous_reference_wheel_.setZero();
    previous_current_des_.setZero();
    have_previous_ = false;
  }

  IoncOutput<S> step(const IoncInput<S>& in) {
    IoncOutput<S> out;
    if (!tracking_input_finite(in)) {
      have_previous_ = false;
      return out;
    }
    const Settings& s = settings_;
    const RobotParams<S>& p = s.nominal;
    const Vec2<S>& nu = in.chi.wheel;
    const Vec2<S>& i = in.chi.current;
    const S v_r = in.reference_twist.v;

    // Wheel stage: sliding variable from the pose and wheel-speed block errors.
    const FrameError<S> fe = reference_frame_error(in.chi.pose, in.reference[0]);
    const S steer = s.k_lateral * v_r;
    const S eps = fe.heading + steer * fe.lateral;
    const S lever = p.R / p.r;
    const Vec2<S> zeta(fe.along / p.r + lever * eps, fe.along / p.r - lever * eps);
    const Vec2<S> nu_r = wheel_speeds(in.reference_twist, p.r, p.R);
    const Vec2<S> dnu_r =
        have_previous_ ? Vec2<S>((nu_r - previous_reference_wheel_) / s.T) : Vec2<S>::Zero();
    const Vec2<S> z2 = nu - nu_r;
    const Vec2<S> s2 = z2 + s.lambda * zeta;
    // zeta_dot: the wheel-speed error plus what the steering adds through e_lat_dot = v_r sin(e_theta).
    const S steer_rate = lever * steer * v_r * std::sin(fe.heading);
    const Vec2<S> zeta_dot(z2(0) + steer_rate, z2(1) - steer_rate);
    const Vec2<S> w2 = wheel_sta_.step(s2, wheel_gains_, s.T, in.measured);
    const Vec2<S> accel = dnu_r - s.lambda * zeta_dot + w2;
    const S theta_dot = S(0.5) * p.r / p.R * (nu(0) - nu(1));
    const Vec2<S> coriolis(coriolis_ * theta_dot * nu(1), -coriolis_ * theta_dot * nu(0));
    const Vec2<S> damping(p.d11 * nu(0), p.d22 * nu(1));
    const Vec2<S> current_des = (inertia_ * accel + damping + coriolis) / (p.N * p.KT);

    // Current stage.
    const Vec2<S> s3 = i - current_des;
    const Vec2<S> dcurrent_des =
        have_previous_ ? Vec2<S>((current_des - previous_current_des_) / s.T) : Vec2<S>::Zero();
    const Vec2<S> w3 = current_sta_.step(s3, current_gains_, s.T, in.measured);
    const Vec2<S> u = p.Ra * i + (p.N * p.KE) * nu + p.La * (dcurrent_des + w3);

    saturate_into(out, u, s.u_max);
    out.wheel_desired = nu_r - s.lambda * zeta;  // the wheel speeds on the sliding surface
    out.current_desired = current_des;
    out.z1 = pose_error(in.chi.pose, in.reference[0]);
    out.z2 = s2;  // the wheel-stage sliding variable
    out.z3 = s3;
    previous_reference_wheel_ = nu_r;
    previous_current_des_ = current_des;
    have_previous_ = true;
    return out;
  }

  [[nodiscard]] const Settings& settings() const { return settings_; }
  [[nodiscard]] const SuperTwistingGains<S>& wheel_gains() const { return wheel_gains_; }
  [[nodiscard]] const SuperTwistingGains<S>& current_gains() const { return current_gains_; }

 private:
  Settings settings_{};
  Mat2<S> inertia_ = Mat2<S>::Identity();
  S coriolis_ = S(0);
  SuperTwistingGains<S> wheel_gains_{};
  SuperTwistingGains<S> current_gains_{};
  SuperTwisting<S> wheel_sta_{};
  SuperTwisting<S> current_sta_{};
  Vec2<S> previous_reference_wheel_ = Vec2<S>::Zero();
  Vec2<S> previous_current_des_ = Vec2<S>::Zero();
  bool have_previous_ = false;
};

}  // namespace diffbot::core
