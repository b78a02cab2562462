// diffbot-fw: the firmware's control task (app::ControlTask, exactly as on the board) on a SocketCAN
// interface, released by a timerfd every 10 ms.
//
//   diffbot-fw --can can0 [--robot robot.yaml] [--drive native|vesc] [--duration 30]
//
// It is configured as the board image is (app::board_config): the robot profile (--robot, or the profile the
// build's images are made for, DIFFBOT_ROBOT) gives the controller's model, the limits and the encoder; the
// drives are our motor driver (native, the synchronous cycle) or two VESCs (--drive vesc, free-running).
// The command line adds what the board leaves at run time: node ids, period and phase, watchdogs, the
// VESCs' ids and the Sync deadline.
//
// It waits for an enable command on the bus (docs/bench.md has the cansend frames), logs every state change
// and every newly raised fault bit to stderr, and on SIGINT/SIGTERM (or after --duration) commands 0 V with
// the power stage disabled, prints its counters and exits 0. Exit status 2: bad usage, a bad profile, or
// the interface cannot be opened (missing, down, permission denied: one line says which); 1: the timer
// failed. Simulated time and lock-step runs are the simulation's diffbot-fw-sim.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <string>

#include "diffbot/app/task_profile.hpp"
#include "diffbot/bench/fw_node.hpp"
#include "diffbot/config/robot_profile_file.hpp"
#include "diffbot/robot/build_profile.hpp"

namespace {

using namespace diffbot;
constexpr const char* kProgram = "diffbot-fw";

struct Options {
  tools::FwCommonOptions common;
  std::string robot_path;  ///< robot profile: what the firmware is told about the robot
  std::string drive = "native";
  unsigned vesc_right_id = app::VescConfig{}.right_id;
  unsigned vesc_left_id = app::VescConfig{}.left_id;
  std::optional<std::uint32_t> sync_deadline_us;
};

std::optional<int> parse_command_line(int argc, char** argv, Options& o) {
  CLI::App app{"diffbot-fw: the firmware control task on a SocketCAN interface, 100 Hz"};
  tools::add_fw_common_options(app, o.common);
  app.add_option(
      "--robot", o.robot_path,
      "robot profile YAML (docs/robot_profile.md): the controller's nominal model, supply, limits, "
      "encoder; default: the profile the firmware images are built for");
  app.add_option("--drive", o.drive, "the drives' protocol: native (our motor driver) or vesc (two VESCs)")
      ->check(CLI::IsMember({"native", "vesc"}))
      ->capture_default_str();
  // 255 addresses every VESC: it cannot be one wheel's.
  app.add_option("--vesc-right-id", o.vesc_right_id, "CAN id of the right wheel's VESC (--drive vesc)")
      ->check(CLI::Range(0u, 254u))
      ->capture_default_str();
  app.add_option("--vesc-left-id", o.vesc_left_id, "CAN id of the left wheel's VESC (--drive vesc)")
      ->check(CLI::Range(0u, 254u))
      ->capture_default_str();
  app.add_option("--sync-deadline-us", o.sync_deadline_us,
                 "synchronous cycle: compute this long after the Sync at the latest (default: the board's)")
      ->check(CLI::Range(1u, 1000000u));
  return tools::parse_or_exit(app, argc, argv);
}

/// The board's configuration for the profile and the drives, with the command line's settings. A bad profile
/// or settings that do not fit together are reported and give nothing.
std::optional<tools::FwConfigs> build_configs(const Options& o) {
  core::RobotProfile<float> profile = robot::kRobot<float>;  // the board's, evaluated the same way
  if (!o.robot_path.empty()) {
    try {
      profile = core::cast_profile<float>(config::load_robot_profile(o.robot_path).profile);
    } catch (const config::YamlFileError& e) {
      std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
      return std::nullopt;
    }
  }
  const app::DriveProtocol protocol =
      o.drive == "vesc" ? app::DriveProtocol::kVesc : app::DriveProtocol::kNative;
  const app::BoardConfig<float> board = app::board_config(profile, protocol);
  tools::FwConfigs c{board.task, board.link};
  c.link.vesc.right_id = static_cast<std::uint8_t>(o.vesc_right_id);
  c.link.vesc.left_id = static_cast<std::uint8_t>(o.vesc_left_id);
  if (o.sync_deadline_us) c.task.sync_deadline_us = *o.sync_deadline_us;
  tools::apply_fw_common_options(o.common, c);
  if (c.task.sync && c.task.sync_deadline_us >= c.task.period_us) {
    std::fprintf(stderr, "%s: --sync-deadline-us %u must be below --period-us %u\n", kProgram,
                 c.task.sync_deadline_us, c.task.period_us);
    return std::nullopt;
  }
  if (c.link.vesc.right_id == c.link.vesc.left_id) {
    std::fprintf(stderr,
                 "%s: --vesc-right-id and --vesc-left-id are both %u: each wheel needs its own VESC\n",
                 kProgram, o.vesc_right_id);
    return std::nullopt;
  }
  return c;
}

void log_start(const Options& o, const tools::FwConfigs& c) {
  char drives[96];
  if (c.link.protocol == app::DriveProtocol::kVesc) {
    std::snprintf(drives, sizeof drives, "VESC %u (right) and %u (left), free-running", c.link.vesc.right_id,
                  c.link.vesc.left_id);
  } else {
    std::snprintf(drives, sizeof drives, "driver %u, SYNC", o.common.bus.ids.driver);
  }
  char start[300];
  std::snprintf(start, sizeof start,
                "controller node %u on %s (%s, vision %u), period %u us, phase %u us; waiting for an enable "
                "command",
                o.common.bus.ids.controller, o.common.bus.iface.c_str(), drives, o.common.bus.ids.vision,
                o.common.period_us, o.common.phase_us);
  tools::log_line(kProgram, start);
}

int run(int argc, char** argv) {
  Options o;
  if (const std::optional<int> done = parse_command_line(argc, argv, o)) return *done;
  if (!tools::fw_options_valid(kProgram, o.common)) return tools::kExitUsage;
  const std::optional<tools::FwConfigs> configs = build_configs(o);
  if (!configs) return tools::kExitUsage;
  std::optional<hal::SocketCanBus> socket = tools::open_bus_or_report(kProgram, o.common.bus.iface);
  if (!socket) return tools::kExitUsage;
  if (!tools::set_up_fw_process(kProgram, o.common.bus.rt_priority)) return tools::kExitFailure;
  log_start(o, *configs);
  return tools::run_fw_timer_released(kProgram, *socket, *configs, tools::ScaledTime(1.0), o.common);
}

}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
