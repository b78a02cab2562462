#include "diffbot/bench/node_cli.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <time.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "diffbot/hal/linux_clock.hpp"

namespace diffbot::tools {

namespace {

void add_id(CLI::App& app, const char* name, std::uint8_t& id, const char* what) {
  app.add_option(name, id, what)
      ->check(CLI::Range(0, static_cast<int>(protocol::kMaxNodeId)))
      ->capture_default_str();
}

}  // namespace

void add_bus_options(CLI::App& app, BusOptions& o, protocol::NodeRole own, bool can_required) {
  auto* can = app.add_option("--can", o.iface, "CAN interface (can0, vcan0, ...)");
  if (can_required) can->required();
  std::uint8_t* own_id = &o.ids.controller;
  if (own == protocol::NodeRole::kDriver) own_id = &o.ids.driver;
  if (own == protocol::NodeRole::kVision) own_id = &o.ids.vision;
  add_id(app, "--node-id", *own_id, "this node's id (0..15); it completes the identifiers it sends");
  if (own != protocol::NodeRole::kController)
    add_id(app, "--controller-id", o.ids.controller, "the controller's node id");
  if (own != protocol::NodeRole::kDriver)
    add_id(app, "--driver-id", o.ids.driver, "the motor driver's node id");
  if (own != protocol::NodeRole::kVision) add_id(app, "--vision-id", o.ids.vision, "the vision node's id");
  app.add_option("--duration", o.duration_s, "stop after this many seconds (0: run until SIGINT/SIGTERM)")
      ->check(CLI::Range(0.0, 1e7));
  app.add_option("--rt-priority", o.rt_priority,
                 "SCHED_FIFO priority 1..99 with locked memory (needs CAP_SYS_NICE); 0: normal scheduling")
      ->check(CLI::Range(0, 99));
}

std::optional<int> parse_or_exit(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

bool open_optional_bus(const char* program, const std::string& iface, std::optional<hal::SocketCanBus>& bus) {
  if (iface.empty()) return true;
  bus = open_bus_or_report(program, iface);
  return bus.has_value();
}

std::optional<hal::SocketCanBus> open_bus_or_report(const char* program, const std::string& iface) {
  hal::SocketCanOpenResult opened = hal::SocketCanBus::open(iface);
  if (!opened) {
    std::fprintf(stderr, "%s: %s\n", program, opened.error.message().c_str());
    return std::nullopt;
  }
  return std::move(*opened.bus);
}

std::string apply_realtime(int priority) {
  if (priority <= 0) return {};
  sched_param p{};
  p.sched_priority = priority;
  if (sched_setscheduler(0, SCHED_FIFO, &p) != 0)
    return std::string("SCHED_FIFO priority ") + std::to_string(priority) + ": " + std::strerror(errno);
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return std::string("mlockall: ") + std::strerror(errno);
  return {};
}

double wall_seconds() { return static_cast<double>(hal::read_clock_ns(CLOCK_REALTIME)) * 1e-9; }

void log_line(const char* program, const std::string& text) {
  const std::int64_t ns = hal::read_clock_ns(CLOCK_REALTIME);
  std::fprintf(stderr, "[%lld.%06lld] %s: %s\n", static_cast<long long>(ns / 1'000'000'000),
               static_cast<long long>((ns % 1'000'000'000) / 1000), program, text.c_str());
  std::fflush(stderr);
}

std::uint64_t aligned_release(std::uint64_t now_us, std::uint64_t period_us, std::uint64_t phase_us,
                              std::uint64_t min_lead_us) {
  std::uint64_t t = (now_us / period_us) * period_us + phase_us % period_us;
  while (t < now_us + min_lead_us) t += period_us;
  return t;
}

std::string fault_names(std::uint32_t faults) {
  std::string out;
  for (unsigned b = 0; b < 32; ++b) {
    if ((faults & (1u << b)) == 0) continue;
    if (!out.empty()) out += '|';
    const char* name = protocol::fault_name(b);
    out += name != nullptr ? std::string(name) : "bit" + std::to_string(b);
  }
  return out.empty() ? "none" : out;
}

const char* state_name(protocol::NodeState s) { return protocol::node_state_name(s); }

}  // namespace diffbot::tools
