#include "diffbot/hal/candump.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "log2long.hpp"

namespace diffbot::hal {
namespace {

CandumpRecord parse_ok(const char* line) {
  std::string error;
  const auto r = parse_candump_line(line, error);
  EXPECT_TRUE(r.has_value()) << line << ": " << error;
  return r.value_or(CandumpRecord{});
}

std::string parse_error(const char* line) {
  std::string error;
  EXPECT_FALSE(parse_candump_line(line, error).has_value()) << line;
  return error;
}

TEST(Candump, ParsesAStandardFrame) {
  const CandumpRecord r = parse_ok("(1700000000.123456) vcan0 123#0011223344556677");
  EXPECT_EQ(r.timestamp, "1700000000.123456");
  EXPECT_EQ(r.interface, "vcan0");
  EXPECT_EQ(r.frame.id, 0x123u);
  EXPECT_EQ(r.frame.flags, kCanFlagNone);
  EXPECT_EQ(r.frame.dlc, 8);
  EXPECT_EQ(r.frame.data[0], 0x00);
  EXPECT_EQ(r.frame.data[7], 0x77);
  EXPECT_EQ(format_frame(r.frame), "123#0011223344556677");
}

TEST(Candump, ParsesShortExtendedRemoteFdAndErrorFrames) {
  CandumpRecord r = parse_ok("(0.5) can1 7FF#AB");
  EXPECT_EQ(r.frame.dlc, 1);
  EXPECT_EQ(r.frame.data[0], 0xAB);
  r = parse_ok("(1.000001) can0 103#");
  EXPECT_EQ(r.frame.dlc, 0);
  r = parse_ok("(1.0) can0 1234ABCD#0102");
  EXPECT_EQ(r.frame.flags, kCanFlagExtended);
  EXPECT_EQ(r.frame.id, 0x1234ABCDu);
  EXPECT_EQ(format_frame(r.frame), "1234ABCD#0102");
  r = parse_ok("(1.0) can0 123#R");
  EXPECT_TRUE(r.frame.flags & kCanFlagRemote);
  r = parse_ok("(1.0) can0 123#R4");
  EXPECT_EQ(r.frame.dlc, 4);
  r = parse_ok("(1.0) can0 123##1001122");
  EXPECT_TRUE(r.fd);
  EXPECT_EQ(r.fd_data.size(), 3u);
  r = parse_ok("(1.0) can0 20000080#0000000000000000");
  EXPECT_TRUE(r.error_frame);
  r = parse_ok("(1.0) can0 123#0011223344556677_C");
  EXPECT_EQ(r.frame.dlc, 12);
  EXPECT_EQ(format_frame(r.frame), "123#0011223344556677_C");
  r = parse_ok("  (1.0) can0 123#00  \r");
  EXPECT_EQ(r.frame.dlc, 1);
}

TEST(Candump, ReportsMalformedLines) {
  EXPECT_NE(parse_error("123#00").find("timestamp"), std::string::npos);
  EXPECT_NE(parse_error("(abc) can0 123#00").find("timestamp"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) can0").find("interface"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) can0 12300").find("'#'"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) can0 12#00").find("3 (standard)"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) can0 800#00").find("7FF"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) can0 12G#00").find("hex"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) can0 123#001").find("even"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) can0 123#001122334455667788").find("more than 8"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) can0 123#00_9").find("8 data bytes"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) can0 123#00 extra").find("after the frame"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) c\xF6n0 123#00").find("interface"), std::string::npos);
  EXPECT_TRUE(blank_line("   \t"));
  EXPECT_FALSE(blank_line(" x "));
}

TEST(Candump, RefusesTheIdentifierWidthsCanUtilsRefuses) {
  // What the virtual bus wrote for VESC frames before the id width followed the extended flag.
  EXPECT_NE(parse_error("(1.0) vbus0 90A#00").find("above 7FF"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) vbus0 1B0A#00").find("3 (standard) or 8 (extended)"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) vbus0 1234567#00").find("3 (standard) or 8 (extended)"), std::string::npos);
  EXPECT_NE(parse_error("(1.0) vbus0 123456789#00").find("3 (standard) or 8 (extended)"), std::string::npos);
}

TEST(Candump, LineWidthFollowsTheExtendedFlagNotTheValue) {
  CanFrame f;
  f.id = 0x90A;  // VESC STATUS (9) of controller 10: fits 11 bits in value, but is a 29-bit frame
  f.flags = kCanFlagExtended;
  f.dlc = 2;
  f.data[0] = 0x01;
  f.data[1] = 0xAB;
  EXPECT_EQ(candump_line(1000100, "vbus0", f), "(0000000001.000100) vbus0 0000090A#01AB");
  f.flags = kCanFlagNone;
  f.id = 0x7FF;
  f.dlc = 0;
  EXPECT_EQ(candump_line(0, "can0", f), "(0000000000.000000) can0 7FF#");
  const CandumpRecord r = parse_ok(candump_line(1000100, "vbus0", f).c_str());
  EXPECT_EQ(r.frame.id, 0x7FFu);
  EXPECT_EQ(r.timestamp, "0000000001.000100");
}

/// Frames of every kind the writer can meet: 11- and 29-bit ids at both ends of their ranges and in
/// between, every length, remote frames.
std::vector<CanFrame> every_kind_of_frame() {
  std::vector<CanFrame> out;
  const std::uint32_t std_ids[] = {0x000, 0x001, 0x081, 0x103, 0x701, 0x7FF};
  const std::uint32_t ext_ids[] = {0x0, 0x7FF, 0x90A, 0x1B0A, 0x1234ABCD, kCanExtendedIdMask};
  for (const bool extended : {false, true}) {
    for (const std::uint32_t id : extended ? ext_ids : std_ids) {
      for (std::uint8_t dlc = 0; dlc <= kCanMaxDlc; ++dlc) {
        CanFrame f;
        f.id = id;
        f.flags = extended ? kCanFlagExtended : kCanFlagNone;
        f.dlc = dlc;
        for (std::uint8_t i = 0; i < dlc; ++i) f.data[i] = static_cast<std::uint8_t>(0x11 * i + id);
        out.push_back(f);
      }
      CanFrame remote;
      remote.id = id;
      remote.flags = static_cast<std::uint8_t>((extended ? kCanFlagExtended : kCanFlagNone) | kCanFlagRemote);
      out.push_back(remote);
    }
  }
  return out;
}

TEST(Candump, CanUtilsLog2longReadsEveryLineTheWriterWritesWithItsIdFlagsAndData) {
  if (test_support::find_log2long().empty())
    GTEST_SKIP() << "log2long (can-utils) not installed: cmake/setup.sh installs it";
  const std::vector<CanFrame> frames = every_kind_of_frame();
  std::string log;
  for (std::size_t i = 0; i < frames.size(); ++i)
    log += candump_line(1000000u * i + 17u, "vbus0", frames[i]) + "\n";
  const test_support::Log2LongRun run = test_support::run_log2long(log);
  EXPECT_EQ(run.status, 0) << run.error;
  EXPECT_TRUE(run.unreadable.empty()) << run.unreadable.front();
  ASSERT_EQ(run.frames.size(), frames.size()) << run.error;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const CanFrame& want = frames[i];
    const CanFrame& got = run.frames[i].frame;
    EXPECT_EQ(got.id, want.id) << "line " << i + 1;
    EXPECT_EQ(got.flags, want.flags) << "line " << i + 1;
    if (want.flags & kCanFlagRemote) continue;
    ASSERT_EQ(got.dlc, want.dlc) << "line " << i + 1;
    for (std::uint8_t b = 0; b < want.dlc; ++b) EXPECT_EQ(got.data[b], want.data[b]) << "line " << i + 1;
    EXPECT_EQ(run.frames[i].interface, "vbus0");
  }
}

TEST(Candump, Log2longStopsAtTheLinesTheOldWriterWrote) {
  // The oracle itself: it must refuse what the reader refuses, or the test above proves nothing.
  if (test_support::find_log2long().empty())
    GTEST_SKIP() << "log2long (can-utils) not installed: cmake/setup.sh installs it";
  const test_support::Log2LongRun run =
      test_support::run_log2long("(0000000001.000000) vbus0 90A#00\n(0000000001.000100) vbus0 1B0A#0102\n");
  EXPECT_NE(run.status, 0);
  ASSERT_EQ(run.frames.size(), 1u);
  EXPECT_EQ(run.frames[0].frame.id, 0x10Au) << "misread as an 11-bit id";
  EXPECT_NE(run.error.find("incomplete CAN frame"), std::string::npos) << run.error;
}

}  // namespace
}  // namespace diffbot::hal
