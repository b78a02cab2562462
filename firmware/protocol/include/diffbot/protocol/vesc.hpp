#pragma once
/// The VESC motor controller's CAN frames that the task uses (VESC firmware, "VESC" CAN mode), as structs in
/// SI units with an encoder and a decoder each. firmware/protocol/vesc.dbc describes the same frames.
///
/// Frame format (vedderb/bldc, comm/comm_can.c and documentation/comm_can.md): 29-bit extended identifier,
/// bits 15..8 the packet id, bits 7..0 the VESC's controller id (255 addresses every VESC), bits 28..16 zero.
/// Payloads are big-endian (Motorola) signed integers with a fixed scale. There is no CRC and no counter:
/// the receiver's plausibility checks (app/vesc_drives.hpp) take the place of the E2E checks.
///
///   SET_DUTY    0  int32 duty x 1e5               (-1..1)
///   SET_CURRENT 1  int32 motor current x 1e3 [A]   (the 4-byte form; the 6-byte form adds an off delay)
///   STATUS      9  int32 ERPM, int16 motor current x 10 [A], int16 duty x 1000
///   STATUS_4   16  int16 FET and motor temperature x 10 [degC], int16 input current x 10 [A],
///                  int16 PID position x 50 [deg]
///   STATUS_5   27  int32 tachometer [1/6 electrical revolution], int16 input voltage x 10 [V], 2 bytes
///                  reserved (sent as zero by current firmware; older firmware sends dlc 6)
///
/// Contract: every function is O(1), allocation-free, non-blocking, reentrant and never throws. Encoders
/// write `out` only on kOk; decoders write `out` only on kOk.

#include <cstdint>

#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::protocol::vesc {

enum class Packet : std::uint8_t {
  kSetDuty = 0,
  kSetCurrent = 1,
  kSetCurrentBrake = 2,
  kSetRpm = 3,
  kStatus = 9,
  kStatus4 = 16,
  kStatus5 = 27,
};

inline constexpr std::uint8_t kBroadcastId = 255;
/// The largest duty command the encoder accepts (the VESC clamps further to its configured maximum).
inline constexpr float kMaxDuty = 1.0f;
/// SET_CURRENT's int32 in mA: the encoder refuses what does not fit.
inline constexpr float kMaxCommandCurrent = 2.0e6f;

/// The frame identifier of a packet for one VESC (extended, 29 bits).
[[nodiscard]] constexpr std::uint32_t frame_id(Packet p, std::uint8_t controller_id) {
  return (static_cast<std::uint32_t>(p) << 8) | controller_id;
}

/// Splits an identifier into packet and controller id. false: a standard or remote frame, or bits 28..16 set
/// (not a VESC frame).
[[nodiscard]] constexpr bool parse_id(const hal::CanFrame& f, std::uint8_t& packet,
                                      std::uint8_t& controller_id) {
  if ((f.flags & hal::kCanFlagExtended) == 0 || (f.flags & hal::kCanFlagRemote) != 0) return false;
  if (f.id > 0xFFFFu) return false;
  packet = static_cast<std::uint8_t>(f.id >> 8);
  controller_id = static_cast<std::uint8_t>(f.id & 0xFFu);
  return true;
}

struct SetDuty {
  float duty = 0.0f;  ///< -1..1
};

struct SetCurrent {
  float current = 0.0f;  ///< motor current [A]
};

struct Status {
  std::int32_t erpm = 0;  ///< electrical revolutions per minute (mechanical rpm x pole pairs)
  float current = 0.0f;   ///< motor current [A], 0.1 A steps
  float duty = 0.0f;      ///< duty cycle now, 0.001 steps
};

struct Status4 {
  float temp_fet = 0.0f;    ///< [degC]
  float temp_motor = 0.0f;  ///< [degC]
  float current_in = 0.0f;  ///< input (battery) current [A]
  float pid_pos = 0.0f;     ///< [deg]
};

struct Status5 {
  std::int32_t tachometer = 0;  ///< [1/6 electrical revolution], wraps as int32
  float input_voltage = 0.0f;   ///< [V], 0.1 V steps
};

/// Commands for VESC `controller_id` (0..255; 255 = every VESC). kNotFinite/kOutOfRange name a bad value.
[[nodiscard]] EncodeStatus encode(const SetDuty& m, std::uint8_t controller_id, hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const SetCurrent& m, std::uint8_t controller_id, hal::CanFrame& out);
/// Status frames (the drive emulator sends them). Values beyond their integer's range, and a STATUS duty
/// beyond +-1 (which the decoder rejects), are kOutOfRange.
[[nodiscard]] EncodeStatus encode(const Status& m, std::uint8_t controller_id, hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const Status4& m, std::uint8_t controller_id, hal::CanFrame& out);
[[nodiscard]] EncodeStatus encode(const Status5& m, std::uint8_t controller_id, hal::CanFrame& out);

/// Decoders: kWrongFormat for a standard or remote frame, kWrongId for another packet or VESC (a command for
/// the broadcast id 255 is every VESC's), kWrongDlc for a short frame, kOutOfRange for a duty beyond +-1.
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, std::uint8_t controller_id, SetDuty& out);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, std::uint8_t controller_id, SetCurrent& out);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, std::uint8_t controller_id, Status& out);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, std::uint8_t controller_id, Status4& out);
[[nodiscard]] DecodeStatus decode(const hal::CanFrame& f, std::uint8_t controller_id, Status5& out);

}  // namespace diffbot::protocol::vesc
