// diffbot-drive-emu: the motor driver emulator on a SocketCAN interface, so that a bench without motors (or
// a virtual bus) has a robot: it applies the latest usable motor command to the plant of model (1)
// (sim::DriveEmulator, the simulator's own node), sends the wheel feedback every 10 ms and the
// simulation-only SimTruthPose (the plant's true pose, docs/protocol.md) at --truth-rate.
//
//   diffbot-drive-emu --can vcan0 [--node-id 2] [--scenario sim/scenarios/paper.yaml] [--set
//   plant.payload=30]
//   diffbot-drive-emu --can vcan0 --protocol vesc [--set drive.vesc.status_rate_hz=500 ...]
//
// --protocol vesc (or the scenario's drive.protocol = vesc) emulates two VESCs instead (sim::VescEmulator,
// the simulator's node, configured by the drive.vesc.* keys): SET_DUTY/SET_CURRENT in, STATUS and STATUS_5
// out at drive.vesc.status_rate_hz on the emulator's own timer; the plant and the SimTruthPose as above.
//
// The plant is integrated every --step-us (1 ms) on a grid aligned to multiples of the feedback period on
// CLOCK_MONOTONIC, so the feedback leaves at offset 0 of every 10 ms and diffbot-fw (offset 2 ms by default)
// reads it fresh. Logs to stderr; SIGINT/SIGTERM or --duration stop it (0 V on the emulated motors) with its
// counters. Exit status 2: bad usage or the interface cannot be opened; 1: the timer failed.

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "diffbot/bench/node_cli.hpp"
#include "diffbot/bench/sim_time.hpp"
#include "diffbot/hal/stop_signal.hpp"
#include "lockstep/lockstep.hpp"
#include "lockstep/time_scale_option.hpp"
#include "lockstep/truth_pose.hpp"
#include "nodes/drive_emulator.hpp"
#include "nodes/vesc_emulator.hpp"
#include "runner/node_configs.hpp"
#include "scenario/scenario_keys.hpp"

namespace {

using namespace diffbot;
constexpr const char* kProgram = "diffbot-drive-emu";
using Bus = tools::ScaledTimeBus<hal::SocketCanBus>;

std::string pose_text(const Eigen::Vector3d& p) {
  char b[96];
  std::snprintf(b, sizeof b, "x %.4f m, y %.4f m, theta %.4f rad", p(0), p(1), p(2));
  return b;
}

/// Follower bookkeeping of the lock-step clock: waited for while present, skipped while absent.
class Follower {
 public:
  explicit Follower(const char* name) : name_(name) {}
  [[nodiscard]] bool present() const { return present_; }
  /// The outcome of this step's wait; logs arrivals and departures.
  void heard(bool yes, std::uint64_t now) {
    if (yes && !present_) log("in lock-step", now);
    if (!yes && present_) log("silent: running on without it", now);
    present_ = yes;
  }

 private:
  void log(const char* what, std::uint64_t now) const {
    tools::log_line(kProgram,
                    "t=" + std::to_string(static_cast<double>(now) * 1e-6) + " " + name_ + " " + what);
  }
  const char* name_;
  bool present_ = false;
};

/// The command line.
struct Options {
  tools::BusOptions bus;
  std::string scenario_path;
  std::vector<std::string> overrides;
  std::uint32_t step_us = 1000;
  std::uint32_t feedback_period_us = 10000;
  double truth_rate = 100.0;
  double time_scale = 1.0;
  double lockstep_timeout_s = 5.0;
  bool lockstep = false;
  std::string lockstep_fifo;
  std::uint32_t controller_phase_us = 2000;
  std::string protocol;  ///< native | vesc; empty: the scenario's drive.protocol
};

void define_options(CLI::App& app, Options& o) {
  tools::add_bus_options(app, o.bus, protocol::NodeRole::kDriver);
  app.add_option("--scenario", o.scenario_path,
                 "scenario YAML: plant.*, start, seed, noise.*, bus.counts_per_rev");
  app.add_option("--set", o.overrides, "override a scenario key: key=value (repeatable)");
  app.add_option("--step-us", o.step_us, "plant integration step and command polling period [us]")
      ->check(CLI::Range(100u, 10000u))
      ->capture_default_str();
  app.add_option("--feedback-period-us", o.feedback_period_us, "wheel feedback period [us]")
      ->check(CLI::Range(1000u, 1000000u))
      ->capture_default_str();
  app.add_option("--truth-rate", o.truth_rate, "SimTruthPose frames per second (0: none)")
      ->check(CLI::Range(0.0, 1000.0))
      ->capture_default_str();
  tools::add_time_scale_option(app, o.time_scale);
  app.add_flag(
      "--lockstep", o.lockstep,
      "be the clock of a lock-step run (docs/bench.md): one feedback period per step, each step waits for "
      "the controller's motor command (diffbot-fw --lockstep) and the vision node's acknowledgement");
  app.add_option(
      "--lockstep-fifo", o.lockstep_fifo,
      "with --lockstep: FIFO on which diffbot-vision --lockstep-fifo acknowledges each step (created if "
      "missing)");
  app.add_option("--lockstep-timeout", o.lockstep_timeout_s,
                 "with --lockstep: wall-clock seconds to wait for a process before counting it absent")
      ->check(CLI::Range(0.01, 600.0))
      ->capture_default_str();
  app.add_option("--protocol", o.protocol,
                 "the drives to emulate: native (our motor driver, the default) or vesc (two VESCs, the "
                 "drive.vesc.* keys); sets the scenario key drive.protocol")
      ->check(CLI::IsMember({"native", "vesc"}));
  app.add_option("--controller-phase-us", o.controller_phase_us,
                 "with --lockstep: the controller's tick offset after the feedback (its --phase-us)")
      ->capture_default_str();
}

/// Fills `o` from the command line. Returns the exit status when there is nothing to run: --help (0) or a
/// parse error, which CLI11 has already reported (kExitUsage).
std::optional<int> parse_command_line(int argc, char** argv, Options& o) {
  CLI::App app{
      "diffbot-drive-emu: motor driver emulator with the plant of model (1) on a SocketCAN interface"};
  define_options(app, o);
  return tools::parse_or_exit(app, argc, argv);
}

/// What CLI11's checks cannot see: options that constrain each other. Reports the first bad one.
bool options_valid(const Options& o) {
  if (o.feedback_period_us % o.step_us != 0) {
    std::fprintf(stderr, "%s: --feedback-period-us %u must be a multiple of --step-us %u\n", kProgram,
                 o.feedback_period_us, o.step_us);
    return false;
  }
  return true;
}

/// The lock-step constraint on --controller-phase-us. Checked after the bus and the FIFO are opened: their
/// errors are reported first.
bool lockstep_options_valid(const Options& o) {
  if (o.lockstep && o.controller_phase_us >= o.feedback_period_us) {
    std::fprintf(stderr, "%s: --controller-phase-us must be below --feedback-period-us\n", kProgram);
    return false;
  }
  return true;
}

/// The SimTruthPose period: --truth-rate rounded to whole steps, at least one step; 0 for none.
std::uint64_t truth_period_us(const Options& o) {
  std::uint64_t period = 0;
  if (o.truth_rate > 0.0) {  // false for NaN too, which the range check lets through
    period = static_cast<std::uint64_t>(std::llround(1e6 / o.truth_rate / o.step_us)) * o.step_us;
    if (period == 0) period = o.step_us;
  }
  return period;
}

/// The scenario of --scenario and --set, validated. A bad one is reported (the key it names) and gives
/// nothing.
std::optional<sim::Scenario> load_scenario(const Options& o) {
  sim::Scenario s;
  try {
    if (!o.scenario_path.empty()) sim::load_scenario_file(s, o.scenario_path);
    for (const auto& override_text : o.overrides) sim::apply_override(s, override_text);
    if (!o.protocol.empty()) sim::set_scenario_key(s, "drive.protocol", o.protocol);
    sim::validate_scenario(s);
  } catch (const sim::ScenarioError& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return std::nullopt;
  }
  return s;
}

/// The scenario's emulator stepped at --step-us, with the ids and the feedback period of the command line.
sim::DriveEmulatorConfig build_emulator_config(const Options& o, const sim::Scenario& s) {
  sim::DriveEmulatorConfig config = sim::drive_emulator_config(s, static_cast<double>(o.step_us));
  config.ids = o.bus.ids;
  config.feedback_period_us = o.feedback_period_us;
  // Lock-step: this process is the clock and sends the feedback of every step itself.
  if (o.lockstep) config.sync = false;
  // On an operating system a Sync can be a few steps late: the flywheel waits a fifth of the period first.
  config.sync_flywheel_margin_us = std::max<std::uint32_t>(o.feedback_period_us / 5, 2 * o.step_us);
  return config;
}

/// An emulator (native or VESC) at the scenario's start pose, at rest. Settings it refuses are reported and
/// give nothing.
template <class Emulator, class Config>
std::optional<Emulator> emulator_at_start(const Config& config, const sim::Scenario& s) {
  std::optional<Emulator> emulator;
  try {
    emulator.emplace(config);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
    return std::nullopt;
  }
  sim::State7 x0 = sim::State7::Zero();
  x0.segment<3>(0) = s.start;
  emulator->set_state(x0);
  return emulator;
}

std::optional<sim::DriveEmulator<Bus>> make_drive(const sim::DriveEmulatorConfig& config,
                                                  const sim::Scenario& s) {
  return emulator_at_start<sim::DriveEmulator<Bus>>(config, s);
}

/// Only the motor commands and the Sync of this driver's controller reach the process.
void receive_own_commands_only(Bus& bus, const protocol::NodeIds& ids) {
  const hal::CanFilter filters[2] = {
      {protocol::frame_id(protocol::MessageKind::kMotorCommand, ids), hal::kCanStandardIdMask},
      {protocol::frame_id(protocol::MessageKind::kSync, ids), hal::kCanStandardIdMask}};
  (void)bus.set_filters(filters, 2);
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

/// With --lockstep and --lockstep-fifo: the vision node's acknowledgements. False (reported) when the FIFO
/// cannot be made or opened. (The reader can be neither copied nor moved, hence the out-parameter.)
bool open_acks(const Options& o, std::optional<tools::LockstepAckReader>& acks) {
  if (!o.lockstep || o.lockstep_fifo.empty()) return true;
  acks.emplace(o.lockstep_fifo);
  if (!acks->error().empty()) {
    std::fprintf(stderr, "%s: %s\n", kProgram, acks->error().c_str());
    return false;
  }
  return true;
}

/// Releases on multiples of the step; the feedback starts on the first multiple of its period. In lock-step
/// one release is one whole feedback period (and only paces a run without followers). Reports a timer
/// failure.
std::optional<tools::PeriodicLoop> make_loop(const Options& o, const tools::ScaledTime& time) {
  std::string error;
  auto loop = tools::PeriodicLoop::create(o.lockstep ? o.feedback_period_us : o.step_us, 0, time,
                                          hal::stop_requested(), error);
  if (!loop) std::fprintf(stderr, "%s: timer: %s\n", kProgram, error.c_str());
  return loop;
}

void log_start(const Options& o, std::uint64_t truth_period, const tools::ScaledTime& time,
               const sim::Scenario& s) {
  char start[240];
  std::snprintf(start, sizeof start,
                "driver node %u on %s (controller %u), step %u us, feedback every %u us, SimTruthPose every "
                "%llu us, time scale %g; start pose %s",
                o.bus.ids.driver, o.bus.iface.c_str(), o.bus.ids.controller, o.step_us, o.feedback_period_us,
                static_cast<unsigned long long>(truth_period), time.scale(), pose_text(s.start).c_str());
  tools::log_line(kProgram, start);
}

/// Lock-step: this process is the clock. Each step samples the feedback, sends the SimTruthPose, waits for
/// the controller's command and the vision node's acknowledgement, and advances the plant by one period.
int run_lockstep(tools::PeriodicLoop& loop, Bus& bus, sim::DriveEmulator<Bus>& drive,
                 tools::TruthPoseSender& truth, tools::LockstepAckReader* acks, const Options& o) {
  const std::uint64_t period_us = o.feedback_period_us;
  const std::uint64_t phase_us = o.controller_phase_us;
  const int timeout_ms = static_cast<int>(o.lockstep_timeout_s * 1000.0);
  Follower controller("controller"), vision("vision");
  tools::ReleaseStats stats;
  const auto end_us = static_cast<std::uint64_t>(o.bus.duration_s * 1e6);
  const double phase_s = static_cast<double>(phase_us) * 1e-6;
  const double rest_s = static_cast<double>(period_us - phase_us) * 1e-6;
  std::uint64_t truth_failed = 0;
  std::uint64_t now = 0;
  for (;;) {
    // With every follower present the run goes as fast as they allow; the timer only paces a run that is
    // waiting for one to appear (at --time-scale of real time).
    const bool all_present = controller.present() && (acks == nullptr || vision.present());
    if (hal::stop_requested().load() || (!all_present && !loop.wait())) break;
    const std::uint64_t start = hal::LinuxMonotonicClock{}.now_us();
    drive.poll(bus, now);  // feedback of this period, sampled at t = now
    const std::uint8_t counter = truth.next_counter();
    if (!truth.send(bus, drive.state().segment<3>(0))) ++truth_failed;
    drive.advance(phase_s);
    controller.heard(bus.inner().wait_readable(controller.present() ? timeout_ms : 0), now);
    drive.poll(bus, now + phase_us);  // the command of this tick acts from the controller's phase on
    if (acks != nullptr) vision.heard(acks->wait(counter, timeout_ms, vision.present()), now);
    drive.advance(rest_s);
    stats.record(0, hal::LinuxMonotonicClock{}.now_us() - start, 0);
    now += period_us;
    if (end_us != 0 && now >= end_us) break;
  }
  const sim::DriveEmulatorCounters& c = drive.counters();
  char summary[400];
  std::snprintf(
      summary, sizeof summary,
      "stopping at t=%.2f: 0 V on both motors; commands applied %u, corrupt %u, stale %u, timeouts %u, "
      "feedback sent %u, tx dropped %u, truth frames failed %llu; final pose %s",
      static_cast<double>(now) * 1e-6, c.commands_applied, c.commands_corrupt, c.commands_stale, c.timeouts,
      c.feedback_sent, c.tx_dropped, static_cast<unsigned long long>(truth_failed),
      pose_text(drive.state().segment<3>(0)).c_str());
  tools::log_line(kProgram, summary);
  tools::log_line(kProgram, "timing (lock-step steps, wall clock): " + stats.summary());
  return loop.error_errno() != 0 ? tools::kExitFailure : tools::kExitOk;
}

/// Timer-released: the plant is integrated every --step-us on CLOCK_MONOTONIC (scaled by --time-scale), the
/// feedback and the SimTruthPose go out on multiples of their periods.
int run_timer_released(tools::PeriodicLoop& loop, Bus& bus, sim::DriveEmulator<Bus>& drive,
                       tools::TruthPoseSender& truth, std::uint32_t command_timeout_us,
                       std::uint64_t truth_period, const tools::ScaledTime& time, const Options& o) {
  const std::uint64_t end_us =
      o.bus.duration_s > 0.0 ? time.now_us() + static_cast<std::uint64_t>(o.bus.duration_s * 1e6) : 0;
  std::uint64_t next_truth_us = 0, truth_failed = 0;
  std::uint32_t last_applied = 0, last_timeouts = 0;
  bool started = false;
  while (loop.wait()) {
    const std::uint64_t now = loop.release_us();
    // Feedback and truth go out on multiples of their periods: wait for the first such instant.
    if (!started) {
      if (now % o.feedback_period_us != 0) {
        loop.body_done();
        continue;
      }
      started = true;
      next_truth_us = now;
    }
    drive.poll(bus, now);
    if (truth_period != 0 && now >= next_truth_us) {
      if (!truth.send(bus, drive.state().segment<3>(0))) ++truth_failed;
      next_truth_us += truth_period;
    }
    const sim::DriveEmulatorCounters& c = drive.counters();
    if (c.commands_applied > 0 && last_applied == 0) tools::log_line(kProgram, "first motor command applied");
    if (c.timeouts != last_timeouts)
      tools::log_line(kProgram, "no usable motor command for " + std::to_string(command_timeout_us / 1000) +
                                    " ms: 0 V on both motors");
    last_applied = c.commands_applied;
    last_timeouts = c.timeouts;
    // Missed releases still pass in the plant: it integrates the whole time since the last release.
    drive.advance(static_cast<double>(o.step_us * (1 + loop.missed())) * 1e-6);
    loop.body_done();
    if (end_us != 0 && now >= end_us) break;
  }
  const sim::DriveEmulatorCounters& c = drive.counters();
  char summary[400];
  std::snprintf(
      summary, sizeof summary,
      "stopping: 0 V on both motors; commands applied %u, corrupt %u, stale %u, timeouts %u, feedback "
      "sent %u, tx dropped %u, truth frames failed %llu; final pose %s",
      c.commands_applied, c.commands_corrupt, c.commands_stale, c.timeouts, c.feedback_sent, c.tx_dropped,
      static_cast<unsigned long long>(truth_failed), pose_text(drive.state().segment<3>(0)).c_str());
  tools::log_line(kProgram, summary);
  tools::log_line(kProgram, "timing: " + loop.stats().summary());
  if (loop.error_errno() != 0) {
    std::fprintf(stderr, "%s: timer failed (errno %d)\n", kProgram, loop.error_errno());
    return tools::kExitFailure;
  }
  return tools::kExitOk;
}

/// Only the commands for the two VESCs (and the broadcast id) reach the process: every packet of the id.
void receive_vesc_commands_only(Bus& bus, const sim::VescEmulatorConfig& c) {
  constexpr std::uint32_t kAnyPacket = 0x1FFF00FFu;  // bits 15..8 free: the packet id
  const hal::CanFilter filters[3] = {
      {c.right_id, kAnyPacket}, {c.left_id, kAnyPacket}, {protocol::vesc::kBroadcastId, kAnyPacket}};
  (void)bus.set_filters(filters, 3);
}

/// Two VESCs, timer-released: the plant integrated every --step-us, the VESCs' statuses on their own timer,
/// the SimTruthPose on multiples of its period.
int run_vesc(tools::PeriodicLoop& loop, Bus& bus, sim::VescEmulator<Bus>& vesc, tools::TruthPoseSender& truth,
             std::uint64_t truth_period, const tools::ScaledTime& time, const Options& o) {
  const std::uint64_t end_us =
      o.bus.duration_s > 0.0 ? time.now_us() + static_cast<std::uint64_t>(o.bus.duration_s * 1e6) : 0;
  std::uint64_t next_truth_us = 0, truth_failed = 0;
  std::uint32_t last_commands = 0, last_timeouts = 0;
  while (loop.wait()) {
    const std::uint64_t now = loop.release_us();
    vesc.poll(bus, now);
    if (truth_period != 0 && now >= next_truth_us) {
      if (!truth.send(bus, vesc.state().segment<3>(0))) ++truth_failed;
      next_truth_us = (next_truth_us == 0 ? now : next_truth_us) + truth_period;
    }
    const sim::VescEmulatorCounters& c = vesc.counters();
    if (c.duty_commands > 0 && last_commands == 0) tools::log_line(kProgram, "first SET_DUTY applied");
    if (c.timeouts != last_timeouts)
      tools::log_line(kProgram, "a VESC's command timeout (" +
                                    std::to_string(vesc.config().command_timeout_us / 1000) +
                                    " ms) passed: motor released");
    last_commands = c.duty_commands;
    last_timeouts = c.timeouts;
    vesc.advance(static_cast<double>(o.step_us * (1 + loop.missed())) * 1e-6);
    loop.body_done();
    if (end_us != 0 && now >= end_us) break;
  }
  const sim::VescEmulatorCounters& c = vesc.counters();
  char summary[400];
  std::snprintf(summary, sizeof summary,
                "stopping: both motors released; SET_DUTY %u, releases %u, SET_CURRENT other than 0 %u, "
                "rejected %u, duty clamped %u, timeouts %u, status frames %u, tx dropped %u, truth frames "
                "failed %llu; final pose %s",
                c.duty_commands, c.releases, c.current_commands, c.commands_rejected, c.duty_clamped,
                c.timeouts, c.status_sent, c.tx_dropped, static_cast<unsigned long long>(truth_failed),
                pose_text(vesc.state().segment<3>(0)).c_str());
  tools::log_line(kProgram, summary);
  tools::log_line(kProgram, "timing: " + loop.stats().summary());
  if (loop.error_errno() != 0) {
    std::fprintf(stderr, "%s: timer failed (errno %d)\n", kProgram, loop.error_errno());
    return tools::kExitFailure;
  }
  return tools::kExitOk;
}

/// The VESC emulator at the scenario's start pose. Settings it refuses, and options that do not fit, are
/// reported and give nothing.
std::optional<sim::VescEmulator<Bus>> make_vesc(const Options& o, const sim::Scenario& s) {
  if (o.lockstep) {
    std::fprintf(stderr, "%s: --lockstep needs the native drives (--protocol native)\n", kProgram);
    return std::nullopt;
  }
  const sim::VescEmulatorConfig config = sim::vesc_emulator_config(s, static_cast<double>(o.step_us));
  if (config.status_period_us % o.step_us != 0) {
    std::fprintf(stderr,
                 "%s: drive.vesc.status_rate_hz: the status period %u us is not a multiple of --step-us %u\n",
                 kProgram, config.status_period_us, o.step_us);
    return std::nullopt;
  }
  return emulator_at_start<sim::VescEmulator<Bus>>(config, s);
}

int run_vesc_node(const Options& o, const sim::Scenario& s, std::uint64_t truth_period) {
  std::optional<sim::VescEmulator<Bus>> vesc = make_vesc(o, s);
  if (!vesc) return tools::kExitUsage;
  std::optional<hal::SocketCanBus> socket = tools::open_bus_or_report(kProgram, o.bus.iface);
  if (!socket) return tools::kExitUsage;
  const tools::ScaledTime time(o.time_scale);
  Bus bus(*socket, time);
  receive_vesc_commands_only(bus, vesc->config());
  tools::TruthPoseSender truth(o.bus.ids);
  if (!set_up_process(o.bus)) return tools::kExitFailure;
  std::optional<tools::PeriodicLoop> loop = make_loop(o, time);
  if (!loop) return tools::kExitFailure;
  char start[240];
  std::snprintf(
      start, sizeof start,
      "VESC %u (right) and %u (left) on %s, status every %u us, step %u us, SimTruthPose every %llu "
      "us, time scale %g; start pose %s",
      vesc->config().right_id, vesc->config().left_id, o.bus.iface.c_str(), vesc->config().status_period_us,
      o.step_us, static_cast<unsigned long long>(truth_period), time.scale(), pose_text(s.start).c_str());
  tools::log_line(kProgram, start);
  return run_vesc(*loop, bus, *vesc, truth, truth_period, time, o);
}

int run(int argc, char** argv) {
  Options o;
  if (const std::optional<int> done = parse_command_line(argc, argv, o)) return *done;
  if (!options_valid(o)) return tools::kExitUsage;
  const std::uint64_t truth_period = truth_period_us(o);
  const std::optional<sim::Scenario> s = load_scenario(o);
  if (!s) return tools::kExitUsage;
  if (s->drive.protocol == app::DriveProtocol::kVesc) return run_vesc_node(o, *s, truth_period);
  const sim::DriveEmulatorConfig config = build_emulator_config(o, *s);
  std::optional<sim::DriveEmulator<Bus>> drive = make_drive(config, *s);
  if (!drive) return tools::kExitUsage;

  std::optional<hal::SocketCanBus> socket = tools::open_bus_or_report(kProgram, o.bus.iface);
  if (!socket) return tools::kExitUsage;
  const tools::ScaledTime time(o.time_scale);
  Bus bus(*socket, time);
  receive_own_commands_only(bus, o.bus.ids);
  tools::TruthPoseSender truth(o.bus.ids);

  if (!set_up_process(o.bus)) return tools::kExitFailure;
  std::optional<tools::LockstepAckReader> acks;
  if (!open_acks(o, acks)) return tools::kExitUsage;
  if (!lockstep_options_valid(o)) return tools::kExitUsage;
  std::optional<tools::PeriodicLoop> loop = make_loop(o, time);
  if (!loop) return tools::kExitFailure;
  log_start(o, truth_period, time, *s);

  if (o.lockstep) return run_lockstep(*loop, bus, *drive, truth, acks ? &*acks : nullptr, o);
  return run_timer_released(*loop, bus, *drive, truth, config.command_timeout_us, truth_period, time, o);
}

}  // namespace

int main(int argc, char** argv) { return run(argc, argv); }
