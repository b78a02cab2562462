// diffbot-sim: runs a scenario closed-loop on the host and reports how well the robot tracks.
//
// Exit status: 0 done; 1 plotting failed; 2 bad usage or input (one line names the flag or key); 3 the run
// did not drive (the controller was never enabled, or the run ended in a fault or an e-stop).

#include <CLI/CLI.hpp>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "diffbot/config/robot_profile_file.hpp"
#include "runner/ablation.hpp"
#include "runner/campaign.hpp"
#include "runner/report.hpp"
#include "runner/run.hpp"
#include "runner/table1.hpp"
#include "runner/timing_sweep.hpp"
#include "runner/zoo.hpp"
#include "scenario/robot_profiles.hpp"
#include "scenario/scenario_keys.hpp"

namespace {

using namespace diffbot::sim;

constexpr int kUsageError = 2;
constexpr int kDidNotDrive = 3;

struct Options {
  std::string scenario_path, robot_path, plant_path, goal, csv_path, json_path,
      bus_mode = "none", canlog_path, figures_dir, references, duration, seed, controller_type, campaign_path;
  std::vector<std::string> overrides;
  bool list_keys = false, quiet = false, table1 = false, timing_sweep = false, ablation = false;
  std::string runs_text, zoo_text;
  unsigned threads = 2;
};

void define_cli(CLI::App& app, Options& o) {
  app.add_option("--scenario", o.scenario_path, "scenario YAML file (default: built-in paper scenario)");
  app.add_option("--robot", o.robot_path,
                 "robot profile YAML: what the firmware believes (the controllers' nominal model, supply, "
                 "limits, encoder); without --plant also the simulated robot (docs/robot_profile.md)");
  app.add_option("--plant", o.plant_path,
                 "robot profile YAML of the simulated robot (the true plant); the controller is not told");
  app.add_option("--goal", o.goal, "desired pose x,y,theta [m, m, rad]");
  app.add_option("--duration", o.duration, "simulated time [s] (sets the duration key)");
  app.add_option("--seed", o.seed, "seed of every random source, an integer in [0, 2^64-1]");
  app.add_option("--csv", o.csv_path, "write every tick to this CSV file");
  app.add_option("--json", o.json_path, "write the run summary to this JSON file");
  app.add_option("--set", o.overrides, "override a scenario key: key=value (repeatable)");
  app.add_option("--bus", o.bus_mode,
                 "none: the firmware task with the software plant as its drives, in process; virtual: the "
                 "task, the motor-driver emulator and the reference node over the virtual CAN bus (bus.* "
                 "keys set its faults)")
      ->check(CLI::IsMember({"none", "virtual"}));
  app.add_option("--canlog", o.canlog_path, "with --bus virtual: write every frame in candump -L format");
  app.add_option("--references", o.references,
                 "vision: the stereo pipeline on rendered images at the camera rate (default); truth: the "
                 "planner fed by the true pose")
      ->check(CLI::IsMember({"vision", "truth"}));
  app.add_option(
      "--figures", o.figures_dir,
      "write the paper's figures 7-14 (PNG) and the run's CSV into this folder (needs python3-matplotlib)");
  app.add_option("--controller", o.controller_type, "tracking controller (sets controller.type)")
      ->check(CLI::IsMember({"ionc", "nbc", "hosm", "pi"}));
  app.add_flag("--table1", o.table1,
               "run every controller on every Table-1 row and print Table 1 (--json: all runs)");
  app.add_flag("--ablation", o.ablation,
               "IONC on the scenario with our defaults, then each deviation from the paper switched back to "
               "the printed form alone, then all together (--json: every run; docs/reproduction.md)");
  app.add_flag("--timing-sweep", o.timing_sweep,
               "every controller over the virtual bus at every controller phase (free-running drive) and "
               "drive clock error (synchronous and free-running); --json: every run");
  app.add_option("--campaign", o.campaign_path, "robustness campaign file (--csv: per run, --json: summary)");
  app.add_option("--runs", o.runs_text,
                 "with --campaign: runs per controller instead of the file's campaign.n, in [1, 1000000]");
  app.add_option(
      "--zoo", o.zoo_text,
      "run every controller on N robots drawn from realistic ranges (--seed: the draw; --json, "
      "--csv: every run; --bus virtual: over the bus), told the exact profile or the geometry only "
      "(docs/robot_zoo.md)");
  app.add_option("--threads", o.threads, "with --table1 / --ablation / --campaign: worker threads")
      ->check(CLI::Range(1u, 64u));
  app.add_flag("--list-keys", o.list_keys, "print every scenario key with its value and exit");
  app.add_flag("--quiet", o.quiet, "no summary on stdout");
}

/// The scenario the options describe: file, then the flags that set keys, then --set in order.
Scenario scenario_from(const Options& o) {
  Scenario s;
  if (!o.scenario_path.empty()) load_scenario_file(s, o.scenario_path);
  // Precedence, lowest first: the scenario file, --robot, --plant, the flags that set keys, --set.
  const auto load = [](const std::string& path) {
    try {
      return diffbot::config::load_robot_profile(path).profile;
    } catch (const diffbot::config::YamlFileError& e) {
      throw ScenarioError(e.what());
    }
  };
  if (!o.robot_path.empty()) {
    const auto robot = load(o.robot_path);
    apply_robot_profile(s, robot);
    if (o.plant_path.empty()) apply_plant_profile(s, robot);
  }
  if (!o.plant_path.empty()) apply_plant_profile(s, load(o.plant_path));
  if (!o.goal.empty()) s.goal = parse_vector3("--goal", o.goal);
  if (!o.duration.empty()) set_scenario_key(s, "duration", o.duration);
  if (!o.seed.empty()) s.seed = parse_seed("--seed", o.seed);
  // Table 1 and the campaign compare controllers on the same references; the planner fed by the true pose
  // keeps them within their time budgets (--references vision runs the camera for every run).
  if ((o.table1 || o.timing_sweep || !o.campaign_path.empty() || !o.zoo_text.empty()) && o.references.empty())
    set_scenario_key(s, "references", "truth");
  if (!o.references.empty()) set_scenario_key(s, "references", o.references);
  if (!o.controller_type.empty()) set_scenario_key(s, "controller.type", o.controller_type);
  for (const auto& a : o.overrides) apply_override(s, a);
  validate_scenario(s);
  return s;
}

/// The folder `dir` (given with `flag`), made if missing; a file of that name, or a folder that cannot be
/// made, is a usage error named by its flag.
void make_output_folder(const char* flag, const std::string& dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (fs::exists(st) && !fs::is_directory(st))
    throw ScenarioError(std::string(flag) + " '" + dir +
                        "' is a file: it must name a folder (made if missing)");
  fs::create_directories(dir, ec);
  if (ec)
    throw ScenarioError(std::string(flag) + " '" + dir + "': cannot make the folder (" + ec.message() + ")");
}

int plot_figures(const Scenario& s, const std::string& dir, const std::string& run_csv, bool quiet) {
  const char* script_env = std::getenv("DIFFBOT_PLOT_SCRIPT");
  const std::string script = script_env ? script_env : DIFFBOT_PLOT_DIR "/paper_figures.py";
  char goal_arg[96];
  std::snprintf(goal_arg, sizeof goal_arg, "%.17g,%.17g,%.17g", s.goal(0), s.goal(1), s.goal(2));
  const std::string cmd = "/usr/bin/python3 '" + script + "' '" + run_csv + "' '" + dir + "' --goal " +
                          goal_arg + (quiet ? " > /dev/null" : "");
  std::cout.flush();  // the summary before the plot script's lines
  if (std::system(cmd.c_str()) != 0) {
    std::cerr << "diffbot-sim: plotting failed (" << script << "); the run's CSV is in " << run_csv << '\n';
    return 1;
  }
  return 0;
}

/// One run: streams the ticks to the CSV files asked for, then the summary, the JSON and the figures.
int run_single(const Scenario& s, const Options& o) {
  const bool virtual_bus = o.bus_mode == "virtual";
  if (!o.canlog_path.empty() && !virtual_bus) throw ScenarioError("--canlog needs --bus virtual");
  std::ofstream canlog, csv, figures_csv;
  if (!o.canlog_path.empty()) canlog = open_output_file(o.canlog_path);
  std::optional<CsvWriter> csv_writer, figures_writer;
  if (!o.csv_path.empty()) {
    csv = open_output_file(o.csv_path);
    csv_writer.emplace(csv);
  }
  const std::string figures_run_csv = o.figures_dir.empty() ? "" : o.figures_dir + "/run.csv";
  if (!o.figures_dir.empty()) {
    make_output_folder("--figures", o.figures_dir);
    figures_csv = open_output_file(figures_run_csv);
    figures_writer.emplace(figures_csv);
  }
  TickSink sink;
  if (csv_writer || figures_writer) {
    sink = [&](const TickRecord& r) {
      if (csv_writer) (*csv_writer)(r);
      if (figures_writer) (*figures_writer)(r);
    };
  }
  const RunResult result = virtual_bus ? run_virtual_bus(s, o.canlog_path.empty() ? nullptr : &canlog, sink)
                                       : run_closed_loop(s, sink);
  const std::string controller = controller_name(s.controller);
  if (!o.json_path.empty()) {
    auto f = open_output_file(o.json_path);
    f << summary_json(s, controller, result).dump(2) << '\n';
  }
  if (!o.quiet) print_summary(std::cout, s, controller, result);
  if (!o.figures_dir.empty()) {
    figures_csv.close();
    if (const int rc = plot_figures(s, o.figures_dir, figures_run_csv, o.quiet); rc != 0) return rc;
  }
  if (result.outcome != RunOutcome::kCompleted) {
    std::cerr << "diffbot-sim: the run did not drive: " << to_string(result.outcome) << " (final state "
              << result.final_state << ")\n";
    return kDidNotDrive;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "diffbot-sim: the paper's closed loop (plant (1), RHONN + EKF identifier, inverse optimal block "
      "controller) on the host, run by the firmware's control task"};
  Options o;
  define_cli(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kUsageError;
  }

  try {
    unsigned runs = 0;  // 0: the campaign file's n
    if (app.count("--runs") > 0) {
      if (o.campaign_path.empty()) throw ScenarioError("--runs needs --campaign");
      runs = parse_count("--runs", o.runs_text, 1, 1000000);
    }
    const Scenario s = scenario_from(o);
    if (o.list_keys) {
      for (const auto& [k, v] : scenario_keys(s)) std::cout << k << " = " << v << '\n';
      return 0;
    }
    if (o.table1) return run_table1_command(s, o.json_path, o.quiet, o.threads);
    if (o.ablation) return run_ablation_command(s, o.json_path, o.quiet, o.threads);
    if (o.timing_sweep) return run_timing_sweep_command(s, o.json_path, o.quiet, o.threads);
    if (!o.zoo_text.empty()) {
      ZooSpec spec;
      spec.n = parse_count("--zoo", o.zoo_text, 1, 100000);
      spec.seed = o.seed.empty() ? 1 : s.seed;
      spec.bus = o.bus_mode == "virtual";
      return run_zoo_command(s, spec, o.threads, o.csv_path, o.json_path);
    }
    if (!o.campaign_path.empty()) {
      std::optional<std::uint64_t> seed;
      if (!o.seed.empty()) seed = s.seed;
      return run_campaign_command(s, o.campaign_path, runs, seed, o.threads, o.csv_path, o.json_path);
    }
    return run_single(s, o);
  } catch (const ScenarioError& e) {
    std::cerr << "diffbot-sim: " << e.what() << '\n';
    return kUsageError;
  } catch (const std::invalid_argument& e) {
    std::cerr << "diffbot-sim: " << e.what() << '\n';
    return kUsageError;
  }
}
