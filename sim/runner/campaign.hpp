#pragma once
/// Robustness campaign: N seeded runs per controller, each drawing the true plant parameters, a torque
/// pulse, measurement noise and (over the virtual bus) frame loss from stated distributions; a summary per
/// controller (median and 95th percentile of every figure, failures); CSV and JSON outputs. The file format
/// is documented in sim/scenarios/campaign.yaml and docs/controller_comparison.md.
///
/// Determinism: run i draws from its own generator seeded by (campaign seed, i), the same draws for every
/// controller (a paired comparison); the scenario seed of run i (sensor noise, bus faults) comes from the
/// same generator. Runs are independent jobs, so results do not depend on the thread count.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "runner/metrics.hpp"
#include "runner/run.hpp"
#include "scenario/controller_dispatch.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// Every figure of the summary finite (tracking, saturation, |du|, goal error, final pose).
[[nodiscard]] bool summary_finite(const RunSummary& m);

/// splitmix64: decorrelates the seeds of consecutive run (or robot) indices.
[[nodiscard]] std::uint64_t seed_mix(std::uint64_t x);

/// A distribution of one scenario value.
struct Draw {
  enum class Kind { kUniform, kNormal };
  Kind kind = Kind::kUniform;
  double a = 0.0;  ///< uniform: low; normal: mean
  double b = 0.0;  ///< uniform: high; normal: standard deviation (truncated at +-3 std)
  [[nodiscard]] double sample(std::mt19937_64& rng) const;
};

/// A scenario key drawn per run; a vector-valued key (e.g. disturbance.pulse_torque) draws each component
/// independently.
struct DrawnKey {
  std::string key;
  Draw draw{};
  unsigned components = 1;
};

/// What counts as a failed run.
struct FailureCriteria {
  double goal_error = 0.1;   ///< [m]
  double saturation = 0.05;  ///< fraction of ticks after 0.5 s
};

struct CampaignSpec {
  unsigned n = 200;
  std::uint64_t seed = 1;
  std::vector<ControllerType> controllers = all_controllers();
  bool bus = true;                     ///< over the virtual bus (the firmware task, float32) or in-process
  std::vector<std::string> overrides;  ///< key=value applied to the base scenario of every run
  std::vector<DrawnKey> draws;
  FailureCriteria failure{};
};

/// Reads a campaign file. Throws ScenarioError naming the file and the bad entry.
[[nodiscard]] CampaignSpec load_campaign_file(const std::string& path, const Scenario& base);

/// Why a run failed; none set: it passed.
struct RunVerdict {
  bool non_finite = false;  ///< a NaN/Inf figure or the controller rejected its input
  bool goal = false;        ///< goal error above the criterion
  bool saturation = false;  ///< saturated on more ticks than the criterion
  bool stopped = false;     ///< the controller never ran, or the run ended in a fault or an e-stop
  [[nodiscard]] bool failed() const { return non_finite || goal || saturation || stopped; }
  [[nodiscard]] std::string reason() const;
};

[[nodiscard]] RunVerdict classify_run(const RunResult& r, const FailureCriteria& c);

struct CampaignRun {
  unsigned index = 0;
  ControllerType controller = ControllerType::kIonc;
  std::uint64_t seed = 0;
  std::vector<double> drawn;  ///< values in the order of the spec's draws (components flattened)
  RunSummary summary{};       ///< its `seen` figures differ from `tracking` by the odometry's drift
  RunVerdict verdict{};
};

/// The scenario of run `index`: the base with the spec's overrides and draws. Also returns the drawn values.
[[nodiscard]] Scenario campaign_scenario(const CampaignSpec& spec, const Scenario& base, unsigned index,
                                         std::vector<double>* drawn = nullptr);

/// Runs spec.n runs per controller on `threads` threads. `progress`, if given, is called after every run
/// (from the worker that finished it, serialised) with (runs done, runs total, failures so far).
[[nodiscard]] std::vector<CampaignRun> run_campaign(
    const CampaignSpec& spec, const Scenario& base, unsigned threads,
    const std::function<void(std::size_t, std::size_t, std::size_t)>& progress = {});

/// The figures summarised per controller, in CSV/JSON order.
[[nodiscard]] const std::vector<std::string>& campaign_figures();
[[nodiscard]] double campaign_figure(const CampaignRun& r, std::size_t figure);

/// p-quantile (0..1) by linear interpolation between order statistics; NaN-free input expected.
[[nodiscard]] double quantile(std::vector<double> v, double p);

/// One row per run: index, controller, seed, the drawn values, every figure, the verdict.
void write_campaign_csv(std::ostream& out, const CampaignSpec& spec, const std::vector<CampaignRun>& runs);

/// Per controller: runs, failures (by cause), the failed run indices, median and p95 of every figure.
[[nodiscard]] nlohmann::ordered_json campaign_json(const CampaignSpec& spec,
                                                   const std::vector<CampaignRun>& runs, double seconds);

/// The per-controller summary for a terminal.
void print_campaign_summary(std::ostream& out, const CampaignSpec& spec, const std::vector<CampaignRun>& runs,
                            double seconds);

/// diffbot-sim --campaign: runs the file (runs_override > 0 replaces its n, seed_override its seed), prints
/// the summary, writes the CSV and JSON where paths are given, a progress line on stderr. Returns the exit
/// code.
int run_campaign_command(const Scenario& base, const std::string& path, unsigned runs_override,
                         std::optional<std::uint64_t> seed_override, unsigned threads,
                         const std::string& csv_path, const std::string& json_path);

}  // namespace diffbot::sim
