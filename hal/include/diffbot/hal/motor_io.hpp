#pragma once
/// The two wheel drives as the control task sees them: a voltage command out, one sample per wheel in.
///
/// Backends are concrete classes that satisfy `MotorIo`: the motor driver on the CAN bus (firmware/app,
/// the native protocol) and the software plant of model (1) (sim/plant). The task is a template on its
/// backend, so a tick makes direct calls. A backend whose drives talk on the task's own CAN bus also
/// satisfies `CanMotorIo`: the task drains the bus once and hands it every frame, and takes its acceptance
/// filters into the bus's filter set.
///
/// Every call is non-blocking, O(1) and allocation-free.

#include <concepts>
#include <cstddef>
#include <cstdint>

#include "diffbot/hal/can.hpp"

namespace diffbot::hal {

/// Armature voltages of the right (1) and left (2) wheel [V]; enable false turns the power stage off.
struct VoltageCommand {
  float u1 = 0.0f;
  float u2 = 0.0f;
  bool enable = false;
};

/// One wheel as its drive sampled it.
struct WheelSample {
  float speed = 0.0f;               ///< nu [rad/s]
  float current = 0.0f;             ///< i [A]
  std::uint16_t encoder_count = 0;  ///< wheel position, wraps modulo 2^16 (take differences modulo 2^16)
  bool enabled = false;             ///< the power stage is on
  bool fault = false;               ///< the drive reports a fault (overcurrent, overtemperature, ...)
  std::uint64_t received_us = 0;    ///< when the sample reached the task, on the task's clock
  /// The cycle the sample belongs to, modulo 16: the cycle of the sync() it was taken on (synchronous
  /// drives), or the drive's own count (free-running drives).
  std::uint8_t cycle = 0;
};

inline constexpr std::uint8_t kCycleModulo = 16;

/// What the link to the drives rejected or missed, cumulative. The task turns increments into fault bits.
struct MotorIoCounters {
  std::uint32_t samples = 0;           ///< usable samples delivered
  std::uint32_t rejected = 0;          ///< samples that failed their checks (CRC, length, range, ...)
  std::uint32_t stale = 0;             ///< intact samples that were not new (repeated, out of sequence)
  std::uint32_t sequence_errors = 0;   ///< gaps or jumps in the sample sequence
  std::uint32_t commands_dropped = 0;  ///< commands the link could not send
};

template <class T>
concept MotorIo = requires(T& m, const T& cm, const VoltageCommand& c, unsigned wheel, WheelSample& s,
                           std::uint8_t cycle, std::uint64_t now_us) {
  { m.write(c) } -> std::same_as<bool>;        ///< false: not sent (the backend counts it)
  { m.take(wheel, s) } -> std::same_as<bool>;  ///< wheel 0 right, 1 left; true: a new sample since the last
  { cm.counters() } -> std::same_as<MotorIoCounters>;
  /// Asks both drives to sample now, as cycle `cycle` (0..15); their samples then carry it. false: the
  /// request could not be sent (counted). Free-running drives ignore it.
  { m.sync(cycle, now_us) } -> std::same_as<bool>;
};

/// Acceptance filters a CAN motor I/O may ask for (the task keeps the rest of the bus's filter banks).
inline constexpr std::size_t kMaxMotorIoFilters = 4;

template <class T>
concept CanMotorIo = MotorIo<T> && requires(T& m, const T& cm, const CanRxFrame& rx, CanFilter* filters) {
  { m.on_frame(rx) } -> std::same_as<bool>;  ///< true: the frame was the drives' and has been consumed
  { cm.filters(filters) } -> std::same_as<std::size_t>;  ///< writes up to kMaxMotorIoFilters, returns count
};

}  // namespace diffbot::hal
