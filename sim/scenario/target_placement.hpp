#pragma once
/// The target board's world placement from a scenario's vision.target.* keys and goal.

#include <cmath>

#include <Eigen/Core>

#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// [x, y, facing] of the board centre: distance beyond the goal along its heading, its front normal pointing
/// back at the goal; each of x, y, facing that was set explicitly replaces its component.
[[nodiscard]] inline Eigen::Vector3d target_placement(const Scenario& s) {
  const TargetSettings& t = s.vision.target;
  const double heading = s.goal(2);
  Eigen::Vector3d p(s.goal(0) + t.distance * std::cos(heading), s.goal(1) + t.distance * std::sin(heading),
                    std::remainder(heading + 3.141592653589793, 2.0 * 3.141592653589793));
  if (t.x_set) p(0) = t.x;
  if (t.y_set) p(1) = t.y;
  if (t.facing_set) p(2) = t.facing;
  return p;
}

}  // namespace diffbot::sim
