// The rendered pair through YUYV (what a camera or vivid's loop-back carries) still gives the pose the
// pipeline finds on the RGB pair: the 4:2:2 chroma and the limited range do not move the circles.
#include <gtest/gtest.h>

#include <vector>

#include "camera/camera_bridge.hpp"
#include "diffbot/vision/side_by_side.hpp"
#include "diffbot/vision/yuyv.hpp"

namespace diffbot::vision {
namespace {

Image through_yuyv(const Image& in) {
  std::vector<std::uint8_t> buf(static_cast<std::size_t>(in.width) * 2U *
                                static_cast<std::size_t>(in.height));
  rgb_to_yuyv(in, buf.data());
  Image out;
  yuyv_to_rgb(buf.data(), in.width, in.height, static_cast<std::size_t>(in.width) * 2U, out);
  return out;
}

TEST(YuyvPipeline, RenderedPairThroughYuyvGivesTheSamePose) {
  sim::StereoCameraConfig config;
  config.noise_std = 0.0;
  sim::StereoCamera cam(config);
  Image dl, dr, l, r;
  cam.render({3.8, -0.8, 0.0}, dl, dr);
  StereoPipeline pipeline(pipeline_config_for(config), dl, dr);
  cam.render({1.8, -0.4, 0.1}, l, r);
  const PoseEstimate rgb = pipeline.estimate(l, r);
  const PoseEstimate yuv = pipeline.estimate(through_yuyv(l), through_yuyv(r));
  ASSERT_TRUE(rgb.ok);
  ASSERT_TRUE(yuv.ok) << to_string(yuv.reason);
  EXPECT_NEAR(yuv.pose.x, rgb.pose.x, 0.01);
  EXPECT_NEAR(yuv.pose.y, rgb.pose.y, 0.01);
  EXPECT_NEAR(yuv.pose.theta, rgb.pose.theta, 0.01);
}

TEST(YuyvPipeline, SideBySideFrameSplitsBackIntoAPairWithThePose) {
  sim::StereoCameraConfig config;
  config.noise_std = 0.0;
  sim::StereoCamera cam(config);
  Image dl, dr, l, r;
  cam.render({3.8, -0.8, 0.0}, dl, dr);
  StereoPipeline pipeline(pipeline_config_for(config), dl, dr);
  cam.render({2.5, -0.6, -0.1}, l, r);
  Image both(2 * l.width, l.height);
  for (int y = 0; y < l.height; ++y) {
    std::copy(l.pixel(0, y), l.pixel(0, y) + 3 * l.width, both.pixel(0, y));
    std::copy(r.pixel(0, y), r.pixel(0, y) + 3 * r.width, both.pixel(l.width, y));
  }
  Image sl, sr;
  split_side_by_side(through_yuyv(both), sl, sr);
  const PoseEstimate direct = pipeline.estimate(l, r);
  const PoseEstimate split = pipeline.estimate(sl, sr);
  ASSERT_TRUE(direct.ok);
  ASSERT_TRUE(split.ok) << to_string(split.reason);
  EXPECT_NEAR(split.pose.x, direct.pose.x, 0.01);
  EXPECT_NEAR(split.pose.y, direct.pose.y, 0.01);
}

}  // namespace
}  // namespace diffbot::vision
