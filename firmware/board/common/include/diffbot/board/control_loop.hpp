#pragma once
/// One period of a board's control loop, apart from the board so it runs on the host in tests: tick the
/// task at its release, then tell it when the tick ended after the next release (it ran past its deadline;
/// the task latches the overrun fault on its next tick). The watchdog is fed only after a healthy tick that
/// was on time. No allocation; O(1) per call, and for the synchronous period O(1) per wake-up (the frames
/// that arrive before the deadline, plus the deadline's).
///
/// Two kinds of period:
///   run_period()       free-running (TaskConfig::sync false): tick at the release.
///   run_sync_period()  synchronous: at the release the task sends the Sync (begin_period()), the loop
///                      sleeps until an interrupt (a received frame, or the deadline compare) and polls
///                      the task after each wake-up until it says the computation is due (both wheels'
///                      samples of the cycle are in, or sync_deadline_us has passed), then ticks once.
/// Interrupts never call the task: they only queue frames and count events; all of this runs in the loop.

#include <concepts>
#include <cstdint>

namespace diffbot::board {

/// The control task bound to its CAN bus and its drives: what a board's loop calls.
template <class Task, class Bus, class Motors>
class BoundTask {
 public:
  BoundTask(Task& task, Bus& bus, Motors& motors) : task_(task), bus_(bus), motors_(motors) {}
  void tick(std::uint64_t now_us) { task_.tick(bus_, motors_, now_us); }
  /// Synchronous cycle: the Sync goes out (the period's start).
  void begin_period(std::uint64_t now_us) { task_.begin_period(motors_, now_us); }
  /// Synchronous cycle: takes in what arrived; true once the computation is due.
  bool poll(std::uint64_t now_us) { return task_.poll(bus_, motors_, now_us); }
  [[nodiscard]] bool healthy() const { return task_.healthy(); }
  void report_overrun() { task_.report_overrun(); }
  void enter_safe_state() { task_.enter_safe_state(motors_); }
  /// The task's configuration asks for the synchronous cycle.
  [[nodiscard]] bool sync() const { return task_.config().sync; }
  [[nodiscard]] std::uint32_t sync_deadline_us() const { return task_.config().sync_deadline_us; }

 private:
  Task& task_;
  Bus& bus_;
  Motors& motors_;
};

/// What run_sync_period() needs of a task beyond run_period()'s tick(), healthy() and report_overrun().
template <class Task>
concept SyncPeriodTask = requires(Task& t, const Task& c, std::uint64_t now_us) {
  t.begin_period(now_us);
  { t.poll(now_us) } -> std::same_as<bool>;
  { c.sync() } -> std::same_as<bool>;
  { c.sync_deadline_us() } -> std::convertible_to<std::uint64_t>;
};

struct PeriodResult {
  bool late = false;           ///< the next release arrived before the tick ended
  bool feed_watchdog = false;  ///< healthy and on time
};

/// After the tick: a release pending now means the tick ended after the next period had begun.
template <class Task, class Timer>
PeriodResult finish_period(Task& task, const Timer& timer) {
  PeriodResult r;
  r.late = timer.release_pending();
  if (r.late) task.report_overrun();
  r.feed_watchdog = task.healthy() && !r.late;
  return r;
}

/// `timer.release_pending()`: a release arrived since the one this tick started on.
template <class Task, class Timer>
PeriodResult run_period(Task& task, const Timer& timer, std::uint64_t now_us) {
  task.tick(now_us);
  return finish_period(task, timer);
}

/// The synchronous period up to its tick, called at the release: begin_period() (the Sync goes out), then
/// poll() at once and after every wake-up until it says due; returns that poll's time, for the tick.
/// `clock.now_us()`: the firmware's monotonic time; `waiter.wait_until(deadline_us)`: sleeps until any
/// interrupt (a received frame, the compare at deadline_us) and may return early, but must not sleep past
/// deadline_us. Ends at the latest at the deadline, where poll() says due.
/// `release_us`: the period's start, for a loop that knows it better than the time it woke up at (a Linux
/// process's timer); the deadline counts from it.
template <SyncPeriodTask Task, class Clock, class Waiter>
std::uint64_t await_sync_due(Task& task, const Clock& clock, Waiter& waiter, std::uint64_t release_us) {
  const std::uint64_t deadline_us = release_us + static_cast<std::uint64_t>(task.sync_deadline_us());
  task.begin_period(release_us);
  std::uint64_t now_us = clock.now_us();
  while (!task.poll(now_us)) {
    waiter.wait_until(deadline_us);
    now_us = clock.now_us();
  }
  return now_us;
}

/// The same, the period starting now.
template <SyncPeriodTask Task, class Clock, class Waiter>
std::uint64_t await_sync_due(Task& task, const Clock& clock, Waiter& waiter) {
  return await_sync_due(task, clock, waiter, clock.now_us());
}

/// One synchronous period, called at the release: await_sync_due(), then one tick at the time it returned,
/// reported as late exactly like run_period(). Exactly one begin_period() and one tick() per call. (A
/// board loop that runs either kind may call run_period(task, timer, sync ? await_sync_due(...) : now):
/// the same steps, with one tick call site in the image.)
template <SyncPeriodTask Task, class Timer, class Clock, class Waiter>
PeriodResult run_sync_period(Task& task, const Timer& timer, const Clock& clock, Waiter& waiter) {
  return run_period(task, timer, await_sync_due(task, clock, waiter));
}

}  // namespace diffbot::board
