#pragma once
/// Closed-loop runs of a scenario: the firmware's control task (app::ControlTask) with the software plant
/// as its drives in process, or with the drive emulator over the virtual CAN bus (runner/robot_loop.hpp).
/// Runs stream: every tick goes to a sink as it happens and the summary is accumulated on line, so memory
/// does not grow with the duration.

#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "runner/metrics.hpp"
#include "runner/tick_record.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// Frame counters of one node of a bus run, by name (e.g. "tx_frames", "wrong_crc").
struct NodeCounters {
  std::string name;
  std::vector<std::pair<std::string, std::uint64_t>> counters;
};

/// What happened on the bus in a --bus virtual run.
struct BusReport {
  std::uint64_t frames = 0, bits = 0, lost = 0, corrupted = 0, duplicated = 0, reordered = 0;
  std::vector<std::uint32_t> corrupted_ids;  ///< identifier of every corrupted frame
  double load_500k = 0.0;                    ///< share of the wire's time at 500 kbit/s
  double load_1m = 0.0;                      ///< and at 1 Mbit/s
  std::vector<NodeCounters> nodes;
  /// drive.protocol = vesc: the task's VESC link counters (app::VescCounters), by field name.
  std::optional<std::vector<std::pair<std::string, std::uint64_t>>> vesc;
};

/// How a run ended, from the task's supervisor.
enum class RunOutcome {
  kCompleted,     ///< the controller was enabled and still running at the end
  kNeverEnabled,  ///< the controller never ran (no enable, or every enable refused)
  kStopped,       ///< it ran, then ended in a fault or an e-stop
};

/// "completed", "never_enabled", "stopped".
[[nodiscard]] const char* to_string(RunOutcome o);

struct RunResult {
  RunSummary summary{};
  RunOutcome outcome = RunOutcome::kCompleted;
  std::string final_state;         ///< the supervisor's state at the end ("running", "fault", ...)
  std::uint32_t final_faults = 0;  ///< its latched fault bits at the end
  /// The largest pose error of the run as a share of the divergence bound (app::DivergenceMonitor): above 1
  /// for the hold time trips kFaultDivergence.
  double divergence_peak = 0.0;
  /// When the pose error first reached half the divergence bound [s] (3x the largest error of any passing
  /// zoo or Table 1 run, docs/divergence.md); negative when it never did.
  double divergence_onset = -1.0;
  /// State changes of the controller, with time [s] and the latched fault bits.
  std::vector<std::pair<double, std::string>> events;
  std::optional<BusReport> bus;
  /// Camera frames whose reference was bridged with odometry; set when the bridge is on (vision.bridge_*).
  std::optional<std::uint32_t> vision_bridged_frames;
};

using TickSink = std::function<void(const TickRecord&)>;

/// The disturbance torque tau_d at time t: the scenario's pulse plus white noise drawn from rng.
[[nodiscard]] Eigen::Vector2d disturbance_at(const Disturbance& d, double t, std::mt19937_64& rng);

/// The task with the software plant as its drives, references and commands on an ideal bus. Deterministic
/// for a given scenario. Throws ScenarioError / std::invalid_argument on settings the nodes refuse.
RunResult run_closed_loop(const Scenario& s, const TickSink& sink = {});

/// The task, the drive emulator, the reference node and a bench node on the virtual CAN bus with the
/// scenario's faults; `canlog`, if given, receives every frame in candump -L format.
RunResult run_virtual_bus(const Scenario& s, std::ostream* canlog = nullptr, const TickSink& sink = {});

/// A run with every tick kept (for tests and short runs).
struct RunLog {
  std::vector<TickRecord> ticks;
  RunResult result;
};
[[nodiscard]] RunLog record_closed_loop(const Scenario& s);
[[nodiscard]] RunLog record_virtual_bus(const Scenario& s, std::ostream* canlog = nullptr);

}  // namespace diffbot::sim
