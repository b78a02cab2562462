#pragma once
/// diffbot-sim --timing-sweep: how every controller copes with the timing of the cycle over the virtual
/// bus, truth-fed. Two sweeps: the free-running drive at every controller phase from 0 to 9.5 ms in 0.5 ms
/// steps (the feedback age when the task computes, on equal clocks), and the drive's clock off by -1 %,
/// -0.1 %, 0, +0.1 %, +1 %, in the synchronous cycle and free-running (a rate error sweeps the phase
/// through the period during the run). Per run: sigma of x, y, theta, saturation, mean |du|, goal error,
/// the median feedback age the task saw and its late cycles.

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runner/run.hpp"
#include "scenario/controller_dispatch.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

struct TimingPoint {
  std::string sweep;  ///< "phase" or "clock"
  bool sync = false;
  double phase_us = 0.0;    ///< bus.controller_phase_us
  double drive_rate = 0.0;  ///< clock.drive.rate
  ControllerType controller = ControllerType::kIonc;
  Scenario scenario{};
  RunResult result{};
};

/// The points of both sweeps for every controller, run on `threads` threads.
[[nodiscard]] std::vector<TimingPoint> run_timing_sweep(const Scenario& base, unsigned threads);

void print_timing_sweep(std::ostream& out, const std::vector<TimingPoint>& points);
[[nodiscard]] nlohmann::ordered_json timing_sweep_json(const std::vector<TimingPoint>& points);

/// Prints both tables, writes the JSON where asked, the wall time on stderr. Returns the exit code.
int run_timing_sweep_command(const Scenario& base, const std::string& json_path, bool quiet,
                             unsigned threads);

}  // namespace diffbot::sim
