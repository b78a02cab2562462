// libFuzzer target for the five VESC decoders (diffbot/protocol/vesc.hpp): every input is one frame given to
// each decoder in turn.
//
// Input: byte 0 controls the envelope (bit 0: standard instead of extended frame; bit 1: remote flag; bit 2:
// take the dlc from bits 4..7, up to 15, instead of 8; bit 3: set identifier bits 16..28 from bytes 12..13),
// byte 1 is the packet id, byte 2 the frame's controller id, byte 3 the receiver's controller id, bytes 4..11
// the data.
//
// Invariants checked for every decoder on every input:
//  - the status is the one the frame dictates, worked out here independently (format, identifier with the
//    broadcast id for commands only, dlc, duty range);
//  - parse_id() agrees with the format and identifier checks;
//  - nothing is written on failure;
//  - an accepted frame holds finite values (a duty within +-1); re-encoding it gives the frame's identifier
//    and the same payload bytes wherever the decoded float is exact, and decoding that frame gives the same
//    struct bit for bit (decode(encode(decode(x))) == decode(x)). A SET_CURRENT beyond kMaxCommandCurrent,
//    which the decoder takes as it is, is the one value the encoder refuses.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <type_traits>

#include "diffbot/protocol/vesc.hpp"

namespace {

using namespace diffbot;
using namespace diffbot::protocol;
using namespace diffbot::protocol::vesc;

#include "fuzz_check.hpp"

std::int32_t i32(const hal::CanFrame& f, std::size_t at) {
  return static_cast<std::int32_t>((std::uint32_t{f.data[at]} << 24) | (std::uint32_t{f.data[at + 1]} << 16) |
                                   (std::uint32_t{f.data[at + 2]} << 8) | std::uint32_t{f.data[at + 3]});
}
std::int16_t i16(const hal::CanFrame& f, std::size_t at) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>((f.data[at] << 8) | f.data[at + 1]));
}

struct Traits {
  Packet packet;
  std::uint8_t min_dlc;
  bool command;
  std::size_t exact_bytes;  ///< payload bytes re-encoding must reproduce when the decoded floats are exact
};

constexpr Traits traits(const SetDuty*) { return {Packet::kSetDuty, 4, true, 4}; }
constexpr Traits traits(const SetCurrent*) { return {Packet::kSetCurrent, 4, true, 4}; }
constexpr Traits traits(const Status*) { return {Packet::kStatus, 8, false, 8}; }
constexpr Traits traits(const Status4*) { return {Packet::kStatus4, 8, false, 8}; }
constexpr Traits traits(const Status5*) { return {Packet::kStatus5, 6, false, 6}; }

// The payload checks beyond the envelope: a duty beyond +-1.
bool payload_ok(const SetDuty*, const hal::CanFrame& f) {
  const std::int32_t raw = i32(f, 0);
  return raw >= -100000 && raw <= 100000;
}
bool payload_ok(const Status*, const hal::CanFrame& f) {
  const std::int16_t raw = i16(f, 6);
  return raw >= -1000 && raw <= 1000;
}
bool payload_ok(const void*, const hal::CanFrame&) { return true; }

bool finite_values(const SetDuty& m) { return std::isfinite(m.duty) && std::fabs(m.duty) <= kMaxDuty; }
bool finite_values(const SetCurrent& m) { return std::isfinite(m.current); }
bool finite_values(const Status& m) {
  return std::isfinite(m.current) && std::isfinite(m.duty) && std::fabs(m.duty) <= kMaxDuty;
}
bool finite_values(const Status4& m) {
  return std::isfinite(m.temp_fet) && std::isfinite(m.temp_motor) && std::isfinite(m.current_in) &&
         std::isfinite(m.pid_pos);
}
bool finite_values(const Status5& m) { return std::isfinite(m.input_voltage); }

// The decoded float is within half a raw step of raw / scale (so re-encoding gives the raw value back) while
// its spacing is below the step: for every signal but SET_CURRENT beyond 2^14 A, where floats are 1/512 A
// apart and the mA steps no longer fit.
bool exact(const SetCurrent*, const hal::CanFrame& f) {
  const std::int32_t raw = i32(f, 0);
  return raw > -16384000 && raw < 16384000;
}
bool exact(const void*, const hal::CanFrame&) { return true; }

template <class M>
void run(const hal::CanFrame& f, std::uint8_t receiver) {
  const Traits t = traits(static_cast<const M*>(nullptr));
  M out;
  std::memset(static_cast<void*>(&out), 0xA5, sizeof out);
  unsigned char before[sizeof(M)];
  std::memcpy(before, &out, sizeof out);
  const DecodeStatus s = decode(f, receiver, out);

  const bool format_ok = (f.flags & hal::kCanFlagExtended) != 0 && (f.flags & hal::kCanFlagRemote) == 0;
  const bool vesc_id = f.id <= 0xFFFFu;
  const auto packet = static_cast<std::uint8_t>(f.id >> 8);
  const auto sender = static_cast<std::uint8_t>(f.id & 0xFFu);
  const bool id_ok = vesc_id && packet == static_cast<std::uint8_t>(t.packet) &&
                     (sender == receiver || (t.command && sender == kBroadcastId));
  std::uint8_t parsed_packet = 0, parsed_id = 0;
  DIFFBOT_CHECK(parse_id(f, parsed_packet, parsed_id) == (format_ok && vesc_id));
  if (!format_ok) {
    DIFFBOT_CHECK(s == DecodeStatus::kWrongFormat);
  } else if (!id_ok) {
    DIFFBOT_CHECK(s == DecodeStatus::kWrongId);
  } else if (f.dlc < t.min_dlc || f.dlc > hal::kCanMaxDlc) {
    DIFFBOT_CHECK(s == DecodeStatus::kWrongDlc);
  } else if (!payload_ok(static_cast<const M*>(nullptr), f)) {
    DIFFBOT_CHECK(s == DecodeStatus::kOutOfRange);
  } else {
    DIFFBOT_CHECK(s == DecodeStatus::kOk);
  }
  if (s != DecodeStatus::kOk) {
    DIFFBOT_CHECK(std::memcmp(before, &out, sizeof out) == 0);
    return;
  }

  DIFFBOT_CHECK(finite_values(out));
  hal::CanFrame again;
  const EncodeStatus e = encode(out, sender, again);
  if constexpr (std::is_same_v<M, SetCurrent>) {
    if (std::fabs(out.current) > kMaxCommandCurrent) {
      DIFFBOT_CHECK(e == EncodeStatus::kOutOfRange);
      return;
    }
  }
  DIFFBOT_CHECK(e == EncodeStatus::kOk);
  DIFFBOT_CHECK(again.id == f.id && again.flags == hal::kCanFlagExtended);
  DIFFBOT_CHECK(again.dlc == (t.command ? 4 : 8));
  if (exact(static_cast<const M*>(nullptr), f)) {
    DIFFBOT_CHECK(std::memcmp(again.data.data(), f.data.data(), t.exact_bytes) == 0);
  }
  for (std::size_t i = t.exact_bytes; i < again.dlc; ++i) DIFFBOT_CHECK(again.data[i] == 0);  // reserved
  M twice;
  DIFFBOT_CHECK(decode(again, receiver, twice) == DecodeStatus::kOk);
  DIFFBOT_CHECK(std::memcmp(&twice, &out, sizeof out) == 0);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 4) return 0;
  const std::uint8_t control = data[0];
  hal::CanFrame f;
  f.id = (std::uint32_t{data[1]} << 8) | data[2];
  if ((control & 0x08) && size > 13) {
    f.id |= ((std::uint32_t{data[12]} << 8 | data[13]) & 0x1FFFu) << 16;
  }
  f.flags = static_cast<std::uint8_t>(((control & 0x01) ? 0 : hal::kCanFlagExtended) |
                                      ((control & 0x02) ? hal::kCanFlagRemote : 0));
  f.dlc = (control & 0x04) ? static_cast<std::uint8_t>(control >> 4) : hal::kCanMaxDlc;
  for (std::size_t i = 0; i < hal::kCanMaxDlc && i + 4 < size; ++i) f.data[i] = data[i + 4];
  const std::uint8_t receiver = data[3];
  run<SetDuty>(f, receiver);
  run<SetCurrent>(f, receiver);
  run<Status>(f, receiver);
  run<Status4>(f, receiver);
  run<Status5>(f, receiver);
  return 0;
}
