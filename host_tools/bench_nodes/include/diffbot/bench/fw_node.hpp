#pragma once
/// The firmware's control task as a Linux process on SocketCAN: the task and its drive link ticked with the
/// logging around it (overruns, state changes, newly raised fault bits, the counters at exit) and the
/// timer-released period of board/control_loop.hpp. diffbot-fw runs it in real time; the simulation's
/// diffbot-fw-sim runs the same code in slow motion or lock-step. Host only (Linux).

#include <cstdint>
#include <cstdio>
#include <string>

#include "diffbot/app/control_task.hpp"
#include "diffbot/app/drive_link.hpp"
#include "diffbot/bench/node_cli.hpp"
#include "diffbot/bench/sim_time.hpp"
#include "diffbot/board/control_loop.hpp"
#include "diffbot/hal/stop_signal.hpp"

namespace diffbot::tools {

/// The task's configuration and its drive link's.
struct FwConfigs {
  app::TaskConfig<> task;
  app::DriveLinkConfig link;
};

/// The options both firmware processes share: the bus (and --duration), the period and its phase, the
/// watchdogs, the overrun limit.
struct FwCommonOptions {
  BusOptions bus;
  std::uint32_t period_us = 10000;
  std::uint32_t phase_us = 2000;  ///< release offset after each multiple of the period
  unsigned overrun_limit = 0;     ///< releases a tick may miss in a row before it reports an overrun
  double reference_timeout_ms = 250.0;
  double feedback_timeout_ms = 100.0;
};

void add_fw_common_options(CLI::App& app, FwCommonOptions& o);

/// --phase-us below --period-us (what CLI11's checks cannot see); reports and returns false otherwise.
[[nodiscard]] bool fw_options_valid(const char* program, const FwCommonOptions& o);

/// The command line's ids, period and watchdogs into the task's configuration, and the ids into the link's.
void apply_fw_common_options(const FwCommonOptions& o, FwConfigs& c);

[[nodiscard]] inline std::string fw_ms(std::uint64_t us) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f ms", static_cast<double>(us) * 1e-3);
  return b;
}

[[nodiscard]] inline std::string fw_hex_faults(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%04X", static_cast<unsigned>(v));
  return b;
}

/// The task and the drives it reaches on the same bus, ticked with the logging around it.
template <class TaskBus>
class FwTaskRunner {
 public:
  using Drives = app::DriveLink<TaskBus>;
  using Task = app::ControlTask<TaskBus, Drives>;

  FwTaskRunner(const char* program, Task& task, TaskBus& bus, unsigned overrun_limit)
      : program_(program), task_(task), drives_(bus), overrun_limit_(overrun_limit) {}

  [[nodiscard]] bool configure(const FwConfigs& c) {
    return drives_.configure(c.link) && task_.configure(c.task);
  }

  /// Synchronous cycle: the period's start (the Sync goes out), then poll() until the computation is due.
  void begin_period(std::uint64_t now) { task_.begin_period(drives_, now); }
  bool poll(TaskBus& bus, std::uint64_t now) { return task_.poll(bus, drives_, now); }

  void tick(TaskBus& bus, std::uint64_t now, std::uint64_t missed) {
    if (missed > overrun_limit_) {
      task_.report_overrun();
      ++overruns_reported_;
      log_line(program_, "tick overrun: " + std::to_string(missed) + " release(s) missed");
    }  // fewer missed releases are only counted (the timing line at exit)
    task_.tick(bus, drives_, now);
    log_changes(now);
  }

  /// 0 V with the power stage disabled, then the counters.
  void stop(TaskBus& bus) {
    task_.enter_safe_state(drives_);
    log_line(program_, "stopping: motor command 0 V, power stage disabled");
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
    log_line(program_, summary);
  }

 private:
  /// State changes and newly raised fault bits. Saturation is a per-tick fact, not a latched fault:
  /// counted, not logged.
  void log_changes(std::uint64_t now) {
    const auto& st = task_.status();
    const std::uint32_t info = st.faults & ~protocol::kFaultSaturation;
    if (st.supervisor.state != last_state_ || st.supervisor.faults != last_latched_) {
      char line[320];
      std::snprintf(
          line, sizeof line,
          "t=%.3f state %s -> %s, latched %s (%s), reference age %s, feedback age %s, command u1 %.3f V "
          "u2 %.3f V %s",
          static_cast<double>(now) * 1e-6, state_name(last_state_), state_name(st.supervisor.state),
          fault_names(st.supervisor.faults).c_str(), fw_hex_faults(st.supervisor.faults).c_str(),
          fw_ms(st.reference_age_us).c_str(), fw_ms(st.feedback_age_us).c_str(),
          static_cast<double>(st.command.u1), static_cast<double>(st.command.u2),
          st.command.enable ? "enabled" : "disabled");
      log_line(program_, line);
    }
    if ((info & ~last_info_) != 0) {
      log_line(program_, "t=" + std::to_string(static_cast<double>(now) * 1e-6) +
                             " fault bits raised: " + fault_names(info & ~last_info_) +
                             " (heartbeat faults " + fw_hex_faults(info) + ")");
    }
    last_state_ = st.supervisor.state;
    last_latched_ = st.supervisor.faults;
    last_info_ = info;
  }

  const char* program_;
  Task& task_;
  Drives drives_;
  unsigned overrun_limit_;
  std::uint64_t overruns_reported_ = 0;
  protocol::NodeState last_state_ = protocol::NodeState::kBoot;
  std::uint16_t last_latched_ = 0;
  std::uint32_t last_info_ = 0;
};

/// The synchronous period of board/control_loop.hpp on SocketCAN: the runner and its bus as the loop's task,
/// the (scaled) monotonic time as its clock, and a wait on the socket (until a frame, or the deadline) as its
/// interrupt wait.
template <class Runner, class TaskBus>
struct FwSyncPeriod {
  Runner& runner;
  TaskBus& bus;
  const app::TaskConfig<>& config;
  const ScaledTime& time;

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

/// Timer-released: one tick per period at the phase on CLOCK_MONOTONIC (scaled by `time`), the synchronous
/// cycle through board::await_sync_due. Returns the process's exit status.
inline int run_fw_timer_released(const char* program, hal::SocketCanBus& socket, const FwConfigs& c,
                                 const ScaledTime& time, const FwCommonOptions& o) {
  using Bus = ScaledTimeBus<hal::SocketCanBus>;
  using Runner = FwTaskRunner<Bus>;
  Bus bus(socket, time);
  static Runner::Task task;  // large (the identifier's covariances): not on the stack
  Runner runner(program, task, bus, o.overrun_limit);
  if (!runner.configure(c)) {
    std::fprintf(stderr, "%s: invalid controller or drive configuration\n", program);
    return kExitUsage;
  }
  std::string error;
  auto loop = PeriodicLoop::create(o.period_us, o.phase_us, time, hal::stop_requested(), error);
  if (!loop) {
    std::fprintf(stderr, "%s: timer: %s\n", program, error.c_str());
    return kExitFailure;
  }
  const std::uint64_t end_us =
      o.bus.duration_s > 0.0 ? time.now_us() + static_cast<std::uint64_t>(o.bus.duration_s * 1e6) : 0;
  FwSyncPeriod<Runner, Bus> period{runner, bus, c.task, time};
  while (loop->wait()) {
    // The Sync goes out at the release; the computation follows both wheels' samples of this cycle, or the
    // deadline, waiting on the socket in between: the board's period (board/control_loop.hpp).
    const std::uint64_t due =
        c.task.sync ? board::await_sync_due(period, period, period, loop->release_us()) : loop->release_us();
    runner.tick(bus, due, loop->missed());
    loop->body_done();
    if (end_us != 0 && loop->release_us() >= end_us) break;
  }
  // Whatever stopped the loop: 0 V and the power stage disabled before the process goes.
  runner.stop(bus);
  log_line(program, "timing: " + loop->stats().summary());
  if (loop->error_errno() != 0) {
    std::fprintf(stderr, "%s: timer failed (errno %d)\n", program, loop->error_errno());
    return kExitFailure;
  }
  return kExitOk;
}

/// Stop signals and the optional real-time scheduling. False (reported) when the handlers cannot be
/// installed.
[[nodiscard]] inline bool set_up_fw_process(const char* program, int rt_priority) {
  if (!hal::install_stop_signal_handlers()) {
    std::fprintf(stderr, "%s: cannot install the SIGINT/SIGTERM handlers\n", program);
    return false;
  }
  if (const std::string err = apply_realtime(rt_priority); !err.empty())
    log_line(program, "warning: " + err + "; running with normal scheduling");
  return true;
}

}  // namespace diffbot::tools
