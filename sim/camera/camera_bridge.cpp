#include "camera/camera_bridge.hpp"

#include <algorithm>
#include <cmath>

namespace diffbot::vision {

Image colour_patch(sim::Rgb8 colour, double gain, int w, int h) {
  const auto scale = [gain](std::uint8_t c) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(c * gain), 0L, 255L));
  };
  Image img(w, h);
  img.fill(scale(colour.r), scale(colour.g), scale(colour.b));
  return img;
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
    if (const auto range =
            learn_colour_range(colour_patch(camera.target.circles.front().colour, camera.gain))) {
      c.detector.colour = *range;
    }
  }
  return c;
}

}  // namespace diffbot::vision
