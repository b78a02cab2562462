#pragma once
/// The task and its drive link configured from the robot profile (docs/robot_profile.md): the one place
/// where the firmware's robot-dependent settings come from the profile, on the board (the image's build-time
/// profile) as in diffbot-fw --robot and the simulator. O(1), no allocation.

#include "diffbot/app/control_task.hpp"
#include "diffbot/app/drive_link.hpp"
#include "diffbot/app/vesc_drives.hpp"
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

/// A task and its drive link as the board configures them: the defaults, the profile's robot, the drives'
/// protocol and its timing (native drives answer the Sync, VESCs run free), the link sharing the task's ids
/// and E2E window, and with VESCs the odometry counting their tachometer. The board image and diffbot-fw
/// (the firmware as a Linux process) both start from here.
template <typename S>
struct BoardConfig {
  TaskConfig<S> task{};
  DriveLinkConfig link{};
};

template <typename S>
[[nodiscard]] BoardConfig<S> board_config(const core::RobotProfile<S>& p, DriveProtocol protocol) {
  BoardConfig<S> c;
  configure_task(c.task, p);
  configure_drives(c.link, p);
  c.link.protocol = protocol;
  c.link.ids = c.task.ids;
  c.link.e2e = c.task.e2e;
  c.task.sync = drive_protocol_syncs(protocol);
  if (protocol == DriveProtocol::kVesc)
    c.task.odometry.counts_per_wheel_rev = static_cast<S>(vesc_counts_per_wheel_rev(c.link.vesc));
  return c;
}

}  // namespace diffbot::app
