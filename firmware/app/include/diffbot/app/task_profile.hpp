#pragma once
/// The task and its drive link configured from the robot profile (docs/robot_profile.md): the one place
/// where the firmware's robot-dependent settings come from the profile, on the board (the image's build-time
/// profile) as in diffbot-fw --robot and the simulator. O(1), no allocation.

#include "diffbot/app/control_task.hpp"
#include "diffbot/app/drive_link.hpp"
#include "diffbot/core/profile_config.hpp"

namespace diffbot::app {

/// The controller, the reference limits, the odometry's geometry and encoder, and the current limit.
template <typename S>
void configure_task(TaskConfig<S>& c, const core::RobotProfile<S>& p) {
  core::configure_controller(c.controller, p);
  core::configure_limits(c.limits, p);
  c.odometry.r = p.params.r;
  c.odometry.R = p.params.R;
  c.odometry.counts_per_wheel_rev = p.counts_per_rev;
  c.current_limit = static_cast<float>(p.current_limit);
}

/// The drive link's robot-dependent settings: the VESCs' gear ratio and wheel signs. The VESC link counts
/// the motor's own tachometer, so its odometry resolution follows from them (vesc_counts_per_wheel_rev).
template <typename S>
void configure_drives(DriveLinkConfig& d, const core::RobotProfile<S>& p) {
  d.vesc.gear_ratio = static_cast<float>(p.params.N);
  d.vesc.right_sign = static_cast<float>(p.right_sign);
  d.vesc.left_sign = static_cast<float>(p.left_sign);
}

}  // namespace diffbot::app
