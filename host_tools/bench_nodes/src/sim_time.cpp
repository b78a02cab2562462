#include "diffbot/bench/sim_time.hpp"

#include "diffbot/bench/node_cli.hpp"

namespace diffbot::tools {

std::optional<PeriodicLoop> PeriodicLoop::create(std::uint64_t period_us, std::uint64_t phase_us,
                                                 ScaledTime time, const std::atomic<bool>& stop,
                                                 std::string& error) {
  if (period_us == 0) {
    error = "period must be > 0";
    return std::nullopt;
  }
  const std::uint64_t wall_period = time.to_wall(period_us);
  const std::uint64_t first_sim = aligned_release(time.now_us(), period_us, phase_us, time.to_sim(2000));
  const std::uint64_t first_wall = time.to_wall(first_sim);
  hal::TimerFdResult t = hal::TimerFdPeriodic::create(wall_period, stop, first_wall);
  if (!t) {
    error = t.error;
    return std::nullopt;
  }
  return PeriodicLoop(std::move(*t.timer), period_us, first_sim, first_wall, wall_period);
}

bool PeriodicLoop::wait() {
  if (!timer_.wait_next()) return false;
  const std::uint64_t total = timer_.expirations();
  missed_ = total - seen_ - 1;
  seen_ = total;
  release_sim_us_ = first_sim_us_ + (total - 1) * period_us_;
  release_wall_us_ = first_wall_us_ + (total - 1) * wall_period_us_;
  started_wall_us_ = hal::LinuxMonotonicClock{}.now_us();
  return true;
}

void PeriodicLoop::body_done() {
  const std::uint64_t end = hal::LinuxMonotonicClock{}.now_us();
  const std::uint64_t late = started_wall_us_ > release_wall_us_ ? started_wall_us_ - release_wall_us_ : 0;
  stats_.record(late, end - started_wall_us_, missed_);
}

}  // namespace diffbot::tools
