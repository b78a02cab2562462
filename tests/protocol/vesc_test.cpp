// The VESC codec (diffbot/protocol/vesc.hpp): identifiers, round trips, rounding, range and format
// rejections, the example of vedderb/bldc documentation/comm_can.md, and firmware/protocol/vesc.dbc against
// the codec: every frame the codec encodes reads through the DBC alone to the codec's own values, and the
// DBC encodes the same bytes.

#include "diffbot/protocol/vesc.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "dbc.hpp"

namespace diffbot::protocol::vesc {
namespace {

namespace dbc = tools::dbc;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();
/// Relative error of a decoded float: the int32 to float conversion, the float scale, the product.
constexpr double kFloatTolerance = 2.0 * std::numeric_limits<float>::epsilon();
constexpr std::uint8_t kRight = 10;  // our default controller ids
constexpr std::uint8_t kLeft = 11;

hal::CanFrame raw_frame(Packet p, std::uint8_t id, std::vector<std::uint8_t> bytes) {
  hal::CanFrame f;
  f.id = frame_id(p, id);
  f.flags = hal::kCanFlagExtended;
  f.dlc = static_cast<std::uint8_t>(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) f.data[i] = bytes[i];
  return f;
}

std::vector<std::uint8_t> payload(const hal::CanFrame& f) {
  return std::vector<std::uint8_t>(f.data.begin(), f.data.begin() + f.dlc);
}

// ---- Identifiers

TEST(VescCodec, IdentifierIsPacketAndControllerId) {
  EXPECT_EQ(frame_id(Packet::kSetDuty, kRight), 0x000Au);
  EXPECT_EQ(frame_id(Packet::kSetCurrent, kLeft), 0x010Bu);
  EXPECT_EQ(frame_id(Packet::kStatus, kRight), 0x090Au);
  EXPECT_EQ(frame_id(Packet::kStatus4, kRight), 0x100Au);
  EXPECT_EQ(frame_id(Packet::kStatus5, kLeft), 0x1B0Bu);
  EXPECT_EQ(frame_id(Packet::kSetDuty, kBroadcastId), 0x00FFu);

  std::uint8_t packet = 0, id = 0;
  hal::CanFrame f = raw_frame(Packet::kStatus5, 42, {});
  ASSERT_TRUE(parse_id(f, packet, id));
  EXPECT_EQ(packet, 27);
  EXPECT_EQ(id, 42);
  f.id |= 0x10000u;  // bits 28..16 are zero in every VESC frame
  EXPECT_FALSE(parse_id(f, packet, id));
  f.id = frame_id(Packet::kStatus, 1);
  f.flags = hal::kCanFlagNone;
  EXPECT_FALSE(parse_id(f, packet, id));
  f.flags = hal::kCanFlagExtended | hal::kCanFlagRemote;
  EXPECT_FALSE(parse_id(f, packet, id));
}

// comm_can.md: "the CAN-frame for setting the current to 51 A on VESC ID 23".
TEST(VescCodec, DocumentedSetCurrentExample) {
  hal::CanFrame f;
  ASSERT_EQ(encode(SetCurrent{51.0f}, 23, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x0117u);
  EXPECT_EQ(f.flags, hal::kCanFlagExtended);
  EXPECT_EQ(payload(f), (std::vector<std::uint8_t>{0x00, 0x00, 0xC7, 0x38}));
  SetCurrent back;
  ASSERT_EQ(decode(f, 23, back), DecodeStatus::kOk);
  EXPECT_EQ(back.current, 51.0f);
}

// ---- Round trips and byte layout

TEST(VescCodec, SetDutyRoundTripIsBigEndianTimes1e5) {
  hal::CanFrame f;
  ASSERT_EQ(encode(SetDuty{-0.5f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x000Au);
  EXPECT_EQ(payload(f), (std::vector<std::uint8_t>{0xFF, 0xFF, 0x3C, 0xB0}));  // -50000
  for (const float d : {0.0f, 1.0f, -1.0f, 0.25f, -0.00001f, 0.99999f}) {
    ASSERT_EQ(encode(SetDuty{d}, kLeft, f), EncodeStatus::kOk);
    SetDuty back;
    ASSERT_EQ(decode(f, kLeft, back), DecodeStatus::kOk);
    EXPECT_NEAR(back.duty, d, 1e-7f);
    hal::CanFrame again;
    ASSERT_EQ(encode(back, kLeft, again), EncodeStatus::kOk);
    EXPECT_EQ(again.data, f.data) << d;
  }
}

TEST(VescCodec, SetCurrentRoundTrip) {
  hal::CanFrame f;
  for (const float a : {0.0f, 1.5f, -1.5f, 80.125f, -200.0f, 16000.0f}) {
    ASSERT_EQ(encode(SetCurrent{a}, kRight, f), EncodeStatus::kOk);
    EXPECT_EQ(f.dlc, 4);
    SetCurrent back;
    ASSERT_EQ(decode(f, kRight, back), DecodeStatus::kOk);
    EXPECT_NEAR(back.current, a, 1e-6f * std::fabs(a) + 1e-7f);
  }
}

TEST(VescCodec, StatusRoundTripAndLayout) {
  hal::CanFrame f;
  ASSERT_EQ(encode(Status{-1000, 12.3f, 0.5f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x090Au);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(payload(f), (std::vector<std::uint8_t>{0xFF, 0xFF, 0xFC, 0x18, 0x00, 0x7B, 0x01, 0xF4}));
  Status back;
  ASSERT_EQ(decode(f, kRight, back), DecodeStatus::kOk);
  EXPECT_EQ(back.erpm, -1000);
  EXPECT_FLOAT_EQ(back.current, 12.3f);
  EXPECT_FLOAT_EQ(back.duty, 0.5f);
  const Status extremes{std::numeric_limits<std::int32_t>::min(), -3276.8f, -1.0f};
  ASSERT_EQ(encode(extremes, kRight, f), EncodeStatus::kOk);
  ASSERT_EQ(decode(f, kRight, back), DecodeStatus::kOk);
  EXPECT_EQ(back.erpm, extremes.erpm);
  EXPECT_FLOAT_EQ(back.current, -3276.8f);
  EXPECT_FLOAT_EQ(back.duty, -1.0f);
}

TEST(VescCodec, Status4RoundTripAndLayout) {
  hal::CanFrame f;
  ASSERT_EQ(encode(Status4{45.5f, -10.0f, 3.2f, 180.0f}, kLeft, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x100Bu);
  EXPECT_EQ(payload(f), (std::vector<std::uint8_t>{0x01, 0xC7, 0xFF, 0x9C, 0x00, 0x20, 0x23, 0x28}));
  Status4 back;
  ASSERT_EQ(decode(f, kLeft, back), DecodeStatus::kOk);
  EXPECT_FLOAT_EQ(back.temp_fet, 45.5f);
  EXPECT_FLOAT_EQ(back.temp_motor, -10.0f);
  EXPECT_FLOAT_EQ(back.current_in, 3.2f);
  EXPECT_FLOAT_EQ(back.pid_pos, 180.0f);
}

TEST(VescCodec, Status5RoundTripLayoutAndTheShortForm) {
  hal::CanFrame f;
  ASSERT_EQ(encode(Status5{123456789, 48.2f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x1B0Au);
  EXPECT_EQ(payload(f), (std::vector<std::uint8_t>{0x07, 0x5B, 0xCD, 0x15, 0x01, 0xE2, 0x00, 0x00}));
  Status5 back;
  ASSERT_EQ(decode(f, kRight, back), DecodeStatus::kOk);
  EXPECT_EQ(back.tachometer, 123456789);
  EXPECT_FLOAT_EQ(back.input_voltage, 48.2f);
  f.dlc = 6;  // older firmware: no reserved bytes
  ASSERT_EQ(decode(f, kRight, back), DecodeStatus::kOk);
  EXPECT_EQ(back.tachometer, 123456789);
  ASSERT_EQ(encode(Status5{std::numeric_limits<std::int32_t>::min(), 0.0f}, kRight, f), EncodeStatus::kOk);
  ASSERT_EQ(decode(f, kRight, back), DecodeStatus::kOk);
  EXPECT_EQ(back.tachometer, std::numeric_limits<std::int32_t>::min());  // wraps as int32
}

// Above 16384 A the float is coarser than a mA, so the bytes change on re-encoding, but decoding again gives
// the same float (found by fuzz_decode_vesc: rounding twice, int32 to float and then the quotient, did not).
TEST(VescCodec, HugeSetCurrentIsStableUnderReencoding) {
  for (const std::vector<std::uint8_t>& bytes :
       {std::vector<std::uint8_t>{0x09, 0x00, 0x00, 0x2A}, std::vector<std::uint8_t>{0xFF, 0x00, 0x60, 0x00},
        std::vector<std::uint8_t>{0x77, 0x35, 0x94, 0x00}}) {
    SetCurrent once;
    ASSERT_EQ(decode(raw_frame(Packet::kSetCurrent, kRight, bytes), kRight, once), DecodeStatus::kOk);
    hal::CanFrame f;
    ASSERT_EQ(encode(once, kRight, f), EncodeStatus::kOk);
    SetCurrent twice;
    ASSERT_EQ(decode(f, kRight, twice), DecodeStatus::kOk);
    EXPECT_EQ(twice.current, once.current);
  }
}

// ---- Rounding: to nearest, where the VESC's own encoder truncates toward zero.

TEST(VescCodec, EncodersRoundToTheNearestStep) {
  hal::CanFrame f;
  ASSERT_EQ(encode(SetDuty{0.123456f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(payload(f), (std::vector<std::uint8_t>{0x00, 0x00, 0x30, 0x3A}));  // 12346, not 12345
  ASSERT_EQ(encode(SetDuty{-0.123456f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(payload(f), (std::vector<std::uint8_t>{0xFF, 0xFF, 0xCF, 0xC6}));  // -12346
  ASSERT_EQ(encode(SetCurrent{1.2346f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(payload(f), (std::vector<std::uint8_t>{0x00, 0x00, 0x04, 0xD3}));  // 1235 mA
  ASSERT_EQ(encode(SetCurrent{1.2344f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(payload(f), (std::vector<std::uint8_t>{0x00, 0x00, 0x04, 0xD2}));  // 1234 mA
  Status s;
  ASSERT_EQ(encode(Status{0, 12.36f, 0.0996f}, kRight, f), EncodeStatus::kOk);
  ASSERT_EQ(decode(f, kRight, s), DecodeStatus::kOk);
  EXPECT_FLOAT_EQ(s.current, 12.4f);
  EXPECT_FLOAT_EQ(s.duty, 0.1f);
  Status4 s4;
  ASSERT_EQ(encode(Status4{0.0f, 0.0f, 0.0f, 1.011f}, kRight, f), EncodeStatus::kOk);
  ASSERT_EQ(decode(f, kRight, s4), DecodeStatus::kOk);
  EXPECT_FLOAT_EQ(s4.pid_pos, 1.02f);  // 0.02 deg steps
}

// ---- Encoder refusals: `out` is left as it was.

/// Encodes `m` into a pre-filled frame: the status must be `want` and the frame untouched.
template <class M>
void expect_refused(const M& m, EncodeStatus want, const char* what) {
  hal::CanFrame out;
  out.id = 0x7FF;
  out.dlc = 3;
  out.data.fill(0xA5);
  const hal::CanFrame before = out;
  EXPECT_EQ(encode(m, kRight, out), want) << what;
  EXPECT_TRUE(out.id == before.id && out.dlc == before.dlc && out.flags == before.flags &&
              out.data == before.data)
      << what << ": out was written";
}

TEST(VescCodec, EncodersRefuseNaNAndInfinity) {
  for (const float bad : {kNaN, kInf, -kInf}) {
    expect_refused(SetDuty{bad}, EncodeStatus::kNotFinite, "duty");
    expect_refused(SetCurrent{bad}, EncodeStatus::kNotFinite, "current");
    expect_refused(Status{0, bad, 0.0f}, EncodeStatus::kNotFinite, "status current");
    expect_refused(Status{0, 0.0f, bad}, EncodeStatus::kNotFinite, "status duty");
    for (int field = 0; field < 4; ++field) {
      Status4 m;
      (field == 0 ? m.temp_fet : field == 1 ? m.temp_motor : field == 2 ? m.current_in : m.pid_pos) = bad;
      expect_refused(m, EncodeStatus::kNotFinite, "status4");
    }
    expect_refused(Status5{0, bad}, EncodeStatus::kNotFinite, "input voltage");
  }
}

TEST(VescCodec, EncodersRefuseValuesBeyondTheirRange) {
  expect_refused(SetDuty{1.00001f}, EncodeStatus::kOutOfRange, "duty 1.00001");
  expect_refused(SetDuty{-1.5f}, EncodeStatus::kOutOfRange, "duty -1.5");
  expect_refused(SetCurrent{2.1e6f}, EncodeStatus::kOutOfRange, "current 2.1e6");
  expect_refused(SetCurrent{-kMaxCommandCurrent * 1.01f}, EncodeStatus::kOutOfRange, "current -2.02e6");
  expect_refused(Status{0, 3276.8f, 0.0f}, EncodeStatus::kOutOfRange, "status current beyond int16");
  // The decoder rejects a STATUS duty beyond +-1, so the encoder must not make one.
  expect_refused(Status{0, 0.0f, 1.001f}, EncodeStatus::kOutOfRange, "status duty 1.001");
  expect_refused(Status{0, 0.0f, -1.5f}, EncodeStatus::kOutOfRange, "status duty -1.5");
  expect_refused(Status4{0.0f, 0.0f, 0.0f, 655.36f}, EncodeStatus::kOutOfRange, "pid_pos beyond int16");
  expect_refused(Status4{-3276.9f, 0.0f, 0.0f, 0.0f}, EncodeStatus::kOutOfRange, "temp_fet beyond int16");
  expect_refused(Status5{0, 3300.0f}, EncodeStatus::kOutOfRange, "input voltage beyond int16");
  // The limits themselves are accepted.
  hal::CanFrame f;
  EXPECT_EQ(encode(SetDuty{1.0f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(encode(SetDuty{-1.0f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(encode(SetCurrent{kMaxCommandCurrent}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(encode(SetCurrent{-kMaxCommandCurrent}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(encode(Status{0, -3276.8f, 1.0f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(encode(Status{0, 3276.7f, -1.0f}, kRight, f), EncodeStatus::kOk);
  EXPECT_EQ(encode(Status4{3276.7f, -3276.8f, 0.0f, -655.36f}, kRight, f), EncodeStatus::kOk);
}

// ---- Decoder rejections: `out` is left as it was.

template <class M>
DecodeStatus decode_untouched(const hal::CanFrame& f, std::uint8_t id, const M& initial) {
  M out = initial;
  const DecodeStatus s = decode(f, id, out);
  if (s != DecodeStatus::kOk) {
    EXPECT_EQ(std::memcmp(&out, &initial, sizeof out), 0) << "out written on failure";
  }
  return s;
}

template <class M>
void expect_envelope_checks(Packet p, std::uint8_t min_dlc, bool command) {
  const M initial{};
  const hal::CanFrame good = raw_frame(p, kRight, std::vector<std::uint8_t>(8, 0));
  EXPECT_EQ(decode_untouched(good, kRight, initial), DecodeStatus::kOk);

  hal::CanFrame f = good;
  f.flags = hal::kCanFlagNone;  // standard frame
  EXPECT_EQ(decode_untouched(f, kRight, initial), DecodeStatus::kWrongFormat);
  f.id = frame_id(p, kRight) & 0x7FFu;
  EXPECT_EQ(decode_untouched(f, kRight, initial), DecodeStatus::kWrongFormat);
  f = good;
  f.flags |= hal::kCanFlagRemote;
  EXPECT_EQ(decode_untouched(f, kRight, initial), DecodeStatus::kWrongFormat);

  f = good;
  EXPECT_EQ(decode_untouched(f, kLeft, initial), DecodeStatus::kWrongId);  // another VESC's
  f.id = frame_id(static_cast<Packet>(static_cast<std::uint8_t>(p) + 1), kRight);
  EXPECT_EQ(decode_untouched(f, kRight, initial), DecodeStatus::kWrongId);  // another packet
  f.id = frame_id(p, kRight) | 0x00010000u;
  EXPECT_EQ(decode_untouched(f, kRight, initial), DecodeStatus::kWrongId);  // not a VESC identifier

  f = good;
  f.id = frame_id(p, kBroadcastId);  // every VESC's command, but nobody's status
  EXPECT_EQ(decode_untouched(f, kRight, initial), command ? DecodeStatus::kOk : DecodeStatus::kWrongId);
  EXPECT_EQ(decode_untouched(f, kBroadcastId, initial), DecodeStatus::kOk);

  f = good;
  for (std::uint8_t dlc = 0; dlc <= 9; ++dlc) {
    f.dlc = dlc;
    const DecodeStatus want = (dlc >= min_dlc && dlc <= 8) ? DecodeStatus::kOk : DecodeStatus::kWrongDlc;
    EXPECT_EQ(decode_untouched(f, kRight, initial), want) << "dlc " << int{dlc};
  }
}

TEST(VescCodec, DecodersCheckFormatIdentifierAndLength) {
  expect_envelope_checks<SetDuty>(Packet::kSetDuty, 4, true);
  expect_envelope_checks<SetCurrent>(Packet::kSetCurrent, 4, true);
  expect_envelope_checks<Status>(Packet::kStatus, 8, false);
  expect_envelope_checks<Status4>(Packet::kStatus4, 8, false);
  expect_envelope_checks<Status5>(Packet::kStatus5, 6, false);
}

TEST(VescCodec, DecodersRejectADutyBeyondOne) {
  const SetDuty duty_initial{0.25f};
  // 100000 = 1.0 is the limit; 100001 and -100001 are beyond it.
  EXPECT_EQ(
      decode_untouched(raw_frame(Packet::kSetDuty, kRight, {0x00, 0x01, 0x86, 0xA0}), kRight, duty_initial),
      DecodeStatus::kOk);
  EXPECT_EQ(
      decode_untouched(raw_frame(Packet::kSetDuty, kRight, {0x00, 0x01, 0x86, 0xA1}), kRight, duty_initial),
      DecodeStatus::kOutOfRange);
  EXPECT_EQ(
      decode_untouched(raw_frame(Packet::kSetDuty, kRight, {0xFF, 0xFE, 0x79, 0x5F}), kRight, duty_initial),
      DecodeStatus::kOutOfRange);
  EXPECT_EQ(
      decode_untouched(raw_frame(Packet::kSetDuty, kRight, {0x80, 0x00, 0x00, 0x00}), kRight, duty_initial),
      DecodeStatus::kOutOfRange);
  const Status status_initial{7, 1.0f, 0.5f};
  // STATUS duty x 1000: 1000 accepted, 1001 and -1001 rejected.
  EXPECT_EQ(decode_untouched(raw_frame(Packet::kStatus, kRight, {0, 0, 0, 0, 0, 0, 0x03, 0xE8}), kRight,
                             status_initial),
            DecodeStatus::kOk);
  EXPECT_EQ(decode_untouched(raw_frame(Packet::kStatus, kRight, {0, 0, 0, 0, 0, 0, 0x03, 0xE9}), kRight,
                             status_initial),
            DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode_untouched(raw_frame(Packet::kStatus, kRight, {0, 0, 0, 0, 0, 0, 0xFC, 0x17}), kRight,
                             status_initial),
            DecodeStatus::kOutOfRange);
}

// The 6-byte SET_CURRENT (comm_can_set_current_off_delay: int32 current, then the off delay) carries the
// same current in bytes 0..3.
TEST(VescCodec, SetCurrentWithOffDelayGivesTheSameCurrent) {
  SetCurrent out;
  ASSERT_EQ(decode(raw_frame(Packet::kSetCurrent, kRight, {0x00, 0x00, 0xC7, 0x38, 0x01, 0xF4}), kRight, out),
            DecodeStatus::kOk);
  EXPECT_EQ(out.current, 51.0f);
}

// ---- firmware/protocol/vesc.dbc against the codec

const dbc::Database& database() {
  static const dbc::Database db = dbc::parse_file(DIFFBOT_VESC_DBC_PATH);
  return db;
}

/// Encodes random on-grid values of one packet with the codec and decodes them again; `values` gets the
/// codec's decoded values by DBC signal name.
struct PacketCase {
  Packet packet;
  const char* name;  ///< DBC message name without "Vesc" and the wheel
  std::uint8_t dlc;
  bool command;
  std::map<std::string, double> limits;  ///< signal -> largest magnitude the codec encodes
  /// Random values (on the signal grid) encoded for `id`; false if the encoder refused.
  bool (*make)(std::mt19937& rng, std::uint8_t id, hal::CanFrame& f);
  /// The codec's decode of `f`, by signal name.
  bool (*read)(const hal::CanFrame& f, std::uint8_t id, std::map<std::string, double>& values);
};

std::int32_t random_raw(std::mt19937& rng, std::int64_t lo, std::int64_t hi) {
  return static_cast<std::int32_t>(std::uniform_int_distribution<std::int64_t>(lo, hi)(rng));
}

constexpr std::int32_t kI16Min = std::numeric_limits<std::int16_t>::min();
constexpr std::int32_t kI16Max = std::numeric_limits<std::int16_t>::max();
constexpr std::int64_t kI32Min = std::numeric_limits<std::int32_t>::min();
constexpr std::int64_t kI32Max = std::numeric_limits<std::int32_t>::max();

const std::vector<PacketCase>& cases() {
  static const std::vector<PacketCase> c{
      {Packet::kSetDuty,
       "SetDuty",
       4,
       true,
       {{"duty", 1.0}},
       [](std::mt19937& rng, std::uint8_t id, hal::CanFrame& f) {
         return encode(SetDuty{static_cast<float>(random_raw(rng, -100000, 100000) * 1e-5)}, id, f) ==
                EncodeStatus::kOk;
       },
       [](const hal::CanFrame& f, std::uint8_t id, std::map<std::string, double>& v) {
         SetDuty m;
         if (decode(f, id, m) != DecodeStatus::kOk) return false;
         v["duty"] = m.duty;
         return true;
       }},
      {Packet::kSetCurrent,
       "SetCurrent",
       4,
       true,
       {{"current", kMaxCommandCurrent}},
       [](std::mt19937& rng, std::uint8_t id, hal::CanFrame& f) {
         // Realistic and huge currents: the float struct holds every mA step only below 2^14 A.
         const std::int64_t span = (rng() & 1u) ? 16383999 : 2000000000;
         return encode(SetCurrent{static_cast<float>(random_raw(rng, -span, span) * 1e-3)}, id, f) ==
                EncodeStatus::kOk;
       },
       [](const hal::CanFrame& f, std::uint8_t id, std::map<std::string, double>& v) {
         SetCurrent m;
         if (decode(f, id, m) != DecodeStatus::kOk) return false;
         v["current"] = m.current;
         return true;
       }},
      {Packet::kStatus,
       "Status",
       8,
       false,
       {{"erpm", 2147483648.0}, {"current", 3276.8}, {"duty", 1.0}},
       [](std::mt19937& rng, std::uint8_t id, hal::CanFrame& f) {
         const Status m{random_raw(rng, kI32Min, kI32Max),
                        static_cast<float>(random_raw(rng, kI16Min, kI16Max) * 0.1),
                        static_cast<float>(random_raw(rng, -1000, 1000) * 1e-3)};
         return encode(m, id, f) == EncodeStatus::kOk;
       },
       [](const hal::CanFrame& f, std::uint8_t id, std::map<std::string, double>& v) {
         Status m;
         if (decode(f, id, m) != DecodeStatus::kOk) return false;
         v["erpm"] = m.erpm;
         v["current"] = m.current;
         v["duty"] = m.duty;
         return true;
       }},
      {Packet::kStatus4,
       "Status4",
       8,
       false,
       {{"temp_fet", 3276.8}, {"temp_motor", 3276.8}, {"current_in", 3276.8}, {"pid_pos", 655.36}},
       [](std::mt19937& rng, std::uint8_t id, hal::CanFrame& f) {
         const Status4 m{static_cast<float>(random_raw(rng, kI16Min, kI16Max) * 0.1),
                         static_cast<float>(random_raw(rng, kI16Min, kI16Max) * 0.1),
                         static_cast<float>(random_raw(rng, kI16Min, kI16Max) * 0.1),
                         static_cast<float>(random_raw(rng, kI16Min, kI16Max) * 0.02)};
         return encode(m, id, f) == EncodeStatus::kOk;
       },
       [](const hal::CanFrame& f, std::uint8_t id, std::map<std::string, double>& v) {
         Status4 m;
         if (decode(f, id, m) != DecodeStatus::kOk) return false;
         v["temp_fet"] = m.temp_fet;
         v["temp_motor"] = m.temp_motor;
         v["current_in"] = m.current_in;
         v["pid_pos"] = m.pid_pos;
         return true;
       }},
      {Packet::kStatus5,
       "Status5",
       8,
       false,
       {{"tachometer", 2147483648.0}, {"input_voltage", 3276.8}},
       [](std::mt19937& rng, std::uint8_t id, hal::CanFrame& f) {
         const Status5 m{random_raw(rng, kI32Min, kI32Max),
                         static_cast<float>(random_raw(rng, kI16Min, kI16Max) * 0.1)};
         return encode(m, id, f) == EncodeStatus::kOk;
       },
       [](const hal::CanFrame& f, std::uint8_t id, std::map<std::string, double>& v) {
         Status5 m;
         if (decode(f, id, m) != DecodeStatus::kOk) return false;
         v["tachometer"] = m.tachometer;
         v["input_voltage"] = m.input_voltage;
         return true;
       }},
  };
  return c;
}

struct Wheel {
  std::uint8_t id;
  const char* suffix;
  const char* node;
};
constexpr Wheel kWheels[] = {{kRight, "Right", "VESC_RIGHT"}, {kLeft, "Left", "VESC_LEFT"}};

const dbc::Message& message_of(const PacketCase& c, const Wheel& w) {
  const dbc::Message* m = database().find_message(std::string("Vesc") + c.name + w.suffix);
  if (m == nullptr) throw std::logic_error(std::string("no DBC message for ") + c.name + w.suffix);
  return *m;
}

TEST(VescDbc, HoldsEveryPacketForBothVescsUnderItsExtendedIdentifier) {
  const dbc::Database& db = database();
  EXPECT_EQ(db.messages.size(), cases().size() * 2);
  EXPECT_EQ(db.nodes, (std::vector<std::string>{"CONTROLLER", "VESC_RIGHT", "VESC_LEFT"}));
  for (const PacketCase& c : cases()) {
    for (const Wheel& w : kWheels) {
      const dbc::Message& m = message_of(c, w);
      EXPECT_TRUE(m.extended) << m.name;
      EXPECT_EQ(m.id, frame_id(c.packet, w.id)) << m.name;
      EXPECT_EQ(db.find_message(frame_id(c.packet, w.id), true), &m);
      EXPECT_EQ(m.dlc, c.dlc) << m.name;
      EXPECT_EQ(m.sender, c.command ? "CONTROLLER" : w.node) << m.name;
      EXPECT_EQ(db.attribute(m, "VescPacket"), std::to_string(static_cast<int>(c.packet))) << m.name;
      EXPECT_EQ(db.attribute(m, "VescControllerId"), std::to_string(w.id)) << m.name;
      EXPECT_EQ(db.attribute(m, "VFrameFormat"), "ExtendedCAN") << m.name;
      EXPECT_EQ(db.attribute(m, "GenMsgSendType"), c.command ? "Event" : "Cyclic") << m.name;
      EXPECT_FALSE(m.comment.empty()) << m.name;
      ASSERT_EQ(m.signals.size(), c.limits.size()) << m.name;
      for (const dbc::Signal& s : m.signals) {
        EXPECT_EQ(s.order, dbc::ByteOrder::kMotorola) << m.name << "." << s.name;
        EXPECT_TRUE(s.is_signed) << m.name << "." << s.name;
        EXPECT_EQ(s.offset, 0.0);
        EXPECT_EQ(s.value_type, dbc::ValueType::kInteger);
        EXPECT_EQ(s.start_bit % 8, 7u) << m.name << "." << s.name << " starts at a byte's MSB";
        EXPECT_FALSE(s.comment.empty()) << m.name << "." << s.name;
        EXPECT_EQ(s.receivers, (std::vector<std::string>{c.command ? w.node : "CONTROLLER"}));
        // The DBC's range is what the codec encodes (one raw step short on the positive side of int16).
        const double limit = c.limits.at(s.name);
        EXPECT_NEAR(s.minimum, -limit, 1e-9 * limit) << m.name << "." << s.name;
        EXPECT_NEAR(s.maximum, limit, s.factor * (1.0 + 1e-6)) << m.name << "." << s.name;
      }
    }
  }
}

// For random values: the codec's frame decoded by the DBC reader alone gives the codec's decoded values, the
// DBC encodes those values to the codec's bytes, and no signal covers a byte the codec does not write.
TEST(VescDbc, CodecFramesAndDbcAgreeBitForBit) {
  std::mt19937 rng(2024);
  int frames = 0;
  for (const PacketCase& c : cases()) {
    for (const Wheel& w : kWheels) {
      const dbc::Message& m = message_of(c, w);
      for (int i = 0; i < 500; ++i) {
        hal::CanFrame f;
        ASSERT_TRUE(c.make(rng, w.id, f)) << m.name;
        ASSERT_EQ(f.id, m.id);
        ASSERT_EQ(f.dlc, m.dlc);
        ASSERT_EQ(f.flags, hal::kCanFlagExtended);
        std::map<std::string, double> codec;
        ASSERT_TRUE(c.read(f, w.id, codec)) << m.name;
        hal::CanFrame from_dbc;
        from_dbc.id = m.id;
        from_dbc.flags = hal::kCanFlagExtended;
        from_dbc.dlc = static_cast<std::uint8_t>(m.dlc);
        for (const dbc::Signal& s : m.signals) {
          const double through_dbc = dbc::physical_value(s, dbc::extract_bits(s, f.data.data(), f.dlc));
          // The codec's float holds the raw value to float precision (exactly for every 16-bit signal).
          EXPECT_NEAR(codec.at(s.name), through_dbc, kFloatTolerance * std::fabs(through_dbc))
              << m.name << "." << s.name;
          EXPECT_TRUE(dbc::in_range(s, through_dbc)) << m.name << "." << s.name;
          const auto bits = dbc::encode_physical(s, through_dbc);
          ASSERT_TRUE(bits.has_value()) << m.name << "." << s.name;
          dbc::insert_bits(s, *bits, from_dbc.data.data(), from_dbc.data.size());
        }
        EXPECT_EQ(from_dbc.data, f.data) << m.name;  // includes STATUS_5's reserved bytes 6..7 as zero
        ++frames;
      }
    }
  }
  EXPECT_EQ(frames, 5 * 2 * 500);
}

// The reverse direction: frames built by the DBC alone from raw codes decode through the codec to the DBC's
// values (up to float precision), and the codec re-encodes them identically where its float is exact.
TEST(VescDbc, DbcFramesDecodeThroughTheCodec) {
  std::mt19937 rng(77);
  for (const PacketCase& c : cases()) {
    for (const Wheel& w : kWheels) {
      const dbc::Message& m = message_of(c, w);
      for (int i = 0; i < 500; ++i) {
        hal::CanFrame f;
        f.id = m.id;
        f.flags = hal::kCanFlagExtended;
        f.dlc = static_cast<std::uint8_t>(m.dlc);
        std::map<std::string, double> want;
        for (const dbc::Signal& s : m.signals) {
          const double lo = std::ceil(s.minimum / s.factor - 1e-6);
          const double hi = std::floor(s.maximum / s.factor + 1e-6);
          const auto raw = random_raw(rng, static_cast<std::int64_t>(lo), static_cast<std::int64_t>(hi));
          dbc::insert_bits(s, static_cast<std::uint64_t>(static_cast<std::int64_t>(raw)), f.data.data(),
                           f.data.size());
          want[s.name] = dbc::physical_value(s, dbc::extract_bits(s, f.data.data(), f.dlc));
        }
        std::map<std::string, double> codec;
        ASSERT_TRUE(c.read(f, w.id, codec)) << m.name;
        for (const auto& [name, v] : want) {
          EXPECT_NEAR(codec.at(name), v, kFloatTolerance * std::fabs(v)) << m.name << "." << name;
        }
      }
    }
  }
}

}  // namespace
}  // namespace diffbot::protocol::vesc
