// diffbot-fw: the firmware's control task (app::ControlTask, exactly as on the board) on a SocketCAN
// interface, released by a timerfd every 10 ms.
//
//   diffbot-fw --can vcan0 [--node-id 1] [--scenario sim/scenarios/paper.yaml] [--duration 30]
//   diffbot-fw --can vcan0 --drive vesc [--set drive.vesc.right_id=10 ...]   two VESCs as the drives
//
// The drives are reached through the firmware's drive link (app::DriveLink): our motor driver (native, the
// default) or two VESCs (--drive vesc, or the scenario's drive.protocol; the drive.vesc.* keys configure
// them). With VESCs the task runs free: they send their status on their own timers.
//
// It waits for an enable command on the bus (docs/bench.md has the cansend frames), logs every state change
// and every newly raised fault bit to stderr, and on SIGINT/SIGTERM (or after --duration) commands 0 V with
// the power stage disabled, prints its counters and exits 0. Exit status 2: bad usage, or the interface
// cannot be opened (missing, down, permission denied: one line says which); 1: the timer failed.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "diffbot/app/control_task.hpp"
#include "diffbot/app/drive_link.hpp"
#include "diffbot/bench/lockstep.hpp"
#include "diffbot/bench/node_cli.hpp"
#include "diffbot/bench/sim_time.hpp"
#include "diffbot/board/control_loop.hpp"
#include "diffbot/config/robot_profile_file.hpp"
#include "diffbot/hal/stop_signal.hpp"
#include "runner/node_configs.hpp"
#include "scenario/robot_profiles.hpp"
#include "scenario/scenario_keys.hpp"

namespace {

using namespace diffbot;
constexpr const char* kProgram = "diffbot-fw";
using Bus = tools::ScaledTimeBus<hal::SocketCanBus>;

std::string ms(std::uint64_t us) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f ms", static_cast<double>(us) * 1e-3);
  return b;
}

std::string hex_faults(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%04X", static_cast<unsigned>(v));
  return b;
}

/// The task and the motor driver it reaches on the same bus, ticked with the logging around it: overruns,
/// state changes, newly raised fault bits.
template <class TaskBus>
class TaskRunner {
 public:
  using Drives = app::DriveLink<TaskBus>;
  using Task = app::ControlTask<TaskBus, Drives>;

  TaskRunner(Task& task, TaskBus& bus, unsigned overrun_limit)
      : task_(task), drives_(bus), overrun_limit_(overrun_limit) {}

  [[nodiscard]] bool configure(const app::TaskConfig<>& config, const app::DriveLinkConfig& link) {
    return drives_.configure(link) && task_.configure(config);
  }

  /// Synchronous cycle: the period's start (the Sync goes out), then poll() until the computation is due.
  void begin_period(std::uint64_t now) { task_.begin_period(drives_, now); }
  bool poll(TaskBus& bus, std::uint64_t now) { return task_.poll(bus, drives_, now); }

  void tick(TaskBus& bus, std::uint64_t now, std::uint64_t missed) {
    if (missed > overrun_limit_) {
      task_.report_overrun();
      ++overruns_reported_;
      tools::log_line(kProgram, "tick overrun: " + std::to_string(missed) + " release(s) missed");
    }  // fewer missed releases are only counted (the timing line at exit)
    task_.tick(bus, drives_, now);
    const auto& st = task_.status();
    // Saturation is a per-tick fact, not a latched fault: counted, not logged.
    const std::uint32_t info = st.faults & ~protocol::kFaultSaturation;
    if (st.supervisor.state != last_state_ || st.supervisor.faults != last_latched_) {
      char line[320];
      std::snprintf(
          line, sizeof line,
          "t=%.3f state %s -> %s, latched %s (%s), reference age %s, feedback age %s, command u1 %.3f V "
          "u2 %.3f V %s",
          static_cast<double>(now) * 1e-6, tools::state_name(last_state_),
          tools::state_name(st.supervisor.state), tools::fault_names(st.supervisor.faults).c_str(),
          hex_faults(st.supervisor.faults).c_str(), ms(st.reference_age_us).c_str(),
          ms(st.feedback_age_us).c_str(), static_cast<double>(st.command.u1),
          static_cast<double>(st.command.u2), st.command.enable ? "enabled" : "disabled");
      tools::log_line(kProgram, line);
    }
    if ((info & ~last_info_) != 0) {
      tools::log_line(kProgram, "t=" + std::to_string(static_cast<double>(now) * 1e-6) +
                                    " fault bits raised: " + tools::fault_names(info & ~last_info_) +
                                    " (heartbeat faults " + hex_faults(info) + ")");
    }
    last_state_ = st.supervisor.state;
    last_latched_ = st.supervisor.faults;
    last_info_ = info;
  }

  /// 0 V with the power stage disabled, then the counters.
  void stop(TaskBus& bus) {
    task_.enter_safe_state(drives_);
    tools::log_line(kProgram, "stopping: motor command 0 V, power stage disabled");
    const app::TaskCounters& c = task_.counters();
    const hal::CanCounters bc = bus.counters();
    char summary[400];
    std::snprintf(
        summary, sizeof summary,
        "ticks %u, overruns reported %llu, saturated ticks %u, rejected frames %u, stale %u, unknown "
        "%u, commands refused %u, tx dropped %u, bus-off %u; bus tx %u rx %u rx_overruns %u",
        c.ticks, static_cast<unsigned long long>(overruns_reported_), c.saturated_ticks,
        c.decode.not_ok() + c.drives.rejected, c.stale_frames + c.drives.stale, c.unknown_frames,
        c.commands_refused, c.tx_dropped, c.bus_off, bc.tx_frames, bc.rx_frames, bc.rx_overruns);
    tools::log_line(kProgram, summary);
  }

 private:
  Task& task_;
  Drives drives_;
  unsigned overrun_limit_;
  std::uint64_t overruns_reported_ = 0;
  protocol::NodeState last_state_ = protocol::NodeState::kBoot;
  std::uint16_t last_latched_ = 0;
  std::uint32_t last_info_ = 0;
};

/// The command line.
struct Options {
  tools::BusOptions bus;
  std::string scenario_path;
  std::string robot_path;  ///< robot profile: what the firmware is told about the robot
  std::vector<std::string> overrides;
  std::uint32_t period_us = 10000;
  std::uint32_t phase_us = 2000;
  double reference_timeout_ms = 250.0;
  double feedback_timeout_ms = 100.0;
  double time_scale = 1.0;
  unsigned overrun_limit = 0;
  bool lockstep = false;
  std::string drive;  ///< native | vesc; empty: the scenario's drive.protocol
};

/// The task's configuration and its drive link's, from one scenario.
struct Configs {
  app::TaskConfig<> task;
  app::DriveLinkConfig link;
};

void define_options(CLI::App& app, Options& o) {
  tools::add_bus_options(app, o.bus, protocol::NodeRole::kController);
  app.add_option("--scenario", o.scenario_path,
                 "scenario YAML: controller.*, limits.*, bus.counts_per_rev keys");
  app.add_option(
      "--robot", o.robot_path,
      "robot profile YAML (docs/robot_profile.md): the controller's nominal model, supply, limits, "
      "encoder; applied after --scenario, before --set");
  app.add_option("--set", o.overrides, "override a scenario key: key=value (repeatable)");
  app.add_option("--period-us", o.period_us, "control period [us]")
      ->check(CLI::Range(1000u, 1000000u))
      ->capture_default_str();
  app.add_option("--phase-us", o.phase_us,
                 "release at this offset after each multiple of the period on CLOCK_MONOTONIC; the driver "
                 "emulator sends its feedback at offset 0")
      ->capture_default_str();
  app.add_option("--reference-timeout-ms", o.reference_timeout_ms,
                 "no usable reference this long: active brake")
      ->check(CLI::Range(1.0, 60000.0))
      ->capture_default_str();
  app.add_option("--feedback-timeout-ms", o.feedback_timeout_ms,
                 "no usable wheel feedback this long: motors off")
      ->check(CLI::Range(1.0, 60000.0))
      ->capture_default_str();
  app.add_option(
         "--overrun-limit", o.overrun_limit,
         "releases a tick may miss in a row before the task is told of an overrun (task-overrun fault, "
         "motors off); 0 = every missed release, as on the board")
      ->capture_default_str();
  app.add_option("--time-scale", o.time_scale,
                 "run in slow motion: simulated time = S x CLOCK_MONOTONIC (0 < S <= 1)")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  app.add_flag(
      "--lockstep", o.lockstep,
      "tick once per SimTruthPose of diffbot-drive-emu --lockstep instead of on the timer (simulated time "
      "advances only when every process is done with the period)");
  app.add_option("--drive", o.drive,
                 "the drives' protocol: native (our motor driver, the default) or vesc (two VESCs; "
                 "drive.vesc.* keys via --set); sets the scenario key drive.protocol")
      ->check(CLI::IsMember({"native", "vesc"}));
}

/// Fills `o` from the command line. Returns the exit status when there is nothing to run: --help (0) or a
/// parse error, which CLI11 has already reported (kExitUsage).
std::optional<int> parse_command_line(int argc, char** argv, Options& o) {
  CLI::App app{"diffbot-fw: the firmware control task on a SocketCAN interface, 100 Hz"};
  define_options(app, o);
  return tools::parse_or_exit(app, argc, argv);
}

/// What CLI11's checks cannot see: options that constrain each other. Reports the first bad one.
bool options_valid(const Options& o) {
  if (o.phase_us >= o.period_us) {
    std::fprintf(stderr, "%s: --phase-us %u must be below --period-us %u\n", kProgram, o.phase_us,
                 o.period_us);
    return false;
  }
  return true;
}

/// The scenario's task configuration at the period of --period-us, with the ids and watchdogs of the command
/// line. A bad scenario is reported (the key it names) and gives nothing.
std::optional<Configs> build_task_config(const Options& o) {
  Configs c;
  app::TaskConfig<>& config = c.task;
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
    s.T = static_cast<double>(o.period_us) * 1e-6;  // the task's period, for the odometry check
    sim::validate_scenario(s);
    if (o.lockstep && s.drive.protocol != app::DriveProtocol::kNative) {
      // The lock-step clock is the native emulator's SimTruthPose cycle (docs/bench.md).
      std::fprintf(stderr, "%s: --lockstep needs the native drives (drive.protocol = native)\n", kProgram);
      return std::nullopt;
    }
    config = sim::task_config<float>(s);  // inside the try: the odometry check throws ScenarioError
    // Lock-step runs take the driver emulator's feedback as their clock: free-running by construction.
    if (o.lockstep) config.sync = false;
    config.ids = o.bus.ids;
    c.link = sim::drive_link_config(s, config);
  } catch (const sim::ScenarioError& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return std::nullopt;
  }
  config.reference_timeout_us = static_cast<std::uint32_t>(o.reference_timeout_ms * 1000.0);
  config.feedback_timeout_us = static_cast<std::uint32_t>(o.feedback_timeout_ms * 1000.0);
  return c;
}

/// Stop signals and the optional real-time scheduling. False (reported) when the handlers cannot be
/// installed.
bool set_up_process(const tools::BusOptions& bus) {
  if (!hal::install_stop_signal_handlers()) {
    std::fprintf(stderr, "%s: cannot install the SIGINT/SIGTERM handlers\n", kProgram);
    return false;
  }
  if (const std::string err = tools::apply_realtime(bus.rt_priority); !err.empty())
    tools::log_line(kProgram, "warning: " + err + "; running with normal scheduling");
  return true;
}

void log_start(const Options& o, const Configs& c, const tools::ScaledTime& time) {
  char drives[96];
  if (c.link.protocol == app::DriveProtocol::kVesc) {
    std::snprintf(drives, sizeof drives, "VESC %u (right) and %u (left), free-running", c.link.vesc.right_id,
                  c.link.vesc.left_id);
  } else {
    std::snprintf(drives, sizeof drives, "driver %u, %s", o.bus.ids.driver,
                  c.task.sync ? "SYNC" : "free-running");
  }
  char start[300];
  std::snprintf(
      start, sizeof start,
      "controller node %u on %s (%s, vision %u), period %u us, phase %u us, %s; waiting for an enable "
      "command",
      o.bus.ids.controller, o.bus.iface.c_str(), drives, o.bus.ids.vision, o.period_us, o.phase_us,
      o.lockstep ? "lock-step on SimTruthPose" : ("time scale " + std::to_string(time.scale())).c_str());
  tools::log_line(kProgram, start);
}

/// The synchronous period of board/control_loop.hpp on SocketCAN: the runner and its bus as the loop's task,
/// the scaled monotonic time as its clock, and a wait on the socket (until a frame, or the deadline) as its
/// interrupt wait.
template <class Runner, class TaskBus>
struct SyncPeriod {
  Runner& runner;
  TaskBus& bus;
  const app::TaskConfig<>& config;
  const tools::ScaledTime& time;

  void begin_period(std::uint64_t now_us) { runner.begin_period(now_us); }
  bool poll(std::uint64_t now_us) { return runner.poll(bus, now_us); }
  [[nodiscard]] bool sync() const { return config.sync; }
  [[nodiscard]] std::uint32_t sync_deadline_us() const { return config.sync_deadline_us; }
  [[nodiscard]] std::uint64_t now_us() const { return time.now_us(); }
  void wait_until(std::uint64_t deadline_us) {
    const std::uint64_t now = time.now_us();
    const std::uint64_t left_us = deadline_us > now ? deadline_us - now : 0;
    (void)bus.inner().wait_readable(static_cast<int>(time.to_wall(left_us) / 1000 + 1));
  }
};

/// Lock-step: one tick per SimTruthPose of the driver emulator (lockstep.hpp), at its time plus the phase.
int run_lockstep(hal::SocketCanBus& socket, const Configs& c, const Options& o) {
  const app::TaskConfig<>& config = c.task;
  using Runner = TaskRunner<tools::LockstepFollowerBus>;
  tools::LockstepFollowerBus bus(socket, config.ids, config.period_us);
  static Runner::Task task;  // large (the identifier's covariances): not on the stack
  Runner runner(task, bus, o.overrun_limit);
  if (!runner.configure(config, c.link)) return tools::kExitUsage;
  tools::ReleaseStats stats;
  const auto end_us = static_cast<std::uint64_t>(o.bus.duration_s * 1e6);
  while (bus.wait_step(hal::stop_requested())) {
    const std::uint64_t start = hal::LinuxMonotonicClock{}.now_us();
    const std::uint64_t now = bus.now_us() + o.phase_us;
    runner.tick(bus, now, 0);
    stats.record(0, hal::LinuxMonotonicClock{}.now_us() - start, 0);
    if (end_us != 0 && now >= end_us) break;
  }
  runner.stop(bus);
  tools::log_line(kProgram, "timing (lock-step, wall clock): " + stats.summary());
  return tools::kExitOk;
}

/// Timer-released: one tick per period at the phase on CLOCK_MONOTONIC (scaled by --time-scale).
int run_timer_released(hal::SocketCanBus& socket, const Configs& c, const tools::ScaledTime& time,
                       const Options& o) {
  const app::TaskConfig<>& config = c.task;
  Bus bus(socket, time);
  static TaskRunner<Bus>::Task task;  // large (the identifier's covariances): not on the stack
  TaskRunner<Bus> runner(task, bus, o.overrun_limit);
  if (!runner.configure(config, c.link)) {
    std::fprintf(stderr,
                 "%s: invalid controller or drive configuration (scenario controller.*, drive.* keys)\n",
                 kProgram);
    return tools::kExitUsage;
  }
  std::string error;
  auto loop = tools::PeriodicLoop::create(o.period_us, o.phase_us, time, hal::stop_requested(), error);
  if (!loop) {
    std::fprintf(stderr, "%s: timer: %s\n", kProgram, error.c_str());
    return tools::kExitFailure;
  }
  const std::uint64_t end_us =
      o.bus.duration_s > 0.0 ? time.now_us() + static_cast<std::uint64_t>(o.bus.duration_s * 1e6) : 0;
  SyncPeriod<TaskRunner<Bus>, Bus> period{runner, bus, config, time};
  while (loop->wait()) {
    if (config.sync) {
      // The Sync goes out at the release; the computation follows both wheels' samples of this cycle, or
      // the deadline, waiting on the socket in between: the board's period (board/control_loop.hpp).
      runner.tick(bus, board::await_sync_due(period, period, period, loop->release_us()), loop->missed());
    } else {
      runner.tick(bus, loop->release_us(), loop->missed());
    }
    loop->body_done();
    if (end_us != 0 && loop->release_us() >= end_us) break;
  }
  // Whatever stopped the loop: 0 V and the power stage disabled before the process goes.
  runner.stop(bus);
  tools::log_line(kProgram, "timing: " + loop->stats().summary());
  if (loop->error_errno() != 0) {
    std::fprintf(stderr, "%s: timer failed (errno %d)\n", kProgram, loop->error_errno());
    return tools::kExitFailure;
  }
  return tools::kExitOk;
}

int run(int argc, char** argv) {
  Options o;
  if (const std::optional<int> done = parse_command_line(argc, argv, o)) return *done;
  if (!options_valid(o)) return tools::kExitUsage;
  const std::optional<Configs> config = build_task_config(o);
  if (!config) return tools::kExitUsage;
  std::optional<hal::SocketCanBus> socket = tools::open_bus_or_report(kProgram, o.bus.iface);
  if (!socket) return tools::kExitUsage;
  if (!set_up_process(o.bus)) return tools::kExitFailure;
  const tools::ScaledTime time(o.time_scale);
  log_start(o, *config, time);
  return o.lockstep ? run_lockstep(*socket, *config, o) : run_timer_released(*socket, *config, time, o);
}

}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
