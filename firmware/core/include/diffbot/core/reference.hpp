#pragma once
/// Reference pose chi_1delta integrated from the planner's (v_r, omega_r) with the unicycle (35), after
/// limiting the twist to what the drive can follow. O(1), no allocation.

#include <array>
#include <cmath>

#include "diffbot/core/math.hpp"
#include "diffbot/core/types.hpp"

namespace diffbot::core {

/// The change of pose over one exact step of the unicycle (35) from heading theta, for a twist held
/// constant over T (arc of a circle).
template <typename S>
[[nodiscard]] Vec3<S> unicycle_increment(S theta, const Twist<S>& tw, S T) {
  const S half = S(0.5) * tw.omega * T;
  // sin(h)/h, by its series where h is small so the ratio stays exact in float32.
  const S sinc = std::abs(half) < S(1e-3) ? S(1) - half * half / S(6) : std::sin(half) / half;
  const S ds = tw.v * T * sinc;
  const S mid = theta + half;
  return {ds * std::cos(mid), ds * std::sin(mid), tw.omega * T};  // (35)
}

/// One exact step of the unicycle (35) for a twist held constant over T.
template <typename S>
[[nodiscard]] Vec3<S> unicycle_step(const Vec3<S>& pose, const Twist<S>& tw, S T) {
  return pose + unicycle_increment(pose(2), tw, T);
}

/// Limits on the reference twist. Wheel-speed and wheel-acceleration limits scale v and omega by one factor,
/// so the turn ratio (the path's curvature) is kept when a limit is hit.
template <typename S>
struct TwistLimits {
  S v_max = S(0.5);             ///< |v| [m/s]
  S omega_max = S(1.0);         ///< |omega| [rad/s]
  S wheel_speed_max = S(12.0);  ///< |nu_j| [rad/s]
  S wheel_accel_max = S(20.0);  ///< |d nu_j / dt| [rad/s^2]
  S r = S(0.15);                ///< wheel radius [m], nominal
  S R = S(0.75);                ///< half width [m], nominal
  /// false: the paper's (35) as printed, the command integrated as it is (non-finite commands still stop).
  bool enabled = true;
};

/// Wheel speeds of a twist: nu_1 = (v + R omega) / r, nu_2 = (v - R omega) / r.
template <typename S>
[[nodiscard]] Vec2<S> wheel_speeds(const Twist<S>& tw, S r, S R) {
  return {(tw.v + R * tw.omega) / r, (tw.v - R * tw.omega) / r};
}

/// Saturates a commanded twist: speed limits first, then the change from the previous twist.
/// Non-finite commands are replaced by a stop. Pure, O(1).
template <typename S>
[[nodiscard]] Twist<S> limit_twist(Twist<S> cmd, const Twist<S>& prev, const TwistLimits<S>& lim, S T) {
  if (!std::isfinite(cmd.v) || !std::isfinite(cmd.omega)) cmd = Twist<S>{};
  if (!lim.enabled) return cmd;
  S scale = S(1);
  if (std::abs(cmd.v) > lim.v_max) scale = lim.v_max / std::abs(cmd.v);
  if (std::abs(cmd.omega) * scale > lim.omega_max) scale = lim.omega_max / std::abs(cmd.omega);
  const Vec2<S> nu = wheel_speeds(cmd, lim.r, lim.R);
  const S nu_peak = nu.cwiseAbs().maxCoeff() * scale;
  if (nu_peak > lim.wheel_speed_max) scale *= lim.wheel_speed_max / nu_peak;
  cmd.v *= scale;
  cmd.omega *= scale;

  Twist<S> change{cmd.v - prev.v, cmd.omega - prev.omega};
  const S dnu_peak = wheel_speeds(change, lim.r, lim.R).cwiseAbs().maxCoeff();
  const S dnu_max = lim.wheel_accel_max * T;
  if (dnu_peak > dnu_max) {
    const S a = dnu_max / dnu_peak;
    change.v *= a;
    change.omega *= a;
  }
  return {prev.v + change.v, prev.omega + change.omega};
}

/// Number of reference poses the controller reads ahead: chi_1delta,k .. chi_1delta,k+3.
inline constexpr int kReferenceWindow = 4;

template <typename S>
class ReferenceGenerator {
 public:
  /// Starts the reference at a pose with zero twist.
  void reset(const Vec3<S>& pose) {
    pose_.reset(pose);
    twist_ = Twist<S>{};
    twist_ahead_ = {};
  }

  /// Limits the command, then fills the window chi_1delta,k .. k+3 holding the limited twist. Call once per
  /// tick before the controller; advance() then moves the reference to k+1. Also predicts the limited twists
  /// of k+1 and k+2 for the command held (twist_ahead()).
  void update(const Twist<S>& command, const TwistLimits<S>& limits, S T) {
    T_ = T;
    twist_ = limit_twist(command, twist_, limits, T);
    window_[0] = pose_.value();
    for (unsigned i = 1; i < kReferenceWindow; ++i) window_[i] = unicycle_step(window_[i - 1], twist_, T);
    twist_ahead_[0] = limit_twist(command, twist_, limits, T);
    twist_ahead_[1] = limit_twist(command, twist_ahead_[0], limits, T);
  }

  /// The reference pose accumulates with compensation (CompensatedSum), so float32 keeps its precision.
  void advance() { pose_.add(unicycle_increment(window_[0](2), twist_, T_)); }

  [[nodiscard]] const std::array<Vec3<S>, kReferenceWindow>& window() const { return window_; }
  [[nodiscard]] const Vec3<S>& pose() const { return pose_.value(); }
  [[nodiscard]] const Twist<S>& twist() const { return twist_; }
  /// The limited twists of k+1 and k+2 if the command is held: while the limiter ramps the twist (the start)
  /// they differ from twist(), which the window holds. chi_1delta,k+1 .. k+3 follow from them exactly as long
  /// as the command does not change.
  [[nodiscard]] const std::array<Twist<S>, 2>& twist_ahead() const { return twist_ahead_; }

 private:
  CompensatedSum<S, 3> pose_{};
  S T_ = S(0);
  Twist<S> twist_{};
  std::array<Twist<S>, 2> twist_ahead_{};
  std::array<Vec3<S>, kReferenceWindow> window_{};
};

}  // namespace diffbot::core
