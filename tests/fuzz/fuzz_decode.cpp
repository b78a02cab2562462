// libFuzzer target for one message decoder, selected at build time (DIFFBOT_FUZZ_MESSAGE, DIFFBOT_FUZZ_KIND).
//
// Input: byte 0 controls the envelope (bit 0: repair the CRC so the payload checks are reached; bit 1:
// extended flag; bit 2: remote flag; bit 3: take the dlc from bits 4..7 instead of 8), bytes 1..8 are the
// data, optional byte 9 XORs the identifier's low byte and optional byte 10 picks other node ids (low nibble:
// controller, high nibble: driver and vision).
//
// Invariants checked on every input:
//  - the status is the one the envelope dictates (format, identifier, dlc, CRC recomputed here
//  independently);
//  - nothing is written on failure; the counter is written exactly when the CRC matched;
//  - an accepted frame holds only finite values within the signal limits, and re-encoding the decoded struct
//    reproduces the frame bit for bit (so decode(encode(decode(x))) == decode(x));
//  - validate() agrees with the typed decoder.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "diffbot/protocol/crc8.hpp"
#include "diffbot/protocol/messages.hpp"

namespace {

using namespace diffbot;
using namespace diffbot::protocol;

#include "fuzz_check.hpp"

bool within(float v, float max) { return std::isfinite(v) && v >= -max && v <= max; }

[[maybe_unused]] bool valid_values(const Command& m) {
  return m.code == CommandCode::kEnable || m.code == CommandCode::kDisable ||
         m.code == CommandCode::kClearFaults || m.code == CommandCode::kEstop;
}
[[maybe_unused]] bool valid_values(const MotorCommand& m) {
  return within(m.u1, kMaxVoltageAnyRange) && within(m.u2, kMaxVoltageAnyRange);
}
[[maybe_unused]] bool valid_values(const MotorFeedback& m) {
  return within(m.wheel_speed, kMaxWheelSpeedAnyRange) && within(m.current, kMaxCurrentAnyRange) &&
         (m.wheel == Wheel::kRight || m.wheel == Wheel::kLeft);
}
[[maybe_unused]] bool valid_values(const Reference& m) {
  return within(m.v, kMaxLinearVelocity) && within(m.omega, kMaxAngularVelocity);
}
template <class Pose>
bool valid_pose(const Pose& m) {
  return within(m.x, kMaxPosition) && within(m.y, kMaxPosition) && within(m.theta, kMaxHeading);
}
[[maybe_unused]] bool valid_values(const ReferencePose& m) { return valid_pose(m); }
[[maybe_unused]] bool valid_values(const TelemetryPose& m) { return valid_pose(m); }
[[maybe_unused]] bool valid_values(const SimTruthPose& m) { return valid_pose(m); }
[[maybe_unused]] bool valid_values(const Heartbeat& m) {
  return static_cast<unsigned>(m.state) <= static_cast<unsigned>(NodeState::kEstop);
}
[[maybe_unused]] bool valid_values(const TelemetryTracking& m) {
  return within(m.e_x, kMaxTrackingPosition) && within(m.e_y, kMaxTrackingPosition) &&
         within(m.e_theta, kMaxTrackingHeading);
}
[[maybe_unused]] bool valid_values(const TelemetryIdentPose& m) {
  return within(m.e_x, kMaxIdentPosition) && within(m.e_y, kMaxIdentPosition) &&
         within(m.e_theta, kMaxIdentHeading);
}
[[maybe_unused]] bool valid_values(const TelemetryIdentDrive& m) {
  return within(m.e_nu1, kMaxIdentWheelSpeed) && within(m.e_nu2, kMaxIdentWheelSpeed) &&
         within(m.e_i1, kMaxIdentCurrent) && within(m.e_i2, kMaxIdentCurrent);
}
[[maybe_unused]] bool valid_values(const Sync&) { return true; }  // no payload: acceptance is the whole check
[[maybe_unused]] bool valid_values(const TelemetryCycle& m) {
  const auto age = [](float a) { return std::isfinite(a) && a >= 0.0f && a <= kMaxCycleAge; };
  return age(m.age_min_ms) && age(m.age_median_ms) && age(m.age_max_ms) && m.late <= kMaxLateCycles;
}  // no payload: acceptance is the whole check
[[maybe_unused]] bool valid_values(const TelemetryClf& m) {
  return within(m.margin, kMaxClfMargin) && std::isfinite(m.lyapunov) && m.lyapunov >= 0.0f &&
         m.lyapunov <= kMaxLyapunov;
}

template <class M>
void run(MessageKind kind, const std::uint8_t* in, std::size_t size) {
  if (size < 1) return;
  const std::uint8_t control = in[0];
  NodeIds ids;
  if (size > 10) {
    ids.controller = static_cast<std::uint8_t>(in[10] & 0x0F);
    ids.driver = static_cast<std::uint8_t>(in[10] >> 4);
    ids.vision = static_cast<std::uint8_t>((in[10] >> 2) & 0x0F);
  }
  // The feedback decoder serves two identifiers: bit 4 of the control byte picks the left wheel's.
  MessageKind target = kind;
  if (kind == MessageKind::kMotorFeedbackRight && (control & 0x10) && !(control & 0x08)) {
    target = MessageKind::kMotorFeedbackLeft;
  }
  hal::CanFrame f;
  f.id = frame_id(target, ids);
  if (size > 9) f.id ^= in[9];
  f.flags = static_cast<std::uint8_t>(((control & 0x02) ? hal::kCanFlagExtended : 0) |
                                      ((control & 0x04) ? hal::kCanFlagRemote : 0));
  f.dlc = (control & 0x08) ? static_cast<std::uint8_t>(control >> 4) : kFrameDlc;
  for (std::size_t i = 0; i < hal::kCanMaxDlc && i + 1 < size; ++i) f.data[i] = in[i + 1];
  if (control & 0x01) f.data[0] = frame_crc(data_id(f.id), f.data);

  M out;
  std::memset(static_cast<void*>(&out), 0xA5, sizeof out);
  unsigned char before[sizeof(M)];
  std::memcpy(before, &out, sizeof out);
  std::uint8_t counter = 0xEE;
  const DecodeStatus s = decode(f, ids, out, counter);

  // The envelope decides the first failing check.
  std::uint8_t covered[9] = {static_cast<std::uint8_t>(data_id(f.id) & 0xFF),
                             static_cast<std::uint8_t>(data_id(f.id) >> 8)};
  for (int i = 1; i < 8; ++i) covered[i + 1] = f.data[static_cast<std::size_t>(i)];
  const bool crc_matches = crc8_j1850(covered, sizeof covered) == f.data[0];
  const bool id_matches =
      f.id == frame_id(kind, ids) ||
      (kind == MessageKind::kMotorFeedbackRight && f.id == frame_id(MessageKind::kMotorFeedbackLeft, ids));
  if (f.flags != 0) {
    DIFFBOT_CHECK(s == DecodeStatus::kWrongFormat);
  } else if (!id_matches) {
    DIFFBOT_CHECK(s == DecodeStatus::kWrongId);
  } else if (f.dlc != kFrameDlc) {
    DIFFBOT_CHECK(s == DecodeStatus::kWrongDlc);
  } else if (!crc_matches) {
    DIFFBOT_CHECK(s == DecodeStatus::kWrongCrc);
  } else {
    DIFFBOT_CHECK(passed_crc(s));
  }
  DIFFBOT_CHECK(passed_crc(s) ? counter == (f.data[1] & 0x0F) : counter == 0xEE);

  if (s != DecodeStatus::kOk) {
    DIFFBOT_CHECK(std::memcmp(before, &out, sizeof out) == 0);
    // Another message's identifier may well hold a valid frame of that message; this decoder's may not.
    if (id_matches) DIFFBOT_CHECK(validate(f, ids) == s);
    return;
  }
  DIFFBOT_CHECK(valid_values(out));
  DIFFBOT_CHECK(validate(f, ids) == DecodeStatus::kOk);
  hal::CanFrame again;
  DIFFBOT_CHECK(encode(out, counter, ids, again) == EncodeStatus::kOk);
  DIFFBOT_CHECK(again.id == f.id && again.dlc == f.dlc && again.flags == f.flags);
  DIFFBOT_CHECK(again.data == f.data);
  M twice;
  std::uint8_t counter_twice = 0;
  DIFFBOT_CHECK(decode(again, ids, twice, counter_twice) == DecodeStatus::kOk);
  hal::CanFrame thrice;
  DIFFBOT_CHECK(encode(twice, counter_twice, ids, thrice) == EncodeStatus::kOk && thrice.data == f.data);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  run<DIFFBOT_FUZZ_MESSAGE>(MessageKind::DIFFBOT_FUZZ_KIND, data, size);
  return 0;
}
