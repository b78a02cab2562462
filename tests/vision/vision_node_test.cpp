#include "diffbot/vision/vision_node.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include <Eigen/Geometry>

#include "camera/camera_bridge.hpp"
#include "camera/stereo_camera.hpp"

namespace diffbot::vision {
namespace {

const Eigen::Vector3d kGoal(3.8, -0.8, 0.0);

struct Fixture {
  sim::StereoCamera cam{[] {
    sim::StereoCameraConfig c;
    c.noise_std = 0.0;
    return c;
  }()};
  std::vector<ReferenceCommand> sent;
  CallbackSink sink{[this](const ReferenceCommand& r) { sent.push_back(r); }};

  StereoPipeline pipeline() {
    Image l, r;
    cam.render(kGoal, l, r);
    return StereoPipeline(pipeline_config_for(cam.config()), l, r);
  }
};

TEST(VisionNode, GoodFrameSendsThePlannersReference) {
  Fixture f;
  StereoPipeline reference_pipe = f.pipeline();
  VisionNode node(f.pipeline(), core::PlannerSettings<double>{}, f.sink);
  Image l, r;
  f.cam.render(Eigen::Vector3d(1.0, -0.4, -0.2), l, r);
  const FrameReport rep = node.process(l, r, 0.5);
  ASSERT_TRUE(rep.estimate.ok);
  ASSERT_TRUE(rep.sent);
  ASSERT_EQ(f.sent.size(), 1u);
  // Exactly what the core planner says for that estimate.
  core::KinematicPlanner<double> planner;
  const auto expected = planner.update(reference_pipe.estimate(l, r).pose, core::PlannerSettings<double>{});
  EXPECT_DOUBLE_EQ(f.sent[0].twist.v, expected.twist.v);
  EXPECT_DOUBLE_EQ(f.sent[0].twist.omega, expected.twist.omega);
  EXPECT_EQ(f.sent[0].frame, 0u);
  EXPECT_DOUBLE_EQ(f.sent[0].t, 0.5);
  EXPECT_DOUBLE_EQ(f.sent[0].pose.y, rep.estimate.pose.y);
}

TEST(VisionNode, BadFrameSendsNothingAndLeavesThePlannerAlone) {
  Fixture f;
  VisionNode node(f.pipeline(), core::PlannerSettings<double>{}, f.sink);
  Image l, r;
  f.cam.render(Eigen::Vector3d(0, 0, std::numbers::pi / 2), l, r);  // target out of view
  const FrameReport rep = node.process(l, r, 0.0);
  EXPECT_FALSE(rep.estimate.ok);
  EXPECT_FALSE(rep.sent);
  EXPECT_TRUE(f.sent.empty());
  EXPECT_FALSE(node.planner().arrived());
  // The next good frame is numbered after the bad one.
  f.cam.render(Eigen::Vector3d(1.0, -0.8, 0.0), l, r);
  EXPECT_EQ(node.process(l, r, 0.033).frame, 1u);
  ASSERT_EQ(f.sent.size(), 1u);
  EXPECT_EQ(f.sent[0].frame, 1u);
}

TEST(VisionNode, SearchTurnsInPlaceUntilTheTargetIsFirstSeen) {
  Fixture f;
  core::PlannerSettings<double> planner;
  VisionNode node(f.pipeline(), planner, f.sink, TargetSearch{5.0, 1.0});  // rate above omega_max: bounded
  Image away_l, away_r, seen_l, seen_r;
  f.cam.render(Eigen::Vector3d(0, 0, std::numbers::pi / 2), away_l, away_r);  // target out of view
  f.cam.render(Eigen::Vector3d(1.0, -0.8, 0.0), seen_l, seen_r);
  const FrameReport first = node.process(away_l, away_r, 10.0);
  ASSERT_TRUE(first.sent);
  EXPECT_TRUE(first.searching);
  EXPECT_DOUBLE_EQ(first.plan.twist.v, 0.0);
  EXPECT_DOUBLE_EQ(first.plan.twist.omega, planner.omega_max);
  // At most max_angle of commanded turn: 1 rad at 0.6 rad/s is 1.67 s after the first frame.
  EXPECT_TRUE(node.process(away_l, away_r, 11.6).searching);
  const FrameReport late = node.process(away_l, away_r, 11.7);
  EXPECT_FALSE(late.sent);
  EXPECT_FALSE(late.searching);
  // Once the target has been seen, losing it again is not searched for.
  node.reset();
  EXPECT_TRUE(node.process(away_l, away_r, 20.0).searching);
  const FrameReport seen = node.process(seen_l, seen_r, 20.1);
  EXPECT_TRUE(seen.sent);
  EXPECT_FALSE(seen.searching);
  EXPECT_FALSE(node.process(away_l, away_r, 20.2).sent);
  // No search unless asked for.
  VisionNode plain(f.pipeline(), planner, f.sink);
  EXPECT_FALSE(plain.process(away_l, away_r, 0.0).sent);
}

TEST(VisionNode, RunsThePosePlannerWhenAskedTo) {
  Fixture f;
  core::PlannerSettings<double> pose;
  pose.type = core::PlannerType::kPose;
  VisionNode node(f.pipeline(), pose, f.sink);
  Image l, r;
  f.cam.render(Eigen::Vector3d(1.0, -0.4, -0.2), l, r);
  const FrameReport rep = node.process(l, r, 0.0);
  ASSERT_TRUE(rep.sent);
  core::PosePlanner<double> planner;
  const auto expected = planner.update(rep.estimate.pose, pose);
  EXPECT_DOUBLE_EQ(rep.plan.twist.v, expected.twist.v);
  EXPECT_DOUBLE_EQ(rep.plan.twist.omega, expected.twist.omega);
}

TEST(VisionNode, ArrivalIsLatchedUntilReset) {
  Fixture f;
  VisionNode node(f.pipeline(), core::PlannerSettings<double>{}, f.sink);
  Image l, r;
  f.cam.render(kGoal, l, r);
  EXPECT_EQ(node.process(l, r, 0.0).plan.phase, core::PlannerPhase::kArrived);
  f.cam.render(Eigen::Vector3d(2.0, -0.8, 0.0), l, r);
  const FrameReport after = node.process(l, r, 0.1);
  EXPECT_EQ(after.plan.phase, core::PlannerPhase::kArrived);
  EXPECT_EQ(after.plan.twist.v, 0.0);
  node.reset();
  const FrameReport again = node.process(l, r, 0.2);
  EXPECT_EQ(again.frame, 0u);
  EXPECT_GT(again.plan.twist.v, 0.0);
}

// SE(2) composition with Eigen's isometries, independent of the node's own arithmetic.
Eigen::Isometry2d iso(double x, double y, double theta) {
  Eigen::Isometry2d m = Eigen::Isometry2d::Identity();
  m.translate(Eigen::Vector2d(x, y));
  m.rotate(theta);
  return m;
}

struct BridgeFixture : Fixture {
  core::PlannerSettings<double> pose_planner = [] {
    core::PlannerSettings<double> p;
    p.type = core::PlannerType::kPose;
    return p;
  }();
  Image away_l, away_r, seen_l, seen_r;
  const Eigen::Vector3d seen{1.0, -0.6, 0.1};
  BridgeFixture() {
    cam.render(Eigen::Vector3d(0, 0, std::numbers::pi / 2), away_l, away_r);  // target out of view
    cam.render(seen, seen_l, seen_r);
  }
};

TEST(VisionNode, BridgePropagatesTheLastFixWithOdometry) {
  BridgeFixture f;
  VisionNode node(f.pipeline(), f.pose_planner, f.sink, {}, OdometryBridge{1.0, 2.0});
  // The odometry frame is arbitrary: only the motion since the fix counts.
  const Eigen::Isometry2d odom_fix = iso(5.0, -3.0, 2.0);
  node.odometry(5.0, -3.0, 2.0);
  const FrameReport fix = node.process(f.seen_l, f.seen_r, 1.0);
  ASSERT_TRUE(fix.estimate.ok);
  // The robot drives 0.3 m forward, 0.05 m to the left and turns 0.8 rad (in its frame at the fix).
  const Eigen::Isometry2d odom_now = odom_fix * iso(0.3, 0.05, 0.8);
  const double theta_now = std::atan2(odom_now.linear()(1, 0), odom_now.linear()(0, 0));
  node.odometry(odom_now.translation().x(), odom_now.translation().y(), theta_now);
  const FrameReport b = node.process(f.away_l, f.away_r, 1.5);
  EXPECT_FALSE(b.estimate.ok);
  ASSERT_TRUE(b.sent);
  EXPECT_TRUE(b.bridged);
  EXPECT_FALSE(b.searching);
  const Eigen::Isometry2d expected =
      iso(fix.estimate.pose.x, fix.estimate.pose.y, fix.estimate.pose.theta) * odom_fix.inverse() * odom_now;
  EXPECT_NEAR(b.bridged_pose.x, expected.translation().x(), 1e-12);
  EXPECT_NEAR(b.bridged_pose.y, expected.translation().y(), 1e-12);
  EXPECT_NEAR(b.bridged_pose.theta, fix.estimate.pose.theta + 0.8, 1e-12);
  // Against the truth: the robot's pose relative to the goal after that motion (clean images).
  const Eigen::Isometry2d world_now = iso(f.seen(0), f.seen(1), f.seen(2)) * iso(0.3, 0.05, 0.8);
  const auto truth = core::relative_pose<double>(
      kGoal, Eigen::Vector3d(world_now.translation().x(), world_now.translation().y(), f.seen(2) + 0.8));
  EXPECT_NEAR(b.bridged_pose.x, truth.x, 0.02);
  EXPECT_NEAR(b.bridged_pose.y, truth.y, 0.02);
  EXPECT_NEAR(b.bridged_pose.theta, truth.theta, 0.01);
  // The planner ran on the propagated pose, and the sink got it.
  core::PosePlanner<double> planner;
  (void)planner.update(fix.estimate.pose, f.pose_planner);
  const auto plan = planner.update(b.bridged_pose, f.pose_planner);
  EXPECT_DOUBLE_EQ(b.plan.twist.v, plan.twist.v);
  EXPECT_DOUBLE_EQ(b.plan.twist.omega, plan.twist.omega);
  ASSERT_EQ(f.sent.size(), 2u);
  EXPECT_DOUBLE_EQ(f.sent[1].pose.x, b.bridged_pose.x);
}

TEST(VisionNode, BridgeStopsAtItsLimitsAndAGoodFrameResetsThem) {
  BridgeFixture f;
  VisionNode node(f.pipeline(), f.pose_planner, f.sink, {}, OdometryBridge{1.0, 2.0});
  node.odometry(0.0, 0.0, 0.0);
  ASSERT_TRUE(node.process(f.seen_l, f.seen_r, 10.0).estimate.ok);
  EXPECT_TRUE(node.process(f.away_l, f.away_r, 11.9).bridged);
  const FrameReport late = node.process(f.away_l, f.away_r, 12.1);  // 2.1 s after the fix
  EXPECT_FALSE(late.sent);
  EXPECT_FALSE(late.bridged);
  // A good frame is a new fix: the clock and the distance start again.
  ASSERT_TRUE(node.process(f.seen_l, f.seen_r, 12.2).estimate.ok);
  EXPECT_TRUE(node.process(f.away_l, f.away_r, 14.1).bridged);
  // The distance is the odometry's path length, not the displacement: 0.3 m out and back, twice.
  for (double x : {0.3, 0.0, 0.3}) node.odometry(x, 0.0, 0.0);
  EXPECT_TRUE(node.process(f.away_l, f.away_r, 14.15).bridged);  // 0.9 m travelled, ...
  node.odometry(0.0, 0.0, 0.0);                                  // ... 1.2 m, 0 m from the fix
  EXPECT_FALSE(node.process(f.away_l, f.away_r, 14.18).sent);
  ASSERT_TRUE(node.process(f.seen_l, f.seen_r, 14.2).estimate.ok);
  node.odometry(0.5, 0.0, 0.0);
  EXPECT_TRUE(node.process(f.away_l, f.away_r, 14.3).bridged);
}

TEST(VisionNode, NoBridgeBeforeAcquisitionWithoutOdometryOrWhenOff) {
  BridgeFixture f;
  VisionNode node(f.pipeline(), f.pose_planner, f.sink, {}, OdometryBridge{1.0, 2.0});
  node.odometry(0.0, 0.0, 0.0);
  EXPECT_FALSE(node.process(f.away_l, f.away_r, 0.0).sent);  // never seen: nothing to propagate
  // After reset() the fix is forgotten along with the first sighting.
  ASSERT_TRUE(node.process(f.seen_l, f.seen_r, 0.1).estimate.ok);
  node.reset();
  EXPECT_FALSE(node.process(f.away_l, f.away_r, 0.2).sent);
  // A fix taken without any odometry cannot be propagated.
  VisionNode blind(f.pipeline(), f.pose_planner, f.sink, {}, OdometryBridge{1.0, 2.0});
  ASSERT_TRUE(blind.process(f.seen_l, f.seen_r, 0.0).estimate.ok);
  blind.odometry(0.1, 0.0, 0.0);
  EXPECT_FALSE(blind.process(f.away_l, f.away_r, 0.1).sent);
  // Either limit 0 turns the bridge off.
  for (const OdometryBridge off : {OdometryBridge{0.0, 2.0}, OdometryBridge{1.0, 0.0}}) {
    VisionNode plain(f.pipeline(), f.pose_planner, f.sink, {}, off);
    plain.odometry(0.0, 0.0, 0.0);
    ASSERT_TRUE(plain.process(f.seen_l, f.seen_r, 0.0).estimate.ok);
    EXPECT_FALSE(plain.process(f.away_l, f.away_r, 0.1).sent);
  }
}

TEST(VisionNode, PaperScenarioClosesTheLoopOnVisionAlone) {
  // Section 7 with the default camera (noise on): start [0 0 0], goal [3.8 -0.8 0], T = 0.01 s, camera at
  // 30 Hz. The robot is an ideal unicycle (35) driven by the last reference the node sent (held between
  // frames); the controller and plant are not part of this test.
  sim::StereoCamera cam{sim::StereoCameraConfig{}};
  Image dl, dr, l, r;
  cam.render(kGoal, dl, dr);
  core::Twist<double> held{};
  int references = 0;
  CallbackSink sink([&](const ReferenceCommand& c) {
    held = c.twist;
    ++references;
  });
  VisionNode node(StereoPipeline(pipeline_config_for(cam.config()), dl, dr), core::PlannerSettings<double>{},
                  sink);
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();
  const double T = 0.01;
  int frames = 0, bad = 0;
  double min_heading = 0.0;
  for (int k = 0; k < 6000 && !node.planner().arrived(); ++k) {
    const double t = k * T;
    if (std::floor(t * 30.0 + 1e-9) > std::floor((t - T) * 30.0 + 1e-9) || k == 0) {
      cam.render(pose, l, r);
      bad += !node.process(l, r, t).estimate.ok;
      ++frames;
    }
    pose += T * Eigen::Vector3d(held.v * std::cos(pose(2)), held.v * std::sin(pose(2)), held.omega);  // (35)
    min_heading = std::min(min_heading, pose(2));
  }
  ASSERT_TRUE(node.planner().arrived());
  EXPECT_EQ(bad, 0) << "frames without an estimate on the way";
  EXPECT_EQ(references, frames);
  const auto rel = core::relative_pose<double>(kGoal, pose);
  EXPECT_NEAR(rel.x, 0.0, 0.02);
  EXPECT_NEAR(rel.y, 0.0, 0.02);
  EXPECT_NEAR(rel.theta, 0.0, 1.0 * std::numbers::pi / 180.0);
  EXPECT_LT(min_heading, -20.0 * std::numbers::pi / 180.0);  // it did turn towards the line on the way
  std::printf("paper loop: %d frames, arrived at x=%+.4f y=%+.4f theta=%+.3f deg, min heading %.1f deg\n",
              frames, rel.x, rel.y, rel.theta * 180.0 / std::numbers::pi,
              min_heading * 180.0 / std::numbers::pi);
}

}  // namespace
}  // namespace diffbot::vision
