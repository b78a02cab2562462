// The simulator's candump -L log (--canlog) read back by can-utils' log2long, for every drive protocol: every
// line, with the identifier, flags and data the frames had on the bus.

#include <gtest/gtest.h>

#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "diffbot/hal/candump.hpp"
#include "diffbot/protocol/vesc.hpp"
#include "log2long.hpp"
#include "runner/run.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {
namespace {

struct LoggedRun {
  RunLog log;
  std::string canlog;
};

LoggedRun logged_run(const std::string& protocol) {
  Scenario s;
  s.references = ReferenceMode::kTruth;
  apply_override(s, "drive.protocol=" + protocol);
  apply_override(s, "duration=3");
  validate_scenario(s);
  std::ostringstream canlog;
  LoggedRun r{record_virtual_bus(s, &canlog), {}};
  r.canlog = canlog.str();
  return r;
}

/// The log's lines as this project's reader sees them (it refuses what can-utils refuses).
std::vector<hal::CandumpRecord> our_reading(const std::string& canlog) {
  std::vector<hal::CandumpRecord> out;
  std::istringstream in(canlog);
  std::string line, error;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto r = hal::parse_candump_line(line, error);
    if (!r) {
      ADD_FAILURE() << "line " << number << ": " << error << ": " << line;
      continue;
    }
    out.push_back(*r);
  }
  return out;
}

/// The first line where log2long's reading differs from ours, or 0.
std::size_t first_difference(const std::vector<hal::CandumpRecord>& ours,
                             const test_support::Log2LongRun& theirs) {
  for (std::size_t i = 0; i < ours.size() && i < theirs.frames.size(); ++i) {
    const hal::CanFrame& a = ours[i].frame;
    const hal::CanFrame& b = theirs.frames[i].frame;
    bool same = a.id == b.id && a.flags == b.flags && a.dlc == b.dlc &&
                theirs.frames[i].timestamp == ours[i].timestamp;
    for (std::uint8_t k = 0; same && k < a.dlc; ++k) same = a.data[k] == b.data[k];
    if (!same) return i + 1;
  }
  return 0;
}

/// Every line back from log2long, each equal to our reading of it; returns the frames.
std::vector<hal::CandumpRecord> expect_log2long_reads_every_line(const LoggedRun& r) {
  const std::vector<hal::CandumpRecord> ours = our_reading(r.canlog);
  EXPECT_EQ(ours.size(), r.log.result.bus->frames) << "one line per frame on the wire";
  const test_support::Log2LongRun theirs = test_support::run_log2long(r.canlog);
  EXPECT_EQ(theirs.status, 0) << theirs.error;
  EXPECT_TRUE(theirs.unreadable.empty()) << theirs.unreadable.front();
  EXPECT_EQ(theirs.frames.size(), ours.size()) << theirs.error;
  EXPECT_EQ(first_difference(ours, theirs), 0u) << "the first line log2long reads differently";
  return ours;
}

TEST(CanlogInterop, Log2longReadsEveryLineOfANativeRunWithItsIdsFlagsAndData) {
  if (test_support::find_log2long().empty())
    GTEST_SKIP() << "log2long (can-utils) not installed: cmake/setup.sh installs it";
  const LoggedRun r = logged_run("native");
  const auto frames = expect_log2long_reads_every_line(r);
  ASSERT_GT(frames.size(), 1000u);
  for (const auto& f : frames) ASSERT_EQ(f.frame.flags, hal::kCanFlagNone) << "the native protocol is 11-bit";
}

TEST(CanlogInterop, Log2longReadsEveryLineOfAVescRunWithTheExtendedIdsTheFramesHad) {
  if (test_support::find_log2long().empty())
    GTEST_SKIP() << "log2long (can-utils) not installed: cmake/setup.sh installs it";
  const LoggedRun r = logged_run("vesc");
  const auto frames = expect_log2long_reads_every_line(r);
  // VESC's 29-bit ids are command << 8 | controller id (10 right, 11 left by default); the status and duty
  // frames among them have small values (0x90A) that an id printed by value would pass off as 11-bit.
  namespace vesc = protocol::vesc;
  std::set<std::uint32_t> commands;
  for (const vesc::Packet p :
       {vesc::Packet::kSetDuty, vesc::Packet::kSetCurrent, vesc::Packet::kSetCurrentBrake,
        vesc::Packet::kSetRpm, vesc::Packet::kStatus, vesc::Packet::kStatus4, vesc::Packet::kStatus5})
    commands.insert(static_cast<std::uint32_t>(p));
  std::size_t extended = 0, small = 0;
  for (const auto& f : frames) {
    if (!(f.frame.flags & hal::kCanFlagExtended)) continue;
    ++extended;
    if (f.frame.id <= hal::kCanStandardIdMask) ++small;
    const std::uint32_t controller = f.frame.id & 0xFFu;
    EXPECT_TRUE(controller == 10u || controller == 11u) << std::hex << f.frame.id;
    EXPECT_TRUE(commands.count(f.frame.id >> 8) == 1) << std::hex << f.frame.id;
  }
  EXPECT_GT(extended, 1000u);
  EXPECT_GT(small, 100u) << "the duty and status frames of both VESCs";
}

}  // namespace
}  // namespace diffbot::sim
