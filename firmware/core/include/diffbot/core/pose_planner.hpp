#pragma once
/// Pose planner: the polar-coordinate steering law of M. Aicardi, G. Casalino, A. Bicchi, A. Balestrino,
/// "Closed loop steering of unicycle-like vehicles via Lyapunov techniques", IEEE Robotics & Automation
/// Magazine 2(1), 1995. Unlike the paper's line follower (planner.hpp) it reaches any pose: position and
/// heading converge together, driving backwards where that is shorter. O(1), no allocation, pure apart from
/// the latched arrival.

#include <cmath>

#include "diffbot/core/math.hpp"
#include "diffbot/core/planner.hpp"

namespace diffbot::core {

/// The error in polar coordinates: e the distance to the goal, theta the direction from the robot to the
/// goal in the goal frame, alpha that direction relative to the robot's heading.
template <typename S>
struct PolarError {
  S e = S(0);
  S theta = S(0);
  S alpha = S(0);
};

/// e = |t|, theta = atan2(-t_y, -t_x), alpha = theta - phi: the polar error of Aicardi et al. (1995).
template <typename S>
[[nodiscard]] PolarError<S> polar_error(const RelativePose<S>& rel) {
  PolarError<S> p;
  p.e = std::sqrt(rel.x * rel.x + rel.y * rel.y);
  p.theta = std::atan2(-rel.y, -rel.x);
  p.alpha = wrap_angle(p.theta - rel.theta);
  return p;
}

/// sin(alpha) / alpha, 1 at alpha = 0 (the limit; the quotient is 0/0 there).
template <typename S>
[[nodiscard]] S sinc(S a) {
  return std::fabs(a) < S(1e-4) ? S(1) - a * a / S(6) : std::sin(a) / a;
}

/// u = gamma e cos(alpha): the speed law of Aicardi et al. (1995).
template <typename S>
[[nodiscard]] S polar_speed(const PolarError<S>& p, S gamma) {
  return gamma * p.e * std::cos(p.alpha);
}

/// omega = k alpha + gamma cos(alpha) sin(alpha)/alpha (alpha + h theta): the turn-rate law of Aicardi et al.
/// (1995); with polar_speed() it makes V = (e^2 + alpha^2 + h theta^2)/2 decrease as
/// -gamma e^2 cos^2(alpha) - k alpha^2.
template <typename S>
[[nodiscard]] S polar_turn_rate(const PolarError<S>& p, S gamma, S k, S h) {
  return k * p.alpha + gamma * std::cos(p.alpha) * sinc(p.alpha) * (p.alpha + h * p.theta);
}

/// (v_r, omega_r) from the two laws within |v| <= v_nominal and |omega| <= omega_max. The bounds keep
/// dV/dt <= 0: the speed bound lowers gamma in both laws (the Lyapunov argument holds for any gamma > 0), and
/// the turn-rate bound scales the whole twist (the kinematics are linear in it, so dV/dt scales with it).
/// Within goal_tolerance the polar angles lose their meaning (theta and alpha are undefined at e = 0), so
/// there it turns in place on the heading error with gain k. Stops once within goal_tolerance and
/// pose.heading_tolerance, and stays stopped until reset().
template <typename S>
class PosePlanner {
 public:
  void reset() { arrived_ = false; }

  [[nodiscard]] PlannerOutput<S> update(const RelativePose<S>& rel, const PlannerSettings<S>& s) {
    PlannerOutput<S> out;
    const PolarError<S> p = polar_error(rel);
    if (!std::isfinite(p.e) || !std::isfinite(rel.theta)) {
      out.phase = arrived_ ? PlannerPhase::kArrived : PlannerPhase::kApproach;
      return out;  // no usable estimate: stop
    }
    if (arrived_ ||
        (p.e <= s.goal_tolerance && std::fabs(wrap_angle(rel.theta)) <= s.pose.heading_tolerance)) {
      arrived_ = true;
      out.phase = PlannerPhase::kArrived;
      return out;
    }
    if (p.e <= s.goal_tolerance) {
      out.twist.omega = clamp(-s.pose.k * wrap_angle(rel.theta), -s.omega_max, s.omega_max);
      out.phase = PlannerPhase::kApproach;
      return out;
    }
    S gamma = s.pose.gamma;
    const S v_free = std::fabs(polar_speed(p, gamma));
    const bool cruise = v_free > s.v_nominal;
    if (cruise) gamma *= s.v_nominal / v_free;
    S v = polar_speed(p, gamma);
    S omega = polar_turn_rate(p, gamma, s.pose.k, s.pose.h);
    if (std::fabs(omega) > s.omega_max) {
      const S scale = s.omega_max / std::fabs(omega);
      v *= scale;
      omega = omega > S(0) ? s.omega_max : -s.omega_max;
    }
    out.twist.v = clamp(v, -s.v_nominal, s.v_nominal);  // rounding only: |v| <= v_nominal already
    out.twist.omega = omega;
    out.phase = cruise ? PlannerPhase::kCruise : PlannerPhase::kApproach;
    return out;
  }

  [[nodiscard]] bool arrived() const { return arrived_; }

 private:
  bool arrived_ = false;
};

/// The planner named by PlannerSettings::type: the paper's (47)-(52) or the pose planner. O(1), no
/// allocation; arrived() is the latch of the planner the last update() ran, reset() clears both.
template <typename S>
class SelectedPlanner {
 public:
  void reset() {
    paper_.reset();
    pose_.reset();
  }

  [[nodiscard]] PlannerOutput<S> update(const RelativePose<S>& rel, const PlannerSettings<S>& s) {
    type_ = s.type;
    return type_ == PlannerType::kPose ? pose_.update(rel, s) : paper_.update(rel, s);
  }

  [[nodiscard]] bool arrived() const {
    return type_ == PlannerType::kPose ? pose_.arrived() : paper_.arrived();
  }

 private:
  PlannerType type_ = PlannerType::kPaper;
  KinematicPlanner<S> paper_{};
  PosePlanner<S> pose_{};
};

}  // namespace diffbot::core
