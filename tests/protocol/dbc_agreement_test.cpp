// firmware/protocol/diffbot.dbc against the firmware's encoders and decoders: identifiers, dlc, senders,
// attributes, and for every signal its bit position, length, sign, scale, offset and range, checked by
// encoding with one side and decoding with the other, in both directions, including CRC and counter. The
// motor frames' range selector is a DBC multiplexer with one multiplexed signal per range and field; every
// range is checked.

#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <set>

#include <gtest/gtest.h>

#include "dbc.hpp"
#include "diffbot/protocol/crc8.hpp"
#include "diffbot/protocol/message_layouts.hpp"
#include "diffbot/protocol/messages.hpp"
#include "message_table.hpp"

namespace diffbot::protocol {
namespace {

using testing::Codec;
using testing::codecs;
using testing::FieldKind;
using testing::Values;
namespace dbc = tools::dbc;

const dbc::Database& database() {
  static const dbc::Database db = dbc::parse_file(DIFFBOT_PROTOCOL_DBC_PATH);
  return db;
}

const dbc::Message& message_of(const Codec& c) {
  const dbc::Message* m = database().find_message(frame_id(c.kind, NodeIds{}));
  if (m == nullptr) throw std::logic_error("no DBC message for " + c.name);
  return *m;
}

const char* role_name(NodeRole r) {
  switch (r) {
    case NodeRole::kController:
      return "CONTROLLER";
    case NodeRole::kDriver:
      return "DRIVER";
    case NodeRole::kVision:
      return "VISION";
    case NodeRole::kBench:
      return "BENCH";
  }
  return "?";
}

int attribute_int(const dbc::Message& m, const char* name) {
  const auto v = database().attribute(m, name);
  if (!v) throw std::logic_error(std::string("attribute ") + name + " missing on " + m.name);
  return std::stoi(*v);
}

/// Builds a frame from the DBC alone: signals from physical values, counter, CRC from the data ID attribute.
/// Ranged messages: the selector is the range the test computes (Codec::range_of), and each ranged field
/// goes into that range's multiplexed signal.
hal::CanFrame dbc_encode(const Codec& c, const dbc::Message& m, const Values& field_values,
                         std::uint8_t counter) {
  const Values v = c.signal_values(field_values);
  hal::CanFrame f;
  f.id = m.id;
  f.dlc = static_cast<std::uint8_t>(m.dlc);
  for (const dbc::Signal& s : m.signals) {
    const auto role = database().attribute(s, "DiffbotE2eRole");
    if (role && *role != "None") continue;
    if (s.mux_value && v.count(s.name) == 0) continue;  // another range's signal
    const auto bits = dbc::encode_physical(s, v.at(s.name));
    if (!bits) throw std::logic_error("DBC cannot encode " + s.name);
    dbc::insert_bits(s, *bits, f.data.data(), f.data.size());
  }
  dbc::insert_bits(*m.find_signal("counter"), counter, f.data.data(), f.data.size());
  const auto id = static_cast<std::uint16_t>(attribute_int(m, "DiffbotDataId"));
  std::uint8_t covered[9] = {static_cast<std::uint8_t>(id & 0xFF), static_cast<std::uint8_t>(id >> 8)};
  for (int i = 1; i < 8; ++i) covered[i + 1] = f.data[static_cast<std::size_t>(i)];
  dbc::insert_bits(*m.find_signal("crc"), crc8_j1850(covered, sizeof covered), f.data.data(), f.data.size());
  return f;
}

/// Half a step of the field at range k (range 0 for unranged fields), plus float rounding.
double tolerance(const testing::Field& fd, int k = 0) {
  if (!fd.ranged()) k = 0;
  return fd.kind == FieldKind::kScaled ? 0.5 * fd.resolution_at(k) + 1e-6 * std::fabs(fd.max_at(k)) : 0.0;
}

/// The DBC signal that carries a field in this payload: the field's own for unranged fields, the present
/// multiplexed signal for ranged ones.
const dbc::Signal& present_signal(const dbc::Message& m, const testing::Field& fd, const hal::CanFrame& f) {
  for (int k = 0; k < fd.ranges; ++k) {
    const dbc::Signal* s = m.find_signal(fd.signal_name(k));
    if (s == nullptr) throw std::logic_error("no DBC signal " + fd.signal_name(k));
    if (dbc::present(m, *s, f.data.data(), f.dlc)) return *s;
  }
  throw std::logic_error("no present DBC signal for " + fd.name);
}

TEST(DiffbotDbc, ParsesAndHoldsOneMessagePerKind) {
  const dbc::Database& db = database();
  EXPECT_EQ(db.messages.size(), kMessageKindCount);
  EXPECT_EQ(db.nodes, (std::vector<std::string>{"CONTROLLER", "DRIVER", "VISION", "BENCH"}));
  EXPECT_EQ(db.attribute("ProtocolVersion"), std::to_string(kProtocolVersion));
  EXPECT_EQ(db.attribute("Baudrate"), "500000");
  for (const MessageInfo& info : kMessages) {
    const dbc::Message* m = db.find_message(frame_id(info.kind, NodeIds{}));
    ASSERT_NE(m, nullptr) << info.name;
    EXPECT_EQ(m->name, info.name);
    EXPECT_EQ(m->dlc, kFrameDlc);
    EXPECT_FALSE(m->extended);
    EXPECT_EQ(m->sender, role_name(info.sender)) << info.name;
    EXPECT_FALSE(m->comment.empty()) << info.name;
  }
}

TEST(DiffbotDbc, AttributesMatchTheIdentifierScheme) {
  for (const MessageInfo& info : kMessages) {
    const dbc::Message& m = *database().find_message(frame_id(info.kind, NodeIds{}));
    EXPECT_EQ(attribute_int(m, "DiffbotDataId"), data_id(m.id)) << info.name;
    EXPECT_EQ(attribute_int(m, "DiffbotIdBase"), static_cast<int>(info.base)) << info.name;
    EXPECT_EQ(database().attribute(m, "DiffbotIdNode"), role_name(info.id_node)) << info.name;
    if (info.period_ms == 0) {
      EXPECT_EQ(database().attribute(m, "GenMsgSendType"), "Event") << info.name;
    } else {
      EXPECT_EQ(database().attribute(m, "GenMsgSendType"), "Cyclic") << info.name;
      EXPECT_EQ(attribute_int(m, "GenMsgCycleTime"), info.period_ms) << info.name;
    }
  }
  const dbc::Message& command = *database().find_message("Command");
  EXPECT_EQ(command.extra_senders, (std::vector<std::string>{"BENCH", "VISION"}));
}

TEST(DiffbotDbc, SignalsAreTheStructFieldsPlusCrcAndCounter) {
  for (const Codec& c : codecs()) {
    const dbc::Message& m = message_of(c);
    std::set<std::string> expected{"crc", "counter"};
    for (const auto& fd : c.fields) {
      for (int k = 0; k < fd.ranges; ++k) expected.insert(fd.signal_name(k));
    }
    if (c.ranged()) expected.insert(testing::kRangeSignal);
    std::set<std::string> actual;
    for (const dbc::Signal& s : m.signals) {
      actual.insert(s.name);
      EXPECT_EQ(s.order, dbc::ByteOrder::kIntel) << c.name << "." << s.name;
      EXPECT_EQ(s.value_type, dbc::ValueType::kInteger);
      EXPECT_EQ(s.offset, 0.0);
      EXPECT_FALSE(s.comment.empty()) << c.name << "." << s.name;
      EXPECT_FALSE(s.receivers.empty());
    }
    EXPECT_EQ(actual, expected) << c.name;
    const dbc::Signal& crc = *m.find_signal("crc");
    const dbc::Signal& counter = *m.find_signal("counter");
    EXPECT_EQ(database().attribute(crc, "DiffbotE2eRole"), "Crc");
    EXPECT_EQ(database().attribute(counter, "DiffbotE2eRole"), "Counter");
    EXPECT_EQ(crc.start_bit, 0u);
    EXPECT_EQ(crc.length, 8u);
    EXPECT_EQ(counter.start_bit, 8u);
    EXPECT_EQ(counter.length, 4u);
    EXPECT_FALSE(crc.is_signed || counter.is_signed);
    // Ranged messages: the selector is the one multiplexer, each range of a field is multiplexed on it.
    for (const dbc::Signal& s : m.signals) {
      EXPECT_EQ(s.is_multiplexer, s.name == testing::kRangeSignal) << c.name << "." << s.name;
    }
    for (const auto& fd : c.fields) {
      for (int k = 0; k < fd.ranges; ++k) {
        const dbc::Signal& s = *m.find_signal(fd.signal_name(k));
        if (fd.ranged()) {
          EXPECT_EQ(s.mux_value, std::optional<std::int64_t>{k}) << c.name << "." << s.name;
        } else {
          EXPECT_FALSE(s.mux_value.has_value()) << c.name << "." << s.name;
        }
      }
    }
    if (c.ranged()) {
      const dbc::Signal& range = *m.find_signal(testing::kRangeSignal);
      EXPECT_EQ(range.length, 2u);
      EXPECT_EQ(range.minimum, 0.0);
      EXPECT_EQ(range.maximum, static_cast<double>(kMaxRange));
      EXPECT_FALSE(range.is_signed);
    }
  }
}

TEST(DiffbotDbc, ScaleAndRangeOfEverySignalMatchTheFirmwareLimits) {
  int checked = 0;
  for (const Codec& c : codecs()) {
    const dbc::Message& m = message_of(c);
    for (const auto& fd : c.fields) {
      for (int k = 0; k < fd.ranges; ++k) {
        const dbc::Signal& s = *m.find_signal(fd.signal_name(k));
        const std::string name = c.name + "." + s.name;
        EXPECT_NEAR(s.factor, fd.resolution_at(k), 1e-12 * fd.resolution_at(k)) << name;
        EXPECT_NEAR(s.minimum, fd.min_at(k), 1e-6 * std::fabs(fd.min_at(k)) + 1e-12) << name;
        EXPECT_NEAR(s.maximum, fd.max_at(k), 1e-6 * std::fabs(fd.max_at(k))) << name;
        EXPECT_EQ(s.is_signed, fd.min < 0.0) << name;
        if (fd.kind == FieldKind::kFlag) {
          EXPECT_EQ(s.length, 1u);
        }
        if (k > 0) {  // the same bits as range 0's signal
          const dbc::Signal& base = *m.find_signal(fd.name);
          EXPECT_EQ(s.start_bit, base.start_bit) << name;
          EXPECT_EQ(s.length, base.length) << name;
        }
        ++checked;
      }
    }
  }
  // 49 fields; u1, u2 and both wheels' wheel_speed and current have three more ranges each.
  EXPECT_EQ(checked, 49 + 6 * 3);
}

// The firmware's layout table (message_layouts.hpp) names each field's bits: the DBC signal of that name has
// the same bits (range 0's signal for a ranged field). The behavioural tests below catch a field whose bits,
// scale or member are wrong; this one catches a right field under the wrong name.
TEST(DiffbotDbc, EveryFieldOfTheFirmwareLayoutTableIsTheDbcSignalOfItsName) {
  int checked = 0;
  for (const Codec& c : codecs()) {
    const dbc::Message& m = message_of(c);
    for (const layout::Signal& fs : layout::signals(c.kind)) {
      const dbc::Signal* s = m.find_signal(fs.name);
      ASSERT_NE(s, nullptr) << c.name << "." << fs.name;
      EXPECT_EQ(s->start_bit, fs.start) << c.name << "." << fs.name;
      EXPECT_EQ(s->length, fs.length) << c.name << "." << fs.name;
      EXPECT_EQ(s->is_signed, fs.min_code < 0) << c.name << "." << fs.name;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 49);
}

TEST(DiffbotDbc, SyncIsTheHeaderAloneFromTheControllerToTheDrivers) {
  const dbc::Message* m = database().find_message("Sync");
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->id, 0x081u);
  EXPECT_EQ(m->sender, "CONTROLLER");
  ASSERT_EQ(m->signals.size(), 2u);  // crc and counter: every other bit reserved
  for (const dbc::Signal& s : m->signals) {
    EXPECT_EQ(s.receivers, (std::vector<std::string>{"DRIVER"})) << s.name;
  }
  EXPECT_EQ(attribute_int(*m, "DiffbotDataId"), 0x0881);
}

TEST(DiffbotDbc, EnumeratorNamesMatchTheFirmware) {
  const dbc::Signal& code = *database().find_message("Command")->find_signal("code");
  EXPECT_EQ(code.value_names.at(static_cast<int>(CommandCode::kEnable)), "enable");
  EXPECT_EQ(code.value_names.at(static_cast<int>(CommandCode::kDisable)), "disable");
  EXPECT_EQ(code.value_names.at(static_cast<int>(CommandCode::kClearFaults)), "clear_faults");
  EXPECT_EQ(code.value_names.at(static_cast<int>(CommandCode::kEstop)), "estop");
  const dbc::Signal& state = *database().find_message("Heartbeat")->find_signal("state");
  EXPECT_EQ(state.value_names.at(static_cast<int>(NodeState::kBoot)), "boot");
  EXPECT_EQ(state.value_names.at(static_cast<int>(NodeState::kIdle)), "idle");
  EXPECT_EQ(state.value_names.at(static_cast<int>(NodeState::kRunning)), "running");
  EXPECT_EQ(state.value_names.at(static_cast<int>(NodeState::kFault)), "fault");
  EXPECT_EQ(state.value_names.at(static_cast<int>(NodeState::kEstop)), "estop");
}

TEST(DiffbotDbc, SignalBitsDoNotOverlapAndEveryOtherBitIsReservedInTheFirmware) {
  for (const Codec& c : codecs()) {
    const dbc::Message& m = message_of(c);
    // Multiplexed signals share bits across ranges by design: no overlap within one multiplexer value.
    std::uint64_t covered = 0;
    for (std::int64_t mux = 0; mux < (c.ranged() ? kRangeCount : 1); ++mux) {
      std::uint64_t in_layout = 0;
      for (const dbc::Signal& s : m.signals) {
        if (s.mux_value && *s.mux_value != mux) continue;
        for (std::uint32_t b = 0; b < s.length; ++b) {
          const std::uint64_t bit = std::uint64_t{1} << (s.start_bit + b);
          EXPECT_EQ(in_layout & bit, 0u) << c.name << "." << s.name << " overlaps at bit " << s.start_bit + b;
          in_layout |= bit;
        }
      }
      if (mux > 0) {
        EXPECT_EQ(in_layout, covered) << c.name << ": every range covers the same bits";
      }
      covered |= in_layout;
    }
    std::mt19937 rng(1);
    const Values zero = testing::sample_values(c, rng, 0).front();
    for (unsigned bit = 12; bit < 64; ++bit) {
      hal::CanFrame f = dbc_encode(c, m, zero, 0);
      f.data[bit / 8] = static_cast<std::uint8_t>(f.data[bit / 8] ^ (1u << (bit % 8)));
      f.data[0] = frame_crc(data_id(f.id), f.data);
      Values v;
      std::uint8_t counter = 0;
      const DecodeStatus s = c.decode(f, NodeIds{}, v, counter);
      if (covered & (std::uint64_t{1} << bit)) {
        EXPECT_NE(s, DecodeStatus::kReservedBits) << c.name << " bit " << bit << " is a DBC signal bit";
      } else {
        EXPECT_EQ(s, DecodeStatus::kReservedBits) << c.name << " bit " << bit << " is in no DBC signal";
      }
    }
  }
}

TEST(DiffbotDbc, FirmwareFramesDecodeThroughTheDbc) {
  std::mt19937 rng(99);
  int frames = 0;
  for (const Codec& c : codecs()) {
    const dbc::Message& m = message_of(c);
    for (std::uint8_t counter = 0; counter < 16; counter += 5) {
      for (const Values& v : testing::sample_values(c, rng, 16)) {
        hal::CanFrame f;
        ASSERT_EQ(c.encode(v, counter, NodeIds{}, f), EncodeStatus::kOk);
        ASSERT_EQ(f.id, m.id);
        ASSERT_EQ(f.dlc, m.dlc);
        Values fw;
        std::uint8_t k = 0;
        ASSERT_EQ(c.decode(f, NodeIds{}, fw, k), DecodeStatus::kOk);
        const int range = c.range_of(v);
        for (const auto& fd : c.fields) {
          const dbc::Signal& s = present_signal(m, fd, f);
          EXPECT_EQ(s.name, fd.signal_name(fd.ranged() ? range : 0)) << c.name << ": the range picked";
          const double through_dbc = dbc::physical_value(s, dbc::extract_bits(s, f.data.data(), f.dlc));
          EXPECT_NEAR(through_dbc, v.at(fd.name), tolerance(fd, range)) << c.name << "." << s.name;
          EXPECT_NEAR(through_dbc, fw.at(fd.name), 1e-6 * std::fabs(s.maximum)) << c.name << "." << s.name;
          EXPECT_TRUE(dbc::in_range(s, through_dbc)) << c.name << "." << s.name;
        }
        const auto bits = [&](const char* n) {
          return dbc::extract_bits(*m.find_signal(n), f.data.data(), f.dlc);
        };
        if (c.ranged()) {
          EXPECT_EQ(bits(testing::kRangeSignal), static_cast<std::uint64_t>(range)) << c.name;
        }
        EXPECT_EQ(bits("counter"), counter);
        EXPECT_EQ(bits("crc"), f.data[0]);
        const auto id = static_cast<std::uint16_t>(attribute_int(m, "DiffbotDataId"));
        std::uint8_t covered[9] = {static_cast<std::uint8_t>(id & 0xFF), static_cast<std::uint8_t>(id >> 8)};
        for (int i = 1; i < 8; ++i) covered[i + 1] = f.data[static_cast<std::size_t>(i)];
        EXPECT_EQ(bits("crc"), crc8_j1850(covered, sizeof covered)) << c.name;
        ++frames;
      }
    }
  }
  // Three ranged messages add, per range above 0, both extremes and two edges per ranged field.
  EXPECT_EQ(frames, 15 * 4 * (5 + 16) + 3 * 4 * 3 * (2 + 2 * 2));
}

TEST(DiffbotDbc, DbcFramesDecodeThroughTheFirmwareAndEqualItsOwnFrames) {
  std::mt19937 rng(314);
  for (const Codec& c : codecs()) {
    const dbc::Message& m = message_of(c);
    for (std::uint8_t counter : {0, 1, 14, 15}) {
      for (const Values& v : testing::sample_values(c, rng, 16)) {
        const hal::CanFrame from_dbc = dbc_encode(c, m, v, counter);
        Values fw;
        std::uint8_t k = 0;
        ASSERT_EQ(c.decode(from_dbc, NodeIds{}, fw, k), DecodeStatus::kOk) << c.name;
        EXPECT_EQ(k, counter);
        for (const auto& fd : c.fields) {
          EXPECT_NEAR(fw.at(fd.name), v.at(fd.name), tolerance(fd, c.range_of(v)))
              << c.name << "." << fd.name;
        }
        hal::CanFrame from_firmware;
        ASSERT_EQ(c.encode(v, counter, NodeIds{}, from_firmware), EncodeStatus::kOk);
        EXPECT_EQ(from_firmware.data, from_dbc.data) << c.name;
        EXPECT_EQ(from_firmware.id, from_dbc.id);
        EXPECT_EQ(from_firmware.dlc, from_dbc.dlc);
      }
    }
  }
}

// Every raw code of every scaled signal (every 97th code of the 24-bit ones), at every range of the ranged
// ones (the selector set to the signal's multiplexer value, the other fields zero): the firmware accepts
// exactly the codes whose DBC value lies in [min, max] and, above range 0, beyond range k - 1's span (a
// smaller code is one the encoder sends at range k - 1), decodes them to the DBC's value, and re-encodes the
// identical frame; it reports the most negative code (all ones when unsigned) as not finite and every other
// code as out of range.
TEST(DiffbotDbc, EveryRawCodeOfEveryScaledSignalAgrees) {
  long long accepted = 0;
  long long rejected = 0;
  for (const Codec& c : codecs()) {
    const dbc::Message& m = message_of(c);
    std::mt19937 rng(1);
    const Values zero = testing::sample_values(c, rng, 0).front();
    for (const auto& fd : c.fields) {
      if (fd.kind != FieldKind::kScaled) continue;
      for (int range = 0; range < fd.ranges; ++range) {
        hal::CanFrame base = dbc_encode(c, m, zero, 3);
        if (fd.ranged()) {
          dbc::insert_bits(*m.find_signal(testing::kRangeSignal), static_cast<std::uint64_t>(range),
                           base.data.data(), base.dlc);
        }
        const dbc::Signal& s = *m.find_signal(fd.signal_name(range));
        const std::uint64_t codes = std::uint64_t{1} << s.length;
        const std::uint64_t stride = s.length > 16 ? 97 : 1;
        const std::uint64_t invalid = s.is_signed ? (codes >> 1) : codes - 1;
        std::vector<std::uint64_t> to_try;
        for (std::uint64_t code = 0; code < codes; code += stride) to_try.push_back(code);
        const auto raw_max = static_cast<std::int64_t>(std::llround(s.maximum / s.factor));
        for (std::int64_t r : {raw_max - 1, raw_max, raw_max + 1, -raw_max - 1, -raw_max, -raw_max + 1}) {
          to_try.push_back(static_cast<std::uint64_t>(r) &
                           (codes - 1));  // two's complement within the length
        }
        to_try.push_back(codes - 1);
        to_try.push_back(invalid);
        for (const std::uint64_t code : to_try) {
          hal::CanFrame f = base;
          dbc::insert_bits(s, code, f.data.data(), f.dlc);
          f.data[0] = frame_crc(data_id(f.id), f.data);
          const double phys = dbc::physical_value(s, code);
          Values fw;
          std::uint8_t k = 0;
          const DecodeStatus status = c.decode(f, NodeIds{}, fw, k);
          if (code == invalid) {
            ASSERT_EQ(status, DecodeStatus::kNotFinite) << c.name << "." << fd.name;
            ++rejected;
          } else if (dbc::in_range(s, phys) &&
                     (range == 0 || std::fabs(phys) > fd.max_at(range - 1) * (1.0 + 1e-9))) {
            ASSERT_EQ(status, DecodeStatus::kOk) << c.name << "." << fd.name << " code " << code;
            ASSERT_NEAR(fw.at(fd.name), phys, 1e-7 * std::fabs(s.maximum)) << c.name << "." << s.name;
            hal::CanFrame again;
            ASSERT_EQ(c.encode(fw, 3, NodeIds{}, again), EncodeStatus::kOk);
            ASSERT_EQ(again.data, f.data) << c.name << "." << fd.name << " code " << code;
            ++accepted;
          } else {
            ASSERT_EQ(status, DecodeStatus::kOutOfRange) << c.name << "." << s.name << " code " << code;
            ++rejected;
          }
        }
      }
    }
  }
  std::printf("[raw codes] %lld accepted and re-encoded identically, %lld rejected\n", accepted, rejected);
  EXPECT_GT(accepted, 1000000);
}

}  // namespace
}  // namespace diffbot::protocol
