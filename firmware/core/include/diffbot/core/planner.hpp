#pragma once
/// Kinematic planner (47)-(52): drives the robot onto the line L_d through the desired pose and along it to
/// the desired pose, then stops. O(1), no allocation, pure apart from the latched arrival.

#include <cmath>
#include <cstdint>

#include "diffbot/core/math.hpp"
#include "diffbot/core/types.hpp"

namespace diffbot::core {

/// The robot's pose expressed in the desired frame F* (x forward along L_d, y to the left, theta
/// counter-clockwise): t = (x, y) and the heading relative to the desired heading. This is (R, t) of (45).
template <typename S>
struct RelativePose {
  S x = S(0);
  S y = S(0);
  S theta = S(0);
};

/// The relative pose of `pose` in the frame of `goal` (both world poses [x, y, theta]).
template <typename S>
[[nodiscard]] RelativePose<S> relative_pose(const Vec3<S>& goal, const Vec3<S>& pose) {
  const S c = std::cos(goal(2));
  const S s = std::sin(goal(2));
  const S dx = pose(0) - goal(0);
  const S dy = pose(1) - goal(1);
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(pose(2) - goal(2))};
}

/// Which planner turns the relative pose into (v_r, omega_r): the paper's line follower (47)-(52), which
/// stops at the goal's normal line, or the polar-coordinate pose controller (pose_planner.hpp), which
/// reaches any pose.
enum class PlannerType : std::uint8_t { kPaper, kPose };

/// Gains of the pose controller of Aicardi, Casalino, Bicchi and Balestrino (1995), see pose_planner.hpp.
template <typename S>
struct PosePlannerGains {
  S gamma = S(1.0);                 ///< gamma of u = gamma e cos(alpha) [1/s]
  S k = S(3.0);                     ///< k of the alpha term of omega [1/s]
  S h = S(1.5);                     ///< h, the weight of theta in V and in omega [-]
  S heading_tolerance = S(0.0087);  ///< arrival heading error, with goal_tolerance [rad] (0.5 deg)
};

template <typename S>
struct PlannerSettings {
  S k_d = S(1.0);               ///< K_d of (49) [rad/(m s)]
  S k_o = S(1.0);               ///< K_o of (50) [1/s]
  S v_nominal = S(0.2);         ///< constant v_r far from the goal [m/s]
  S kappa_v = S(0.5);           ///< kappa_v of (52) [1/s]
  S omega_max = S(0.6);         ///< |omega_r| bound [rad/s]
  S goal_tolerance = S(0.005);  ///< arrival radius [m]
  PlannerType type = PlannerType::kPaper;
  PosePlannerGains<S> pose{};  ///< used when type is kPose
};

enum class PlannerPhase : std::uint8_t { kCruise, kApproach, kArrived };

template <typename S>
struct PlannerOutput {
  Twist<S> twist{};
  PlannerPhase phase = PlannerPhase::kCruise;
};

/// omega_r = -K_d d + K_o (theta* - theta) with d = [t_x t_y 1] . [0 1 0] = t_y;  (47)-(51)
/// v_r = min(v_nominal, kappa_v |t|), and zero once the robot has reached the goal's normal line (t_x >= 0)
/// or is within goal_tolerance: it stops at the goal and never drives past it.  (52)
template <typename S>
class KinematicPlanner {
 public:
  void reset() { arrived_ = false; }

  [[nodiscard]] PlannerOutput<S> update(const RelativePose<S>& rel, const PlannerSettings<S>& s) {
    PlannerOutput<S> out;
    const S dist = std::sqrt(rel.x * rel.x + rel.y * rel.y);
    if (!std::isfinite(dist) || !std::isfinite(rel.theta)) {
      out.phase = arrived_ ? PlannerPhase::kArrived : PlannerPhase::kApproach;
      return out;  // no usable estimate: stop
    }
    if (arrived_ || dist <= s.goal_tolerance || rel.x >= S(0)) {
      arrived_ = true;
      out.phase = PlannerPhase::kArrived;
      return out;
    }
    const S d = rel.y;                                                    // (48)
    const S beta_d = -s.k_d * d;                                          // (49)
    const S beta_o = s.k_o * (S(0) - rel.theta);                          // (50)
    out.twist.omega = clamp(beta_d + beta_o, -s.omega_max, s.omega_max);  // (51)
    const S v_near = s.kappa_v * dist;                                    // (52)
    out.twist.v = v_near < s.v_nominal ? v_near : s.v_nominal;
    out.phase = v_near < s.v_nominal ? PlannerPhase::kApproach : PlannerPhase::kCruise;
    return out;
  }

  [[nodiscard]] bool arrived() const { return arrived_; }

 private:
  bool arrived_ = false;
};

}  // namespace diffbot::core
