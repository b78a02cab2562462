#include "diffbot/vision/stereo_pipeline.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numbers>
#include <stdexcept>

#include "camera/camera_bridge.hpp"
#include "camera/stereo_camera.hpp"
#include "diffbot/core/planner.hpp"
#include "synthetic.hpp"

// Counts heap allocations while armed, to show that a steady stream of frames does not allocate. Not under
// AddressSanitizer, which owns operator new itself.
#if defined(__SANITIZE_ADDRESS__)
#define DIFFBOT_COUNT_ALLOCATIONS 0
#else
#define DIFFBOT_COUNT_ALLOCATIONS 1
#endif
namespace {
std::atomic<bool> g_count{false};
std::atomic<long> g_allocations{0};
}  // namespace
#if DIFFBOT_COUNT_ALLOCATIONS
void* operator new(std::size_t n) {
  if (g_count.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace diffbot::vision {
namespace {

using sim::StereoCamera;
using sim::StereoCameraConfig;

const Eigen::Vector3d kGoal(3.8, -0.8, 0.0);
constexpr double kDeg = std::numbers::pi / 180.0;

StereoCameraConfig camera_config(double noise) {
  StereoCameraConfig c;
  c.noise_std = noise;
  return c;
}

// The pipeline for a camera, with the desired pair rendered at the paper's desired pose.
StereoPipeline pipeline_for(StereoCamera& cam) {
  Image l, r;
  cam.render(kGoal, l, r);
  return StereoPipeline(pipeline_config_for(cam.config()), l, r);
}

struct GridStats {
  int poses = 0;
  double max_pos = 0, sum_pos2 = 0, max_heading = 0, sum_heading2 = 0;
  int failed = 0;
  [[nodiscard]] double rms_pos() const { return std::sqrt(sum_pos2 / poses); }
  [[nodiscard]] double rms_heading() const { return std::sqrt(sum_heading2 / poses); }
};

// Poses 1..5 m from the target (distance of the rig centre to the board plane), heading -20..20 degrees,
// and three bearings of the target centre in the image (-10, 0, 10 degrees); poses where a circle would leave
// either image are skipped (the visibility test is the renderer's geometry, not the pipeline).
GridStats run_grid(double noise, std::vector<std::pair<double, double>>* covered = nullptr) {
  StereoCamera cam(camera_config(noise));
  StereoPipeline pipe = pipeline_for(cam);
  const StereoCameraConfig& c = cam.config();
  GridStats g;
  Image l, r;
  for (double D : {1.0, 1.5, 2.0, 3.0, 4.0, 5.0}) {
    for (double heading : {-20.0, -10.0, 0.0, 10.0, 20.0}) {
      for (double bearing : {-10.0, 0.0, 10.0}) {
        const double th = heading * kDeg;
        const Eigen::Vector2d rig(c.target.position.x() - D,
                                  c.target.position.y() - D * std::tan(th + bearing * kDeg));
        const Eigen::Vector3d pose(rig.x() - c.mount_forward * std::cos(th),
                                   rig.y() - c.mount_forward * std::sin(th), th);
        if (!cam.target_visible(pose, 3.0)) continue;
        cam.render(pose, l, r);
        const PoseEstimate e = pipe.estimate(l, r);
        const auto truth = core::relative_pose<double>(kGoal, pose);
        ++g.poses;
        if (covered) covered->push_back({D, heading});
        if (!e.ok) {
          ++g.failed;
          ADD_FAILURE() << "no estimate at D=" << D << " heading=" << heading << ": " << to_string(e.reason);
          continue;
        }
        EXPECT_EQ(e.feature_count, 5);
        const double ep = std::hypot(e.pose.x - truth.x, e.pose.y - truth.y);
        const double eh = std::abs(core::wrap_angle(e.pose.theta - truth.theta)) / kDeg;
        g.max_pos = std::max(g.max_pos, ep);
        g.max_heading = std::max(g.max_heading, eh);
        g.sum_pos2 += ep * ep;
        g.sum_heading2 += eh * eh;
      }
    }
  }
  return g;
}

void report(const char* name, const GridStats& g) {
  std::printf("grid %-6s poses %d  position max %.2f mm rms %.2f mm  heading max %.4f deg rms %.4f deg\n",
              name, g.poses, 1e3 * g.max_pos, 1e3 * g.rms_pos(), g.max_heading, g.rms_heading());
  ::testing::Test::RecordProperty(std::string(name) + "_position_max_mm", std::to_string(1e3 * g.max_pos));
  ::testing::Test::RecordProperty(std::string(name) + "_position_rms_mm", std::to_string(1e3 * g.rms_pos()));
  ::testing::Test::RecordProperty(std::string(name) + "_heading_max_deg", std::to_string(g.max_heading));
  ::testing::Test::RecordProperty(std::string(name) + "_heading_rms_deg", std::to_string(g.rms_heading()));
}

TEST(StereoPipeline, GridOfPosesCleanWithin2cmAndHalfADegree) {
  std::vector<std::pair<double, double>> covered;
  const GridStats g = run_grid(0.0, &covered);
  report("clean", g);
  EXPECT_EQ(g.failed, 0);
  EXPECT_GE(g.poses, 70);
  // Every distance and every heading of the grid is represented.
  for (double D : {1.0, 1.5, 2.0, 3.0, 4.0, 5.0}) {
    for (double h : {-20.0, -10.0, 0.0, 10.0, 20.0}) {
      EXPECT_NE(std::find(covered.begin(), covered.end(), std::make_pair(D, h)), covered.end())
          << D << " " << h;
    }
  }
  EXPECT_LE(g.max_pos, 0.02);
  EXPECT_LE(g.max_heading, 0.5);
}

TEST(StereoPipeline, GridOfPosesWithDefaultNoiseWithinTwiceTheCleanBars) {
  const GridStats g = run_grid(StereoCameraConfig{}.noise_std);
  report("noisy", g);
  EXPECT_EQ(g.failed, 0);
  EXPECT_LE(g.max_pos, 2 * 0.02);
  EXPECT_LE(g.max_heading, 2 * 0.5);
}

TEST(StereoPipeline, DesiredPairGivesTheTargetGeometry) {
  StereoCamera cam(camera_config(0.0));
  StereoPipeline pipe = pipeline_for(cam);
  ASSERT_EQ(pipe.desired_features().size(), 5u);
  for (const Point3& p : pipe.desired_features()) EXPECT_NEAR(p.Z, 1.0, 1e-3);  // board 1.0 m from the rig
  double xs = 0.0;
  for (const Point3& p : pipe.desired_features()) xs += p.X;
  EXPECT_NEAR(xs, 0.0, 1e-3);  // centred
}

TEST(StereoPipeline, AtTheDesiredPoseTheEstimateIsZero) {
  StereoCamera cam(camera_config(2.0));
  StereoPipeline pipe = pipeline_for(cam);
  Image l, r;
  cam.render(kGoal, l, r);  // fresh noise
  const PoseEstimate e = pipe.estimate(l, r);
  ASSERT_TRUE(e.ok);
  EXPECT_NEAR(e.pose.x, 0.0, 1e-3);
  EXPECT_NEAR(e.pose.y, 0.0, 1e-3);
  EXPECT_NEAR(e.pose.theta, 0.0, 0.05 * kDeg);
}

TEST(StereoPipeline, PaperStartPoseSignsFeedThePlannerCorrectly) {
  // Start [0 0 0], goal [3.8 -0.8 0]: the robot is 3.8 m behind and 0.8 m to the left of the goal.
  StereoCamera cam(camera_config(2.0));
  StereoPipeline pipe = pipeline_for(cam);
  Image l, r;
  cam.render(Eigen::Vector3d::Zero(), l, r);
  const PoseEstimate e = pipe.estimate(l, r);
  ASSERT_TRUE(e.ok);
  EXPECT_NEAR(e.pose.x, -3.8, 0.01);
  EXPECT_NEAR(e.pose.y, 0.8, 0.01);
  core::KinematicPlanner<double> planner;
  const auto out = planner.update(e.pose, core::PlannerSettings<double>{});
  EXPECT_LT(out.twist.omega, 0.0);  // turn right, towards the line through the goal
  EXPECT_NEAR(out.twist.v, 0.2, 1e-12);
}

TEST(StereoPipeline, BrightnessChangeAndGradientKeepTheAccuracy) {
  StereoCamera desired_cam(camera_config(2.0));
  StereoPipeline pipe = pipeline_for(desired_cam);
  StereoCameraConfig c = camera_config(2.0);
  c.gain = 0.6;
  c.gain_gradient = 0.3;
  StereoCamera cam(c);
  Image l, r;
  const Eigen::Vector3d pose(1.5, -0.5, -0.2);
  cam.render(pose, l, r);
  const PoseEstimate e = pipe.estimate(l, r);
  ASSERT_TRUE(e.ok) << to_string(e.reason);
  const auto truth = core::relative_pose<double>(kGoal, pose);
  EXPECT_NEAR(e.pose.x, truth.x, 0.01);
  EXPECT_NEAR(e.pose.y, truth.y, 0.01);
  EXPECT_NEAR(e.pose.theta, truth.theta, 0.2 * kDeg);
}

TEST(StereoPipeline, OneCircleHiddenFromBothCamerasLeavesFour) {
  StereoCamera plain(camera_config(0.0));
  StereoPipeline pipe = pipeline_for(plain);
  StereoCameraConfig c = camera_config(0.0);
  const Eigen::Vector3d hidden = plain.circle_centre(4);
  c.occluders.push_back({{4.6, hidden.y()}, std::numbers::pi, 0.25, 0.0, 1.5, {60, 60, 70}});
  StereoCamera cam(c);
  Image l, r;
  const Eigen::Vector3d pose(1.0, -0.6, -0.05);
  cam.render(pose, l, r);
  const PoseEstimate e = pipe.estimate(l, r);
  ASSERT_TRUE(e.ok) << to_string(e.reason);
  EXPECT_EQ(e.feature_count, 4);
  const auto truth = core::relative_pose<double>(kGoal, pose);
  EXPECT_NEAR(e.pose.x, truth.x, 0.02);
  EXPECT_NEAR(e.pose.y, truth.y, 0.02);
}

// --- bad frames: no estimate and the reason, never a pose ---

void expect_no_estimate(const PoseEstimate& e, EstimateReason why) {
  EXPECT_FALSE(e.ok);
  EXPECT_EQ(e.reason, why) << to_string(e.reason);
  EXPECT_EQ(e.pose.x, 0.0);
  EXPECT_EQ(e.pose.y, 0.0);
  EXPECT_EQ(e.pose.theta, 0.0);
}

TEST(StereoPipeline, NoTargetInViewGivesNoEstimate) {
  StereoCamera cam(camera_config(2.0));
  StereoPipeline pipe = pipeline_for(cam);
  Image l, r;
  cam.render(Eigen::Vector3d(0, 0, std::numbers::pi / 2), l, r);  // looking sideways
  expect_no_estimate(pipe.estimate(l, r), EstimateReason::kNoTarget);
}

TEST(StereoPipeline, TooFewCirclesGivesNoEstimate) {
  StereoCamera plain(camera_config(0.0));
  StereoPipeline pipe = pipeline_for(plain);
  StereoCameraConfig c = camera_config(0.0);
  c.occluders.push_back(
      {{4.6, -0.8}, std::numbers::pi, 0.6, 0.0, 1.5, {60, 60, 70}});  // hides the middle three
  StereoCamera cam(c);
  Image l, r;
  cam.render(Eigen::Vector3d(1.0, -0.8, 0.0), l, r);
  expect_no_estimate(pipe.estimate(l, r), EstimateReason::kTooFewCircles);
}

TEST(StereoPipeline, ACircleSeenByOneCameraOnlyGivesNoEstimate) {
  // A thin post close to the rig cuts the left camera's line of sight to the middle circle only.
  StereoCamera plain(camera_config(0.0));
  StereoPipeline pipe = pipeline_for(plain);
  StereoCameraConfig c = camera_config(0.0);
  const Eigen::Vector3d left_eye(0.2, 0.15, 0.5), mid = plain.circle_centre(2);
  const double x = 1.0,
               y = left_eye.y() + (mid.y() - left_eye.y()) * (x - left_eye.x()) / (mid.x() - left_eye.x());
  c.occluders.push_back({{x, y}, std::numbers::pi, 0.04, 0.0, 1.0, {60, 60, 70}});
  StereoCamera cam(c);
  Image l, r;
  cam.render(Eigen::Vector3d::Zero(), l, r);
  const PoseEstimate e = pipe.estimate(l, r);
  expect_no_estimate(e, EstimateReason::kMismatchedCounts);
  EXPECT_EQ(e.left_circles, 4);
  EXPECT_EQ(e.right_circles, 5);
}

TEST(StereoPipeline, SwappedImagesHaveNegativeDisparityAndNoEstimate) {
  StereoCamera cam(camera_config(2.0));
  StereoPipeline pipe = pipeline_for(cam);
  Image l, r;
  cam.render(Eigen::Vector3d(1.0, -0.5, 0.0), l, r);
  expect_no_estimate(pipe.estimate(r, l), EstimateReason::kUnmatchedCircles);
}

TEST(StereoPipeline, ACircleThatIsNotInTheDesiredSetGivesNoEstimate) {
  StereoCamera plain(camera_config(0.0));
  StereoPipeline pipe = pipeline_for(plain);
  StereoCameraConfig c = camera_config(0.0);
  c.target.circles.push_back({0.0, 0.2, 0.05, {200, 30, 40}});  // 0.2 m: no desired circle at that height
  StereoCamera cam(c);
  Image l, r;
  cam.render(Eigen::Vector3d(1.0, -0.8, 0.0), l, r);
  expect_no_estimate(pipe.estimate(l, r), EstimateReason::kUnknownFeature);
}

TEST(StereoPipeline, AWrongTargetLayoutIsCaughtByTheFitResidual) {
  // Same heights (so every circle is "identified"), different positions along the board.
  StereoCamera plain(camera_config(0.0));
  StereoPipeline pipe = pipeline_for(plain);
  StereoCameraConfig c = camera_config(0.0);
  c.target.circles[1].u = -0.38;
  c.target.circles[3].u = 0.37;
  StereoCamera cam(c);
  Image l, r;
  cam.render(Eigen::Vector3d(1.0, -0.8, 0.0), l, r);
  const PoseEstimate e = pipe.estimate(l, r);
  expect_no_estimate(e, EstimateReason::kFitResidual);
  EXPECT_GT(e.fit_rms, 0.02);
}

TEST(StereoPipeline, DisparitiesOffOnePlaneGiveNoEstimate) {
  // Painted pairs: five circles on distinct rows, four with disparity 30 px and one with 45 px (a point well
  // in front of the others' plane, or a wrong partner).
  Image l(640, 480), r(640, 480);
  l.fill(230, 230, 230);
  r.fill(230, 230, 230);
  const double us[5] = {150, 250, 330, 420, 500}, vs[5] = {200, 260, 230, 290, 215},
               d[5] = {30, 30, 45, 30, 30};
  for (int i = 0; i < 5; ++i) {
    test::paint_disc(l, us[i], vs[i], 8.0, test::kRed);
    test::paint_disc(r, us[i] - d[i], vs[i], 8.0, test::kRed);
  }
  StereoPipeline pipe(PipelineConfig{},
                      {{-0.5, -0.1, 4}, {-0.2, 0.05, 4}, {0.0, -0.02, 4}, {0.3, 0.1, 4}, {0.5, -0.05, 4}});
  expect_no_estimate(pipe.estimate(l, r), EstimateReason::kInconsistentDisparity);
}

TEST(StereoPipeline, CirclesThatCannotBeToldApartGiveNoEstimate) {
  // With a height tolerance wider than the target's height steps all five circles form one band; with one of
  // them hidden the band is ambiguous (which one is missing?) and nothing is identified.
  StereoCamera plain(camera_config(0.0));
  Image dl, dr;
  plain.render(kGoal, dl, dr);
  PipelineConfig config = pipeline_config_for(plain.config());
  config.correspondence.height_tolerance = 0.2;
  StereoPipeline pipe(config, dl, dr);
  StereoCameraConfig c = camera_config(0.0);
  const Eigen::Vector3d hidden = plain.circle_centre(4);
  c.occluders.push_back({{4.6, hidden.y()}, std::numbers::pi, 0.25, 0.0, 1.5, {60, 60, 70}});
  StereoCamera cam(c);
  Image l, r;
  cam.render(Eigen::Vector3d(1.0, -0.6, -0.05), l, r);
  const PoseEstimate e = pipe.estimate(l, r);
  expect_no_estimate(e, EstimateReason::kTooFewCorrespondences);
  EXPECT_EQ(e.left_circles, 4);
}

TEST(StereoPipeline, BadImagesGiveNoEstimate) {
  StereoCamera cam(camera_config(0.0));
  StereoPipeline pipe = pipeline_for(cam);
  Image l, r;
  cam.render(kGoal, l, r);
  expect_no_estimate(pipe.estimate(Image{}, r), EstimateReason::kBadImage);
  Image small(320, 240);
  expect_no_estimate(pipe.estimate(l, small), EstimateReason::kBadImage);
}

TEST(StereoPipeline, UnusableDesiredPairIsRejectedAtConstruction) {
  StereoCamera cam(camera_config(0.0));
  Image l, r;
  cam.render(Eigen::Vector3d(0, 0, std::numbers::pi), l, r);
  EXPECT_THROW(StereoPipeline(pipeline_config_for(cam.config()), l, r), std::invalid_argument);
  EXPECT_THROW(StereoPipeline(PipelineConfig{}, std::vector<Point3>{{0, 0, 1}}), std::invalid_argument);
  PipelineConfig bad;
  bad.rig.baseline = 0.0;
  EXPECT_THROW(StereoPipeline(bad, std::vector<Point3>{{0, 0, 1}, {1, 0, 1}, {2, 0, 1}}),
               std::invalid_argument);
}

TEST(StereoPipeline, SteadyStreamOfFramesDoesNotAllocate) {
  if (!DIFFBOT_COUNT_ALLOCATIONS) GTEST_SKIP() << "allocation counting is off under AddressSanitizer";
  StereoCamera cam(camera_config(2.0));
  StereoPipeline pipe = pipeline_for(cam);
  Image l, r;
  cam.render(Eigen::Vector3d(1.0, -0.5, -0.1), l, r);
  for (int i = 0; i < 2; ++i) ASSERT_TRUE(pipe.estimate(l, r).ok);  // buffers grow here
  g_allocations = 0;
  g_count = true;
  const PoseEstimate e = pipe.estimate(l, r);
  g_count = false;
  EXPECT_TRUE(e.ok);
  EXPECT_EQ(g_allocations.load(), 0);
}

}  // namespace
}  // namespace diffbot::vision
