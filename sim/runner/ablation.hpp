#pragma once
/// The ablation of our deviations from the paper: the paper scenario with our defaults, then each switch back
/// to the paper's printed form alone, then all of them together (the paper as printed). Each row is the
/// scenario keys that make it, applied to the base scenario (docs/reproduction.md).

#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runner/run.hpp"
#include "runner/table1.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// Ours; one row per deviation switched back to the printed form; structure = paper (the identifier and the
/// law as printed); every switch together.
[[nodiscard]] std::vector<Table1Row> default_ablation_rows();

struct AblationEntry {
  Table1Row row;
  Scenario scenario{};
  RunResult result{};
};

/// Runs every row on `threads` threads; the results do not depend on the thread count. Throws ScenarioError
/// on a bad row key.
[[nodiscard]] std::vector<AblationEntry> run_ablation(const Scenario& base,
                                                      const std::vector<Table1Row>& rows,
                                                      unsigned threads = 2);

/// One line per row: mean, sigma, RMSE per axis, saturation, mean |du|, goal error, CLF violations.
void print_ablation(std::ostream& out, const std::vector<AblationEntry>& entries);

/// An array with one object per row: the single-run summary keys plus "ablation": {name, overrides}.
[[nodiscard]] nlohmann::ordered_json ablation_json(const std::vector<AblationEntry>& entries);

/// diffbot-sim --ablation: runs default_ablation_rows(), prints the table (unless quiet), writes the JSON
/// array to json_path if given and the wall time to stderr. Returns the exit code.
int run_ablation_command(const Scenario& base, const std::string& json_path, bool quiet, unsigned threads);

}  // namespace diffbot::sim
