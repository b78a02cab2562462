#pragma once
/// The timing of the control cycle as the task saw it: how old the wheel samples were when the task
/// computed (minimum, median and maximum over a window of ticks) and how many ticks ran without both
/// wheels' samples of their cycle (released by the deadline). O(1) per tick, fixed memory: the median comes
/// from a histogram of 100 us bins.

#include <array>
#include <cstdint>

namespace diffbot::app {

struct CycleSummary {
  std::uint32_t age_min_us = 0;  ///< youngest sample age at a tick, over the window
  std::uint32_t age_median_us =
      0;  ///< to the bin (100 us): the lower edge of the bin holding it, in [min, max]
  std::uint32_t age_max_us = 0;
  std::uint32_t ticks = 0;  ///< ticks in the window
  std::uint32_t late = 0;   ///< of them, ticks without both wheels' samples of their cycle
};

class CycleStats {
 public:
  static constexpr std::uint32_t kBinUs = 100;
  static constexpr std::uint32_t kBins = 128;  ///< ages from 12.8 ms on share the last bin
  static constexpr std::uint32_t kWindowTicks = 100;

  /// One tick: the age of the older of the two samples it used, and whether it was late.
  void record(std::uint64_t age_us, bool late) {
    const std::uint32_t age = age_us > 0xFFFFFFFFull ? 0xFFFFFFFFu : static_cast<std::uint32_t>(age_us);
    const std::uint32_t bin = age / kBinUs < kBins ? age / kBinUs : kBins - 1u;
    ++histogram_[bin];
    if (window_.ticks == 0 || age < window_.age_min_us) window_.age_min_us = age;
    if (age > window_.age_max_us) window_.age_max_us = age;
    ++window_.ticks;
    if (late) {
      ++window_.late;
      ++late_total_;
    }
    ++ticks_total_;
    if (window_.ticks == kWindowTicks) close_window();
  }

  /// The last complete window (all zero before the first one closes).
  [[nodiscard]] const CycleSummary& last_window() const { return last_; }
  [[nodiscard]] std::uint32_t late_total() const { return late_total_; }
  [[nodiscard]] std::uint32_t ticks_total() const { return ticks_total_; }

 private:
  void close_window() {
    std::uint32_t seen = 0;
    std::uint32_t median_bin = 0;
    for (std::uint32_t b = 0; b < kBins; ++b) {
      seen += histogram_[b];
      if (2u * seen >= window_.ticks) {
        median_bin = b;
        break;
      }
    }
    const std::uint32_t edge = median_bin * kBinUs;
    window_.age_median_us = edge < window_.age_min_us   ? window_.age_min_us
                            : edge > window_.age_max_us ? window_.age_max_us
                                                        : edge;
    last_ = window_;
    window_ = CycleSummary{};
    histogram_.fill(0u);
  }

  std::array<std::uint8_t, kBins> histogram_{};  // at most kWindowTicks (100) per bin
  CycleSummary window_{};
  CycleSummary last_{};
  std::uint32_t late_total_ = 0;
  std::uint32_t ticks_total_ = 0;
};

}  // namespace diffbot::app
