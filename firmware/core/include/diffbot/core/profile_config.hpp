#pragma once
/// The controller's configuration from the robot profile, in one place for the board, the Linux firmware
/// and the simulator (docs/robot_profile.md): IONC's nominal model, supply and profile-derived tuning, and
/// the reference limits the task enforces. Runs once when the task is configured; O(1), no allocation.

#include "diffbot/core/ionc.hpp"
#include "diffbot/core/ionc_tuning.hpp"
#include "diffbot/core/reference.hpp"
#include "diffbot/core/robot_profile.hpp"

namespace diffbot::core {

/// IONC told the profile's robot: its nominal model (1), its supply, and the identifier scaled to it
/// (scale_identifier_to_robot).
template <typename S>
void configure_controller(IoncSettings<S>& c, const RobotProfile<S>& p) {
  c.nominal = p.params;
  c.u_max = p.u_max;
  scale_identifier_to_robot(c, p);
}

/// The reference limits of the profile, with the geometry the limiter converts twists with.
template <typename S>
void configure_limits(TwistLimits<S>& l, const RobotProfile<S>& p) {
  l.v_max = p.limits.v_max;
  l.omega_max = p.limits.omega_max;
  l.wheel_speed_max = p.limits.wheel_speed_max;
  l.wheel_accel_max = p.limits.wheel_accel_max;
  l.r = p.params.r;
  l.R = p.params.R;
}

}  // namespace diffbot::core
