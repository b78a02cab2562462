// diffbot-can-probe: opens a CAN interface the way the robot's Linux binaries do (SocketCanBus) and reports
// what they would see: the open error in one line (exit 2), or the bus state, and optionally the frames
// received for a while with their monotonic timestamps, and the counters.
//
//   diffbot-can-probe IFACE [--listen SECONDS] [--send ID#DATA]...
//
// Exit status: 0 opened (and every --send was queued), 1 a send was refused, 2 bad usage or open failed.

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "diffbot/hal/candump.hpp"
#include "diffbot/hal/linux_clock.hpp"
#include "diffbot/hal/socketcan_bus.hpp"
#include "diffbot/hal/stop_signal.hpp"

namespace {

using diffbot::hal::CanBusState;
using diffbot::hal::CanFrame;
using diffbot::hal::CanTxResult;

const char* to_string(CanBusState s) {
  switch (s) {
    case CanBusState::kErrorActive:
      return "error-active";
    case CanBusState::kErrorPassive:
      return "error-passive";
    case CanBusState::kBusOff:
      return "bus-off";
  }
  return "unknown";
}

const char* to_string(CanTxResult r) {
  switch (r) {
    case CanTxResult::kQueued:
      return "queued";
    case CanTxResult::kBufferFull:
      return "buffer-full";
    case CanTxResult::kBusOff:
      return "bus-off";
    case CanTxResult::kInvalid:
      return "invalid";
  }
  return "unknown";
}

int hex_digit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// cansend syntax, data frames only: 3 hex digits = standard id, 8 = extended; up to 8 data bytes.
bool parse_frame(const std::string& text, CanFrame& f) {
  const std::size_t hash = text.find('#');
  if (hash != 3 && hash != 8) return false;
  f = CanFrame{};
  for (std::size_t i = 0; i < hash; ++i) {
    const int d = hex_digit(text[i]);
    if (d < 0) return false;
    f.id = (f.id << 4) | static_cast<std::uint32_t>(d);
  }
  if (hash == 8) f.flags = diffbot::hal::kCanFlagExtended;
  const std::string data = text.substr(hash + 1);
  if (data.size() % 2 != 0 || data.size() > 16) return false;
  for (std::size_t i = 0; i < data.size(); i += 2) {
    const int hi = hex_digit(data[i]);
    const int lo = hex_digit(data[i + 1]);
    if (hi < 0 || lo < 0) return false;
    f.data[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  f.dlc = static_cast<std::uint8_t>(data.size() / 2);
  return diffbot::hal::frame_valid(f);
}

int usage(const char* why) {
  std::fprintf(
      stderr,
      "diffbot-can-probe: %s\nusage: diffbot-can-probe IFACE [--listen SECONDS] [--send ID#DATA]...\n", why);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage("missing interface");
  const std::string iface = argv[1];
  double listen_s = 0.0;
  std::vector<CanFrame> to_send;
  for (int i = 2; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--listen" && i + 1 < argc) {
      char* end = nullptr;
      listen_s = std::strtod(argv[++i], &end);
      if (end == argv[i] || *end != '\0' || !(listen_s >= 0.0 && listen_s <= 86400.0)) {
        return usage(("bad --listen value '" + std::string(argv[i]) + "' (seconds, 0..86400)").c_str());
      }
    } else if (arg == "--send" && i + 1 < argc) {
      CanFrame f;
      if (!parse_frame(argv[++i], f)) {
        return usage(
            ("bad --send frame '" + std::string(argv[i]) + "' (ID#DATA, e.g. 123#DEADBEEF)").c_str());
      }
      to_send.push_back(f);
    } else {
      return usage(("unknown argument '" + arg + "'").c_str());
    }
  }

  diffbot::hal::SocketCanOpenResult opened = diffbot::hal::SocketCanBus::open(iface);
  if (!opened) {
    std::fprintf(stderr, "diffbot-can-probe: %s\n", opened.error.message().c_str());
    return 2;
  }
  diffbot::hal::SocketCanBus& bus = *opened.bus;
  std::printf("%s: open (ifindex %d), state %s\n", iface.c_str(), bus.interface_index(),
              to_string(bus.state()));

  int status = 0;
  for (const CanFrame& f : to_send) {
    const CanTxResult r = bus.send(f);
    std::printf("send %03X: %s\n", static_cast<unsigned>(f.id), to_string(r));
    if (r != CanTxResult::kQueued) status = 1;
  }

  if (listen_s > 0.0) {
    diffbot::hal::install_stop_signal_handlers();
    const diffbot::hal::LinuxMonotonicClock clock;
    const std::uint64_t end_us = clock.now_us() + static_cast<std::uint64_t>(listen_s * 1e6);
    diffbot::hal::CanRxFrame rx;
    while (!diffbot::hal::stop_requested().load() && clock.now_us() < end_us) {
      if (!bus.receive(rx)) {
        const std::uint64_t left_ms = (end_us - clock.now_us()) / 1000u;
        bus.wait_readable(static_cast<int>(left_ms < 100u ? left_ms : 100u));
        continue;
      }
      // candump -L layout, but on CLOCK_MONOTONIC (what the firmware's timeouts see).
      std::printf("%s\n", diffbot::hal::candump_line(rx.timestamp_us, iface, rx.frame).c_str());
    }
    std::printf("state %s\n", to_string(bus.state()));
  }
  const diffbot::hal::CanCounters c = bus.counters();
  std::printf(
      "counters: tx %u, tx_dropped %u, rx %u, rx_overruns %u, error_frames %u, bus_off %u, recoveries %u, "
      "tec %u, rec %u\n",
      c.tx_frames, c.tx_dropped, c.rx_frames, c.rx_overruns, c.error_frames, c.bus_off_events,
      c.bus_off_recoveries, static_cast<unsigned>(c.tx_error_counter),
      static_cast<unsigned>(c.rx_error_counter));
  return status;
}
