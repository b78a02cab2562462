#include "runner/timing_sweep.hpp"

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "runner/report.hpp"
#include "runner/table1.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {
namespace {

Scenario point_scenario(const Scenario& base, ControllerType c, bool sync, double phase_us, double rate) {
  Scenario s = base;
  s.controller = c;
  s.drive.sync = sync;
  s.bus.controller_phase_us = phase_us;
  s.clock.drive.rate = rate;
  validate_scenario(s);
  return s;
}

}  // namespace

std::vector<TimingPoint> run_timing_sweep(const Scenario& base, unsigned threads) {
  std::vector<TimingPoint> points;
  for (ControllerType c : all_controllers()) {
    for (int k = 0; k < 20; ++k) {
      TimingPoint p;
      p.sweep = "phase";
      p.sync = false;
      p.phase_us = 500.0 * k;
      p.controller = c;
      points.push_back(p);
    }
    for (bool sync : {true, false}) {
      for (double rate : {-0.01, -0.001, 0.0, 0.001, 0.01}) {
        TimingPoint p;
        p.sweep = "clock";
        p.sync = sync;
        p.phase_us = base.bus.controller_phase_us;
        p.drive_rate = rate;
        p.controller = c;
        points.push_back(p);
      }
    }
  }
  for (TimingPoint& p : points)
    p.scenario = point_scenario(base, p.controller, p.sync, p.phase_us, p.drive_rate);
  parallel_jobs(points.size(), threads,
                [&](std::size_t i) { points[i].result = run_virtual_bus(points[i].scenario); });
  return points;
}

void print_timing_sweep(std::ostream& out, const std::vector<TimingPoint>& points) {
  char line[256];
  const auto row = [&](const TimingPoint& p, const std::string& what) {
    const RunSummary& m = p.result.summary;
    std::snprintf(line, sizeof line, "  %-5s %-14s %9.2e %9.2e %9.2e %7.2f %7.3f %7.4f %8.1f %6u  %s\n",
                  controller_name(p.controller), what.c_str(), m.tracking[0].std, m.tracking[1].std,
                  m.tracking[2].std, 100.0 * m.saturation_fraction, m.mean_abs_du, m.goal_error,
                  m.feedback_age_median_us, m.late_ticks, to_string(p.result.outcome));
    out << line;
  };
  const char* header =
      "  ctrl  point             sigma_x   sigma_y  sigma_th   sat %    du V  goal m  age med   late  "
      "outcome\n";
  out << "Timing sweep over the virtual bus, truth-fed references; sigma in m, m, rad; age: the median age "
         "of "
         "the\n  wheel samples when the task computed [us]; late: ticks released by the sync deadline\n";
  out << "\nFree-running drive, controller phase after the drive's sample (equal clocks)\n" << header;
  for (const TimingPoint& p : points) {
    if (p.sweep != "phase") continue;
    char what[32];
    std::snprintf(what, sizeof what, "phase %.1f ms", p.phase_us * 1e-3);
    row(p, what);
  }
  for (bool sync : {true, false}) {
    out << (sync ? "\nSynchronous cycle (Sync frame), drive clock error\n"
                 : "\nFree-running drive, drive clock error\n")
        << header;
    for (const TimingPoint& p : points) {
      if (p.sweep != "clock" || p.sync != sync) continue;
      char what[32];
      std::snprintf(what, sizeof what, "rate %+.1f %%", p.drive_rate * 100.0);
      row(p, what);
    }
  }
}

nlohmann::ordered_json timing_sweep_json(const std::vector<TimingPoint>& points) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const TimingPoint& p : points) {
    nlohmann::ordered_json j = summary_json(p.scenario, controller_name(p.controller), p.result);
    j.erase("bus");
    j["sweep"] = p.sweep;
    j["mode"] = p.sync ? "sync" : "free_running";
    j["controller_phase_us"] = p.phase_us;
    j["drive_clock_rate"] = p.drive_rate;
    a.push_back(j);
  }
  return a;
}

int run_timing_sweep_command(const Scenario& base, const std::string& json_path, bool quiet,
                             unsigned threads) {
  const auto start = std::chrono::steady_clock::now();
  const auto points = run_timing_sweep(base, threads);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!quiet) print_timing_sweep(std::cout, points);
  if (!json_path.empty()) {
    std::ofstream f(json_path);
    if (!f) throw ScenarioError("cannot write '" + json_path + "'");
    f << timing_sweep_json(points).dump(2) << '\n';
  }
  std::fprintf(stderr, "timing sweep: %zu runs in %.1f s\n", points.size(), seconds);
  return 0;
}

}  // namespace diffbot::sim
