// diffbot-fw-sim: diffbot-fw's control task (the same runner, tools::FwTaskRunner) configured from a
// simulation scenario, in real time, in slow motion or in lock-step with the driver emulator.
//
//   diffbot-fw-sim --can vcan0 [--scenario sim/scenarios/paper.yaml] [--set key=value ...] [--duration 30]
//   diffbot-fw-sim --can vcan0 --time-scale 0.1           slow motion (every process with the same scale)
//   diffbot-fw-sim --can vcan0 --lockstep                 one tick per SimTruthPose of diffbot-drive-emu
//
// The scenario's controller.*, reference.*, drive.* and bus.* keys configure the task as they do in
// diffbot-sim, so a run over SocketCAN and one in process agree (docs/bench.md). Exit statuses as
// diffbot-fw's.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "diffbot/bench/fw_node.hpp"
#include "diffbot/config/robot_profile_file.hpp"
#include "lockstep/lockstep.hpp"
#include "lockstep/time_scale_option.hpp"
#include "runner/node_configs.hpp"
#include "scenario/robot_profiles.hpp"
#include "scenario/scenario_keys.hpp"

namespace {

using namespace diffbot;
constexpr const char* kProgram = "diffbot-fw-sim";
/// The command line.
struct Options {
  tools::FwCommonOptions common;
  std::string scenario_path;
  std::string robot_path;  ///< robot profile: what the firmware is told about the robot
  std::vector<std::string> overrides;
  double time_scale = 1.0;
  bool lockstep = false;
  std::string drive;  ///< native | vesc; empty: the scenario's drive.protocol
};

void define_options(CLI::App& app, Options& o) {
  tools::add_fw_common_options(app, o.common);
  app.add_option("--scenario", o.scenario_path,
                 "scenario YAML: controller.*, limits.*, bus.counts_per_rev keys");
  app.add_option(
      "--robot", o.robot_path,
      "robot profile YAML (docs/robot_profile.md): the controller's nominal model, supply, limits, "
      "encoder; applied after --scenario, before --set");
  app.add_option("--set", o.overrides, "override a scenario key: key=value (repeatable)");
  tools::add_time_scale_option(app, o.time_scale);
  app.add_flag(
      "--lockstep", o.lockstep,
      "tick once per SimTruthPose of diffbot-drive-emu --lockstep instead of on the timer (simulated time "
      "advances only when every process is done with the period)");
  app.add_option("--drive", o.drive,
                 "the drives' protocol: native (our motor driver, the default) or vesc (two VESCs; "
                 "drive.vesc.* keys via --set); sets the scenario key drive.protocol")
      ->check(CLI::IsMember({"native", "vesc"}));
}

/// The scenario's task configuration at the period of --period-us, with the ids and watchdogs of the command
/// line. A bad scenario is reported (the key it names) and gives nothing.
std::optional<tools::FwConfigs> build_task_config(const Options& o) {
  tools::FwConfigs c;
  try {
    sim::Scenario s;
    if (!o.scenario_path.empty()) sim::load_scenario_file(s, o.scenario_path);
    if (!o.robot_path.empty()) {
      try {
        sim::apply_robot_profile(s, config::load_robot_profile(o.robot_path).profile);
      } catch (const config::YamlFileError& e) {
        throw sim::ScenarioError(e.what());
      }
    }
    for (const auto& override_text : o.overrides) sim::apply_override(s, override_text);
    if (!o.drive.empty()) sim::set_scenario_key(s, "drive.protocol", o.drive);
    s.T = static_cast<double>(o.common.period_us) * 1e-6;  // the task's period, for the odometry check
    sim::validate_scenario(s);
    if (o.lockstep && s.drive.protocol != app::DriveProtocol::kNative) {
      // The lock-step clock is the native emulator's SimTruthPose cycle (docs/bench.md).
      std::fprintf(stderr, "%s: --lockstep needs the native drives (drive.protocol = native)\n", kProgram);
      return std::nullopt;
    }
    c.task = sim::task_config<float>(s);  // inside the try: the odometry check throws ScenarioError
    // Lock-step runs take the driver emulator's feedback as their clock: free-running by construction.
    if (o.lockstep) c.task.sync = false;
    c.link = sim::drive_link_config(s, c.task);
  } catch (const sim::ScenarioError& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return std::nullopt;
  }
  tools::apply_fw_common_options(o.common, c);
  return c;
}

void log_start(const Options& o, const tools::FwConfigs& c, const tools::ScaledTime& time) {
  const tools::BusOptions& bus = o.common.bus;
  char drives[96];
  if (c.link.protocol == app::DriveProtocol::kVesc) {
    std::snprintf(drives, sizeof drives, "VESC %u (right) and %u (left), free-running", c.link.vesc.right_id,
                  c.link.vesc.left_id);
  } else {
    std::snprintf(drives, sizeof drives, "driver %u, %s", bus.ids.driver,
                  c.task.sync ? "SYNC" : "free-running");
  }
  char start[300];
  std::snprintf(
      start, sizeof start,
      "controller node %u on %s (%s, vision %u), period %u us, phase %u us, %s; waiting for an enable "
      "command",
      bus.ids.controller, bus.iface.c_str(), drives, bus.ids.vision, o.common.period_us, o.common.phase_us,
      o.lockstep ? "lock-step on SimTruthPose" : ("time scale " + std::to_string(time.scale())).c_str());
  tools::log_line(kProgram, start);
}

/// Lock-step: one tick per SimTruthPose of the driver emulator (lockstep.hpp), at its time plus the phase.
int run_lockstep(hal::SocketCanBus& socket, const tools::FwConfigs& c, const Options& o) {
  using Runner = tools::FwTaskRunner<tools::LockstepFollowerBus>;
  tools::LockstepFollowerBus bus(socket, c.task.ids, c.task.period_us);
  static Runner::Task task;  // large (the identifier's covariances): not on the stack
  Runner runner(kProgram, task, bus, o.common.overrun_limit);
  if (!runner.configure(c)) return tools::kExitUsage;
  tools::ReleaseStats stats;
  const auto end_us = static_cast<std::uint64_t>(o.common.bus.duration_s * 1e6);
  while (bus.wait_step(hal::stop_requested())) {
    const std::uint64_t start = hal::LinuxMonotonicClock{}.now_us();
    const std::uint64_t now = bus.now_us() + o.common.phase_us;
    runner.tick(bus, now, 0);
    stats.record(0, hal::LinuxMonotonicClock{}.now_us() - start, 0);
    if (end_us != 0 && now >= end_us) break;
  }
  runner.stop(bus);
  tools::log_line(kProgram, "timing (lock-step, wall clock): " + stats.summary());
  return tools::kExitOk;
}

int run(int argc, char** argv) {
  Options o;
  CLI::App app{
      "diffbot-fw-sim: the firmware control task on a SocketCAN interface, configured from a "
      "simulation scenario; real time, slow motion or lock-step"};
  define_options(app, o);
  if (const std::optional<int> done = tools::parse_or_exit(app, argc, argv)) return *done;
  if (!tools::fw_options_valid(kProgram, o.common)) return tools::kExitUsage;
  const std::optional<tools::FwConfigs> configs = build_task_config(o);
  if (!configs) return tools::kExitUsage;
  std::optional<hal::SocketCanBus> socket = tools::open_bus_or_report(kProgram, o.common.bus.iface);
  if (!socket) return tools::kExitUsage;
  if (!tools::set_up_fw_process(kProgram, o.common.bus.rt_priority)) return tools::kExitFailure;
  const tools::ScaledTime time(o.time_scale);
  log_start(o, *configs, time);
  return o.lockstep ? run_lockstep(*socket, *configs, o)
                    : tools::run_fw_timer_released(kProgram, *socket, *configs, time, o.common);
}

}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
