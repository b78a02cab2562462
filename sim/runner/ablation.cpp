#include "runner/ablation.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "runner/report.hpp"
#include "scenario/controller_dispatch.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {

std::vector<Table1Row> default_ablation_rows() {
  // The plant as the paper's discrete model: Euler at T (the paper does not say how it simulated (1)).
  const std::vector<std::string> euler_plant = {"plant.integrator=euler", "plant.substeps=1"};
  std::vector<Table1Row> rows = {
      {"ours (defaults)", {}},
      {"identifier without the known structure", {"controller.known_structure=false"}},
      {"fixed weights w' as printed", {"controller.input_gains=printed"}},
      {"random initial weights", {"controller.initial_weights=random"}},
      {"(33) literally, no feedforward", {"controller.feedforward=false"}},
      {"no lateral term (k_lat = 0)", {"controller.k_lateral=0"}},
      {"no twist limiter, omega unclamped", {"reference.limit_twist=false"}},
      {"reference look-ahead holds the twist", {"controller.twist_ahead=false"}},
      {"chi_3delta,k+1 held", {"controller.look_ahead=hold"}},
      {"planner on the rig centre", {"planner.geometry=rig"}},
      {"Euler plant at T", euler_plant},
      {"structure = paper", {"controller.structure=paper"}},
  };
  Table1Row all{"the paper as printed (all)",
                {"controller.structure=paper", "reference.limit_twist=false", "controller.twist_ahead=false",
                 "controller.look_ahead=hold", "planner.geometry=rig"}};
  all.overrides.insert(all.overrides.end(), euler_plant.begin(), euler_plant.end());
  rows.push_back(all);
  return rows;
}

std::vector<AblationEntry> run_ablation(const Scenario& base, const std::vector<Table1Row>& rows,
                                        unsigned threads) {
  std::vector<AblationEntry> entries;
  for (const Table1Row& row : rows) {
    AblationEntry e;
    e.row = row;
    e.scenario = base;
    for (const auto& o : row.overrides) apply_override(e.scenario, o);
    validate_scenario(e.scenario);
    entries.push_back(e);
  }
  parallel_jobs(entries.size(), threads, [&](std::size_t i) {
    const Scenario& s = entries[i].scenario;
    entries[i].result = entries[i].row.bus ? run_virtual_bus(s) : run_closed_loop(s);
  });
  return entries;
}

void print_ablation(std::ostream& out, const std::vector<AblationEntry>& entries) {
  char line[400];
  out << "Ablation: IONC on the paper scenario, each deviation switched back to the printed form alone, then "
         "all\n";
  out << "  tracking error (plant - reference), every tick: mean / std / rmse of x, y [m], theta [rad]; sat: "
         "saturated\n";
  out << "  ticks after 0.5 s [%]; du: mean |u_k - u_k-1| [V]; goal: final position error [m]; clf: ticks "
         "with V_bar > 0\n";
  if (!entries.empty()) {
    out << (entries.front().scenario.references == ReferenceMode::kVision
                ? "  references: the stereo pipeline on rendered images\n"
                : "  references: the planner fed by the true pose\n");
  }
  std::snprintf(line, sizeof line, "\n  %-38s %28s %28s %28s %7s %7s %7s %5s\n", "", "x: mean std rmse",
                "y: mean std rmse", "theta: mean std rmse", "sat %", "du V", "goal m", "clf");
  out << line;
  for (const AblationEntry& e : entries) {
    const RunSummary& m = e.result.summary;
    std::snprintf(line, sizeof line,
                  "  %-38s %+.2e %.2e %.2e %+.2e %.2e %.2e %+.2e %.2e %.2e %7.2f %7.3f %7.4f %5u%s\n",
                  e.row.name.c_str(), m.tracking[0].mean, m.tracking[0].std, m.tracking[0].rmse,
                  m.tracking[1].mean, m.tracking[1].std, m.tracking[1].rmse, m.tracking[2].mean,
                  m.tracking[2].std, m.tracking[2].rmse, 100.0 * m.saturation_fraction, m.mean_abs_du,
                  m.goal_error, m.clf_violations,
                  e.result.outcome == RunOutcome::kCompleted ? "" : "  (did not drive)");
    out << line;
  }
}

nlohmann::ordered_json ablation_json(const std::vector<AblationEntry>& entries) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const AblationEntry& e : entries) {
    nlohmann::ordered_json j = summary_json(e.scenario, controller_name(e.scenario.controller), e.result);
    j["ablation"] = {{"name", e.row.name}, {"overrides", e.row.overrides}};
    a.push_back(j);
  }
  return a;
}

int run_ablation_command(const Scenario& base, const std::string& json_path, bool quiet, unsigned threads) {
  const auto start = std::chrono::steady_clock::now();
  const auto entries = run_ablation(base, default_ablation_rows(), threads);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!quiet) print_ablation(std::cout, entries);
  if (!json_path.empty()) {
    std::ofstream f(json_path);
    if (!f) throw ScenarioError("cannot write '" + json_path + "'");
    f << ablation_json(entries).dump(2) << '\n';
  }
  std::fprintf(stderr, "ablation: %zu runs in %.2f s\n", entries.size(), seconds);
  return 0;
}

}  // namespace diffbot::sim
