// The paper scenario closed-loop with the truth-fed planner, the firmware task with the software plant as
// its drives, against the tracking and smoothness bars (tracking_bars.hpp).
// (The same with references from the vision pipeline: vision_loop_test.cpp.)

#include "runner/run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "diffbot/core/math.hpp"
#include "runner/metrics.hpp"
#include "runner/report.hpp"
#include "scenario/scenario_keys.hpp"
#include "tracking_bars.hpp"

namespace diffbot::sim {
namespace {

RunSummary run(const std::vector<std::string>& overrides = {}) {
  Scenario s;
  s.references = ReferenceMode::kTruth;
  for (const auto& o : overrides) apply_override(s, o);
  return run_closed_loop(s).summary;
}

void expect_bars_without_resets(const RunSummary& m, const char* what) {
  expect_tracking_bars(m, what);
  EXPECT_EQ(m.covariance_resets, 0u) << what;
}

TEST(ClosedLoop, PaperScenarioMeetsTheTrackingAndSmoothnessBars) {
  const RunSummary m = run();
  expect_bars_without_resets(m, "nominal");
  EXPECT_LE(m.goal_error, 0.02);
  EXPECT_EQ(m.ticks, 3000u);
}

// A goal that needs a large turn: the paper's planner stops at the goal's normal line, the pose planner
// reaches the pose (docs/planner.md).
TEST(ClosedLoop, PosePlannerReachesAGoalThatNeedsALargeTurn) {
  const RunSummary m = run({"goal=1.5,0,1.2", "planner.type=pose"});
  EXPECT_LE(m.goal_error, 0.02);
  EXPECT_LE(std::fabs(core::wrap_angle(m.final_pose(2) - 1.2)), 2.0 * 3.141592653589793 / 180.0);
  EXPECT_LT(m.saturation_fraction, 0.01);
  const RunSummary paper = run({"goal=1.5,0,1.2"});
  EXPECT_GT(paper.goal_error, 0.1);
}

TEST(ClosedLoop, UnknownPayloadKeepsSigmaWithinTwiceNominal) {
  const RunSummary nominal = run();
  const RunSummary m = run({"plant.payload=30"});
  expect_bars_without_resets(m, "payload +30 kg");
  for (unsigned a = 0; a < 3; ++a)
    EXPECT_LE(m.tracking[a].std, 2.0 * nominal.tracking[a].std) << "axis " << a;
  EXPECT_LE(m.goal_error, 0.02);
}

TEST(ClosedLoop, UnknownMotorParametersKeepSigmaWithinTwiceNominal) {
  const RunSummary nominal = run();
  const RunSummary m = run({"plant.Ra=3.25", "plant.KT=0.209"});
  expect_bars_without_resets(m, "Ra +30 %, KT -20 %");
  for (unsigned a = 0; a < 3; ++a)
    EXPECT_LE(m.tracking[a].std, 2.0 * nominal.tracking[a].std) << "axis " << a;
  EXPECT_LE(m.goal_error, 0.02);
}

TEST(ClosedLoop, Float32CoreTracksWithinFivePercentOfDouble) {
  const RunSummary d = run();
  const RunSummary f = run({"controller.scalar=float"});
  for (unsigned a = 0; a < 3; ++a) {
    EXPECT_NEAR(f.tracking[a].std, d.tracking[a].std, 0.05 * d.tracking[a].std) << "axis " << a;
    EXPECT_NEAR(f.tracking[a].rmse, d.tracking[a].rmse, 0.05 * d.tracking[a].rmse) << "axis " << a;
    // The means are micrometres (y: 0.4 um of a 4 um RMSE), small differences of large sums: their
    // float-vs-double difference is measured on the RMSE's scale, as the emulated-MCU comparison measures
    // figures below 0.01 absolutely. Relative to itself the y mean differs by 18 % (docs/ionc_design.md,
    // "Float32").
    EXPECT_NEAR(f.tracking[a].mean, d.tracking[a].mean, 0.05 * d.tracking[a].rmse) << "axis " << a;
  }
  expect_bars_without_resets(f, "float");
}

std::string csv_of(const std::vector<std::string>& overrides) {
  Scenario s;
  s.references = ReferenceMode::kTruth;
  for (const auto& o : overrides) apply_override(s, o);
  std::ostringstream out;
  CsvWriter csv(out);
  (void)run_closed_loop(s, [&](const TickRecord& r) { csv(r); });
  return out.str();
}

TEST(ClosedLoop, SameSeedGivesAByteIdenticalCsv) {
  const std::vector<std::string> noisy = {"noise.wheel_speed=0.01", "noise.current=0.002",
                                          "disturbance.noise=0.05", "duration=5"};
  auto with_seed = [&](const char* seed) {
    auto o = noisy;
    o.push_back(std::string("seed=") + seed);
    return csv_of(o);
  };
  const std::string a = with_seed("7");
  EXPECT_EQ(a, with_seed("7"));
  EXPECT_NE(a, with_seed("8")) << "the seed must reach the noise sources";
}

TEST(ClosedLoop, EulerPlantOptionRunsAndStillTracks) {
  expect_bars_without_resets(run({"plant.integrator=euler", "plant.substeps=1"}), "euler plant");
}

TEST(ClosedLoop, TorquePulseIsRejected) {
  const RunSummary m =
      run({"disturbance.pulse_start=8", "disturbance.pulse_duration=0.5", "disturbance.pulse_torque=2,-2"});
  expect_bars_without_resets(m, "torque pulse");
  EXPECT_LE(m.goal_error, 0.02);
}

void expect_finite(const RunSummary& m, const char* what) {
  for (unsigned a = 0; a < 3; ++a) {
    EXPECT_TRUE(std::isfinite(m.tracking[a].mean) && std::isfinite(m.tracking[a].std) &&
                std::isfinite(m.tracking[a].rmse))
        << what << " axis " << a;
  }
  EXPECT_TRUE(std::isfinite(m.saturation_fraction) && std::isfinite(m.mean_abs_du)) << what;
  EXPECT_TRUE(m.final_pose.allFinite() && std::isfinite(m.goal_error)) << what;
}

TEST(ClosedLoop, PaperStructureRunsToTheEndWithFiniteFigures) {
  for (const auto& overrides : std::vector<std::vector<std::string>>{
           {"controller.structure=paper"},
           // and with every other switch back to the printed form (the geometry only acts on vision)
           {"controller.structure=paper", "reference.limit_twist=false", "controller.twist_ahead=false",
            "controller.look_ahead=hold", "plant.integrator=euler", "plant.substeps=1"}}) {
    Scenario s;
    s.references = ReferenceMode::kTruth;
    // The printed law loses the reference (the divergence monitor would stop it, which the next lines
    // check); here it runs on to show that its figures stay finite.
    for (const auto& o : overrides) apply_override(s, o);
    EXPECT_NE(run_closed_loop(s).final_faults & protocol::kFaultDivergence, 0u) << overrides.size();
    s.divergence.enabled = false;
    const RunResult r = run_closed_loop(s);
    EXPECT_EQ(r.outcome, RunOutcome::kCompleted) << overrides.size();
    EXPECT_EQ(r.summary.ticks, 3000u);
    expect_finite(r.summary, "paper structure");
    EXPECT_GT(r.summary.clf_violations, 0u) << "the monitor reports the literal law's violations";
  }
}

TEST(ClosedLoop, TheSwitchesAtTheirDefaultsLeaveTheRunUnchanged) {
  Scenario s;
  s.references = ReferenceMode::kTruth;
  s.duration = 5.0;
  Scenario explicit_defaults = s;
  for (const char* o :
       {"controller.structure=ours", "controller.known_structure=true", "controller.initial_weights=zero",
        "controller.initial_weight_bound=5", "controller.input_gains=euler", "reference.limit_twist=true",
        "planner.geometry=axle"})
    apply_override(explicit_defaults, o);
  EXPECT_EQ(summary_json(s, "ionc", run_closed_loop(s)).dump(),
            summary_json(explicit_defaults, "ionc", run_closed_loop(explicit_defaults)).dump());
}

TEST(ClosedLoop, RandomInitialWeightsAreDrawnFromTheScenarioSeed) {
  const auto first_u = [](const std::vector<std::string>& overrides) {
    Scenario s;
    s.references = ReferenceMode::kTruth;
    s.duration = 0.2;
    for (const auto& o : overrides) apply_override(s, o);
    const RunLog log = record_closed_loop(s);
    for (const TickRecord& r : log.ticks)
      if (r.running) return r.u;
    return Eigen::Vector2d(Eigen::Vector2d::Zero());
  };
  EXPECT_EQ(first_u({"seed=1"}), first_u({"seed=2"})) << "zero initial weights: the seed plays no part";
  const Eigen::Vector2d r1 = first_u({"seed=1", "controller.initial_weights=random"});
  EXPECT_EQ(r1, first_u({"seed=1", "controller.initial_weights=random"}));
  EXPECT_NE(r1, first_u({"seed=2", "controller.initial_weights=random"}));
  EXPECT_NE(r1, first_u({"seed=1"}));
}

TEST(ClosedLoop, WithoutTheTwistLimiterTheReferenceTakesThePlannersCommandAtOnce) {
  const auto first_running = [](bool limited) {
    Scenario s;
    s.references = ReferenceMode::kTruth;
    s.duration = 0.2;
    if (!limited) apply_override(s, "reference.limit_twist=false");
    const RunLog log = record_closed_loop(s);
    for (const TickRecord& r : log.ticks)
      if (r.running && r.v_cmd > 0.0) return r;
    return TickRecord{};
  };
  const TickRecord limited = first_running(true);
  const TickRecord printed = first_running(false);
  // At the start the planner asks for 0.2 m/s and turns at -K_d t_y = -0.8 rad/s, beyond the 0.6 clamp.
  EXPECT_LT(limited.v_ref, 0.5 * limited.v_cmd) << "the limiter ramps the twist";
  EXPECT_GE(limited.omega_cmd, -0.6 - 1e-6) << "the planner clamps omega";
  EXPECT_DOUBLE_EQ(printed.v_ref, printed.v_cmd);
  EXPECT_DOUBLE_EQ(printed.omega_ref, printed.omega_cmd);
  EXPECT_LT(printed.omega_cmd, -0.7) << "omega unclamped";
}

}  // namespace
}  // namespace diffbot::sim
