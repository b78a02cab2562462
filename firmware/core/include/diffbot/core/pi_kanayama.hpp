#pragma once
/// The classical baseline: Kanayama's tracking law for (v, omega) and a PI wheel-speed loop per wheel with
/// back-calculation anti-windup and a nominal-model voltage feed-forward. Equations and tuning:
/// docs/controller_comparison.md.
///
/// Kanayama, Kimura, Miyazaki, Noguchi, "A stable tracking control method for an autonomous mobile robot",
/// ICRA 1990. With e = [e_x, e_y, e_theta] the reference minus the robot, in the robot frame:
///   v     = v_r cos e_theta + k_x e_x
///   omega = omega_r + v_r (k_y e_y + k_theta sin e_theta)
/// and the wheel speeds nu_d = [(v + R omega) / r, (v - R omega) / r].
///
/// Wheel loop, per wheel, from the nominal first-order wheel dynamics with the back-EMF damping (L_a
/// neglected): tau nu_dot + nu = K u, tau = m11 / (d + N K_T N K_E / R_a), K = (N K_T / R_a) / (d + ...).
/// IMC (Rivera, Morari, Skogestad 1986) with closed-loop time constant lambda gives the PI
///   K_p = tau / (K lambda), T_i = tau,
///   u = u_ff + K_p e + I,  I <- I + T (K_p / T_i e + (sat(u) - u) / T_t)   (back-calculation, T_t = T_i)
/// and the feed-forward inverts the same nominal model: u_ff = nu_d / K + (R_a / N K_T) M dnu_r/dt, where
/// dnu_r/dt is the change of the reference twist's wheel speeds over one tick.
///
/// Contract: step() is O(1), allocation-free, non-blocking and never throws; non-finite inputs yield u = 0
/// and valid = false. Call from the control task only.

#include "diffbot/core/baseline_support.hpp"
#include "diffbot/core/reference.hpp"
#include "diffbot/core/robot_params.hpp"

namespace diffbot::core {

template <typename S>
struct PiKanayamaSettings {
  S T = S(0.01);             ///< sampling time [s]
  S u_max = S(24);           ///< supply voltage [V]
  RobotParams<S> nominal{};  ///< nominal parameters: wheel geometry, the first-order wheel model
  S k_x = S(10);             ///< Kanayama K_x [1/s]
  S k_y = S(400);            ///< Kanayama K_y [1/m^2]
  S k_theta = S(40);         ///< Kanayama K_theta [1/m]
  S lambda = S(0.03);        ///< IMC closed-loop time constant of the wheel loop [s]
  S tracking_time = S(0);    ///< back-calculation T_t [s]; 0: T_t = T_i
  bool feedforward = true;   ///< nominal-model voltage feed-forward

  template <typename T>
  [[nodiscard]] PiKanayamaSettings<T> cast() const {
    return {T(this->T), T(u_max),  nominal.template cast<T>(), T(k_x),     T(k_y),
            T(k_theta), T(lambda), T(tracking_time),           feedforward};
  }
};

template <typename S>
class PiKanayama {
 public:
  using Scalar = S;
  using Settings = PiKanayamaSettings<S>;
  static constexpr const char* kName = "pi";

  /// Validates the settings and derives the PI gains from the nominal model. False on invalid settings.
  [[nodiscard]] bool configure(const Settings& s) {
    if (!(s.T > S(0) && s.u_max > S(0) && s.lambda > S(0) && s.tracking_time >= S(0))) return false;
    if (!(s.k_x >= S(0) && s.k_y >= S(0) && s.k_theta >= S(0))) return false;
    const RobotParams<S>& p = s.nominal;
    if (!(p.r > S(0) && p.R > S(0) && p.Ra > S(0) && p.N * p.KT > S(0))) return false;
    const Mat2<S> m = inertia_matrix(p);
    const S emf_damping = p.N * p.KT * p.N * p.KE / p.Ra;
    const S damping = S(0.5) * (p.d11 + p.d22) + emf_damping;
    if (!(m(0, 0) > S(0) && damping > S(0))) return false;
    tau_ = m(0, 0) / damping;
    gain_ = (p.N * p.KT / p.Ra) / damping;
    kp_ = tau_ / (gain_ * s.lambda);
    ki_ = kp_ / tau_;
    tt_ = s.tracking_time > S(0) ? s.tracking_time : tau_;
    inertial_ff_ = m * (p.Ra / (p.N * p.KT));
    if (!std::isfinite(kp_) || !std::isfinite(ki_) || !inertial_ff_.allFinite()) return false;
    settings_ = s;
    reset();
    return true;
  }

  /// Integrators to zero, no history.
  void reset() {
    integral_.setZero();
    previous_reference_wheel_.setZero();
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
    const Vec3<S>& pose = in.chi.pose;
    const Vec3<S>& ref = in.reference[0];
    const Twist<S>& tw = in.reference_twist;

    // Kanayama: reference minus robot, in the robot frame.
    const S c = std::cos(pose(2));
    const S sn = std::sin(pose(2));
    const S dx = ref(0) - pose(0);
    const S dy = ref(1) - pose(1);
    const S ex = c * dx + sn * dy;
    const S ey = -sn * dx + c * dy;
    const S eth = wrap_angle(ref(2) - pose(2));
    Twist<S> cmd;
    cmd.v = tw.v * std::cos(eth) + s.k_x * ex;
    cmd.omega = tw.omega + tw.v * (s.k_y * ey + s.k_theta * std::sin(eth));
    const Vec2<S> wheel_des = wheel_speeds(cmd, p.r, p.R);

    const Vec2<S> reference_wheel = wheel_speeds(tw, p.r, p.R);
    const Vec2<S> reference_accel =
        have_previous_ ? Vec2<S>((reference_wheel - previous_reference_wheel_) / s.T) : Vec2<S>::Zero();

    const Vec2<S> e = wheel_des - in.chi.wheel;
    Vec2<S> u = kp_ * e + integral_;
    if (s.feedforward) u += wheel_des / gain_ + inertial_ff_ * reference_accel;
    saturate_into(out, u, s.u_max);
    if (in.measured) integral_ += s.T * (ki_ * e + (out.u - u) / tt_);  // back-calculation anti-windup

    out.wheel_desired = wheel_des;
    out.z1 = pose_error(pose, ref);
    out.z2 = in.chi.wheel - wheel_des;
    previous_reference_wheel_ = reference_wheel;
    have_previous_ = true;
    return out;
  }

  [[nodiscard]] const Settings& settings() const { return settings_; }
  [[nodiscard]] S proportional_gain() const { return kp_; }  ///< K_p [V s/rad]
  [[nodiscard]] S integral_gain() const { return ki_; }      ///< K_p / T_i [V/rad]
  [[nodiscard]] S wheel_time_constant() const { return tau_; }
  [[nodiscard]] S wheel_gain() const { return gain_; }

 private:
  Settings settings_{};
  S tau_ = S(1);
  S gain_ = S(1);
  S kp_ = S(0);
  S ki_ = S(0);
  S tt_ = S(1);
  Mat2<S> inertial_ff_ = Mat2<S>::Zero();
  Vec2<S> integral_ = Vec2<S>::Zero();
  Vec2<S> previous_reference_wheel_ = Vec2<S>::Zero();
  bool have_previous_ = false;
};

}  // namespace diffbot::core
