#pragma once
/// Table 1 of the paper, for real: the paper scenario for every controller and every robustness row, with
/// the signed mean, sigma and RMSE of the x, y, theta tracking errors, the saturation fraction and the mean
/// |du|, and the paper's published (mean, sigma) beside ours.

#include <array>
#include <cstddef>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runner/metrics.hpp"
#include "runner/run.hpp"
#include "scenario/controller_dispatch.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// Calls job(i) for every i in [0, n) on up to `threads` std::threads (0: one per hardware thread). Each
/// job writes only its own result slot, so results do not depend on the thread count. An exception thrown by
/// a job is rethrown here (the first one, by index) after every thread has joined.
void parallel_jobs(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job);

/// One row of the table: a name, the scenario keys that make it (applied to the base scenario) and whether
/// the task reaches its drives over the virtual bus instead of in process.
struct Table1Row {
  std::string name;
  std::vector<std::string> overrides;
  bool bus = false;
};

/// nominal; +100 % body mass (plant.payload=30); R_a +30 % / K_T -20 %; a torque pulse; sensor noise; the
/// virtual bus with 10 % frame loss and sensor noise, the controller in float32 as on the board.
[[nodiscard]] std::vector<Table1Row> default_table1_rows();

/// The paper's published Table 1 entry (mean, std; the signal is unspecified), if the controller has one.
struct PublishedEntry {
  double mean = 0.0;
  double std = 0.0;
};
[[nodiscard]] std::optional<PublishedEntry> published_table1(ControllerType c);

struct Table1Entry {
  std::string row;
  bool bus = false;
  ControllerType controller = ControllerType::kIonc;
  Scenario scenario{};
  RunResult result{};
};

/// Runs every (row, controller) pair of the base scenario, on `threads` threads (results do not
/// depend on it). Throws ScenarioError on a bad row key, std::invalid_argument on invalid settings.
[[nodiscard]] std::vector<Table1Entry> run_table1(const Scenario& base, const std::vector<Table1Row>& rows,
                                                  const std::vector<ControllerType>& controllers,
                                                  unsigned threads = 2);

/// The table for a terminal: one block per row, one line per controller, the paper's row beside.
void print_table1(std::ostream& out, const std::vector<Table1Entry>& entries);

/// An array with one object per (row, controller): the single-run summary keys plus "row" and, where the
/// paper has one, "paper": {mean, std}.
[[nodiscard]] nlohmann::ordered_json table1_json(const std::vector<Table1Entry>& entries);

/// diffbot-sim --table1: runs default_table1_rows() for every controller, prints the table (unless quiet),
/// writes the JSON array to json_path if given and the wall time to stderr. Returns the exit code.
int run_table1_command(const Scenario& base, const std::string& json_path, bool quiet, unsigned threads);

/// sigma of IONC over sigma of `other`, per axis, in the same row (for the findings in the report).
[[nodiscard]] std::array<double, 3> sigma_ratio(const std::vector<Table1Entry>& entries,
                                                const std::string& row, ControllerType other);

}  // namespace diffbot::sim
