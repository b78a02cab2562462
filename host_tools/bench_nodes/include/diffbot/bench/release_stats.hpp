#pragma once
/// Timing of a timer-driven loop on Linux: how late each release was served (start of the loop body minus
/// the release time on CLOCK_MONOTONIC), how long the body ran, and how many releases were missed outright
/// (timerfd overruns). The processes print it when they stop; the VM test reports it. Host only, O(1) per
/// release, no allocation after construction.

#include <cstdint>
#include <cstdio>
#include <string>

namespace diffbot::tools {

class ReleaseStats {
 public:
  /// One served release: `lateness_us` after its release time, the body took `busy_us`, and `missed`
  /// releases before it were skipped.
  void record(std::uint64_t lateness_us, std::uint64_t busy_us, std::uint64_t missed) {
    ++releases_;
    missed_ += missed;
    sum_lateness_us_ += lateness_us;
    if (lateness_us > max_lateness_us_) max_lateness_us_ = lateness_us;
    if (busy_us > max_busy_us_) max_busy_us_ = busy_us;
    sum_busy_us_ += busy_us;
    if (lateness_us > 1000) ++late_1ms_;
    if (lateness_us > 5000) ++late_5ms_;
  }

  [[nodiscard]] std::uint64_t releases() const { return releases_; }
  [[nodiscard]] std::uint64_t missed() const { return missed_; }
  [[nodiscard]] std::uint64_t max_lateness_us() const { return max_lateness_us_; }
  [[nodiscard]] std::uint64_t late_1ms() const { return late_1ms_; }
  [[nodiscard]] std::uint64_t late_5ms() const { return late_5ms_; }
  [[nodiscard]] std::uint64_t max_busy_us() const { return max_busy_us_; }

  /// "releases 2500, missed 0, late >1 ms 3, >5 ms 0, lateness mean 85 us max 2100 us, busy mean 40 us max
  /// 900 us"
  [[nodiscard]] std::string summary() const {
    const double n = releases_ > 0 ? static_cast<double>(releases_) : 1.0;
    char buf[256];
    std::snprintf(
        buf, sizeof buf,
        "releases %llu, missed %llu, late >1 ms %llu, >5 ms %llu, lateness mean %.0f us max %llu us, "
        "busy mean %.0f us max %llu us",
        static_cast<unsigned long long>(releases_), static_cast<unsigned long long>(missed_),
        static_cast<unsigned long long>(late_1ms_), static_cast<unsigned long long>(late_5ms_),
        static_cast<double>(sum_lateness_us_) / n, static_cast<unsigned long long>(max_lateness_us_),
        static_cast<double>(sum_busy_us_) / n, static_cast<unsigned long long>(max_busy_us_));
    return buf;
  }

 private:
  std::uint64_t releases_ = 0;
  std::uint64_t missed_ = 0;
  std::uint64_t late_1ms_ = 0;
  std::uint64_t late_5ms_ = 0;
  std::uint64_t max_lateness_us_ = 0;
  std::uint64_t sum_lateness_us_ = 0;
  std::uint64_t max_busy_us_ = 0;
  std::uint64_t sum_busy_us_ = 0;
};

}  // namespace diffbot::tools
