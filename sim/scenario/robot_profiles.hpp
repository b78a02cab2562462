#pragma once
/// Robot profiles in a scenario (diffbot-sim --robot, --plant; docs/robot_profile.md): what the firmware
/// believes about the robot, and the robot the simulator drives.

#include "diffbot/core/robot_profile.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// What the firmware knows: the controllers' nominal model (controller.nominal.*), the supply
/// (controller.u_max), the reference limits (reference.*), the encoder resolution (bus.counts_per_rev) and
/// the VESC link's gear ratio and wheel signs (drive.vesc.*), all from the one profile, and IONC's
/// identifier scaled to the robot (core::scale_identifier_to_robot).
void apply_robot_profile(Scenario& s, const core::RobotProfile<double>& p);

/// The simulated robot: the true plant (plant.*, plant.u_max) and the emulated VESCs' supply.
void apply_plant_profile(Scenario& s, const core::RobotProfile<double>& p);

}  // namespace diffbot::sim
