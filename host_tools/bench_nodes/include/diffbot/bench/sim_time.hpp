#pragma once
/// The time base of the robot's Linux processes and their periodic loops.
///
/// Every process reads CLOCK_MONOTONIC scaled by one factor, `--time-scale S` (default 1, real time). With
/// S < 1 the whole robot runs in slow motion: a 10 ms control period lasts 10 ms / S on the wall clock, and
/// so do every timeout, feedback period and camera period, while every number the nodes see (periods, ages,
/// rates) stays in simulated time. Processes on one machine share CLOCK_MONOTONIC, so with the same S they
/// agree on the simulated time without exchanging anything, and their loops keep fixed phases (the driver
/// emulator at phase 0, the firmware task after it). For machines too slow for real time; when and how to use
/// it, and the lock-step alternative: docs/bench.md, "Lock-step and slow motion".
///
/// ScaledTimeBus maps the receive timestamps of any CanBus (CLOCK_MONOTONIC for SocketCanBus) to the same
/// simulated time. PeriodicLoop releases a loop on a grid of simulated time through a timerfd and measures
/// how late each release was served. Host only (Linux).

#include <atomic>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "diffbot/bench/release_stats.hpp"
#include "diffbot/hal/can.hpp"
#include "diffbot/hal/linux_clock.hpp"
#include "diffbot/hal/timerfd_periodic.hpp"

namespace diffbot::tools {

class ScaledTime {
 public:
  /// `scale` in (0, 1]; values outside are clamped into it (the CLIs check the option).
  explicit ScaledTime(double scale = 1.0) : scale_(scale > 0.0 && scale <= 1.0 ? scale : 1.0) {}

  [[nodiscard]] double scale() const { return scale_; }
  /// Simulated time [us] of a CLOCK_MONOTONIC reading [us].
  [[nodiscard]] std::uint64_t to_sim(std::uint64_t mono_us) const {
    return scale_ == 1.0 ? mono_us
                         : static_cast<std::uint64_t>(std::llround(static_cast<double>(mono_us) * scale_));
  }
  /// CLOCK_MONOTONIC [us] of a simulated time [us].
  [[nodiscard]] std::uint64_t to_wall(std::uint64_t sim_us) const {
    return scale_ == 1.0 ? sim_us
                         : static_cast<std::uint64_t>(std::llround(static_cast<double>(sim_us) / scale_));
  }
  [[nodiscard]] std::uint64_t now_us() const { return to_sim(hal::LinuxMonotonicClock{}.now_us()); }

 private:
  double scale_;
};

/// A CanBus whose receive timestamps are in simulated time; everything else is the wrapped bus's.
template <hal::CanBus Bus>
class ScaledTimeBus {
 public:
  ScaledTimeBus(Bus& bus, ScaledTime time) : bus_(bus), time_(time) {}

  hal::CanTxResult send(const hal::CanFrame& f) { return bus_.send(f); }
  bool receive(hal::CanRxFrame& rx) {
    if (!bus_.receive(rx)) return false;
    rx.timestamp_us = time_.to_sim(rx.timestamp_us);
    return true;
  }
  bool set_filters(const hal::CanFilter* filters, std::size_t count) {
    return bus_.set_filters(filters, count);
  }
  [[nodiscard]] hal::CanBusState state() const { return bus_.state(); }
  [[nodiscard]] hal::CanCounters counters() const { return bus_.counters(); }
  void recover() { bus_.recover(); }

  [[nodiscard]] Bus& inner() { return bus_; }

 private:
  Bus& bus_;
  ScaledTime time_;
};

/// Releases a loop every `period_us` of simulated time at `phase_us` past each multiple of the period.
class PeriodicLoop {
 public:
  /// Arms the timer; on failure returns nothing and sets `error`.
  static std::optional<PeriodicLoop> create(std::uint64_t period_us, std::uint64_t phase_us, ScaledTime time,
                                            const std::atomic<bool>& stop, std::string& error);

  /// Blocks until the next release; false once the stop flag is set or the timer failed (error_errno()).
  bool wait();
  /// Call when the loop body is done: records lateness and run time of this release.
  void body_done();

  /// Simulated time of the current release (on the grid, however late it is served).
  [[nodiscard]] std::uint64_t release_us() const { return release_sim_us_; }
  /// Releases skipped before the current one (the body before it ran past a whole period, or the process was
  /// not scheduled).
  [[nodiscard]] std::uint64_t missed() const { return missed_; }
  [[nodiscard]] std::uint64_t period_us() const { return period_us_; }
  [[nodiscard]] const ReleaseStats& stats() const { return stats_; }
  [[nodiscard]] int error_errno() const { return timer_.error_errno(); }

 private:
  PeriodicLoop(hal::TimerFdPeriodic timer, std::uint64_t period_us, std::uint64_t first_sim_us,
               std::uint64_t first_wall_us, std::uint64_t wall_period_us)
      : timer_(std::move(timer)),
        period_us_(period_us),
        first_sim_us_(first_sim_us),
        first_wall_us_(first_wall_us),
        wall_period_us_(wall_period_us) {}

  hal::TimerFdPeriodic timer_;
  std::uint64_t period_us_;
  std::uint64_t first_sim_us_;
  std::uint64_t first_wall_us_;
  std::uint64_t wall_period_us_;
  std::uint64_t seen_ = 0;  ///< timer expirations so far
  std::uint64_t release_sim_us_ = 0;
  std::uint64_t release_wall_us_ = 0;
  std::uint64_t started_wall_us_ = 0;
  std::uint64_t missed_ = 0;
  ReleaseStats stats_{};
};

}  // namespace diffbot::tools
