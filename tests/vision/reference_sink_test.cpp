#include "diffbot/vision/reference_sink.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <numbers>
#include <type_traits>
#include <vector>

#include "camera/camera_bridge.hpp"
#include "camera/stereo_camera.hpp"
#include "diffbot/vision/vision_node.hpp"

namespace diffbot::vision {
namespace {

// The node holds its sink by reference and a CAN sink keeps an alive counter: a copy would split that state.
static_assert(std::is_abstract_v<ReferenceSink>);
static_assert(std::has_virtual_destructor_v<ReferenceSink>);
static_assert(!std::is_copy_constructible_v<CallbackSink> && !std::is_copy_assignable_v<CallbackSink>);
static_assert(!std::is_copy_constructible_v<NullSink> && !std::is_copy_assignable_v<NullSink>);

ReferenceCommand command(std::uint64_t frame) {
  // Every field distinct from the defaults and from the other frames' fields.
  ReferenceCommand r;
  r.frame = frame;
  r.t = 0.25 + 0.033 * static_cast<double>(frame);
  r.twist = {0.1 + 0.01 * static_cast<double>(frame), -0.3 + 0.02 * static_cast<double>(frame)};
  r.pose = {-1.5 + 0.1 * static_cast<double>(frame), 0.4 - 0.05 * static_cast<double>(frame),
            0.2 + 0.01 * static_cast<double>(frame)};
  r.phase = frame % 2 == 0 ? core::PlannerPhase::kApproach : core::PlannerPhase::kArrived;
  return r;
}

void expect_same(const ReferenceCommand& got, const ReferenceCommand& want) {
  EXPECT_EQ(got.frame, want.frame);
  EXPECT_EQ(got.t, want.t);
  EXPECT_EQ(got.twist.v, want.twist.v);
  EXPECT_EQ(got.twist.omega, want.twist.omega);
  EXPECT_EQ(got.pose.x, want.pose.x);
  EXPECT_EQ(got.pose.y, want.pose.y);
  EXPECT_EQ(got.pose.theta, want.pose.theta);
  EXPECT_EQ(got.phase, want.phase);
}

TEST(CallbackSink, PassesEveryReferenceUnchangedOnceAndInOrder) {
  std::vector<ReferenceCommand> got;
  CallbackSink sink([&](const ReferenceCommand& r) { got.push_back(r); });
  ReferenceSink& base = sink;  // as the node sees it
  for (std::uint64_t k = 0; k < 4; ++k) {
    base.send(command(k));
    ASSERT_EQ(got.size(), k + 1) << "delivered during send(), once";
  }
  for (std::uint64_t k = 0; k < 4; ++k) expect_same(got[k], command(k));
}

TEST(CallbackSink, KeepsItsOwnCallableAndReleasesItWithTheSink) {
  auto calls = std::make_shared<int>(0);
  std::function<void(const ReferenceCommand&)> fn = [calls](const ReferenceCommand&) { ++*calls; };
  std::unique_ptr<ReferenceSink> sink = std::make_unique<CallbackSink>(fn);
  fn = nullptr;  // the caller's callable is gone; the sink's copy must still work
  sink->send(command(0));
  EXPECT_EQ(*calls, 1);
  EXPECT_EQ(calls.use_count(), 2);
  sink.reset();  // through the base: the callable and what it captured are freed
  EXPECT_EQ(calls.use_count(), 1);
}

TEST(CallbackSink, WithoutACallableDropsReferencesQuietly) {
  CallbackSink from_null{nullptr};
  CallbackSink from_empty{std::function<void(const ReferenceCommand&)>{}};
  EXPECT_NO_THROW(from_null.send(command(0)));
  EXPECT_NO_THROW(from_empty.send(command(1)));
}

TEST(NullSink, AcceptsAndDropsEverything) {
  NullSink sink;
  ReferenceSink& base = sink;
  for (std::uint64_t k = 0; k < 3; ++k) EXPECT_NO_THROW(base.send(command(k)));
}

// The contract the header states for the node's side: one send() per frame with a pose estimate, from
// inside process(), in frame order, carrying that frame's estimate and plan; nothing at all for a bad frame
// (no repeat of the last reference, no made-up one).
TEST(ReferenceSink, TheNodeSendsOncePerGoodFrameAndNothingForABadOne) {
  sim::StereoCameraConfig config;
  config.noise_std = 0.0;
  sim::StereoCamera cam(config);
  Image dl, dr;
  const Eigen::Vector3d goal(3.8, -0.8, 0.0);
  cam.render(goal, dl, dr);
  std::vector<ReferenceCommand> sent;
  CallbackSink sink([&](const ReferenceCommand& r) { sent.push_back(r); });
  VisionNode node(StereoPipeline(pipeline_config_for(config), dl, dr), core::PlannerSettings<double>{}, sink);

  // Good, good, target out of view, no image, good again, left and right of different sizes, good, and
  // good at the goal (where the planner's phase is no longer the default one).
  enum Frame { kGood, kAway, kEmpty, kMismatched };
  const std::vector<std::pair<Frame, Eigen::Vector3d>> frames = {{kGood, {0.0, 0.0, 0.0}},
                                                                 {kGood, {0.5, -0.1, -0.1}},
                                                                 {kAway, {0.5, -0.1, std::numbers::pi / 2}},
                                                                 {kEmpty, {0.5, -0.1, -0.1}},
                                                                 {kGood, {1.0, -0.3, -0.2}},
                                                                 {kMismatched, {1.0, -0.3, -0.2}},
                                                                 {kGood, {1.5, -0.5, -0.2}},
                                                                 {kGood, goal}};
  std::vector<std::uint64_t> good_frames;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const auto& [kind, pose] = frames[k];
    Image l, r;
    if (kind != kEmpty) cam.render(pose, l, r);
    if (kind == kMismatched) r.resize(r.width / 2, r.height);
    const double t = 0.1 * static_cast<double>(k);
    const std::size_t before = sent.size();
    const FrameReport rep = node.process(l, r, t);
    ASSERT_EQ(rep.estimate.ok, kind == kGood) << "frame " << k << ": " << to_string(rep.estimate.reason);
    EXPECT_EQ(rep.sent, kind == kGood) << "frame " << k;
    ASSERT_EQ(sent.size(), before + (kind == kGood ? 1u : 0u)) << "frame " << k;
    if (kind != kGood) continue;
    good_frames.push_back(rep.frame);
    const ReferenceCommand& c = sent.back();
    EXPECT_EQ(c.frame, rep.frame);
    EXPECT_EQ(c.frame, k);
    EXPECT_EQ(c.t, t);
    EXPECT_EQ(c.twist.v, rep.plan.twist.v);
    EXPECT_EQ(c.twist.omega, rep.plan.twist.omega);
    EXPECT_EQ(c.pose.x, rep.estimate.pose.x);
    EXPECT_EQ(c.pose.y, rep.estimate.pose.y);
    EXPECT_EQ(c.pose.theta, rep.estimate.pose.theta);
    EXPECT_EQ(c.phase, rep.plan.phase);
    if (pose == goal) {
      EXPECT_EQ(c.phase, core::PlannerPhase::kArrived);
      continue;
    }
    // A real reference, not a zero one: far from the goal the planner drives forward.
    EXPECT_GT(c.twist.v, 0.0) << "frame " << k;
    EXPECT_LT(c.pose.x, -1.0) << "frame " << k;  // behind the goal along its heading
  }
  EXPECT_EQ(good_frames, (std::vector<std::uint64_t>{0, 1, 4, 6, 7}));
  ASSERT_EQ(sent.size(), 5u);
  for (std::size_t i = 1; i < sent.size(); ++i) EXPECT_GT(sent[i].t, sent[i - 1].t);
}

}  // namespace
}  // namespace diffbot::vision
