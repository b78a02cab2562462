#pragma once
/// The diffbot CAN messages: one struct per message in physical SI units, an encoder (struct + alive counter
/// -> hal::CanFrame) and a decoder (frame -> struct) per message, each returning a typed status per cause.
/// firmware/protocol/diffbot.dbc describes the same frames; tests/protocol/dbc_agreement_test.cpp proves that
/// the two agree bit for bit. docs/protocol.md has the frame table, rates and bus load.
///
/// Where a layout is written: once, in message_layouts.hpp. Its entry for each struct lists the fields in
/// check order (layout, struct member, DBC signal name); messages.cpp instantiates every encoder and decoder
/// below from these entries and derives the reserved bits from them. To add a message: its struct, kind,
/// kMessages entry, identify() case and encode/decode declarations here; its entry in message_layouts.hpp
/// (appended to AllMessages); the two forwarding definitions in messages.cpp; the DBC message; its adapter in
/// tests/protocol/message_table.cpp.
///
/// Frame layout (every message, AUTOSAR E2E profile 1 style): classic CAN, 11-bit identifier, no RTR, dlc 8,
/// little-endian (Intel) signals. Byte 0 is the CRC-8 SAE J1850 (crc8.hpp) over the 16-bit data ID, low byte
/// then high byte, followed by bytes 1..7. Byte 1 bits 0..3 are the alive counter (e2e.hpp). Byte 1 bits 4..7
/// and bytes 2..7 carry the payload. Reserved bits are sent as zero; a frame with a reserved bit set is
/// rejected (so that the accepted frames and the message structs map one to one).
///
/// Identifiers: id = base + node id, node ids 0..15 in the low nibble of the identifier. The node id is that
/// of the producer, except in the command frame, which several nodes may send (bench, vision) and which
/// carries the node id of the controller it addresses. Data ID = (kProtocolVersion << 11) | id: every frame
/// is checked against its own identifier and protocol version, so a frame whose identifier was corrupted into
/// another of ours fails its CRC, and nodes of another protocol version reject each other's frames.
///
/// Fixed point: physical = raw / scale_inverse (an integer: 1000 for 1 mV). Ranges are symmetric for signed
/// signals. The most negative code of a signed signal (-2^(n-1)), and the all-ones code of an unsigned
/// physical signal, is the "no valid value" code: the encoder never emits it (it refuses NaN/Inf), the
/// decoder reports it as kNotFinite. Other codes outside [min, max] are kOutOfRange.
///
/// Contract: every function is O(1), allocation-free, non-blocking, reentrant and never throws. Encoders
/// write `out` only on kOk. Decoders write `out` only on kOk and write `counter` whenever the CRC matched
/// (kOk and the payload rejections), so the E2E checker sees every intact frame. Measured cost on the
/// Cortex-M4F and on the host: docs/protocol.md, "Cost".

#include <array>
#include <cstddef>
#include <cstdint>

#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/counters.hpp"

namespace diffbot::protocol {

inline constexpr std::uint8_t kProtocolVersion = 1;
inline constexpr std::uint8_t kFrameDlc = 8;
inline constexpr std::uint8_t kMaxNodeId = 15;
inline constexpr std::uint32_t kInvalidFrameId = 0xFFFFFFFFu;

// ---- Nodes and identifiers

enum class NodeRole : std::uint8_t { kController, kDriver, kVision, kBench };

/// Node ids (0..15) of the three nodes; the defaults give the identifiers in diffbot.dbc.
struct NodeIds {
  std::uint8_t controller = 1;
  std::uint8_t driver = 2;
  std::uint8_t vision = 3;
};

[[nodiscard]] constexpr bool node_ids_valid(const NodeIds& ids) {
  return ids.controller <= kMaxNodeId && ids.driver <= kMaxNodeId && ids.vision <= kMaxNodeId;
}

enum class MessageKind : std::uint8_t {
  kCommand,
  kMotorCommand,
  kMotorFeedbackRight,
  kMotorFeedbackLeft,
  kReference,
  kReferencePose,
  kHeartbeat,
  kTelemetryPose,
  kTelemetryTracking,
  kTelemetryIdentPose,
  kTelemetryIdentDrive,
  kTelemetryClf,
  kSimTruthPose,    ///< simulation only: the emulated plant's true pose (diffbot-drive-emu), never hardware
  kSync,            ///< start of a control period (appended: the other enumerators keep their values)
  kTelemetryCycle,  ///< the control cycle's timing statistics (appended)
  kUnknown,         ///< not a frame of this protocol (identify() only)
};
inline constexpr std::size_t kMessageKindCount = 15;  ///< every kind but kUnknown
static_assert(static_cast<std::size_t>(MessageKind::kUnknown) == kMessageKindCount);

/// What the protocol fixes about a message; the DBC carries the same facts.
struct MessageInfo {
  MessageKind kind;
  const char* name;         ///< the DBC message name
  std::uint32_t base;       ///< identifier base; id = base + node id of `id_node`
  NodeRole id_node;         ///< whose node id completes the identifier
  NodeRole sender;          ///< the (main) producer
  std::uint16_t period_ms;  ///< planned cycle; 0 = sent on event
};

inline constexpr std::array<MessageInfo, kMessageKindCount> kMessages{{
    {MessageKind::kCommand, "Command", 0x010, NodeRole::kController, NodeRole::kBench, 0},
    {MessageKind::kMotorCommand, "MotorCommand", 0x040, NodeRole::kController, NodeRole::kController, 10},
    {MessageKind::kMotorFeedbackRight, "MotorFeedbackRight", 0x050, NodeRole::kDriver, NodeRole::kDriver, 10},
    {MessageKind::kMotorFeedbackLeft, "MotorFeedbackLeft", 0x060, NodeRole::kDriver, NodeRole::kDriver, 10},
    {MessageKind::kReference, "Reference", 0x100, NodeRole::kVision, NodeRole::kVision, 33},
    {MessageKind::kReferencePose, "ReferencePose", 0x110, NodeRole::kVision, NodeRole::kVision, 33},
    {MessageKind::kHeartbeat, "Heartbeat", 0x700, NodeRole::kController, NodeRole::kController, 100},
    {MessageKind::kTelemetryPose, "TelemetryPose", 0x300, NodeRole::kController, NodeRole::kController, 50},
    {MessageKind::kTelemetryTracking, "TelemetryTracking", 0x310, NodeRole::kController,
     NodeRole::kController, 50},
    {MessageKind::kTelemetryIdentPose, "TelemetryIdentPose", 0x320, NodeRole::kController,
     NodeRole::kController, 50},
    {MessageKind::kTelemetryIdentDrive, "TelemetryIdentDrive", 0x330, NodeRole::kController,
     NodeRole::kController, 50},
    {MessageKind::kTelemetryClf, "TelemetryClf", 0x340, NodeRole::kController, NodeRole::kController, 50},
    // Lowest priority of all; 0x7E0 and 0x7F0 are the bring-up image's echo and status identifiers.
    {MessageKind::kSimTruthPose, "SimTruthPose", 0x7D0, NodeRole::kDriver, NodeRole::kDriver, 10},
    // CANopen's SYNC identifier is 0x080; ours adds the controller's node id like every frame it sends.
    {MessageKind::kSync, "Sync", 0x080, NodeRole::kController, NodeRole::kController, 10},
    {MessageKind::kTelemetryCycle, "TelemetryCycle", 0x350, NodeRole::kController, NodeRole::kController,
     100},
}};

/// One entry per kind, in kind order (a missing entry would otherwise be a silent all-zero one).
static_assert([] {
  for (std::size_t i = 0; i < kMessageKindCount; ++i) {
    if (static_cast<std::size_t>(kMessages[i].kind) != i || kMessages[i].name == nullptr) return false;
  }
  return true;
}());

/// The table entry of a kind. `kind` must not be kUnknown (kUnknown maps to the first entry).
[[nodiscard]] constexpr const MessageInfo& message_info(MessageKind kind) {
  const auto i = static_cast<std::size_t>(kind);
  return kMessages[i < kMessageKindCount ? i : 0];
}

[[nodiscard]] constexpr std::uint8_t node_id_of(NodeRole role, const NodeIds& ids) {
  switch (role) {
    case NodeRole::kController:
      return ids.controller;
    case NodeRole::kDriver:
      return ids.driver;
    case NodeRole::kVision:
      return ids.vision;
    case NodeRole::kBench:
      break;
  }
  return 0;
}

/// The 11-bit identifier of a message; kInvalidFrameId for kUnknown or invalid node ids.
[[nodiscard]] constexpr std::uint32_t frame_id(MessageKind kind, const NodeIds& ids) {
  if (static_cast<std::size_t>(kind) >= kMessageKindCount || !node_ids_valid(ids)) return kInvalidFrameId;
  const MessageInfo& m = message_info(kind);
  return m.base + node_id_of(m.id_node, ids);
}

/// The message an identifier belongs to, kUnknown if none (for these node ids). O(1): the base selects the
/// candidate, whose node id must then match.
[[nodiscard]] constexpr MessageKind identify(std::uint32_t id, const NodeIds& ids) {
  if (id > hal::kCanStandardIdMask || !node_ids_valid(ids)) return MessageKind::kUnknown;
  MessageKind kind = MessageKind::kUnknown;
  switch (id & ~std::uint32_t{kMaxNodeId}) {
    case 0x010:
      kind = MessageKind::kCommand;
      break;
    case 0x040:
      kind = MessageKind::kMotorCommand;
      break;
    case 0x050:
      kind = MessageKind::kMotorFeedbackRight;
      break;
    case 0x060:
      kind = MessageKind::kMotorFeedbackLeft;
      break;
    case 0x100:
      kind = MessageKind::kReference;
      break;
    case 0x110:
      kind = MessageKind::kReferencePose;
      break;
    case 0x700:
      kind = MessageKind::kHeartbeat;
      break;
    case 0x300:
      kind = MessageKind::kTelemetryPose;
      break;
    case 0x310:
      kind = MessageKind::kTelemetryTracking;
      break;
    case 0x320:
      kind = MessageKind::kTelemetryIdentPose;
      break;
    case 0x330:
      kind = MessageKind::kTelemetryIdentDrive;
      break;
    case 0x340:
      kind = MessageKind::kTelemetryClf;
      break;
    case 0x7D0:
      kind = MessageKind::kSimTruthPose;
      break;
    case 0x080:
      kind = MessageKind::kSync;
      break;
    case 0x350:
      kind = MessageKind::kTelemetryCycle;
      break;
    default:
      return MessageKind::kUnknown;
  }
  return frame_id(kind, ids) == id ? kind : MessageKind::kUnknown;
}

/// identify() agrees with the table for the default node ids (the tests check every node id combination).
static_assert([] {
  for (const MessageInfo& m : kMessages) {
    if (identify(frame_id(m.kind, NodeIds{}), NodeIds{}) != m.kind) return false;
  }
  return true;
}());

/// The E2E data ID of a frame identifier. O(1).
[[nodiscard]] constexpr std::uint16_t data_id(std::uint32_t id) {
  return static_cast<std::uint16_t>((static_cast<std::uint32_t>(kProtocolVersion) << 11) | (id & 0x7FFu));
}

/// CRC of a frame's data bytes 1..7 under a data ID (the value byte 0 must hold). O(1).
[[nodiscard]] std::uint8_t frame_crc(std::uint16_t data_id,
                                     const std::array<std::uint8_t, hal::kCanMaxDlc>& data);

/// Alive counter of a frame (byte 1, low nibble). O(1).
[[nodiscard]] constexpr std::uint8_t frame_counter(const hal::CanFrame& f) {
  return static_cast<std::uint8_t>(f.data[1] & 0x0Fu);
}

// ---- Statuses

enum class EncodeStatus : std::uint8_t {
  kOk,
  kNotFinite,       ///< a value is NaN or infinite
  kOutOfRange,      ///< a value outside its signal's range, or an unknown enumerator
  kInvalidCounter,  ///< alive counter above 15
  kInvalidNodeIds,  ///< a node id above 15
};
inline constexpr std::size_t kEncodeStatusCount = 5;

enum class DecodeStatus : std::uint8_t {
  kOk,
  kWrongId,       ///< the identifier is not this message's (for these node ids)
  kWrongFormat,   ///< extended identifier or remote frame: the protocol uses neither
  kWrongDlc,      ///< dlc is not 8
  kWrongCrc,      ///< byte 0 is not the CRC of the data ID and bytes 1..7
  kReservedBits,  ///< a reserved bit is set
  kNotFinite,     ///< a signal carries the "no valid value" code (the frame's NaN)
  kOutOfRange,    ///< a signal outside its range, or an unknown enumerator
};
inline constexpr std::size_t kDecodeStatusCount = 8;

/// True when the decoder got past the CRC check (the frame is intact; the counter is valid).
[[nodiscard]] constexpr bool passed_crc(DecodeStatus s) {
  return s == DecodeStatus::kOk || s == DecodeStatus::kReservedBits || s == DecodeStatus::kNotFinite ||
         s == DecodeStatus::kOutOfRange;
}

[[nodiscard]] const char* to_string(EncodeStatus s);
[[nodiscard]] const char* to_string(DecodeStatus s);

using EncodeCounters = StatusCounters<EncodeStatus, kEncodeStatusCount>;
using DecodeCounters = StatusCounters<DecodeStatus, kDecodeStatusCount>;

// ---- Range selectors (MotorCommand, MotorFeedback)
// The motor frames carry a 2-bit range selector k in 0..3 (MotorCommand bits 13..14, MotorFeedback bits
// 14..15) that multiplies the resolution and the span of the frame's scaled fields by 10^k: u1 and u2 share
// the command's selector, wheel_speed and current the feedback's. Range 0 is the original fixed scaling, so
// a frame whose values fit range 0 is bit for bit the frame the protocol sent before the selector existed
// (the selector bits were reserved, hence zero). The encoder picks, per frame, the smallest range whose span
// holds every scaled field of the frame; a value beyond range 3 is kOutOfRange, NaN/Inf kNotFinite. Frames
// are canonical: a range k > 0 whose every code would fit range k - 1 (|raw| <= raw_max / 10) is never sent
// (a value that rounds onto range k - 1's edge is sent at range k - 1) and is rejected as kOutOfRange, so
// accepted frames and structs still map one to one. The DBC describes each range as a multiplexed signal.

inline constexpr std::uint8_t kRangeCount = 4;  ///< range selector values 0..3
inline constexpr std::uint8_t kMaxRange = kRangeCount - 1;

/// 10^k: how much coarser (and wider) range k is than range 0. k must be below kRangeCount.
[[nodiscard]] constexpr std::int32_t range_factor(std::uint8_t k) {
  std::int32_t f = 1;
  for (std::uint8_t i = 0; i < k; ++i) f *= 10;
  return f;
}

// ---- Signal limits (physical units)
// Each is the largest magnitude a signal carries; the resolution is in the comment. The DBC has the same
// min/max. For the ranged signals the constant is range 0's; range k carries 10^k times as much at 10^k
// times the step (kMax...AnyRange: range 3, the largest a frame can carry).

inline constexpr float kMaxVoltage = 32.0f;     ///< u1, u2 at range 0 [V]; 1 mV
inline constexpr float kMaxWheelSpeed = 30.0f;  ///< wheel speed at range 0 [rad/s]; 1 mrad/s
inline constexpr float kMaxCurrent = 15.0f;     ///< motor current at range 0 [A]; 0.5 mA
inline constexpr float kMaxVoltageAnyRange = kMaxVoltage * static_cast<float>(range_factor(kMaxRange));
inline constexpr float kMaxWheelSpeedAnyRange = kMaxWheelSpeed * static_cast<float>(range_factor(kMaxRange));
inline constexpr float kMaxCurrentAnyRange = kMaxCurrent * static_cast<float>(range_factor(kMaxRange));
inline constexpr float kMaxLinearVelocity = 5.0f;       ///< v_r [m/s]; 1 mm/s
inline constexpr float kMaxAngularVelocity = 10.0f;     ///< omega_r [rad/s]; 1 mrad/s
inline constexpr float kMaxPosition = 32.767f;          ///< pose x, y [m]; 1 mm
inline constexpr float kMaxHeading = 3.1416f;           ///< pose theta [rad]; 0.1 mrad (covers [-pi, pi])
inline constexpr float kMaxTrackingPosition = 3.2767f;  ///< tracking error x, y [m]; 0.1 mm
inline constexpr float kMaxTrackingHeading = 3.2767f;   ///< tracking error theta [rad]; 0.1 mrad
inline constexpr float kMaxIdentPosition = 0.32767f;    ///< identification error x, y [m]; 0.01 mm
inline constexpr float kMaxIdentHeading = 0.32767f;     ///< identification error theta [rad]; 0.01 mrad
inline constexpr float kMaxIdentWheelSpeed = 2.047f;   ///< identification error nu [rad/s]; 1 mrad/s (12 bit)
inline constexpr float kMaxIdentCurrent = 2.047f;      ///< identification error i [A]; 1 mA (12 bit)
inline constexpr float kMaxCycleAge = 40.94f;          ///< feedback age [ms]; 0.01 ms (12 bit, unsigned)
inline constexpr std::uint16_t kMaxLateCycles = 4095;  ///< late cycles per window (12 bit)
inline constexpr float kMaxClfMargin = 4.0f;           ///< V_bar of Definition 1 [1]; 1e-6 (24 bit)
inline constexpr float kMaxLyapunov = 40.0f;           ///< V = 1/2 z^T P z >= 0 [1]; 1e-5 (24 bit)

// ---- Messages

/// Command to the controller (bench or vision -> controller), sent on event. Every code is idempotent, so a
/// repeated frame does no harm; the receiver checks the CRC and need not sequence-check the counter.
enum class CommandCode : std::uint8_t {
  kEnable = 1,       ///< idle -> running (refused while faults are latched)
  kDisable = 2,      ///< running -> idle, outputs to zero
  kClearFaults = 3,  ///< clear latched faults, including a latched e-stop
  kEstop = 4,        ///< emergency stop: brake, latch until kClearFaults
};
struct Command {
  CommandCode code = CommandCode::kDisable;
};

/// Motor voltages (controller -> driver), 100 Hz. u1 right, u2 left [V]; up to kMaxVoltageAnyRange, at the
/// resolution of the frame's range (see "Range selectors").
struct MotorCommand {
  float u1 = 0.0f;
  float u2 = 0.0f;
  bool enable = false;  ///< power stage enabled; false: driver brakes/turns off regardless of u
};

enum class Wheel : std::uint8_t { kRight = 0, kLeft = 1 };  ///< 1 = right, 2 = left in the paper's indices

/// Feedback of one wheel (driver -> controller), 100 Hz per wheel: two frames, MotorFeedbackRight/Left.
/// wheel_speed and current share the frame's range selector (see "Range selectors").
struct MotorFeedback {
  Wheel wheel = Wheel::kRight;  ///< selects the frame (encode) / set from the identifier (decode)
  float wheel_speed = 0.0f;     ///< nu [rad/s]
  float current = 0.0f;         ///< i [A]
  /// Raw encoder position, wraps modulo 2^16 (differences modulo 2^16); not range-scaled, so the counts of
  /// one control period must stay below 2^15 (the odometry's configuration check, odometry.hpp, enforces it).
  std::uint16_t encoder_count = 0;
  bool enabled = false;  ///< power stage on
  bool fault = false;    ///< driver-side fault (overcurrent, overtemperature, undervoltage)
};

/// Velocity reference (vision -> controller), 30 Hz.
struct Reference {
  float v = 0.0f;      ///< v_r [m/s]
  float omega = 0.0f;  ///< omega_r [rad/s]
};

/// Optional reference pose (vision -> controller), sent along with Reference when the planner has one.
struct ReferencePose {
  float x = 0.0f;      ///< [m]
  float y = 0.0f;      ///< [m]
  float theta = 0.0f;  ///< [rad], in [-pi, pi] (wrap before encoding)
};

enum class NodeState : std::uint8_t { kBoot = 0, kIdle = 1, kRunning = 2, kFault = 3, kEstop = 4 };

/// "boot", "idle", "running", "fault", "estop" (for logs and tools); "unknown" for any other value.
constexpr const char* node_state_name(NodeState s) {
  switch (s) {
    case NodeState::kBoot:
      return "boot";
    case NodeState::kIdle:
      return "idle";
    case NodeState::kRunning:
      return "running";
    case NodeState::kFault:
      return "fault";
    case NodeState::kEstop:
      return "estop";
  }
  return "unknown";
}

/// Fault bits of the heartbeat (latched by the controller until cleared, except where noted).
enum FaultBit : std::uint32_t {
  kFaultReferenceTimeout = 1u << 0,  ///< no usable reference within the timeout: active brake
  kFaultFeedbackTimeout = 1u << 1,   ///< no usable feedback of a wheel within the timeout
  kFaultInvalidFrame = 1u << 2,      ///< at least one frame rejected (CRC, dlc, range, ...)
  kFaultBusOff = 1u << 3,            ///< the CAN controller went bus-off (recovered and counted)
  kFaultEkfReset = 1u << 4,          ///< an identifier covariance was reset
  kFaultSaturation = 1u << 5,        ///< the voltage saturated at the supply (not latched: this tick)
  kFaultEstop = 1u << 6,             ///< e-stop received
  kFaultWatchdog = 1u << 7,          ///< watchdog reset seen at boot
  kFaultDriver = 1u << 8,            ///< the driver reported a fault in its feedback
  kFaultTxDropped = 1u << 9,         ///< a frame could not be queued for transmission
  kFaultRxOverrun = 1u << 10,        ///< the receive buffer overflowed
  kFaultSequence = 1u << 11,         ///< E2E wrong sequence or lost frames on a stream
  kFaultNonFinite = 1u << 12,        ///< the controller produced or was fed a non-finite value
  kFaultOvercurrent = 1u << 13,      ///< a measured current beyond the configured limit
  kFaultTaskOverrun = 1u << 14,      ///< a control tick missed its deadline
  kFaultConfig = 1u << 15,           ///< invalid configuration: controller stays idle
  /// The controller cannot track: the pose left the reference by more than the divergence bound for the
  /// hold time (app::DivergenceMonitor). Motors off, latched.
  kFaultDivergence = 1u << 16,
};

/// The short name of fault bit `bit` ("reference-timeout", ...; the tools print them); nullptr for an
/// unassigned bit.
constexpr const char* fault_name(unsigned bit) {
  constexpr const char* kNames[] = {"reference-timeout", "feedback-timeout", "invalid-frame", "bus-off",
                                    "ekf-reset",         "saturation",       "estop",         "watchdog",
                                    "driver-fault",      "tx-dropped",       "rx-overrun",    "sequence",
                                    "non-finite",        "overcurrent",      "task-overrun",  "config",
                                    "divergence"};
  return bit < sizeof(kNames) / sizeof(kNames[0]) ? kNames[bit] : nullptr;
}

/// The heartbeat's fault field is 20 bits wide (bits 17..19 unassigned), its rejected-frame counter 12 bits:
/// 4096 frames per 100 ms is more than a 1 Mbit/s bus carries, so differences of successive heartbeats
/// stay unambiguous.
inline constexpr std::uint32_t kMaxHeartbeatFaults = (1u << 20) - 1u;
inline constexpr std::uint16_t kHeartbeatInvalidFramesModulo = 4096;

/// Controller status (controller -> all), 10 Hz. The counters wrap (receivers take differences).
struct Heartbeat {
  NodeState state = NodeState::kBoot;
  std::uint32_t faults = 0;          ///< FaultBit mask, 0..kMaxHeartbeatFaults
  std::uint16_t invalid_frames = 0;  ///< rejected frames, all causes, sent modulo 2^12
  std::uint8_t overruns = 0;         ///< task overruns, modulo 2^8
  std::uint8_t bus_off_count = 0;    ///< bus-off events, modulo 2^8
};

/// Estimated pose (controller telemetry).
struct TelemetryPose {
  float x = 0.0f;      ///< [m]
  float y = 0.0f;      ///< [m]
  float theta = 0.0f;  ///< [rad], in [-pi, pi]
};

/// Pose tracking error z1 = chi_1 - chi_1delta (controller telemetry).
struct TelemetryTracking {
  float e_x = 0.0f;      ///< [m]
  float e_y = 0.0f;      ///< [m]
  float e_theta = 0.0f;  ///< [rad]
};

/// One-step identification error (19) of the pose neurons 1..3 (controller telemetry).
struct TelemetryIdentPose {
  float e_x = 0.0f;      ///< [m]
  float e_y = 0.0f;      ///< [m]
  float e_theta = 0.0f;  ///< [rad]
};

/// One-step identification error (19) of neurons 4..7: wheel speeds and currents (controller telemetry).
struct TelemetryIdentDrive {
  float e_nu1 = 0.0f;  ///< [rad/s]
  float e_nu2 = 0.0f;  ///< [rad/s]
  float e_i1 = 0.0f;   ///< [A]
  float e_i2 = 0.0f;   ///< [A]
};

/// CLF monitor of the current block (controller telemetry).
struct TelemetryClf {
  float margin = 0.0f;    ///< V_bar = V(z_k+1) - V(z_k) + u^T R u; <= 0 wanted (Definition 1)
  float lyapunov = 0.0f;  ///< V(z_k) = 1/2 z^T P z, >= 0
  bool valid = false;     ///< margin was evaluated this tick
  bool u1_saturated = false;
  bool u2_saturated = false;
};

/// Timing of the control cycle over the task's last window of 100 ticks (controller telemetry, 10 Hz): how
/// old the older wheel sample was when the task computed, and how many ticks were released by the SYNC
/// deadline without both samples of their cycle. Ages above kMaxCycleAge are sent as kMaxCycleAge.
struct TelemetryCycle {
  float age_min_ms = 0.0f;
  float age_median_ms = 0.0f;
  float age_max_ms = 0.0f;
  std::uint16_t late = 0;  ///< 0..kMaxLateCycles
};

/// SIMULATION ONLY. The true pose of the emulated plant (driver emulator -> vision renderer, test scripts),
/// 100 Hz. Real motor drivers never send it and the controller never reads it (its filters drop it): it lets
/// a process that renders the synthetic camera, or a test that measures the goal error, see the plant that
/// lives in another process.
struct SimTruthPose {
  float x = 0.0f;      ///< world x [m]
  float y = 0.0f;      ///< world y [m]
  float theta = 0.0f;  ///< world heading [rad], in [-pi, pi] (wrap before encoding)
};

/// Start of a control period (controller -> drivers), sent by the controller first thing in each 10 ms
/// period. No payload: the frame is the header alone (CRC and alive counter; bits 12..63 reserved), and its
/// alive counter is the period's cycle number modulo 16, so a period whose SYNC could not be sent leaves a
/// gap the drivers see as a lost frame.
///
/// Synchronous mode: a driver samples wheel speed, current and encoder count when a SYNC arrives and answers
/// with MotorFeedbackRight/Left whose alive counter equals the counter of that SYNC, so the controller knows
/// which period each sample belongs to. Drivers check the SYNC stream like any other (E2eReceiver): a
/// repeated SYNC is not a new period. Free-running mode (drivers that cannot sample on a frame): the drivers
/// ignore the SYNC and the feedback counter is the driver's own.
struct Sync {};

// ---- Encoders: struct + counter (0..15) -> frame

[[nodiscard]] EncodeStatus encode(const Command& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const MotorCommand& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const MotorFeedback& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const Reference& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const ReferencePose& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const Heartbeat& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const TelemetryPose& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const TelemetryTracking& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const TelemetryIdentPose& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const TelemetryIdentDrive& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const TelemetryClf& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const SimTruthPose& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const Sync& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const TelemetryCycle& m, std::uint8_t counter, const NodeIds& ids,
                                  hal::CanFrame& out);

// ---- Decoders: frame -> struct
// Checks, in order: format (standard id, no RTR), identifier, dlc, CRC, reserved bits, signal values.

[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Command& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, MotorCommand& out,
                                  std::uint8_t& counter);
/// Accepts either wheel's frame and sets out.wheel from the identifier.
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, MotorFeedback& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Reference& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, ReferencePose& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Heartbeat& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryPose& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryTracking& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryIdentPose& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryIdentDrive& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryClf& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, SimTruthPose& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, Sync& out,
                                  std::uint8_t& counter);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, const NodeIds& ids, TelemetryCycle& out,
                                  std::uint8_t& counter);

/// Checks everything a decoder checks before the payload (format, identifier of `kind`, dlc, CRC) and reads
/// the counter when the CRC matched. Useful to validate frames of any kind without decoding them. O(1).
[[nodiscard]] DecodeStatus check_frame(const hal::CanFrame& f, MessageKind kind, const NodeIds& ids,
                                       std::uint8_t& counter);

/// Decodes a frame of any kind into a scratch struct and reports only the status: "would this frame be
/// accepted". kWrongId when identify() gives kUnknown. O(1) (one identify, one decode).
[[nodiscard]] DecodeStatus validate(const hal::CanFrame& f, const NodeIds& ids);

}  // namespace diffbot::protocol
