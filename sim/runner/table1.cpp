#include "runner/table1.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <thread>

#include "runner/report.hpp"
#include "runner/run.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {

void parallel_jobs(std::size_t n, unsigned threads, const std::function<void(std::size_t)>& job) {
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, std::max<std::size_t>(n, 1)));
  std::vector<std::exception_ptr> errors(n);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    for (std::size_t i = next++; i < n; i = next++) {
      try {
        job(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  for (const auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

std::vector<Table1Row> default_table1_rows() {
  return {
      {"nominal", {}},
      {"body mass +100 %", {"plant.payload=30"}},
      {"Ra +30 %, KT -20 %", {"plant.Ra=3.25", "plant.KT=0.209"}},
      {"torque pulse",
       {"disturbance.pulse_start=8", "disturbance.pulse_duration=0.5", "disturbance.pulse_torque=2,-2"}},
      {"sensor noise", {"noise.wheel_speed=0.01", "noise.current=0.005"}},
      {"bus, 10 % loss, noise",
       {"bus.loss=0.1", "noise.wheel_speed=0.01", "noise.current=0.005", "controller.scalar=float"},
       true},
      // A free-running drive whose clock runs 0.1 % fast: the feedback's age sweeps the whole period three
      // times in the 30 s.
      {"drives on their own clock",
       {"drive.sync=false", "clock.drive.rate=0.001", "controller.scalar=float"},
       true},
  };
}

std::optional<PublishedEntry> published_table1(ControllerType c) {
  switch (c) {
    case ControllerType::kNbc:
      return PublishedEntry{-0.0149, 0.0894};
    case ControllerType::kHosm:
      return PublishedEntry{-0.0223, 0.0967};
    case ControllerType::kIonc:
      return PublishedEntry{0.0034, 0.0398};
    case ControllerType::kPi:
      break;
  }
  return std::nullopt;
}

std::vector<Table1Entry> run_table1(const Scenario& base, const std::vector<Table1Row>& rows,
                                    const std::vector<ControllerType>& controllers, unsigned threads) {
  std::vector<Table1Entry> entries;
  for (const Table1Row& row : rows) {
    for (ControllerType c : controllers) {
      Table1Entry e;
      e.row = row.name;
      e.bus = row.bus;
      e.controller = c;
      e.scenario = base;
      e.scenario.controller = c;
      for (const auto& o : row.overrides) apply_override(e.scenario, o);
      entries.push_back(e);
    }
  }
  parallel_jobs(entries.size(), threads, [&](std::size_t i) {
    const Scenario& s = entries[i].scenario;
    entries[i].result = entries[i].bus ? run_virtual_bus(s) : run_closed_loop(s);
  });
  return entries;
}

void print_table1(std::ostream& out, const std::vector<Table1Entry>& entries) {
  char line[320];
  out << "Table 1: tracking error (plant - reference) of the paper scenario, every tick; mean / std / rmse\n";
  out << "  x, y [m], theta [rad]; sat: saturated ticks after 0.5 s; du: mean |u_k - u_k-1| [V]; paper: "
         "the\n";
  out << "  published mean / std (signal unspecified)\n";
  if (!entries.empty()) {
    out << (entries.front().scenario.references == ReferenceMode::kTruth
                ? "  references: the planner fed by the true pose (--references vision: the stereo "
                  "pipeline)\n"
                : "  references: the stereo pipeline on rendered images\n");
  }
  std::string current_row;
  for (const Table1Entry& e : entries) {
    if (e.row != current_row) {
      current_row = e.row;
      std::snprintf(line, sizeof line, "\n%s\n  %-5s %28s %28s %28s %7s %7s %7s  %s\n", e.row.c_str(), "",
                    "x: mean std rmse", "y: mean std rmse", "theta: mean std rmse", "sat %", "du V", "goal m",
                    "paper");
      out << line;
    }
    const RunSummary& m = e.result.summary;
    std::string paper = "-";
    if (const auto p = published_table1(e.controller)) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%+.4f / %.4f", p->mean, p->std);
      paper = buf;
    }
    std::snprintf(
        line, sizeof line, "  %-5s %+.2e %.2e %.2e %+.2e %.2e %.2e %+.2e %.2e %.2e %7.2f %7.3f %7.4f  %s\n",
        controller_name(e.controller), m.tracking[0].mean, m.tracking[0].std, m.tracking[0].rmse,
        m.tracking[1].mean, m.tracking[1].std, m.tracking[1].rmse, m.tracking[2].mean, m.tracking[2].std,
        m.tracking[2].rmse, 100.0 * m.saturation_fraction, m.mean_abs_du, m.goal_error, paper.c_str());
    out << line;
  }
}

nlohmann::ordered_json table1_json(const std::vector<Table1Entry>& entries) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (const Table1Entry& e : entries) {
    nlohmann::ordered_json j = summary_json(e.scenario, controller_name(e.controller), e.result);
    j["row"] = e.row;
    j["bus"] = e.bus ? "virtual" : "none";
    if (const auto p = published_table1(e.controller)) j["paper"] = {{"mean", p->mean}, {"std", p->std}};
    a.push_back(j);
  }
  return a;
}

int run_table1_command(const Scenario& base, const std::string& json_path, bool quiet, unsigned threads) {
  const auto start = std::chrono::steady_clock::now();
  const auto entries = run_table1(base, default_table1_rows(), all_controllers(), threads);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!quiet) print_table1(std::cout, entries);
  if (!json_path.empty()) {
    std::ofstream f(json_path);
    if (!f) throw ScenarioError("cannot write '" + json_path + "'");
    f << table1_json(entries).dump(2) << '\n';
  }
  std::fprintf(stderr, "table1: %zu runs in %.2f s\n", entries.size(), seconds);
  return 0;
}

std::array<double, 3> sigma_ratio(const std::vector<Table1Entry>& entries, const std::string& row,
                                  ControllerType other) {
  const RunSummary* ionc = nullptr;
  const RunSummary* o = nullptr;
  for (const Table1Entry& e : entries) {
    if (e.row != row) continue;
    if (e.controller == ControllerType::kIonc) ionc = &e.result.summary;
    if (e.controller == other) o = &e.result.summary;
  }
  std::array<double, 3> r{};
  for (unsigned a = 0; a < 3; ++a)
    r[a] = ionc && o && o->tracking[a].std > 0.0 ? ionc->tracking[a].std / o->tracking[a].std : 0.0;
  return r;
}

}  // namespace diffbot::sim
