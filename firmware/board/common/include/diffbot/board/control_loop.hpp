#pragma once
/// One period of a board's control loop, apart from the board so it runs on the host in tests: tick the
/// task at its release, then tell it when the tick ended after the next release (it ran past its deadline;
/// the task latches the overrun fault on its next tick). The watchdog is fed only after a healthy tick that
/// was on time. O(1), no allocation.

#include <cstdint>

namespace diffbot::board {

/// The control task bound to its CAN bus and its drives: what a board's loop calls.
template <class Task, class Bus, class Motors>
class BoundTask {
 public:
  BoundTask(Task& task, Bus& bus, Motors& motors) : task_(task), bus_(bus), motors_(motors) {}
  void tick(std::uint64_t now_us) { task_.tick(bus_, motors_, now_us); }
  [[nodiscard]] bool healthy() const { return task_.healthy(); }
  void report_overrun() { task_.report_overrun(); }
  void enter_safe_state() { task_.enter_safe_state(motors_); }

 private:
  Task& task_;
  Bus& bus_;
  Motors& motors_;
};

struct PeriodResult {
  bool late = false;           ///< the next release arrived before the tick ended
  bool feed_watchdog = false;  ///< healthy and on time
};

/// `timer.release_pending()`: a release arrived since the one this tick started on.
template <class Task, class Timer>
PeriodResult run_period(Task& task, const Timer& timer, std::uint64_t now_us) {
  task.tick(now_us);
  PeriodResult r;
  r.late = timer.release_pending();
  if (r.late) task.report_overrun();
  r.feed_watchdog = task.healthy() && !r.late;
  return r;
}

}  // namespace diffbot::board
