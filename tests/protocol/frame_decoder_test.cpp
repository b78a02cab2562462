#include "frame_decoder.hpp"

#include <gtest/gtest.h>

#include "diffbot/protocol/messages.hpp"

namespace diffbot::tools {
namespace {

const dbc::Database& database() {
  static const dbc::Database db = dbc::parse_file(DIFFBOT_PROTOCOL_DBC_PATH);
  return db;
}

hal::CanFrame reference_frame(float v, float omega, std::uint8_t counter, const protocol::NodeIds& ids = {}) {
  hal::CanFrame f;
  EXPECT_EQ(protocol::encode(protocol::Reference{v, omega}, counter, ids, f), protocol::EncodeStatus::kOk);
  return f;
}

double value(const DecodedFrame& d, const std::string& name) {
  for (const DecodedSignal& s : d.signals) {
    if (s.signal->name == name) return s.value;
  }
  ADD_FAILURE() << "no signal " << name;
  return 0.0;
}

TEST(FrameDecoder, DecodesFirmwareFramesThroughTheDbcAndChecksTheE2eFields) {
  FrameDecoder decoder(database());
  DecodedFrame d = decoder.decode(reference_frame(0.2f, -0.15f, 3));
  ASSERT_NE(d.message, nullptr);
  EXPECT_EQ(d.message->name, "Reference");
  EXPECT_TRUE(d.dlc_ok);
  EXPECT_NEAR(value(d, "v_r"), 0.2, 1e-9);
  EXPECT_NEAR(value(d, "omega_r"), -0.15, 1e-9);
  EXPECT_EQ(d.crc_ok, true);
  EXPECT_EQ(d.counter, 3);
  EXPECT_EQ(d.e2e, protocol::E2eStatus::kInitial);
  EXPECT_TRUE(d.all_in_range());
  d = decoder.decode(reference_frame(0.2f, -0.15f, 4));
  EXPECT_EQ(d.e2e, protocol::E2eStatus::kOk);
  d = decoder.decode(reference_frame(0.2f, -0.15f, 4));
  EXPECT_EQ(d.e2e, protocol::E2eStatus::kRepeated);
  d = decoder.decode(reference_frame(0.2f, -0.15f, 12));
  EXPECT_EQ(d.e2e, protocol::E2eStatus::kWrongSequence);
}

TEST(FrameDecoder, FlagsBadCrcWrongDlcUnknownIdsAndOutOfRangeValues) {
  FrameDecoder decoder(database());
  hal::CanFrame f = reference_frame(1.0f, 0.0f, 0);
  f.data[3] ^= 0x40;
  DecodedFrame d = decoder.decode(f);
  EXPECT_EQ(d.crc_ok, false);
  EXPECT_EQ(d.e2e, protocol::E2eStatus::kWrongCrc);

  f = reference_frame(1.0f, 0.0f, 0);
  f.dlc = 6;
  d = decoder.decode(f);
  ASSERT_NE(d.message, nullptr);
  EXPECT_FALSE(d.dlc_ok);
  EXPECT_TRUE(d.signals.empty());

  f.id = 0x7F0;
  f.dlc = 8;
  EXPECT_EQ(decoder.decode(f).message, nullptr);

  f = reference_frame(1.0f, 0.0f, 1);
  f.data[2] = 0x89;  // v_r = 0x1389 = 5001 mm/s, above the DBC maximum
  f.data[3] = 0x13;
  d = decoder.decode(f);
  EXPECT_FALSE(d.all_in_range());
}

TEST(FrameDecoder, NodeIdsRemapTheIdentifiers) {
  const protocol::NodeIds ids{4, 5, 6};
  FrameDecoder remapped(database(), ids);
  DecodedFrame d = remapped.decode(reference_frame(0.5f, 0.0f, 0, ids));
  ASSERT_NE(d.message, nullptr);
  EXPECT_EQ(d.message->name, "Reference");
  EXPECT_EQ(d.crc_ok, true);  // the data ID follows the identifier
  FrameDecoder plain(database());
  EXPECT_EQ(plain.decode(reference_frame(0.5f, 0.0f, 0, ids)).message, nullptr);
  EXPECT_THROW(FrameDecoder(database(), protocol::NodeIds{16, 0, 0}), std::invalid_argument);
  FrameDecoder same(database(), protocol::NodeIds{1, 1, 1});  // bases differ: equal node ids never collide
  EXPECT_EQ(same.decode(reference_frame(0.5f, 0.0f, 0, protocol::NodeIds{1, 1, 1})).crc_ok, true);
}

TEST(FrameDecoder, TableRowAndJsonCarryEverySignalWithUnits) {
  FrameDecoder decoder(database());
  CandumpRecord r;
  r.timestamp = "1700000000.123456";
  r.interface = "vcan0";
  hal::CanFrame f;
  ASSERT_EQ(protocol::encode(protocol::Heartbeat{protocol::NodeState::kRunning, 0x21, 3, 0, 1}, 2,
                             protocol::NodeIds{}, f),
            protocol::EncodeStatus::kOk);
  r.frame = f;
  const DecodedFrame d = decoder.decode(f);
  const std::string row = table_row(r, d);
  EXPECT_NE(row.find("0x701"), std::string::npos) << row;
  EXPECT_NE(row.find("Heartbeat"), std::string::npos);
  EXPECT_NE(row.find("crc ok #2 initial"), std::string::npos) << row;
  EXPECT_NE(row.find("state=2(running)"), std::string::npos) << row;
  EXPECT_NE(row.find("invalid_frames=3 frames"), std::string::npos) << row;
  const nlohmann::json j = to_json(7, r, d);
  EXPECT_EQ(j["line"], 7);
  EXPECT_EQ(j["message"], "Heartbeat");
  EXPECT_EQ(j["signals"]["faults"], 33.0);
  EXPECT_EQ(j["signals"]["counter"], 2.0);
  EXPECT_EQ(j["crc_ok"], true);
  EXPECT_EQ(j["e2e"], "initial");
  // After the CRC byte: counter and state, faults 0x21 in bits 16..35, invalid_frames 3 in bits 36..47.
  EXPECT_EQ(j["data"].get<std::string>().substr(2), "22210030000001");
}

TEST(FrameDecoder, SyncDecodesToItsCounterAlone) {
  FrameDecoder decoder(database());
  CandumpRecord r;
  r.timestamp = "1700000000.200000";
  r.interface = "vcan0";
  hal::CanFrame f;
  ASSERT_EQ(protocol::encode(protocol::Sync{}, 5, protocol::NodeIds{}, f), protocol::EncodeStatus::kOk);
  r.frame = f;
  DecodedFrame d = decoder.decode(f);
  ASSERT_NE(d.message, nullptr);
  EXPECT_EQ(d.message->name, "Sync");
  EXPECT_EQ(d.crc_ok, true);
  EXPECT_EQ(d.counter, 5);
  EXPECT_EQ(d.e2e, protocol::E2eStatus::kInitial);
  const std::string row = table_row(r, d);
  EXPECT_NE(row.find("0x081"), std::string::npos) << row;
  EXPECT_NE(row.find("Sync"), std::string::npos) << row;
  EXPECT_NE(row.find("crc ok #5 initial"), std::string::npos) << row;
  const nlohmann::json j = to_json(1, r, d);
  EXPECT_EQ(j["message"], "Sync");
  EXPECT_EQ(j["signals"].size(), 2u);  // crc and counter
  EXPECT_EQ(j["signals"]["counter"], 5.0);
  ASSERT_EQ(protocol::encode(protocol::Sync{}, 7, protocol::NodeIds{}, f), protocol::EncodeStatus::kOk);
  d = decoder.decode(f);
  EXPECT_EQ(d.e2e, protocol::E2eStatus::kOkSomeLost);  // SYNC 6 missing
}

TEST(FrameDecoder, DecimalsFollowTheFactor) {
  dbc::Signal s;
  s.factor = 0.001;
  EXPECT_EQ(decimals_for(s), 3);
  s.factor = 0.0005;
  EXPECT_EQ(decimals_for(s), 4);
  s.factor = 1.0;
  EXPECT_EQ(decimals_for(s), 0);
  s.factor = 0.000001;
  EXPECT_EQ(decimals_for(s), 6);
}

}  // namespace
}  // namespace diffbot::tools
