#include "diffbot/app/task_profile.hpp"
#include "diffbot/robot/build_profile.hpp"
#include "paper_rig.hpp"

namespace diffbot::sim::emulated {

app::TaskConfig<float> profile_task_config() {
  app::TaskConfig<float> config;
  app::configure_task(config, robot::kRobot<float>);
  return config;
}

PlantDriveConfig profile_plant_config() {
  const core::RobotProfile<double>& plant = robot::kRobot<double>;
  PlantDriveConfig drive;
  drive.robot = plant.params;
  drive.u_max = plant.u_max;
  drive.counts_per_wheel_rev = plant.counts_per_rev;
  return drive;
}

}  // namespace diffbot::sim::emulated
