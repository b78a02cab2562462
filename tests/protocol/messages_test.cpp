#include "diffbot/protocol/messages.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "diffbot/protocol/crc8.hpp"
#include "message_table.hpp"

namespace diffbot::protocol {
namespace {

using testing::Codec;
using testing::codec;
using testing::codecs;
using testing::FieldKind;
using testing::Values;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

/// Rewrites byte 0 so that the frame passes the CRC check again (to reach the payload checks).
void fix_crc(hal::CanFrame& f) { f.data[0] = frame_crc(data_id(f.id), f.data); }

hal::CanFrame valid_frame(MessageKind kind, std::uint8_t counter = 0, const NodeIds& ids = {}) {
  std::mt19937 rng(7);
  const Codec& c = codec(kind);
  hal::CanFrame f;
  EXPECT_EQ(c.encode(testing::sample_values(c, rng, 0).front(), counter, ids, f), EncodeStatus::kOk);
  return f;
}

// ---- Identifiers

TEST(MessageIds, DefaultNodeIdsGiveTheDocumentedIdentifiers) {
  const NodeIds ids;
  EXPECT_EQ(frame_id(MessageKind::kCommand, ids), 0x011u);
  EXPECT_EQ(frame_id(MessageKind::kMotorCommand, ids), 0x041u);
  EXPECT_EQ(frame_id(MessageKind::kMotorFeedbackRight, ids), 0x052u);
  EXPECT_EQ(frame_id(MessageKind::kMotorFeedbackLeft, ids), 0x062u);
  EXPECT_EQ(frame_id(MessageKind::kReference, ids), 0x103u);
  EXPECT_EQ(frame_id(MessageKind::kReferencePose, ids), 0x113u);
  EXPECT_EQ(frame_id(MessageKind::kHeartbeat, ids), 0x701u);
  EXPECT_EQ(frame_id(MessageKind::kTelemetryPose, ids), 0x301u);
  EXPECT_EQ(frame_id(MessageKind::kTelemetryTracking, ids), 0x311u);
  EXPECT_EQ(frame_id(MessageKind::kTelemetryIdentPose, ids), 0x321u);
  EXPECT_EQ(frame_id(MessageKind::kTelemetryIdentDrive, ids), 0x331u);
  EXPECT_EQ(frame_id(MessageKind::kTelemetryClf, ids), 0x341u);
  EXPECT_EQ(frame_id(MessageKind::kSimTruthPose, ids), 0x7D2u);  // the driver's (emulator's) node id
  EXPECT_EQ(frame_id(MessageKind::kSync, ids), 0x081u);
}

TEST(MessageIds, TableIsInKindOrder) {
  for (std::size_t i = 0; i < kMessageKindCount; ++i) {
    EXPECT_EQ(static_cast<std::size_t>(kMessages[i].kind), i);
    EXPECT_EQ(kMessages[i].base & 0x0Fu, 0u) << kMessages[i].name;  // the low nibble is the node id
  }
}

TEST(MessageIds, EveryNodeIdCombinationGivesDistinctIdentifiersThatIdentifyBack) {
  for (unsigned c = 0; c <= kMaxNodeId; ++c) {
    for (unsigned d = 0; d <= kMaxNodeId; ++d) {
      for (unsigned v = 0; v <= kMaxNodeId; ++v) {
        const NodeIds ids{static_cast<std::uint8_t>(c), static_cast<std::uint8_t>(d),
                          static_cast<std::uint8_t>(v)};
        std::set<std::uint32_t> seen;
        for (const MessageInfo& m : kMessages) {
          const std::uint32_t id = frame_id(m.kind, ids);
          ASSERT_LE(id, hal::kCanStandardIdMask);
          ASSERT_TRUE(seen.insert(id).second) << m.name;
          ASSERT_EQ(identify(id, ids), m.kind);
        }
      }
    }
  }
}

TEST(MessageIds, OtherIdentifiersAreUnknown) {
  const NodeIds ids;
  int known = 0;
  for (std::uint32_t id = 0; id <= hal::kCanStandardIdMask; ++id)
    known += identify(id, ids) != MessageKind::kUnknown;
  EXPECT_EQ(known, static_cast<int>(kMessageKindCount));
}

TEST(MessageIds, InvalidNodeIdsGiveNoIdentifierAndAreRefusedByEncoders) {
  const NodeIds bad{16, 2, 3};
  EXPECT_FALSE(node_ids_valid(bad));
  EXPECT_EQ(frame_id(MessageKind::kReference, bad), kInvalidFrameId);
  EXPECT_EQ(frame_id(MessageKind::kUnknown, NodeIds{}), kInvalidFrameId);
  hal::CanFrame f;
  EXPECT_EQ(encode(Reference{}, 0, bad, f), EncodeStatus::kInvalidNodeIds);
  const hal::CanFrame good = valid_frame(MessageKind::kReference);
  Reference r;
  std::uint8_t counter = 0;
  EXPECT_EQ(decode(good, bad, r, counter), DecodeStatus::kWrongId);
}

TEST(MessageIds, DataIdIsVersionAndIdentifier) {
  EXPECT_EQ(data_id(0x103), 0x0903);
  EXPECT_EQ(data_id(0x701), 0x0F01);
  EXPECT_EQ(data_id(0x011), 0x0811);
}

TEST(MessageIds, NodeIdsMoveTheIdentifiers) {
  const NodeIds ids{5, 6, 7};
  hal::CanFrame f;
  ASSERT_EQ(encode(Reference{0.1f, 0.0f}, 0, ids, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x107u);
  ASSERT_EQ(encode(Command{CommandCode::kEstop}, 0, ids, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x015u);  // the addressed controller's node id
  ASSERT_EQ(encode(MotorFeedback{Wheel::kLeft, 0, 0, 0, false, false}, 0, ids, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x066u);
  Reference r;
  std::uint8_t counter = 0;
  ASSERT_EQ(encode(Reference{0.1f, 0.0f}, 0, ids, f), EncodeStatus::kOk);
  EXPECT_EQ(decode(f, NodeIds{}, r, counter), DecodeStatus::kWrongId);
  EXPECT_EQ(decode(f, ids, r, counter), DecodeStatus::kOk);
}

// ---- Frame layout

TEST(MessageLayout, ReferenceFrameBytes) {
  hal::CanFrame f;
  ASSERT_EQ(encode(Reference{0.2f, -0.15f}, 3, NodeIds{}, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x103u);
  EXPECT_EQ(f.dlc, 8);
  EXPECT_EQ(f.flags, hal::kCanFlagNone);
  EXPECT_EQ(f.data[1], 0x03);                       // counter
  EXPECT_EQ(f.data[2] | (f.data[3] << 8), 200);     // 0.2 m/s in mm/s, little-endian
  EXPECT_EQ(f.data[4] | (f.data[5] << 8), 0xFF6A);  // -150 mrad/s, two's complement
  EXPECT_EQ(f.data[6], 0);
  EXPECT_EQ(f.data[7], 0);
  // CRC over data ID low, high, then bytes 1..7.
  const std::uint8_t covered[] = {0x03,      0x09,      f.data[1], f.data[2], f.data[3],
                                  f.data[4], f.data[5], f.data[6], f.data[7]};
  EXPECT_EQ(f.data[0], crc8_j1850(covered, sizeof covered));
}

TEST(MessageLayout, CommandFrameBytes) {
  hal::CanFrame f;
  ASSERT_EQ(encode(Command{CommandCode::kEstop}, 9, NodeIds{}, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x011u);
  EXPECT_EQ(f.data[1], 0x09);
  EXPECT_EQ(f.data[2], 4);
  for (std::size_t i = 3; i < 8; ++i) EXPECT_EQ(f.data[i], 0);
}

// ---- Sync

TEST(MessageSync, IdentifierIsEightyHexPlusTheControllerNodeId) {
  EXPECT_EQ(frame_id(MessageKind::kSync, NodeIds{}), 0x081u);
  EXPECT_EQ(identify(0x081, NodeIds{}), MessageKind::kSync);
  EXPECT_EQ(identify(0x080, NodeIds{}), MessageKind::kUnknown);  // CANopen's default: not ours
  EXPECT_EQ(identify(0x082, NodeIds{}), MessageKind::kUnknown);  // the driver does not send SYNC
  const NodeIds ids{5, 6, 7};
  hal::CanFrame f;
  ASSERT_EQ(encode(Sync{}, 0, ids, f), EncodeStatus::kOk);
  EXPECT_EQ(f.id, 0x085u);
  EXPECT_EQ(identify(0x085, ids), MessageKind::kSync);
  const MessageInfo& info = message_info(MessageKind::kSync);
  EXPECT_STREQ(info.name, "Sync");
  EXPECT_EQ(info.sender, NodeRole::kController);
  EXPECT_EQ(info.period_ms, 10);
}

TEST(MessageSync, FrameIsTheHeaderAlone) {
  for (std::uint8_t counter = 0; counter < 16; ++counter) {
    hal::CanFrame f;
    ASSERT_EQ(encode(Sync{}, counter, NodeIds{}, f), EncodeStatus::kOk);
    EXPECT_EQ(f.id, 0x081u);
    EXPECT_EQ(f.dlc, 8);
    EXPECT_EQ(f.flags, hal::kCanFlagNone);
    EXPECT_EQ(f.data[1], counter);  // bits 4..7 reserved
    for (std::size_t i = 2; i < 8; ++i) EXPECT_EQ(f.data[i], 0) << i;
    // CRC over data ID 0x0881 (low, high), then bytes 1..7.
    const std::uint8_t covered[] = {0x81, 0x08, counter, 0, 0, 0, 0, 0, 0};
    EXPECT_EQ(f.data[0], crc8_j1850(covered, sizeof covered));
    Sync back;
    std::uint8_t k = 99;
    ASSERT_EQ(decode(f, NodeIds{}, back, k), DecodeStatus::kOk);
    EXPECT_EQ(k, counter);
    EXPECT_EQ(validate(f, NodeIds{}), DecodeStatus::kOk);
  }
  hal::CanFrame f;
  EXPECT_EQ(encode(Sync{}, 16, NodeIds{}, f), EncodeStatus::kInvalidCounter);
  EXPECT_EQ(encode(Sync{}, 0, NodeIds{16, 2, 3}, f), EncodeStatus::kInvalidNodeIds);
}

TEST(MessageSync, ASetReservedBitIsRejectedWithTheCounterStillReported) {
  const hal::CanFrame good = valid_frame(MessageKind::kSync, 9);
  for (unsigned bit = 12; bit < 64; ++bit) {
    hal::CanFrame f = good;
    f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
    fix_crc(f);
    Sync m;
    std::uint8_t counter = 0;
    EXPECT_EQ(decode(f, NodeIds{}, m, counter), DecodeStatus::kReservedBits) << bit;
    EXPECT_EQ(counter, 9) << bit;  // intact frame: the E2E checker still hears of it
    EXPECT_EQ(validate(f, NodeIds{}), DecodeStatus::kReservedBits);
  }
}

TEST(MessageSync, AWrongCrcIsRejectedAndTheCounterNotWritten) {
  const hal::CanFrame good = valid_frame(MessageKind::kSync, 3);
  for (unsigned bit = 0; bit < 64; ++bit) {
    hal::CanFrame f = good;
    f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
    Sync m;
    std::uint8_t counter = 77;
    EXPECT_EQ(decode(f, NodeIds{}, m, counter), DecodeStatus::kWrongCrc) << bit;
    EXPECT_EQ(counter, 77);
  }
  // Another message's CRC (same bytes under another data ID) does not pass either.
  hal::CanFrame f = good;
  f.id = 0x082;
  fix_crc(f);
  f.id = 0x081;
  Sync m;
  std::uint8_t counter = 0;
  EXPECT_EQ(decode(f, NodeIds{}, m, counter), DecodeStatus::kWrongCrc);
  f = good;
  f.dlc = 0;  // a CANopen-style empty SYNC is not ours
  EXPECT_EQ(decode(f, NodeIds{}, m, counter), DecodeStatus::kWrongDlc);
}

// ---- Round trips

TEST(MessageRoundTrip, EveryMessageAtItsLimitsAndOnRandomValues) {
  std::mt19937 rng(2024);
  int checked = 0;
  for (const Codec& c : codecs()) {
    for (std::uint8_t counter : {0, 7, 15}) {
      for (const Values& v : testing::sample_values(c, rng, 32)) {
        hal::CanFrame f;
        ASSERT_EQ(c.encode(v, counter, NodeIds{}, f), EncodeStatus::kOk) << c.name;
        Values back;
        std::uint8_t k = 99;
        ASSERT_EQ(c.decode(f, NodeIds{}, back, k), DecodeStatus::kOk) << c.name;
        EXPECT_EQ(k, counter);
        ASSERT_EQ(back.size(), v.size());
        const int range = c.range_of(v);
        for (const auto& fd : c.fields) {
          const int fk = fd.ranged() ? range : 0;
          const double tol = fd.kind == FieldKind::kScaled
                                 ? 0.5 * fd.resolution_at(fk) + 1e-6 * std::fabs(fd.max_at(fk))
                                 : 0.0;
          EXPECT_NEAR(back.at(fd.name), v.at(fd.name), tol) << c.name << "." << fd.name;
        }
        // Decoded values re-encode to the identical frame: accepted frames and structs map one to one.
        hal::CanFrame again;
        ASSERT_EQ(c.encode(back, counter, NodeIds{}, again), EncodeStatus::kOk);
        EXPECT_EQ(again.data, f.data) << c.name;
        ++checked;
      }
    }
  }
  // Three ranged messages add, per range above 0, both extremes and two edges per ranged field.
  EXPECT_EQ(checked, 15 * 3 * (5 + 32) + 3 * 3 * 3 * (2 + 2 * 2));
}

TEST(MessageRoundTrip, ExactLimitsDecodeToTheHeaderConstants) {
  hal::CanFrame f;
  MotorCommand m{kMaxVoltage, -kMaxVoltage, true};
  ASSERT_EQ(encode(m, 0, NodeIds{}, f), EncodeStatus::kOk);
  MotorCommand back;
  std::uint8_t counter = 0;
  ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
  EXPECT_EQ(back.u1, kMaxVoltage);
  EXPECT_EQ(back.u2, -kMaxVoltage);
  EXPECT_TRUE(back.enable);

  ReferencePose p{kMaxPosition, -kMaxPosition, 3.14159265f};
  ASSERT_EQ(encode(p, 0, NodeIds{}, f), EncodeStatus::kOk);
  ReferencePose pb;
  ASSERT_EQ(decode(f, NodeIds{}, pb, counter), DecodeStatus::kOk);
  EXPECT_EQ(pb.x, kMaxPosition);
  EXPECT_NEAR(pb.theta, 3.1416f, 1e-6f);  // pi rounds up to 31416 raw, still inside the range
}

TEST(MessageRoundTrip, FeedbackDecoderSetsTheWheelFromTheIdentifier) {
  for (Wheel w : {Wheel::kRight, Wheel::kLeft}) {
    hal::CanFrame f;
    ASSERT_EQ(encode(MotorFeedback{w, 1.5f, -0.25f, 4321, true, false}, 1, NodeIds{}, f), EncodeStatus::kOk);
    MotorFeedback back;
    back.wheel = w == Wheel::kRight ? Wheel::kLeft : Wheel::kRight;
    std::uint8_t counter = 0;
    ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
    EXPECT_EQ(back.wheel, w);
    EXPECT_EQ(back.encoder_count, 4321);
  }
}

TEST(MessageRoundTrip, SmallValuesKeepTheirResolution) {
  hal::CanFrame f;
  ASSERT_EQ(encode(MotorFeedback{Wheel::kRight, 0.001f, 0.0005f, 0, false, false}, 0, NodeIds{}, f),
            EncodeStatus::kOk);
  MotorFeedback back;
  std::uint8_t counter = 0;
  ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
  EXPECT_FLOAT_EQ(back.wheel_speed, 0.001f);
  EXPECT_FLOAT_EQ(back.current, 0.0005f);
  ASSERT_EQ(encode(MotorFeedback{Wheel::kRight, 0.0004f, 0.0002f, 0, false, false}, 0, NodeIds{}, f),
            EncodeStatus::kOk);
  ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
  EXPECT_EQ(back.wheel_speed, 0.0f);  // below half a step rounds to zero
  EXPECT_EQ(back.current, 0.0f);
}

// ---- Range selectors (MotorCommand bits 13..14, MotorFeedback bits 14..15)

/// The range selector of a motor frame, read straight from the bits.
unsigned command_range(const hal::CanFrame& f) { return (f.data[1] >> 5) & 0x3u; }
unsigned feedback_range(const hal::CanFrame& f) { return (f.data[1] >> 6) & 0x3u; }

/// The frame the fixed-scaling protocol (before the range selector) sent, computed here from its layout:
/// 1 mV u1 in bytes 2..3, u2 in bytes 4..5, enable bit 12, counter bits 8..11, CRC over data ID and
/// bytes 1..7.
std::array<std::uint8_t, 8> fixed_scaling_command(float u1, float u2, bool enable, std::uint8_t counter) {
  std::array<std::uint8_t, 8> d{};
  const auto r1 = static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(u1 * 1000.0)));
  const auto r2 = static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(u2 * 1000.0)));
  d[1] = static_cast<std::uint8_t>(counter | (enable ? 0x10 : 0x00));
  d[2] = static_cast<std::uint8_t>(r1 & 0xFF);
  d[3] = static_cast<std::uint8_t>(r1 >> 8);
  d[4] = static_cast<std::uint8_t>(r2 & 0xFF);
  d[5] = static_cast<std::uint8_t>(r2 >> 8);
  const std::uint16_t id = (1u << 11) | 0x041u;
  std::uint8_t covered[9] = {static_cast<std::uint8_t>(id & 0xFF), static_cast<std::uint8_t>(id >> 8)};
  for (int i = 1; i < 8; ++i) covered[i + 1] = d[static_cast<std::size_t>(i)];
  d[0] = crc8_j1850(covered, sizeof covered);
  return d;
}

/// The same for the right wheel's feedback: 1 mrad/s in bytes 2..3, 0.5 mA in bytes 4..5, encoder 6..7.
std::array<std::uint8_t, 8> fixed_scaling_feedback(float speed, float current, std::uint16_t encoder,
                                                   bool enabled, bool fault, std::uint8_t counter) {
  std::array<std::uint8_t, 8> d{};
  const auto rs = static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(speed * 1000.0)));
  const auto ri = static_cast<std::uint16_t>(static_cast<std::int16_t>(std::lround(current * 2000.0)));
  d[1] = static_cast<std::uint8_t>(counter | (enabled ? 0x10 : 0x00) | (fault ? 0x20 : 0x00));
  d[2] = static_cast<std::uint8_t>(rs & 0xFF);
  d[3] = static_cast<std::uint8_t>(rs >> 8);
  d[4] = static_cast<std::uint8_t>(ri & 0xFF);
  d[5] = static_cast<std::uint8_t>(ri >> 8);
  d[6] = static_cast<std::uint8_t>(encoder & 0xFF);
  d[7] = static_cast<std::uint8_t>(encoder >> 8);
  const std::uint16_t id = (1u << 11) | 0x052u;
  std::uint8_t covered[9] = {static_cast<std::uint8_t>(id & 0xFF), static_cast<std::uint8_t>(id >> 8)};
  for (int i = 1; i < 8; ++i) covered[i + 1] = d[static_cast<std::size_t>(i)];
  d[0] = crc8_j1850(covered, sizeof covered);
  return d;
}

TEST(MessageRange, RangeZeroFramesAreTheFixedScalingFramesBitForBit) {
  std::mt19937 rng(48);
  std::uniform_int_distribution<int> u(-32000, 32000), nu(-30000, 30000), i(-30000, 30000);
  std::vector<std::pair<float, float>> commands{
      {0.0f, 0.0f}, {32.0f, -32.0f}, {-32.0f, 32.0f}, {1.234f, -1.234f}, {0.0004f, -0.0004f}};
  std::vector<std::pair<float, float>> feedbacks{
      {0.0f, 0.0f}, {30.0f, -15.0f}, {-30.0f, 15.0f}, {1.5f, -0.25f}, {0.0004f, 0.0002f}};
  for (int n = 0; n < 200; ++n) {
    commands.emplace_back(static_cast<float>(u(rng)) / 1000.0f, static_cast<float>(u(rng)) / 1000.0f);
    feedbacks.emplace_back(static_cast<float>(nu(rng)) / 1000.0f, static_cast<float>(i(rng)) / 2000.0f);
  }
  std::uint8_t counter = 0;
  for (const auto& [u1, u2] : commands) {
    hal::CanFrame f;
    const bool enable = (counter & 1u) != 0u;
    ASSERT_EQ(encode(MotorCommand{u1, u2, enable}, counter, NodeIds{}, f), EncodeStatus::kOk);
    EXPECT_EQ(f.data, fixed_scaling_command(u1, u2, enable, counter)) << u1 << " " << u2;
    EXPECT_EQ(command_range(f), 0u);
    counter = static_cast<std::uint8_t>((counter + 1) & 0x0F);
  }
  for (const auto& [speed, current] : feedbacks) {
    hal::CanFrame f;
    const auto encoder = static_cast<std::uint16_t>(counter * 4099u);
    ASSERT_EQ(encode(MotorFeedback{Wheel::kRight, speed, current, encoder, true, counter > 7}, counter,
                     NodeIds{}, f),
              EncodeStatus::kOk);
    EXPECT_EQ(f.data, fixed_scaling_feedback(speed, current, encoder, true, counter > 7, counter))
        << speed << " " << current;
    EXPECT_EQ(feedback_range(f), 0u);
    counter = static_cast<std::uint8_t>((counter + 1) & 0x0F);
  }
}

TEST(MessageRange, EveryRangeRoundTripsAtItsEdges) {
  for (std::uint8_t k = 0; k < kRangeCount; ++k) {
    const auto factor = static_cast<float>(range_factor(k));
    const float u_max = kMaxVoltage * factor;
    const float u_step = 0.001f * factor;
    // The largest value of range k, either sign, in either field.
    for (const MotorCommand m : {MotorCommand{u_max, 0.0f, true}, MotorCommand{0.0f, -u_max, false},
                                 MotorCommand{-u_max, u_max, true}}) {
      hal::CanFrame f;
      ASSERT_EQ(encode(m, 1, NodeIds{}, f), EncodeStatus::kOk) << int{k};
      EXPECT_EQ(command_range(f), k);
      MotorCommand back;
      std::uint8_t counter = 0;
      ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
      EXPECT_EQ(back.u1, m.u1);
      EXPECT_EQ(back.u2, m.u2);
    }
    const float s_max = kMaxWheelSpeed * factor;
    const float i_max = kMaxCurrent * factor;
    for (const MotorFeedback m : {MotorFeedback{Wheel::kLeft, s_max, 0.0f, 7, true, false},
                                  MotorFeedback{Wheel::kRight, 0.0f, -i_max, 65535, false, true},
                                  MotorFeedback{Wheel::kRight, -s_max, i_max, 0, true, true}}) {
      hal::CanFrame f;
      ASSERT_EQ(encode(m, 2, NodeIds{}, f), EncodeStatus::kOk) << int{k};
      EXPECT_EQ(feedback_range(f), k);
      MotorFeedback back;
      std::uint8_t counter = 0;
      ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
      EXPECT_EQ(back.wheel_speed, m.wheel_speed);
      EXPECT_EQ(back.current, m.current);
      EXPECT_EQ(back.encoder_count, m.encoder_count);
    }
    if (k + 1 < kRangeCount) {
      // The smallest value that needs range k + 1: one of its steps above range k's edge.
      const float next = u_max + 10.0f * u_step;
      hal::CanFrame f;
      ASSERT_EQ(encode(MotorCommand{next, 0.0f, true}, 0, NodeIds{}, f), EncodeStatus::kOk);
      EXPECT_EQ(command_range(f), k + 1u);
      MotorCommand back;
      std::uint8_t counter = 0;
      ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
      EXPECT_NEAR(back.u1, next, 1e-6f * next);
      // A value above range k's edge that rounds onto it at range k + 1 is sent at range k: canonical.
      const float just_above = u_max + 2.0f * u_step;
      ASSERT_EQ(encode(MotorCommand{-just_above, 0.0f, true}, 0, NodeIds{}, f), EncodeStatus::kOk);
      EXPECT_EQ(command_range(f), k);
      ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
      EXPECT_EQ(back.u1, -u_max);
      const float s_next = s_max + 0.01f * factor;
      const float i_next = i_max + 0.005f * factor;
      for (const MotorFeedback m : {MotorFeedback{Wheel::kRight, s_next, 0.0f, 0, false, false},
                                    MotorFeedback{Wheel::kRight, 0.0f, -i_next, 0, false, false}}) {
        ASSERT_EQ(encode(m, 0, NodeIds{}, f), EncodeStatus::kOk);
        EXPECT_EQ(feedback_range(f), k + 1u);
        MotorFeedback fb;
        ASSERT_EQ(decode(f, NodeIds{}, fb, counter), DecodeStatus::kOk);
        EXPECT_NEAR(fb.wheel_speed, m.wheel_speed, 1e-6f * s_next);
        EXPECT_NEAR(fb.current, m.current, 1e-6f * i_next);
      }
    }
  }
}

TEST(MessageRange, AFortyEightVoltRobotIsCommandedAtRangeOne) {
  hal::CanFrame f;
  ASSERT_EQ(encode(MotorCommand{48.0f, -47.5f, true}, 3, NodeIds{}, f), EncodeStatus::kOk);
  EXPECT_EQ(command_range(f), 1u);  // 32 V < 48 V <= 320 V, 10 mV steps
  MotorCommand back;
  std::uint8_t counter = 0;
  ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
  EXPECT_EQ(back.u1, 48.0f);
  EXPECT_EQ(back.u2, -47.5f);
  EXPECT_TRUE(back.enable);
  // The other voltage shares the range: 10 mV steps.
  ASSERT_EQ(encode(MotorCommand{48.0f, 0.123f, true}, 3, NodeIds{}, f), EncodeStatus::kOk);
  ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
  EXPECT_NEAR(back.u2, 0.12f, 1e-6f);
}

TEST(MessageRange, FastWheelsAndEightyAmpsAreFedBackAtRangeOne) {
  hal::CanFrame f;
  MotorFeedback back;
  std::uint8_t counter = 0;
  // A 0.03 m wheel at 2.5 m/s: 83.3 rad/s; an 80 A motor.
  for (const MotorFeedback m : {MotorFeedback{Wheel::kLeft, 83.33f, 80.0f, 1234, true, false},
                                MotorFeedback{Wheel::kRight, 83.33f, 0.5f, 0, true, false},
                                MotorFeedback{Wheel::kRight, -1.0f, -80.0f, 0, true, false}}) {
    ASSERT_EQ(encode(m, 4, NodeIds{}, f), EncodeStatus::kOk);
    EXPECT_EQ(feedback_range(f), 1u);  // 10 mrad/s, 5 mA steps
    ASSERT_EQ(decode(f, NodeIds{}, back, counter), DecodeStatus::kOk);
    EXPECT_EQ(back.wheel, m.wheel);
    EXPECT_NEAR(back.wheel_speed, m.wheel_speed, 0.005f + 1e-5f);
    EXPECT_NEAR(back.current, m.current, 0.0025f + 1e-5f);
    EXPECT_EQ(back.encoder_count, m.encoder_count);
  }
}

TEST(MessageRange, RefusesValuesBeyondRangeThreeAndNonFiniteValues) {
  hal::CanFrame f;
  EXPECT_EQ(encode(MotorCommand{kMaxVoltageAnyRange, -kMaxVoltageAnyRange, true}, 0, NodeIds{}, f),
            EncodeStatus::kOk);
  EXPECT_EQ(command_range(f), 3u);
  for (const MotorCommand m :
       {MotorCommand{kMaxVoltageAnyRange + 1.0f, 0.0f, true},
        MotorCommand{0.0f, -kMaxVoltageAnyRange - 1.0f, true}, MotorCommand{1e30f, 1.0f, true}}) {
    EXPECT_EQ(encode(m, 0, NodeIds{}, f), EncodeStatus::kOutOfRange) << m.u1 << " " << m.u2;
  }
  EXPECT_EQ(encode(MotorCommand{kNaN, 1.0f, true}, 0, NodeIds{}, f), EncodeStatus::kNotFinite);
  EXPECT_EQ(encode(MotorCommand{1.0f, -kInf, true}, 0, NodeIds{}, f), EncodeStatus::kNotFinite);
  // The first refused value decides, as with the other messages.
  EXPECT_EQ(encode(MotorCommand{1e30f, kNaN, true}, 0, NodeIds{}, f), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode(MotorCommand{kNaN, 1e30f, true}, 0, NodeIds{}, f), EncodeStatus::kNotFinite);

  EXPECT_EQ(encode(MotorFeedback{Wheel::kRight, kMaxWheelSpeedAnyRange, -kMaxCurrentAnyRange, 0, true, false},
                   0, NodeIds{}, f),
            EncodeStatus::kOk);
  EXPECT_EQ(feedback_range(f), 3u);
  EXPECT_EQ(encode(MotorFeedback{Wheel::kRight, kMaxWheelSpeedAnyRange + 1.0f, 0.0f, 0, true, false}, 0,
                   NodeIds{}, f),
            EncodeStatus::kOutOfRange);
  EXPECT_EQ(
      encode(MotorFeedback{Wheel::kRight, 0.0f, kMaxCurrentAnyRange + 0.5f, 0, true, false}, 0, NodeIds{}, f),
      EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode(MotorFeedback{Wheel::kRight, kInf, 0.0f, 0, true, false}, 0, NodeIds{}, f),
            EncodeStatus::kNotFinite);
  EXPECT_EQ(encode(MotorFeedback{Wheel::kRight, 0.0f, kNaN, 0, true, false}, 0, NodeIds{}, f),
            EncodeStatus::kNotFinite);
}

TEST(MessageRange, DecoderRejectsRangesTheEncoderNeverSendsAndTheBitLeftReserved) {
  // MotorCommand with u1 = raw code `code` at range `k` (bits 13..14), u2 = 0.
  const auto command = [](unsigned k, std::int16_t code, bool bit15) {
    hal::CanFrame f = valid_frame(MessageKind::kMotorCommand, 5);
    f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0x1F) | (k << 5) | (bit15 ? 0x80 : 0x00));
    const auto raw = static_cast<std::uint16_t>(code);
    f.data[2] = static_cast<std::uint8_t>(raw & 0xFF);
    f.data[3] = static_cast<std::uint8_t>(raw >> 8);
    fix_crc(f);
    return f;
  };
  struct Case {
    unsigned k;
    std::int16_t code;
    bool bit15;
    DecodeStatus expected;
  };
  for (const Case& c :
       {Case{1, 3201, false, DecodeStatus::kOk}, Case{3, -3201, false, DecodeStatus::kOk},
        Case{1, 3200, false, DecodeStatus::kOutOfRange},  // range 0 holds it: non-canonical
        Case{2, -100, false, DecodeStatus::kOutOfRange}, Case{3, 0, false, DecodeStatus::kOutOfRange},
        Case{1, 32001, false, DecodeStatus::kOutOfRange}, Case{2, -32768, false, DecodeStatus::kNotFinite},
        Case{0, 3200, true, DecodeStatus::kReservedBits}, Case{1, 3201, true, DecodeStatus::kReservedBits}}) {
    const hal::CanFrame f = command(c.k, c.code, c.bit15);
    MotorCommand m{9.0f, 9.0f, false};
    std::uint8_t counter = 0;
    EXPECT_EQ(decode(f, NodeIds{}, m, counter), c.expected) << c.k << " " << c.code << " " << c.bit15;
    EXPECT_EQ(counter, 5);
    if (c.expected == DecodeStatus::kOk) {
      EXPECT_FLOAT_EQ(m.u1, static_cast<float>(c.code) * 0.001f *
                                static_cast<float>(range_factor(static_cast<std::uint8_t>(c.k))));
      hal::CanFrame again;
      ASSERT_EQ(encode(m, 5, NodeIds{}, again), EncodeStatus::kOk);
      EXPECT_EQ(again.data, f.data);
    } else {
      EXPECT_EQ(m.u1, 9.0f);  // untouched
    }
  }
  // Feedback: either field may carry the range; both small at range 1 is non-canonical.
  const auto feedback = [](unsigned k, std::int16_t speed, std::int16_t current) {
    hal::CanFrame f = valid_frame(MessageKind::kMotorFeedbackRight, 2);
    f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0x3F) | (k << 6));
    f.data[2] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(speed) & 0xFF);
    f.data[3] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(speed) >> 8);
    f.data[4] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(current) & 0xFF);
    f.data[5] = static_cast<std::uint8_t>(static_cast<std::uint16_t>(current) >> 8);
    fix_crc(f);
    return f;
  };
  MotorFeedback fb;
  std::uint8_t counter = 0;
  EXPECT_EQ(decode(feedback(1, 3001, 0), NodeIds{}, fb, counter), DecodeStatus::kOk);
  EXPECT_EQ(decode(feedback(1, 0, -3001), NodeIds{}, fb, counter), DecodeStatus::kOk);
  EXPECT_EQ(decode(feedback(1, 3000, 3000), NodeIds{}, fb, counter), DecodeStatus::kOutOfRange);
  EXPECT_EQ(decode(feedback(3, 30000, 30000), NodeIds{}, fb, counter), DecodeStatus::kOk);
  EXPECT_EQ(fb.wheel_speed, kMaxWheelSpeedAnyRange);
  EXPECT_EQ(fb.current, kMaxCurrentAnyRange);
  EXPECT_EQ(decode(feedback(3, 30001, 0), NodeIds{}, fb, counter), DecodeStatus::kOutOfRange);
}

// ---- Encode refusals

TEST(MessageEncode, RefusesNanInfAndOutOfRangeInEveryScaledFieldAndCountsThem) {
  EncodeCounters counters;
  std::mt19937 rng(5);
  int cases = 0;
  for (const Codec& c : codecs()) {
    const Values base = testing::sample_values(c, rng, 0).front();
    for (const auto& fd : c.fields) {
      if (fd.kind != FieldKind::kScaled) continue;
      // Ranged fields: beyond the largest range (range 0's limits are in range 1).
      const double above = fd.top_max() + fd.resolution_at(fd.ranges - 1);
      const double below = fd.top_min() - fd.resolution_at(fd.ranges - 1);
      const std::vector<std::pair<double, EncodeStatus>> bad{
          {kNaN, EncodeStatus::kNotFinite},   {-kNaN, EncodeStatus::kNotFinite},
          {kInf, EncodeStatus::kNotFinite},   {-kInf, EncodeStatus::kNotFinite},
          {above, EncodeStatus::kOutOfRange}, {below, EncodeStatus::kOutOfRange},
          {1e30, EncodeStatus::kOutOfRange},  {-1e30, EncodeStatus::kOutOfRange},
      };
      for (const auto& [value, expected] : bad) {
        Values v = base;
        v[fd.name] = value;
        hal::CanFrame f;
        f.id = 0x5A5;  // must stay untouched
        const EncodeStatus s = c.encode(v, 0, NodeIds{}, f);
        EXPECT_EQ(s, expected) << c.name << "." << fd.name << " = " << value;
        EXPECT_EQ(f.id, 0x5A5u);
        counters.count(s);
        ++cases;
      }
    }
  }
  EXPECT_EQ(counters[EncodeStatus::kOk], 0u);
  EXPECT_EQ(counters[EncodeStatus::kNotFinite] + counters[EncodeStatus::kOutOfRange],
            static_cast<std::uint32_t>(cases));
  EXPECT_EQ(counters[EncodeStatus::kNotFinite], static_cast<std::uint32_t>(cases / 2));
}

TEST(MessageEncode, RefusesUnknownEnumeratorsAndCountersAboveFifteen) {
  hal::CanFrame f;
  EXPECT_EQ(encode(Command{static_cast<CommandCode>(0)}, 0, NodeIds{}, f), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode(Command{static_cast<CommandCode>(5)}, 0, NodeIds{}, f), EncodeStatus::kOutOfRange);
  Heartbeat h;
  h.state = static_cast<NodeState>(5);
  EXPECT_EQ(encode(h, 0, NodeIds{}, f), EncodeStatus::kOutOfRange);
  MotorFeedback m;
  m.wheel = static_cast<Wheel>(2);
  EXPECT_EQ(encode(m, 0, NodeIds{}, f), EncodeStatus::kOutOfRange);
  EXPECT_EQ(encode(Reference{}, 16, NodeIds{}, f), EncodeStatus::kInvalidCounter);
  EXPECT_EQ(encode(Reference{}, 15, NodeIds{}, f), EncodeStatus::kOk);
}

TEST(MessageEncode, NegativeZeroEncodesAsZero) {
  hal::CanFrame a, b;
  ASSERT_EQ(encode(Reference{-0.0f, -0.0f}, 0, NodeIds{}, a), EncodeStatus::kOk);
  ASSERT_EQ(encode(Reference{0.0f, 0.0f}, 0, NodeIds{}, b), EncodeStatus::kOk);
  EXPECT_EQ(a.data, b.data);
}

// ---- Decode rejections

TEST(MessageDecode, RejectsEnvelopeErrorsInOrder) {
  DecodeCounters counters;
  const hal::CanFrame good = valid_frame(MessageKind::kReference, 4);
  Reference r{9.0f, 9.0f};
  std::uint8_t counter = 77;

  hal::CanFrame f = good;
  f.flags = hal::kCanFlagExtended;
  counters.count(decode(f, NodeIds{}, r, counter));
  EXPECT_EQ(decode(f, NodeIds{}, r, counter), DecodeStatus::kWrongFormat);
  f.flags = hal::kCanFlagRemote;
  EXPECT_EQ(decode(f, NodeIds{}, r, counter), DecodeStatus::kWrongFormat);
  counters.count(decode(f, NodeIds{}, r, counter));

  f = good;
  f.id = 0x104;
  EXPECT_EQ(decode(f, NodeIds{}, r, counter), DecodeStatus::kWrongId);
  counters.count(decode(f, NodeIds{}, r, counter));

  for (std::uint8_t dlc : {0, 1, 7, 9, 15}) {
    f = good;
    f.dlc = dlc;
    EXPECT_EQ(decode(f, NodeIds{}, r, counter), DecodeStatus::kWrongDlc) << int{dlc};
    counters.count(decode(f, NodeIds{}, r, counter));
  }

  f = good;
  f.data[0] ^= 0x01;
  EXPECT_EQ(decode(f, NodeIds{}, r, counter), DecodeStatus::kWrongCrc);
  counters.count(decode(f, NodeIds{}, r, counter));

  EXPECT_EQ(counter, 77);  // never written before the CRC matched
  EXPECT_EQ(r.v, 9.0f);    // never written on failure
  EXPECT_EQ(counters[DecodeStatus::kWrongFormat], 2u);
  EXPECT_EQ(counters[DecodeStatus::kWrongId], 1u);
  EXPECT_EQ(counters[DecodeStatus::kWrongDlc], 5u);
  EXPECT_EQ(counters[DecodeStatus::kWrongCrc], 1u);
  EXPECT_EQ(counters.not_ok(), 9u);
  EXPECT_FALSE(passed_crc(DecodeStatus::kWrongCrc));
}

TEST(MessageDecode, RejectsTheNoValidValueCodeAsNotFiniteAndOtherCodesAsOutOfRange) {
  DecodeCounters counters;
  // Reference: v_r in bytes 2..3 (range +-5000 mm/s), omega_r in bytes 4..5.
  const hal::CanFrame good = valid_frame(MessageKind::kReference, 6);
  struct Case {
    std::uint16_t raw;
    DecodeStatus expected;
  };
  for (const Case& c : {Case{0x8000, DecodeStatus::kNotFinite}, Case{5001, DecodeStatus::kOutOfRange},
                        Case{static_cast<std::uint16_t>(-5001), DecodeStatus::kOutOfRange},
                        Case{0x7FFF, DecodeStatus::kOutOfRange}, Case{5000, DecodeStatus::kOk},
                        Case{static_cast<std::uint16_t>(-5000), DecodeStatus::kOk}}) {
    hal::CanFrame f = good;
    f.data[2] = static_cast<std::uint8_t>(c.raw & 0xFF);
    f.data[3] = static_cast<std::uint8_t>(c.raw >> 8);
    fix_crc(f);
    Reference r{9.0f, 9.0f};
    std::uint8_t counter = 0;
    const DecodeStatus s = decode(f, NodeIds{}, r, counter);
    EXPECT_EQ(s, c.expected) << c.raw;
    EXPECT_EQ(counter, 6);  // the frame is intact: the counter is reported for the E2E checker
    EXPECT_TRUE(passed_crc(s));
    if (s != DecodeStatus::kOk) {
      EXPECT_EQ(r.v, 9.0f);
    }
    counters.count(s);
  }
  EXPECT_EQ(counters[DecodeStatus::kNotFinite], 1u);
  EXPECT_EQ(counters[DecodeStatus::kOutOfRange], 3u);
  EXPECT_EQ(counters[DecodeStatus::kOk], 2u);
}

TEST(MessageDecode, NoValidValueCodeOfTwelveAndTwentyFourBitSignals) {
  hal::CanFrame f = valid_frame(MessageKind::kTelemetryIdentDrive);
  f.data[2] = 0x00;
  f.data[3] = 0x08;  // e_nu1 = bits 16..27 = 0x800: -2048
  fix_crc(f);
  TelemetryIdentDrive d;
  std::uint8_t counter = 0;
  EXPECT_EQ(decode(f, NodeIds{}, d, counter), DecodeStatus::kNotFinite);

  f = valid_frame(MessageKind::kTelemetryClf);
  f.data[2] = 0x00;
  f.data[3] = 0x00;
  f.data[4] = 0x80;  // margin = bits 16..39 = 0x800000
  fix_crc(f);
  TelemetryClf c;
  EXPECT_EQ(decode(f, NodeIds{}, c, counter), DecodeStatus::kNotFinite);
  f.data[4] = 0x7F;  // 0x7F0000 > 4 000 000
  fix_crc(f);
  EXPECT_EQ(decode(f, NodeIds{}, c, counter), DecodeStatus::kOutOfRange);
  f = valid_frame(MessageKind::kTelemetryClf);
  f.data[5] = 0xFF;
  f.data[6] = 0xFF;
  f.data[7] = 0xFF;  // lyapunov all ones: the unsigned no-valid-value code
  fix_crc(f);
  EXPECT_EQ(decode(f, NodeIds{}, c, counter), DecodeStatus::kNotFinite);
}

TEST(MessageDecode, RejectsUnknownEnumerators) {
  hal::CanFrame f = valid_frame(MessageKind::kCommand);
  Command c;
  std::uint8_t counter = 0;
  for (std::uint8_t code : {0, 5, 255}) {
    f.data[2] = code;
    fix_crc(f);
    EXPECT_EQ(decode(f, NodeIds{}, c, counter), DecodeStatus::kOutOfRange) << int{code};
  }
  f = valid_frame(MessageKind::kHeartbeat);
  f.data[1] = static_cast<std::uint8_t>((f.data[1] & 0x0F) | (5u << 4));  // state 5
  fix_crc(f);
  Heartbeat h;
  EXPECT_EQ(decode(f, NodeIds{}, h, counter), DecodeStatus::kOutOfRange);
}

TEST(MessageDecode, RejectsEveryReservedBitOfEveryMessage) {
  // A bit is reserved when setting it alone (CRC fixed) is rejected as kReservedBits; the payload bits must
  // instead decode or be rejected by a value check. Count both, per message.
  int reserved = 0;
  for (const Codec& c : codecs()) {
    const hal::CanFrame good = valid_frame(c.kind);
    for (unsigned bit = 12; bit < 64; ++bit) {
      hal::CanFrame f = good;
      f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
      fix_crc(f);
      Values v;
      std::uint8_t counter = 0;
      const DecodeStatus s = c.decode(f, NodeIds{}, v, counter);
      EXPECT_TRUE(passed_crc(s));
      reserved += s == DecodeStatus::kReservedBits;
    }
  }
  // Reserved bits per message: Command 44, MotorCommand 17 (bit 15 and bits 48..63; 13..14 are the range
  // selector), feedback 0 (bits 14..15 are the selector), Reference 20, poses and errors 4 x 6 (SimTruthPose
  // included), heartbeat 0, ident drive 4, CLF 1, Sync 52 (everything after the counter), TelemetryCycle 4.
  EXPECT_EQ(reserved, 44 + 17 + 0 + 0 + 20 + 4 + 0 + 4 + 4 + 4 + 4 + 1 + 4 + 52 + 4);
}

TEST(MessageDecode, ValidateAcceptsEveryValidFrameOfEveryKind) {
  for (const hal::CanFrame& f : testing::sample_frames(NodeIds{}, 3, 8)) {
    EXPECT_EQ(validate(f, NodeIds{}), DecodeStatus::kOk) << std::hex << f.id;
  }
  hal::CanFrame unknown = valid_frame(MessageKind::kReference);
  unknown.id = 0x7FF;
  EXPECT_EQ(validate(unknown, NodeIds{}), DecodeStatus::kWrongId);
}

TEST(MessageDecode, EachDecoderRejectsEveryOtherMessage) {
  for (const Codec& frame_codec : codecs()) {
    const hal::CanFrame f = valid_frame(frame_codec.kind);
    for (const Codec& decoder : codecs()) {
      Values v;
      std::uint8_t counter = 0;
      const DecodeStatus s = decoder.decode(f, NodeIds{}, v, counter);
      if (decoder.kind == frame_codec.kind) {
        EXPECT_EQ(s, DecodeStatus::kOk);
      } else {
        EXPECT_EQ(s, DecodeStatus::kWrongId) << decoder.name << " on " << frame_codec.name;
      }
    }
  }
}

TEST(MessageDecode, CheckFrameReadsTheCounterOfAnIntactFrame) {
  const hal::CanFrame f = valid_frame(MessageKind::kHeartbeat, 11);
  std::uint8_t counter = 0;
  EXPECT_EQ(check_frame(f, MessageKind::kHeartbeat, NodeIds{}, counter), DecodeStatus::kOk);
  EXPECT_EQ(counter, 11);
  EXPECT_EQ(check_frame(f, MessageKind::kTelemetryPose, NodeIds{}, counter), DecodeStatus::kWrongId);
}

TEST(MessageStatus, NamesAreDistinct) {
  std::set<std::string> names;
  for (std::size_t i = 0; i < kDecodeStatusCount; ++i) names.insert(to_string(static_cast<DecodeStatus>(i)));
  EXPECT_EQ(names.size(), kDecodeStatusCount);
  names.clear();
  for (std::size_t i = 0; i < kEncodeStatusCount; ++i) names.insert(to_string(static_cast<EncodeStatus>(i)));
  EXPECT_EQ(names.size(), kEncodeStatusCount);
}

// ---- Single-bit errors

/// Flips one bit of the frame as it is on the wire: identifier (11), RTR, IDE, DLC (4), data (64) = 81
/// positions.
hal::CanFrame flip(const hal::CanFrame& f, unsigned position) {
  hal::CanFrame g = f;
  if (position < 11) {
    g.id ^= 1u << position;
  } else if (position == 11) {
    g.flags = static_cast<std::uint8_t>(g.flags ^ hal::kCanFlagRemote);
  } else if (position == 12) {
    g.flags = static_cast<std::uint8_t>(g.flags ^ hal::kCanFlagExtended);
  } else if (position < 17) {
    g.dlc = static_cast<std::uint8_t>(g.dlc ^ (1u << (position - 13)));
  } else {
    const unsigned bit = position - 17;
    g.data[bit / 8] = static_cast<std::uint8_t>(g.data[bit / 8] ^ (1u << (bit % 8)));
  }
  return g;
}
constexpr unsigned kFramePositions = 81;

TEST(MessageBitFlips, EverySingleBitFlipOfEveryMessageIsDetected) {
  DecodeCounters by_cause;
  int flips = 0;
  std::set<MessageKind> kinds;
  for (const hal::CanFrame& f : testing::sample_frames(NodeIds{}, 11, 4)) {
    kinds.insert(identify(f.id, NodeIds{}));
    for (unsigned p = 0; p < kFramePositions; ++p) {
      const hal::CanFrame g = flip(f, p);
      // A receiver dispatches on the identifier: the flipped frame must be rejected by whichever decoder its
      // identifier selects (or belong to no message at all).
      const DecodeStatus s = validate(g, NodeIds{});
      ASSERT_NE(s, DecodeStatus::kOk) << std::hex << "id " << f.id << " position " << std::dec << p;
      by_cause.count(s);
      ++flips;
    }
  }
  EXPECT_EQ(kinds.size(), kMessageKindCount);
  EXPECT_EQ(by_cause[DecodeStatus::kOk], 0u);
  std::printf(
      "[bit flips] %d single-bit flips (81 positions x %d frames of %zu messages): %d detected "
      "(wrong_id/unknown %u, wrong_format %u, wrong_dlc %u, wrong_crc %u)\n",
      flips, flips / 81, kinds.size(), static_cast<int>(by_cause.not_ok()), by_cause[DecodeStatus::kWrongId],
      by_cause[DecodeStatus::kWrongFormat], by_cause[DecodeStatus::kWrongDlc],
      by_cause[DecodeStatus::kWrongCrc]);
  ::testing::Test::RecordProperty("single_bit_flips", flips);
}

TEST(MessageBitFlips, EveryDataBitFlipIsCaughtByTheCrcItself) {
  // Stronger than the above for the payload: with the identifier intact, each of the 64 data bits is caught
  // by the CRC, never by a later value check.
  for (const hal::CanFrame& f : testing::sample_frames(NodeIds{}, 13, 2)) {
    for (unsigned p = 17; p < kFramePositions; ++p) {
      ASSERT_EQ(validate(flip(f, p), NodeIds{}), DecodeStatus::kWrongCrc)
          << std::hex << f.id << std::dec << " " << p;
    }
  }
}

TEST(MessageBitFlips, IdentifierFlipsIntoAnotherMessageFailItsCrc) {
  // The data ID covers the identifier, so a flip that lands on another protocol identifier fails the CRC.
  int into_other_message = 0;
  for (const hal::CanFrame& f : testing::sample_frames(NodeIds{}, 17, 2)) {
    for (unsigned p = 0; p < 11; ++p) {
      const hal::CanFrame g = flip(f, p);
      if (identify(g.id, NodeIds{}) == MessageKind::kUnknown) continue;
      ++into_other_message;
      EXPECT_EQ(validate(g, NodeIds{}), DecodeStatus::kWrongCrc);
    }
  }
  EXPECT_GT(into_other_message, 0);
}

TEST(MessageBitFlips, EveryDoubleBitFlipInTheDataIsDetected) {
  int patterns = 0;
  for (const Codec& c : codecs()) {
    const hal::CanFrame f = valid_frame(c.kind);
    for (unsigned a = 0; a < 64; ++a) {
      for (unsigned b = a + 1; b < 64; ++b) {
        const hal::CanFrame g = flip(flip(f, 17 + a), 17 + b);
        ASSERT_EQ(validate(g, NodeIds{}), DecodeStatus::kWrongCrc) << c.name << " " << a << " " << b;
        ++patterns;
      }
    }
  }
  EXPECT_EQ(patterns, 15 * 2016);
}

}  // namespace
}  // namespace diffbot::protocol
