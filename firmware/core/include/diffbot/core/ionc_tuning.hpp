#pragma once
/// IONC's robot-dependent tuning derived from the robot profile (docs/ionc_design.md, "Tuning from the
/// profile"). The defaults were tuned on the paper's robot; each rule scales a setting by the ratio of the
/// physical scale it acts on to the paper's, so the paper's robot keeps its settings exactly.
///
/// Runs once when the task is configured, on the board as on the host; O(1), no allocation.

#include <cmath>

#include "diffbot/core/ionc.hpp"
#include "diffbot/core/robot_profile.hpp"

namespace diffbot::core {

/// The paper robot's odometry quantum: one encoder count of a 0.15 m wheel at 4096 counts per motor turn
/// through the 62.55 gear [m].
template <typename S>
[[nodiscard]] constexpr S paper_odometry_quantum() {
  return S(2.0 * 3.14159265358979323846 * 0.15 / (4096.0 * 62.55));
}

/// The distance one encoder count moves the wheel's contact point [m].
template <typename S>
[[nodiscard]] S odometry_quantum(const RobotProfile<S>& p) {
  return S(2) * S(3.14159265358979323846) * p.params.r / p.counts_per_rev;
}

/// Rule 1: the pose neurons learn from the pose the odometry measures, whose noise is its quantum: their
/// EKFs' measurement noise R scales with the square of the quantum's ratio to the paper's.
template <typename S>
void scale_identifier_to_robot(IoncSettings<S>& s, const RobotProfile<S>& p) {
  const S ratio = odometry_quantum(p) / paper_odometry_quantum<S>();
  if (!(std::isfinite(ratio) && ratio > S(0))) return;
  if (std::abs(ratio - S(1)) < S(1e-6)) return;  // the paper's encoder: its settings unchanged, bit for bit
  for (int i = 0; i < 3; ++i) s.rhonn.ekf[static_cast<unsigned>(i)].r *= ratio * ratio;
}

}  // namespace diffbot::core
