#pragma once
/// Outputs of a run: the per-tick CSV, the JSON summary (keys other tools read) and the human summary.

#include <fstream>
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "runner/metrics.hpp"
#include "runner/run.hpp"
#include "runner/tick_record.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// Every tick as a CSV row, written as the run goes: time, plant state, reference, desired pseudo-controls,
/// voltages, identification errors, CLF. Fixed columns and number format, so the same seed gives a
/// byte-identical file. The header goes out on construction.
class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& out);
  void operator()(const TickRecord& r);

 private:
  std::ostream& out_;
};

/// The JSON summary of one run. Keys are an interface: controller,
/// tracking_error.{x,y,theta}.{mean,std,rmse}, saturation_fraction, mean_abs_du, identification_rms[7],
/// clf_violations, final_pose[3], goal_error, ticks, outcome ("completed", "never_enabled", "stopped"),
/// final_state, final_faults, and bus for a --bus virtual run.
[[nodiscard]] nlohmann::ordered_json summary_json(const Scenario& s, const std::string& controller,
                                                  const RunResult& r);

/// Bus statistics and the frame counters per node and per fault cause of a --bus virtual run.
[[nodiscard]] nlohmann::ordered_json bus_json(const BusReport& b);

/// The supervisor's state changes of a run: [{"t": s, "state": "running"}, ...].
[[nodiscard]] nlohmann::ordered_json events_json(const RunResult& r);

/// The Table-1-style row, the smoothness figures and how the run ended, for a terminal; the bus report
/// and the controller's state changes for a --bus virtual run.
/// An output file opened for writing; an empty path gives a closed stream. Throws ScenarioError naming a
/// path that cannot be written.
[[nodiscard]] std::ofstream open_output_file(const std::string& path);

void print_summary(std::ostream& out, const Scenario& s, const std::string& controller, const RunResult& r);

}  // namespace diffbot::sim
