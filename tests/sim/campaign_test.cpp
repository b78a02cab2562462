// The robustness campaign: the shipped file, determinism, thread-count independence, failure classification.

#include "runner/campaign.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "runner/run.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {
namespace {

const std::string kCampaignFile = std::string(DIFFBOT_SOURCE_DIR) + "/sim/scenarios/campaign.yaml";

std::string write_temp(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

/// The shipped campaign, shortened so the tests stay fast.
CampaignSpec short_spec(unsigned n, bool bus) {
  CampaignSpec spec = load_campaign_file(kCampaignFile, Scenario{});
  spec.n = n;
  spec.bus = bus;
  spec.overrides.push_back("duration=4");
  return spec;
}

std::string csv_of(const CampaignSpec& spec, const std::vector<CampaignRun>& runs) {
  std::ostringstream out;
  write_campaign_csv(out, spec, runs);
  return out.str();
}

TEST(Campaign, ShippedFileHasTwoHundredRunsOfEveryControllerOverTheBus) {
  const CampaignSpec spec = load_campaign_file(kCampaignFile, Scenario{});
  EXPECT_EQ(spec.n, 200u);
  EXPECT_TRUE(spec.bus);
  EXPECT_EQ(spec.controllers, all_controllers());
  std::vector<std::string> keys;
  for (const auto& d : spec.draws) keys.push_back(d.key);
  for (const char* k :
       {"plant.mc", "plant.payload", "plant.Ra", "plant.KT", "plant.KE", "plant.La", "plant.d11", "plant.d22",
        "plant.r", "disturbance.pulse_torque", "noise.wheel_speed", "noise.current", "bus.loss"})
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k;
  EXPECT_DOUBLE_EQ(spec.failure.goal_error, 0.1);
  EXPECT_DOUBLE_EQ(spec.failure.saturation, 0.05);
}

TEST(Campaign, EveryRunDrawsWithinItsRangesAndTheSameForEveryController) {
  const CampaignSpec spec = short_spec(20, false);
  for (unsigned i = 0; i < spec.n; ++i) {
    std::vector<double> drawn;
    const Scenario s = campaign_scenario(spec, Scenario{}, i, &drawn);
    EXPECT_GE(s.plant.robot.Ra, 2.0);
    EXPECT_LE(s.plant.robot.Ra, 3.25);
    EXPECT_GE(s.bus.loss, 0.0);
    EXPECT_LE(s.bus.loss, 0.1);
    EXPECT_LE(std::abs(s.disturbance.pulse_torque(0)), 3.0);
    EXPECT_NE(s.disturbance.pulse_torque(0), s.disturbance.pulse_torque(1));
    std::vector<double> again;
    (void)campaign_scenario(spec, Scenario{}, i, &again);
    EXPECT_EQ(drawn, again);
  }
  std::vector<double> a, b;
  (void)campaign_scenario(spec, Scenario{}, 0, &a);
  (void)campaign_scenario(spec, Scenario{}, 1, &b);
  EXPECT_NE(a, b);
}

TEST(Campaign, SameSeedGivesTheSameRunsWhateverTheThreadCount) {
  const CampaignSpec spec = short_spec(2, true);
  const auto one = run_campaign(spec, Scenario{}, 1);
  const auto two = run_campaign(spec, Scenario{}, 2);
  EXPECT_EQ(csv_of(spec, one), csv_of(spec, two));
  CampaignSpec other = spec;
  other.seed = 2;
  EXPECT_NE(csv_of(spec, one), csv_of(other, run_campaign(other, Scenario{}, 2)));
}

/// A completed run with these figures.
RunResult result_with(const RunSummary& m, RunOutcome outcome = RunOutcome::kCompleted) {
  RunResult r;
  r.summary = m;
  r.outcome = outcome;
  return r;
}

TEST(Campaign, NanFiguresAndRejectedInputsAreFailures) {
  RunSummary m;
  m.goal_error = 0.01;
  EXPECT_FALSE(classify_run(result_with(m), {}).failed());
  m.tracking[1].std = std::numeric_limits<double>::quiet_NaN();
  RunVerdict v = classify_run(result_with(m), {});
  EXPECT_TRUE(v.non_finite);
  EXPECT_TRUE(v.failed());
  EXPECT_EQ(v.reason(), "nan");
  m = RunSummary{};
  m.invalid_ticks = 3;
  EXPECT_TRUE(classify_run(result_with(m), {}).non_finite);
  m = RunSummary{};
  m.goal_error = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(classify_run(result_with(m), {}).goal);
}

TEST(Campaign, GoalAndSaturationCriteriaAreApplied) {
  RunSummary m;
  m.goal_error = 0.2;
  m.saturation_fraction = 0.06;
  const RunVerdict v = classify_run(result_with(m), {});
  EXPECT_TRUE(v.goal && v.saturation && !v.non_finite);
  EXPECT_EQ(v.reason(), "goal+saturation");
  EXPECT_FALSE(classify_run(result_with(m), {0.3, 0.1}).failed());
}

TEST(Campaign, ARunThatDidNotDriveToTheEndIsAFailure) {
  RunSummary m;
  m.goal_error = 0.01;
  EXPECT_TRUE(classify_run(result_with(m, RunOutcome::kNeverEnabled), {}).stopped);
  const RunVerdict v = classify_run(result_with(m, RunOutcome::kStopped), {});
  EXPECT_TRUE(v.failed());
  EXPECT_EQ(v.reason(), "stopped");
}

TEST(Campaign, AHugeTorquePulseMakesARunFail) {
  Scenario s;
  for (const char* o :
       {"disturbance.pulse_start=2", "disturbance.pulse_duration=20", "disturbance.pulse_torque=300,300"})
    apply_override(s, o);
  const RunResult r = run_closed_loop(s);
  const RunVerdict v = classify_run(r, {});
  EXPECT_TRUE(v.failed());
  // 300 N m on both wheels pushes the robot off its reference: the task stops it with the named fault.
  EXPECT_TRUE(v.stopped);
  EXPECT_NE(r.final_faults & protocol::kFaultDivergence, 0u);
  // With the monitor off the run is driven to the end, saturated.
  s.divergence.enabled = false;
  const RunVerdict off = classify_run(run_closed_loop(s), {});
  EXPECT_TRUE(off.failed());
  EXPECT_TRUE(off.saturation);
}

TEST(Campaign, SummaryHasMedianAndP95OfEveryFigureAndTheFailures) {
  const CampaignSpec spec = short_spec(3, false);
  const auto runs = run_campaign(spec, Scenario{}, 2);
  const auto j = campaign_json(spec, runs, 1.0);
  for (ControllerType c : all_controllers()) {
    const auto& cj = j["controllers"][controller_name(c)];
    EXPECT_EQ(cj["runs"], 3);
    for (const auto& f : campaign_figures()) {
      EXPECT_TRUE(cj["figures"][f].contains("median")) << f;
      EXPECT_TRUE(cj["figures"][f].contains("p95")) << f;
    }
    EXPECT_TRUE(cj.contains("failures"));
    EXPECT_TRUE(cj["failures_by_cause"].contains("nan"));
  }
  const std::string csv = csv_of(spec, runs);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 1 + 3 * 4);
  EXPECT_NE(csv.find("disturbance.pulse_torque[1]"), std::string::npos);
}

TEST(Campaign, QuantileInterpolatesBetweenOrderStatistics) {
  EXPECT_DOUBLE_EQ(quantile({3.0, 1.0, 2.0}, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(quantile({1.0, 2.0, 3.0, 4.0, 5.0}, 0.95), 4.8);
  EXPECT_TRUE(std::isnan(quantile({}, 0.5)));
}

TEST(Campaign, BadFilesAreRefusedWithTheFileAndTheEntry) {
  auto expect_error = [](const std::string& text, const std::string& needle) {
    const std::string path = write_temp("campaign_bad.yaml", text);
    try {
      (void)load_campaign_file(path, Scenario{});
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    }
  };
  expect_error("draws:\n  plant.nope: {uniform: [1, 2]}\n", "plant.nope");
  expect_error("draws:\n  plant.Ra: {triangle: [1, 2]}\n", "triangle");
  expect_error("draws:\n  plant.Ra: {uniform: [3, 2]}\n", "low <= high");
  expect_error("campaign:\n  controllers: [ionc, lqr]\n", "lqr");
  expect_error("campaign:\n  n: 0\n", "campaign.n");
  expect_error("scenario:\n  duration: -1\n", "duration");
  expect_error("other: 1\n", "other");
}

}  // namespace
}  // namespace diffbot::sim
