#include "scenario/robot_profiles.hpp"

#include "diffbot/core/profile_config.hpp"

namespace diffbot::sim {

void apply_robot_profile(Scenario& s, const core::RobotProfile<double>& p) {
  // The firmware's own rules (app::configure_task uses the same two), then the scenario's keys for what the
  // scenario keeps apart from the task: the encoder and the VESC link.
  core::configure_controller(s.ionc, p);
  core::configure_limits(s.limits, p);
  s.bus.counts_per_rev = p.counts_per_rev;
  s.drive.vesc.gear_ratio = p.params.N;
  s.drive.vesc.right_sign = p.right_sign;
  s.drive.vesc.left_sign = p.left_sign;
}

void apply_plant_profile(Scenario& s, const core::RobotProfile<double>& p) {
  s.plant.robot = p.params;
  s.plant.u_max = p.u_max;
  s.drive.vesc.vin = p.u_max;
  s.drive.vesc.vin_step_to = p.u_max;
}

}  // namespace diffbot::sim
