#pragma once
/// End-to-end protection in the manner of AUTOSAR E2E profile 1: a 4-bit alive counter on the sender side
/// and, per received stream, a checker that classifies every frame (ok, initial, repeated, some lost, wrong
/// sequence, wrong CRC) and every task tick without a frame (no new data).
///
/// Differences from profile 1, on purpose: the counter runs over all 16 values (15 -> 0 is the normal wrap;
/// profile 1 skips 15); a wrong sequence resynchronises at once on the received counter (profile 1 first
/// waits for consecutive frames), so a rebooted sender costs one frame; the allowed counter jump is fixed (no
/// growth on missed receptions), because the checker is called at the task rate, not at the stream rate.
///
/// How the task uses it, once per tick:
///   1. for every frame of the stream drained from the bus: decode it; if the decoder got past the CRC check
///      (`passed_crc()` in messages.hpp, also true when the payload was then rejected) call
///      on_frame(counter, true), on a CRC mismatch on_frame(counter, false); use the data only when the
///      returned status is `e2e_usable()` and the decoder returned kOk;
///   2. then call on_tick(): kNoNewData when no frame at all arrived since the previous on_tick(),
///      otherwise the status of the most recent usable frame of this tick, or of the most recent frame when
///      none was usable.
/// "No new data" is therefore decided per tick and is normal on most ticks of a stream slower than the task
/// (the 30 Hz reference seen by the 100 Hz task). Timeouts are not decided here: the task measures the age of
/// the last usable frame on its own clock.
///
/// Contract: every call is O(1), allocation-free, non-blocking and never fails (measured cost:
/// docs/protocol.md, "Cost"); one checker per stream, owned by the control task (not thread-safe).

#include <cstddef>
#include <cstdint>

#include "diffbot/protocol/counters.hpp"

namespace diffbot::protocol {

inline constexpr std::uint8_t kAliveCounterMask = 0x0F;
inline constexpr std::uint8_t kAliveCounterModulo = 16;

enum class E2eStatus : std::uint8_t {
  kOk,             ///< counter advanced by exactly one: data usable
  kInitial,        ///< first valid frame after reset (nothing to compare with): data usable
  kRepeated,       ///< same counter as the last accepted frame: stale, not usable
  kOkSomeLost,     ///< counter advanced by 2..max_delta_counter: data usable, frames were lost
  kWrongSequence,  ///< counter jumped further (or went back): not usable; the checker resynchronises on it
  kWrongCrc,       ///< CRC mismatch: not usable, checker state unchanged
  kNoNewData,      ///< (on_tick only) no frame since the previous tick
};
inline constexpr std::size_t kE2eStatusCount = 7;

/// True for the statuses whose data the task may use.
[[nodiscard]] constexpr bool e2e_usable(E2eStatus s) {
  return s == E2eStatus::kOk || s == E2eStatus::kInitial || s == E2eStatus::kOkSomeLost;
}

/// Short lower-case name ("ok", "repeated", ...), for logs and bench tools. Unknown values give "invalid".
[[nodiscard]] const char* to_string(E2eStatus s);

using E2eCounters = StatusCounters<E2eStatus, kE2eStatusCount>;

/// Sender side: the alive counter of one stream. next() returns the value for the frame about to be sent and
/// advances modulo 16. O(1).
class AliveCounter {
 public:
  [[nodiscard]] constexpr std::uint8_t next() {
    const std::uint8_t c = value_;
    value_ = static_cast<std::uint8_t>((value_ + 1u) & kAliveCounterMask);
    return c;
  }
  [[nodiscard]] constexpr std::uint8_t peek() const { return value_; }
  constexpr void reset(std::uint8_t start = 0) {
    value_ = static_cast<std::uint8_t>(start & kAliveCounterMask);
  }

 private:
  std::uint8_t value_ = 0;
};

struct E2eConfig {
  /// Largest counter step still accepted as kOkSomeLost (profile 1's MaxDeltaCounter), 1..14. 1 accepts no
  /// loss; 2 tolerates one lost frame. Steps of 15 (one back) and beyond the limit are kWrongSequence.
  std::uint8_t max_delta_counter = 2;
};

[[nodiscard]] constexpr bool e2e_config_valid(const E2eConfig& c) {
  return c.max_delta_counter >= 1 && c.max_delta_counter <= 14;
}

/// Receiver side: the checker of one stream.
class E2eReceiver {
 public:
  constexpr E2eReceiver() = default;

  /// Sets the configuration and resets the checker. An invalid configuration is refused (returns false) and
  /// the previous one kept. O(1).
  [[nodiscard]] bool configure(const E2eConfig& config);

  /// Back to "waiting for the first frame"; counters kept. O(1).
  void reset();

  /// Classifies one received frame. `counter` is the frame's alive counter (only its low 4 bits are used);
  /// `crc_ok` whether its CRC matched. Counts the status. O(1).
  E2eStatus on_frame(std::uint8_t counter, bool crc_ok);

  /// Closes the current tick; see the file comment. Counts kNoNewData (other tick results were already
  /// counted per frame). O(1).
  E2eStatus on_tick();

  [[nodiscard]] const E2eConfig& config() const { return config_; }
  [[nodiscard]] const E2eCounters& counters() const { return counters_; }
  /// Frames lost according to the counter steps of kOkSomeLost frames (step - 1 each), saturated.
  [[nodiscard]] std::uint32_t lost_frames() const { return lost_frames_; }
  /// Consecutive ticks that ended without a usable frame, saturated.
  [[nodiscard]] std::uint32_t ticks_without_usable() const { return ticks_without_usable_; }
  /// Counter of the last accepted frame; meaningful once synchronised().
  [[nodiscard]] std::uint8_t last_counter() const { return last_counter_; }
  [[nodiscard]] bool synchronised() const { return synchronised_; }

 private:
  E2eConfig config_{};
  E2eCounters counters_{};
  std::uint32_t lost_frames_ = 0;
  std::uint32_t ticks_without_usable_ = 0;
  std::uint8_t last_counter_ = 0;
  bool synchronised_ = false;
  bool frame_this_tick_ = false;
  bool usable_this_tick_ = false;
  E2eStatus last_status_ = E2eStatus::kNoNewData;
  E2eStatus last_usable_status_ = E2eStatus::kNoNewData;
};

}  // namespace diffbot::protocol
