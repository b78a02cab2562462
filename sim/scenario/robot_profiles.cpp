#include "scenario/robot_profiles.hpp"

#include "diffbot/core/ionc_tuning.hpp"

namespace diffbot::sim {

void apply_robot_profile(Scenario& s, const core::RobotProfile<double>& p) {
  s.ionc.nominal = p.params;
  s.ionc.u_max = p.u_max;
  s.limits.v_max = p.limits.v_max;
  s.limits.omega_max = p.limits.omega_max;
  s.limits.wheel_speed_max = p.limits.wheel_speed_max;
  s.limits.wheel_accel_max = p.limits.wheel_accel_max;
  s.bus.counts_per_rev = p.counts_per_rev;
  s.drive.vesc.gear_ratio = p.params.N;
  s.drive.vesc.right_sign = p.right_sign;
  s.drive.vesc.left_sign = p.left_sign;
  core::scale_identifier_to_robot(s.ionc, p);
}

void apply_plant_profile(Scenario& s, const core::RobotProfile<double>& p) {
  s.plant.robot = p.params;
  s.plant.u_max = p.u_max;
  s.drive.vesc.vin = p.u_max;
  s.drive.vesc.vin_step_to = p.u_max;
}

}  // namespace diffbot::sim
