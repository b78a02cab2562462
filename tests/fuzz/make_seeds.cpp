// Writes the seed corpora of the fuzz targets from valid frames: make_seeds <output dir>.
// One subdirectory per target; decoder seeds are every sample frame of that message in the decode input
// format (control byte, 8 data bytes), as they are and with the CRC-repair bit set. The VESC target gets
// frames of every VESC packet in its own input format (fuzz_decode_vesc.cpp).

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "diffbot/hal/candump.hpp"
#include "diffbot/protocol/messages.hpp"
#include "diffbot/protocol/vesc.hpp"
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
    const std::string line = "(1700000000.000000) vcan0 " + hal::format_frame(f);
    write(root / "fuzz_candump", n++, std::vector<std::uint8_t>(line.begin(), line.end()));
  }
  // VESC: control byte (0: extended, dlc 8), packet, frame's controller id, receiver's id, data. Both wheels,
  // a command to every VESC, extremes, and STATUS_5 in the older 6-byte form (control bit 2, dlc in 4..7).
  {
    namespace vesc = protocol::vesc;
    std::vector<hal::CanFrame> frames;
    const auto add = [&](protocol::EncodeStatus s, const hal::CanFrame& f) {
      if (s == protocol::EncodeStatus::kOk) frames.push_back(f);
    };
    for (const std::uint8_t id : {std::uint8_t(10), std::uint8_t(11), vesc::kBroadcastId}) {
      hal::CanFrame f;
      add(vesc::encode(vesc::SetDuty{0.5f}, id, f), f);
      add(vesc::encode(vesc::SetDuty{-1.0f}, id, f), f);
      add(vesc::encode(vesc::SetCurrent{51.0f}, id, f), f);
      add(vesc::encode(vesc::SetCurrent{-vesc::kMaxCommandCurrent}, id, f), f);
      add(vesc::encode(vesc::Status{-3000, 12.3f, 0.25f}, id, f), f);
      add(vesc::encode(vesc::Status{2147483647, -3276.8f, 1.0f}, id, f), f);
      add(vesc::encode(vesc::Status4{45.5f, 60.0f, 3.2f, 180.0f}, id, f), f);
      add(vesc::encode(vesc::Status5{123456789, 48.2f}, id, f), f);
    }
    for (const hal::CanFrame& f : frames) {
      const auto packet = static_cast<std::uint8_t>(f.id >> 8);
      const auto id = static_cast<std::uint8_t>(f.id & 0xFF);
      const auto receiver = static_cast<std::uint8_t>(id == vesc::kBroadcastId ? 10 : id);
      std::vector<std::uint8_t> bytes{0x00, packet, id, receiver};
      bytes.insert(bytes.end(), f.data.begin(), f.data.end());
      write(root / "fuzz_decode_vesc", n++, bytes);
      if (packet == static_cast<std::uint8_t>(vesc::Packet::kStatus5)) {
        bytes[0] = 0x64;  // dlc 6
        write(root / "fuzz_decode_vesc", n++, bytes);
      }
      const std::string line = "(1700000000.000000) vcan0 " + hal::format_frame(f);
      write(root / "fuzz_candump", n++, std::vector<std::uint8_t>(line.begin(), line.end()));
    }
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
  std::ifstream vesc_dbc(DIFFBOT_VESC_DBC_PATH, std::ios::binary);
  const std::vector<std::uint8_t> vesc_text((std::istreambuf_iterator<char>(vesc_dbc)),
                                            std::istreambuf_iterator<char>());
  write(root / "fuzz_dbc", n++, vesc_text);
  const std::string small =
      "VERSION \"\"\nBU_: A B\nBO_ 100 M: 8 A\n SG_ s : 7|12@0- (0.5,1) [0|0] \"u\" B\n";
  write(root / "fuzz_dbc", n++, std::vector<std::uint8_t>(small.begin(), small.end()));
  std::printf("%d seeds in %s\n", n, root.c_str());
  return 0;
}
