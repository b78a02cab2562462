// The paper scenario with references from the stereo pipeline on rendered images.

#include <gtest/gtest.h>

#include <cmath>

#include "camera/stereo_camera.hpp"
#include "nodes/vision_references.hpp"
#include "runner/metrics.hpp"
#include "runner/run.hpp"
#include "scenario/scenario_keys.hpp"
#include "tracking_bars.hpp"

namespace diffbot::sim {
namespace {

Scenario scenario(const std::vector<std::string>& overrides = {}) {
  Scenario s;  // references = vision is the default
  for (const auto& o : overrides) apply_override(s, o);
  return s;
}

void expect_bars(const RunSummary& m) {
  expect_tracking_bars(m, "vision");
  EXPECT_LE(m.goal_error, 0.05);
}

TEST(VisionLoop, PaperScenarioWithVisionReferencesMeetsTheBars) {
  const Scenario s = scenario();
  ASSERT_EQ(s.references, ReferenceMode::kVision);
  const RunLog log = record_closed_loop(s);
  expect_bars(log.result.summary);
  unsigned frames = 0, estimates = 0;
  for (const auto& r : log.ticks) frames += r.vision_frame, estimates += r.vision_estimate;
  EXPECT_EQ(frames, 900u) << "30 Hz for 30 s";
  EXPECT_EQ(estimates, frames) << "every frame of the nominal run gives an estimate";
}

TEST(VisionLoop, TargetLostForOneSecondBrakesAndHoldsUntilTheOperatorClears) {
  const Scenario s = scenario({"vision.lost_start=8", "vision.lost_duration=1"});
  const RunLog log = record_closed_loop(s);
  unsigned lost_frames = 0;
  for (const auto& r : log.ticks) {
    if (r.t >= 8.0 && r.t < 9.0 && r.vision_frame) {
      ++lost_frames;
      EXPECT_FALSE(r.vision_estimate) << "no made-up pose at " << r.t;
    }
  }
  EXPECT_GE(lost_frames, 29u);
  const auto at = [&](double t) { return log.ticks[static_cast<std::size_t>(std::llround(t / s.T))]; };
  EXPECT_EQ(at(8.5).v_cmd, 0.0) << "no reference for longer than the timeout: braking";
  EXPECT_LT(std::abs(at(8.95).plant(3)), 0.05) << "the wheels are at rest";
  EXPECT_TRUE(at(9.5).vision_estimate || at(9.5 - 1.0 / 30.0).vision_estimate) << "the target is seen again";
  // Nobody cleared the latched reference timeout: the robot stays braked to the end of the run.
  for (double t = 9.0; t < s.duration - 0.01; t += 0.5) EXPECT_EQ(at(t).v_cmd, 0.0) << "moved at " << t;
  EXPECT_LT(std::abs(at(s.duration - 0.01).plant(3)), 0.05) << "and at rest";
  ASSERT_FALSE(log.result.events.empty());
  EXPECT_EQ(log.result.events.back().second, "fault 0x0001") << "the run ends in the fault";
}

TEST(VisionLoop, TheOperatorsClearResumesTheRunAfterTheTargetIsSeenAgain) {
  // The bench node (the operator) clears once references flow again; the reference frame carries v_r in
  // mm/s and the task reads it as float32.
  const Scenario s = scenario({"vision.lost_start=8", "vision.lost_duration=1", "bus.clear_at=9.3"});
  const RunLog log = record_closed_loop(s);
  const auto at = [&](double t) { return log.ticks[static_cast<std::size_t>(std::llround(t / s.T))]; };
  EXPECT_EQ(at(9.2).v_cmd, 0.0) << "still braked before the clear";
  EXPECT_NEAR(at(9.5).v_cmd, 0.2, 1e-6) << "running again after the clear";
  expect_bars(log.result.summary);
}

TEST(VisionLoop, OverTheBusTheFirmwareFaultsBrakesAndResumesOnlyOnTheBenchClear) {
  const auto states_of = [](const RunLog& log) {
    std::vector<std::string> states;
    for (const auto& [t, e] : log.result.events) states.push_back(e);
    return states;
  };
  {
    const Scenario s = scenario({"vision.lost_start=8", "vision.lost_duration=1", "duration=20"});
    const RunLog log = record_virtual_bus(s);
    ASSERT_TRUE(log.result.bus);
    const std::vector<std::string> states = states_of(log);
    ASSERT_EQ(states.size(), 3u);
    EXPECT_EQ(states[2], "fault 0x0001");
    EXPECT_GT(log.result.events[2].first, 8.0);
    EXPECT_LT(log.result.events[2].first, 8.3);
  }
  const Scenario s =
      scenario({"vision.lost_start=8", "vision.lost_duration=1", "duration=20", "bus.clear_at=9.3"});
  const RunLog log = record_virtual_bus(s);
  const std::vector<std::string> states = states_of(log);
  ASSERT_EQ(states.size(), 4u);
  EXPECT_EQ(states[2], "fault 0x0001");
  EXPECT_EQ(states[3], "running");
  EXPECT_GT(log.result.events[3].first, 9.29) << "not before the clear at 9.3 s";
  EXPECT_LT(log.result.events[3].first, 9.35);
}

TEST(VisionLoop, RigGeometryHandsThePlannerTheRigCentresPose) {
  // Turned away from the goal's heading, the rig centre's pose relative to its place at the goal differs from
  // the axle's by the mount's lever arm.
  const Eigen::Vector3d pose(1.0, -0.3, -0.3);
  const auto estimate = [&](const char* geometry) {
    const Scenario s = scenario({std::string("planner.geometry=") + geometry});
    VisionReferences v(s);
    const auto report = v.poll(0.0, pose);
    EXPECT_TRUE(report && report->estimate.ok) << geometry;
    return report ? report->estimate.pose : core::RelativePose<double>{};
  };
  const Scenario s;
  const double forward = StereoCameraConfig{}.mount_forward;
  const auto rig_of = [&](const Eigen::Vector3d& p) {
    return Eigen::Vector3d(p(0) + forward * std::cos(p(2)), p(1) + forward * std::sin(p(2)), p(2));
  };
  const core::RelativePose<double> axle_truth = core::relative_pose<double>(s.goal, pose);
  const core::RelativePose<double> rig_truth = core::relative_pose<double>(rig_of(s.goal), rig_of(pose));
  ASSERT_GT(std::abs(rig_truth.y - axle_truth.y), 0.05);
  const core::RelativePose<double> axle = estimate("axle");
  const core::RelativePose<double> rig = estimate("rig");
  EXPECT_NEAR(axle.y, axle_truth.y, 0.01);
  EXPECT_NEAR(rig.y, rig_truth.y, 0.01);
  EXPECT_NEAR(rig.x, rig_truth.x, 0.02);
  EXPECT_NEAR(rig.theta, axle.theta, 1e-9);
}

TEST(VisionLoop, OdometryBridgeCarriesTheRobotThroughALargeTurn) {
  // The board in front of goal (1.5, 0, 1.2) leaves the field of view as the robot turns towards the goal.
  const std::vector<std::string> goal = {"planner.type=pose", "goal=1.5,0,1.2", "duration=20"};
  std::vector<std::string> bridged = goal;
  bridged.insert(bridged.end(), {"vision.bridge_distance=2", "vision.bridge_time=10"});
  const RunResult off = run_closed_loop(scenario(goal));
  EXPECT_GT(off.summary.goal_error, 0.5) << "without the bridge the watchdog brakes on the way";
  EXPECT_FALSE(off.vision_bridged_frames) << "not counted when the bridge is off";
  const RunResult on = run_closed_loop(scenario(bridged));
  EXPECT_LE(on.summary.goal_error, 0.05);
  ASSERT_TRUE(on.vision_bridged_frames);
  EXPECT_GT(*on.vision_bridged_frames, 30u);
  EXPECT_EQ(on.final_state, "running");
}

}  // namespace
}  // namespace diffbot::sim
