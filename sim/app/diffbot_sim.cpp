// diffbot-sim: runs a scenario closed-loop on the host and reports how well the robot tracks.

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "runner/bus_loop.hpp"
#include "runner/campaign.hpp"
#include "runner/closed_loop.hpp"
#include "runner/metrics.hpp"
#include "runner/report.hpp"
#include "runner/table1.hpp"
#include "scenario/scenario_keys.hpp"

namespace {

constexpr int kUsageError = 2;

std::ofstream open_output(const std::string& path) {
  std::ofstream f(path);
  if (!f) throw diffbot::sim::ScenarioError("cannot write '" + path + "'");
  return f;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace diffbot::sim;
  CLI::App app{
      "diffbot-sim: the paper's closed loop (plant (1), RHONN + EKF identifier, inverse optimal block "
      "controller) on the host"};
  std::string scenario_path, goal, csv_path, json_path, bus_mode = "none", canlog_path, figures_dir,
                                                        references;
  double duration = 0.0;
  std::uint64_t seed = 0;
  std::vector<std::string> overrides;
  bool list_keys = false, quiet = false;
  app.add_option("--scenario", scenario_path, "scenario YAML file (default: built-in paper scenario)");
  app.add_option("--goal", goal, "desired pose x,y,theta [m, m, rad]");
  auto* duration_opt = app.add_option("--duration", duration, "simulated time [s]");
  auto* seed_opt = app.add_option("--seed", seed, "seed of every random source");
  app.add_option("--csv", csv_path, "write every tick to this CSV file");
  app.add_option("--json", json_path, "write the run summary to this JSON file");
  app.add_option("--set", overrides, "override a scenario key: key=value (repeatable)");
  app.add_option(
         "--bus", bus_mode,
         "none: the controller core in-process; virtual: the firmware task, the motor-driver emulator and "
         "the reference source over the virtual CAN bus (bus.* keys set its faults)")
      ->check(CLI::IsMember({"none", "virtual"}));
  app.add_option("--canlog", canlog_path, "with --bus virtual: write every frame in candump -L format");
  app.add_option(
         "--references", references,
         "vision: the stereo pipeline on rendered images at the camera rate (default); truth: the planner "
         "fed by the true pose every tick")
      ->check(CLI::IsMember({"vision", "truth"}));
  app.add_option(
      "--figures", figures_dir,
      "write the paper's figures 7-14 (PNG) and the run's CSV into this folder (needs python3-matplotlib)");
  std::string controller_type, campaign_path;
  bool table1 = false;
  unsigned runs = 0, threads = 2;
  app.add_option("--controller", controller_type, "tracking controller (sets controller.type)")
      ->check(CLI::IsMember({"ionc", "nbc", "hosm", "pi"}));
  app.add_flag("--table1", table1,
               "run every controller on every Table-1 row and print Table 1 (--json: all runs)");
  app.add_option("--campaign", campaign_path, "robustness campaign file (--csv: per run, --json: summary)");
  app.add_option("--runs", runs, "with --campaign: runs per controller instead of the file's campaign.n");
  app.add_option("--threads", threads, "with --table1 / --campaign: worker threads")
      ->check(CLI::Range(1u, 64u));
  app.add_flag("--list-keys", list_keys, "print every scenario key with its value and exit");
  app.add_flag("--quiet", quiet, "no summary on stdout");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kUsageError;
  }

  try {
    Scenario s;
    if (!scenario_path.empty()) load_scenario_file(s, scenario_path);
    if (!goal.empty()) s.goal = parse_vector3("--goal", goal);
    if (duration_opt->count() > 0) set_scenario_key(s, "duration", std::to_string(duration));
    if (seed_opt->count() > 0) s.seed = seed;
    // Table 1 and the campaign compare controllers on the same references; the planner fed by the true pose
    // keeps them within their time budgets (--references vision runs the camera for every run).
    if ((table1 || !campaign_path.empty()) && references.empty()) set_scenario_key(s, "references", "truth");
    if (!references.empty()) set_scenario_key(s, "references", references);
    if (!controller_type.empty()) set_scenario_key(s, "controller.type", controller_type);
    for (const auto& o : overrides) apply_override(s, o);
    if (!(s.duration > 0.0) || !(s.T > 0.0)) throw ScenarioError("duration and T must be > 0");
    if (list_keys) {
      for (const auto& [k, v] : scenario_keys(s)) std::cout << k << " = " << v << '\n';
      return 0;
    }

    if (table1) return run_table1_command(s, json_path, quiet, threads);
    if (!campaign_path.empty())
      return run_campaign_command(s, campaign_path, runs, threads, csv_path, json_path);

    if (!canlog_path.empty() && bus_mode != "virtual") throw ScenarioError("--canlog needs --bus virtual");
    std::ofstream canlog;
    if (!canlog_path.empty()) canlog = open_output(canlog_path);
    const RunLog log = bus_mode == "virtual" ? run_virtual_bus(s, canlog_path.empty() ? nullptr : &canlog)
                                             : run_closed_loop(s);
    const RunSummary m = summarize(log, s.goal);
    const std::string controller = controller_name(s.controller);
    if (!csv_path.empty()) {
      auto f = open_output(csv_path);
      write_csv(f, log);
    }
    if (!json_path.empty()) {
      auto f = open_output(json_path);
      auto j = summary_json(s, controller, m);
      if (log.bus) j["bus"] = bus_json(*log.bus);
      f << j.dump(2) << '\n';
    }
    if (!quiet) {
      print_summary(std::cout, s, controller, m);
      if (log.bus) print_bus_summary(std::cout, *log.bus);
    }
    if (!figures_dir.empty()) {
      std::filesystem::create_directories(figures_dir);
      const std::string run_csv = figures_dir + "/run.csv";
      {
        auto f = open_output(run_csv);
        write_csv(f, log);
      }
      const char* script_env = std::getenv("DIFFBOT_PLOT_SCRIPT");
      const std::string script = script_env ? script_env : DIFFBOT_PLOT_DIR "/paper_figures.py";
      char goal_arg[96];
      std::snprintf(goal_arg, sizeof goal_arg, "%.17g,%.17g,%.17g", s.goal(0), s.goal(1), s.goal(2));
      const std::string cmd = "/usr/bin/python3 '" + script + "' '" + run_csv + "' '" + figures_dir +
                              "' --goal " + goal_arg + (quiet ? " > /dev/null" : "");
      std::cout.flush();  // the summary before the plot script's lines
      if (std::system(cmd.c_str()) != 0) {
        std::cerr << "diffbot-sim: plotting failed (" << script << "); the run's CSV is in " << run_csv
                  << '\n';
        return 1;
      }
    }
  } catch (const ScenarioError& e) {
    std::cerr << "diffbot-sim: " << e.what() << '\n';
    return kUsageError;
  } catch (const std::invalid_argument& e) {
    std::cerr << "diffbot-sim: " << e.what() << '\n';
    return kUsageError;
  }
  return 0;
}
