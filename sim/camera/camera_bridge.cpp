#include "camera/camera_bridge.hpp"

namespace diffbot::vision {

Image colour_patch(sim::Rgb8 colour, double gain, int w, int h) {
  return uniform_patch({colour.r, colour.g, colour.b}, gain, w, h);
}

PipelineConfig pipeline_config_for(const sim::StereoCameraConfig& camera) {
  PipelineConfig c;
  c.rig.baseline = camera.baseline;
  c.rig.focal_px = camera.focal_px;
  c.rig.cx = camera.cx;
  c.rig.cy = camera.cy;
  c.mount.forward = camera.mount_forward;
  c.mount.left = camera.mount_left;
  c.mount.height = camera.mount_height;
  if (!camera.target.circles.empty()) {
    const sim::Rgb8 colour = camera.target.circles.front().colour;
    c.detector.colour = target_colour_range({colour.r, colour.g, colour.b}, camera.gain);
  }
  return c;
}

}  // namespace diffbot::vision
