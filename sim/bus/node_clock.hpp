#pragma once
/// A node's own oscillator in the simulated world: its time runs at (1 + rate) times the world's from
/// offset_us at the world's zero, and its periodic timer fires up to jitter_us late (uniform, from a seeded
/// xorshift generator). Header-only, no allocation: the emulated MCU's rig uses it too.

#include <cmath>
#include <cstdint>

namespace diffbot::sim {

class NodeClock {
 public:
  NodeClock() = default;
  NodeClock(double offset_us, double rate, double jitter_us, std::uint64_t seed)
      : offset_us_(offset_us), rate_(rate), jitter_us_(jitter_us), state_(seed | 1u) {}

  /// The node's time at world time t_us.
  [[nodiscard]] std::uint64_t local(std::uint64_t t_us) const {
    const double l = offset_us_ + static_cast<double>(t_us) * (1.0 + rate_);
    return l > 0.0 ? static_cast<std::uint64_t>(std::floor(l)) : 0u;
  }

  /// The lateness of the next timer event [us].
  [[nodiscard]] std::uint64_t next_jitter() {
    if (!(jitter_us_ > 0.0)) return 0;
    state_ ^= state_ << 13;
    state_ ^= state_ >> 7;
    state_ ^= state_ << 17;
    const double u = static_cast<double>(state_ >> 11) * (1.0 / 9007199254740992.0);  // [0, 1)
    return static_cast<std::uint64_t>(u * jitter_us_);
  }

 private:
  double offset_us_ = 0.0;
  double rate_ = 0.0;
  double jitter_us_ = 0.0;
  std::uint64_t state_ = 1;
};

/// A periodic timer on a node's clock: due() is true once per period, at (k * period + phase) of the node's
/// time plus that event's jitter.
class NodeTimer {
 public:
  NodeTimer() = default;
  NodeTimer(std::uint64_t period_us, std::uint64_t phase_us) : period_us_(period_us), next_us_(phase_us) {}

  bool due(std::uint64_t local_us, NodeClock& clock) {
    if (!armed_) {
      late_us_ = clock.next_jitter();
      armed_ = true;
    }
    if (local_us < next_us_ + late_us_) return false;
    next_us_ += period_us_;
    armed_ = false;
    return true;
  }

 private:
  std::uint64_t period_us_ = 10000;
  std::uint64_t next_us_ = 0;
  std::uint64_t late_us_ = 0;
  bool armed_ = false;
};

}  // namespace diffbot::sim
