#include "camera/camera_bridge.hpp"

#include <gtest/gtest.h>

namespace diffbot::vision {
namespace {

TEST(CameraBridge, PipelineUsesTheCamerasRigAndMount) {
  sim::StereoCameraConfig cam;
  cam.baseline = 0.25;
  cam.focal_px = 520.0;
  cam.cx = 330.0;
  cam.cy = 250.0;
  cam.mount_forward = 0.35;
  cam.mount_left = -0.05;
  const PipelineConfig p = pipeline_config_for(cam);
  EXPECT_EQ(p.rig.baseline, 0.25);
  EXPECT_EQ(p.rig.focal_px, 520.0);
  EXPECT_EQ(p.rig.cx, 330.0);
  EXPECT_EQ(p.rig.cy, 250.0);
  EXPECT_EQ(p.mount.forward, 0.35);
  EXPECT_EQ(p.mount.left, -0.05);
}

TEST(CameraBridge, DefaultsAgree) {
  const sim::StereoCameraConfig cam;
  const PipelineConfig p;
  EXPECT_EQ(p.rig.baseline, cam.baseline);
  EXPECT_EQ(p.rig.focal_px, cam.focal_px);
  EXPECT_EQ(p.rig.cx, cam.cx);
  EXPECT_EQ(p.rig.cy, cam.cy);
  EXPECT_EQ(p.mount.forward, cam.mount_forward);
  EXPECT_EQ(p.mount.left, cam.mount_left);
  EXPECT_EQ(p.mount.height, cam.mount_height);
  // The default HSV window accepts the default circle colour.
  const auto& c = cam.target.circles.front().colour;
  EXPECT_TRUE(p.detector.colour.contains(rgb_to_hsv(c.r, c.g, c.b)));
}

TEST(CameraBridge, LearnedColourRangeKeepsDimmerCircles) {
  const sim::StereoCameraConfig cam;
  const PipelineConfig p = pipeline_config_for(cam);
  const auto& c = cam.target.circles.front().colour;
  for (double gain : {0.5, 1.0, 1.2}) {
    const Image patch = colour_patch(c, gain, 2, 2);
    const std::uint8_t* px = patch.pixel(0, 0);
    EXPECT_TRUE(p.detector.colour.contains(rgb_to_hsv(px[0], px[1], px[2]))) << gain;
  }
  EXPECT_FALSE(p.detector.colour.contains(rgb_to_hsv(230, 230, 230)));
}

}  // namespace
}  // namespace diffbot::vision
