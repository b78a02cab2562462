#pragma once
/// What the robot's Linux processes (diffbot-fw, diffbot-drive-emu, diffbot-vision --can) share: the bus
/// options (--can IFACE, --node-id and the other nodes' ids), opening the interface with a one-line error and
/// exit status 2, the optional real-time priority, and stderr logging stamped like `candump -L`. Host only.

#include <CLI/CLI.hpp>

#include <cstdint>
#include <optional>
#include <string>

#include "diffbot/hal/socketcan_bus.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;  ///< bad usage or input, and every interface that cannot be opened

struct BusOptions {
  std::string iface;        ///< --can
  protocol::NodeIds ids{};  ///< --node-id sets the own role's id, the others have their own options
  double duration_s = 0.0;  ///< --duration: stop after this long [s]; 0 runs until SIGINT/SIGTERM
  int rt_priority = 0;      ///< --rt-priority: SCHED_FIFO priority 1..99, 0 = normal scheduling
};

/// Adds --can (required unless `can_required` is false), --node-id (the id of `own`, 0..15), the other two
/// nodes' ids (--controller-id, --driver-id, --vision-id minus the own one), --duration and --rt-priority.
void add_bus_options(CLI::App& app, BusOptions& options, protocol::NodeRole own, bool can_required = true);

/// Parses the command line. Returns the exit status when there is nothing to run: --help (kExitOk) or a parse
/// error, which CLI11 has already reported (kExitUsage); nullopt to go on.
[[nodiscard]] std::optional<int> parse_or_exit(CLI::App& app, int argc, char** argv);

/// Opens the interface as the control task would. On failure prints "<program>: <one-line reason>" on stderr
/// (e.g. "no such CAN interface 'can9'") and returns nothing: the caller exits with kExitUsage.
[[nodiscard]] std::optional<hal::SocketCanBus> open_bus_or_report(const char* program,
                                                                  const std::string& iface);

/// The same for an optional bus: an empty `iface` leaves `bus` empty and is fine; false (reported) when the
/// interface asked for cannot be opened.
[[nodiscard]] bool open_optional_bus(const char* program, const std::string& iface,
                                     std::optional<hal::SocketCanBus>& bus);

/// SCHED_FIFO at `priority` and locked memory, for tight release latencies on a loaded machine. Returns an
/// empty string on success (or when priority is 0), else why it failed (the caller warns and goes on).
[[nodiscard]] std::string apply_realtime(int priority);

/// CLOCK_REALTIME [s] as candump -L prints it, so log lines and bus logs can be lined up.
[[nodiscard]] double wall_seconds();

/// "[1700000000.123456] <program>: <text>" on stderr, one line, flushed.
void log_line(const char* program, const std::string& text);

/// First release of a periodic loop on CLOCK_MONOTONIC: the next multiple of `period_us` after `now_us` plus
/// `phase_us` (< period_us), at least `min_lead_us` ahead. Processes on one machine that use the same period
/// and different phases run in a fixed order (the driver emulator at phase 0, the firmware task after it).
[[nodiscard]] std::uint64_t aligned_release(std::uint64_t now_us, std::uint64_t period_us,
                                            std::uint64_t phase_us, std::uint64_t min_lead_us = 1000);

/// Names of the heartbeat fault bits set in `faults`, joined by '|' ("reference-timeout|invalid-frame"), or
/// "none".
[[nodiscard]] std::string fault_names(std::uint32_t faults);

/// "boot", "idle", "running", "fault", "estop".
[[nodiscard]] const char* state_name(protocol::NodeState s);

}  // namespace diffbot::tools
