#pragma once
/// The emulated MCU's closed loop: the firmware's control task (float32 IONC) on the ideal bus with the
/// software plant of model (1) as its drives, the truth-fed planner as its reference node and a bench node
/// enabling it; the paper scenario at the same defaults as `diffbot-sim --references truth` with no noise
/// and no disturbance (tests/mcu compares the two). Statically allocated: the task's covariances are too
/// large for the stack. The robot, the task's as the plant's, is the build's profile (DIFFBOT_ROBOT,
/// docs/firmware.md; the paper's by default, as the comparison with diffbot-sim expects).

#include <cstdint>

#include "diffbot/app/control_task.hpp"
#include "diffbot/core/defaults.hpp"
#include "runner/robot_loop.hpp"
#include "runner/run_stats.hpp"

namespace diffbot::sim::emulated {

inline constexpr std::uint64_t kTicks = 3000;  // 30 s at T = 0.01 s

using World = InProcessWorld<NoSensorNoise>;

/// The task's configuration for the build's robot profile (app::configure_task, as diffbot-sim --robot), and
/// the plant of the same robot in double precision (as diffbot-sim --plant); rig_profile.cpp. In a unit of
/// their own: in the rig's unit the configuration code changed GCC's inlining of the controller step.
[[nodiscard]] app::TaskConfig<float> profile_task_config();
[[nodiscard]] PlantDriveConfig profile_plant_config();
using Task = app::ControlTask<World::Port, World::Motors, core::Ionc<float, core::IoncProduct>>;

struct PaperRig {
  World world{};
  Task task{};
  TruthReferences<World::Port> references{
      ReferenceSourceConfig{protocol::NodeIds{}, 10000, core::default_planner_settings<double>()},
      core::Vec3<double>(3.8, -0.8, 0.0)};
  BenchNode<World::Port> bench{BenchSchedule{}, protocol::NodeIds{}};
  LoopSchedule schedule{};
  core::Vec3<double> goal = core::Vec3<double>(3.8, -0.8, 0.0);

  /// False when a node refuses its default configuration.
  [[nodiscard]] bool configure() {
    schedule.ticks = kTicks;
    app::TaskConfig<float> config = profile_task_config();
    config.feedback_transfer_us = 0;  // in process: sampled and applied as the task ticks
    if (!task.configure(config)) return false;
    const PlantDriveConfig drive = profile_plant_config();  // RK4 with 10 substeps
    return world.configure(drive, PlantState<double>::Zero());
  }
};

/// Feeds every tick into the Table-1 statistics and remembers the last sampled pose.
struct RigStatistics {
  RunAccumulator acc{};
  core::Vec3<double> last_pose = core::Vec3<double>::Zero();
  unsigned invalid_ticks = 0;

  template <class T>
  void operator()(const TickRecord& r, const T&) {
    acc.add(r.t, r.plant.segment<3>(0), r.reference, r.u, r.saturated, r.identification_error, r.clf_valid,
            r.clf_margin);
    last_pose = r.plant.segment<3>(0);
    if (!r.valid) ++invalid_ticks;
  }
};

/// tau_d = 0 throughout.
struct NoDisturbance {
  core::Vec2<double> operator()(std::uint64_t) const { return core::Vec2<double>::Zero(); }
};

}  // namespace diffbot::sim::emulated
