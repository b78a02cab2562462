// Writes the seed corpora of the fuzz targets from valid frames: make_seeds <output dir>.
// One subdirectory per target; decoder seeds are every sample frame of that message in the decode input
// format (control byte, 8 data bytes), as they are and with the CRC-repair bit set.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "candump.hpp"
#include "diffbot/protocol/messages.hpp"
#include "message_table.hpp"

namespace {

namespace fs = std::filesystem;
using namespace diffbot;

void write(const fs::path& dir, int index, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(dir);
  std::ofstream out(dir / ("seed_" + std::to_string(index)), std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
}

const char* target_of(protocol::MessageKind k) {
  switch (k) {
    case protocol::MessageKind::kCommand:
      return "fuzz_decode_command";
    case protocol::MessageKind::kMotorCommand:
      return "fuzz_decode_motor_command";
    case protocol::MessageKind::kMotorFeedbackRight:
    case protocol::MessageKind::kMotorFeedbackLeft:
      return "fuzz_decode_motor_feedback";
    case protocol::MessageKind::kReference:
      return "fuzz_decode_reference";
    case protocol::MessageKind::kReferencePose:
      return "fuzz_decode_reference_pose";
    case protocol::MessageKind::kHeartbeat:
      return "fuzz_decode_heartbeat";
    case protocol::MessageKind::kTelemetryPose:
      return "fuzz_decode_telemetry_pose";
    case protocol::MessageKind::kTelemetryTracking:
      return "fuzz_decode_telemetry_tracking";
    case protocol::MessageKind::kTelemetryIdentPose:
      return "fuzz_decode_telemetry_ident_pose";
    case protocol::MessageKind::kTelemetryIdentDrive:
      return "fuzz_decode_telemetry_ident_drive";
    case protocol::MessageKind::kTelemetryClf:
      return "fuzz_decode_telemetry_clf";
    case protocol::MessageKind::kSimTruthPose:
      return "fuzz_decode_sim_truth_pose";
    case protocol::MessageKind::kSync:
      return "fuzz_decode_sync";
    case protocol::MessageKind::kTelemetryCycle:
      return "fuzz_decode_telemetry_cycle";
    case protocol::MessageKind::kUnknown:
      break;
  }
  return "fuzz_unknown";
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds <output dir>\n");
    return 2;
  }
  const fs::path root = argv[1];
  int n = 0;
  for (const hal::CanFrame& f : protocol::testing::sample_frames(protocol::NodeIds{}, 5, 6)) {
    const protocol::MessageKind kind = protocol::identify(f.id, protocol::NodeIds{});
    const std::uint8_t left = kind == protocol::MessageKind::kMotorFeedbackLeft ? 0x10 : 0x00;
    for (std::uint8_t control : {std::uint8_t(0x00), std::uint8_t(0x01)}) {
      std::vector<std::uint8_t> bytes{static_cast<std::uint8_t>(control | left)};
      bytes.insert(bytes.end(), f.data.begin(), f.data.end());
      write(root / target_of(kind), n++, bytes);
    }
    const std::string line = "(1700000000.000000) vcan0 " + tools::format_frame(f);
    write(root / "fuzz_candump", n++, std::vector<std::uint8_t>(line.begin(), line.end()));
  }
  // E2E: in-order, lossy, repeated and corrupted sequences with ticks in between.
  const std::vector<std::vector<std::uint8_t>> e2e{
      {1, 0, 0x80, 1, 0x80, 2, 0x80, 3, 0x80, 15, 0, 1},
      {2, 0, 2, 5, 0x80, 0x80, 6, 6, 0x16, 7, 0x40, 9, 10},
      {13, 3, 0x80, 0x80, 0x80, 4, 12, 13, 0x1F, 14, 15, 0, 0x80},
  };
  for (const auto& s : e2e) write(root / "fuzz_e2e", n++, s);
  // DBC: the project's DBC.
  std::ifstream dbc(DIFFBOT_PROTOCOL_DBC_PATH, std::ios::binary);
  const std::vector<std::uint8_t> text((std::istreambuf_iterator<char>(dbc)),
                                       std::istreambuf_iterator<char>());
  write(root / "fuzz_dbc", n++, text);
  const std::string small =
      "VERSION \"\"\nBU_: A B\nBO_ 100 M: 8 A\n SG_ s : 7|12@0- (0.5,1) [0|0] \"u\" B\n";
  write(root / "fuzz_dbc", n++, std::vector<std::uint8_t>(small.begin(), small.end()));
  std::printf("%d seeds in %s\n", n, root.c_str());
  return 0;
}
