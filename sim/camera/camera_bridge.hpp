#pragma once
/// Glue between the rendered camera and the vision pipeline: a PipelineConfig whose rig, mount and colour
/// range match a StereoCameraConfig. It lives with the camera because the simulator sits above the vision
/// library (docs/architecture.md); the functions stay in diffbot::vision, beside the config they make.

#include "camera/stereo_camera.hpp"
#include "diffbot/vision/stereo_pipeline.hpp"

namespace diffbot::vision {

/// The rig (b, f, principal point) and mount of `camera`, and the colour range learned from a patch of its
/// first circle's colour (the pipeline's reference-patch step); everything else at the defaults.
[[nodiscard]] PipelineConfig pipeline_config_for(const sim::StereoCameraConfig& camera);

/// A w x h patch of one colour, scaled by `gain` (a reference patch as the renderer would show it).
[[nodiscard]] Image colour_patch(sim::Rgb8 colour, double gain = 1.0, int w = 16, int h = 16);

}  // namespace diffbot::vision
