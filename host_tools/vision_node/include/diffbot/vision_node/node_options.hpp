#pragma once
/// The companion vision node's command line and set-up, shared by the shipped diffbot-vision and the
/// simulation's diffbot-vision-sim: the rig, the pipeline (desired pair, colour, calibration), the planner
/// and the bus options, and the pipeline built from them. Host only.

#include <CLI/CLI.hpp>

#include <string>

#include "diffbot/bench/node_cli.hpp"
#include "diffbot/core/planner.hpp"
#include "diffbot/vision/image.hpp"
#include "diffbot/vision/stereo_pipeline.hpp"
#include "diffbot/vision/vision_node.hpp"
#include "diffbot/vision_node/program.hpp"

namespace diffbot::vision_node {

/// The cameras as the pipeline assumes them: image size, intrinsics, baseline and mount.
struct RigOptions {
  int width = 640;
  int height = 480;
  vision::StereoRig rig{};
  vision::CameraMount mount{};

  /// Empty when usable, else what is wrong: an image size outside 1..8192, a baseline or focal length that
  /// is not positive, a principal point outside the image.
  [[nodiscard]] std::string validate() const;
};

/// What both programs set from the command line.
struct NodeOptions {
  std::string desired_left, desired_right, colour_patch;
  bool json = false;
  double fps = 30.0;
  RigOptions rig{};
  std::string calibration;  ///< stereo calibration (diffbot-calibrate): rectify every pair
  std::string rectify = "points";
  core::PlannerSettings<double> planner{};
  tools::BusOptions bus{};
  vision::OdometryBridge bridge{};
};

/// The options the programs combine with their own sources of frames.
struct NodeCli {
  CLI::Option* desired_left = nullptr;
  CLI::Option* desired_right = nullptr;
};

/// --desired-left/right, --json, --fps, --colour-patch, --calibration, --rectify, the rig's flags (--width,
/// --height, --baseline, --focal, --cx, --cy, --mount-forward, --mount-left), the planner's, the bus options
/// (--can and the ids; not required) and the odometry bridge's (--bridge-distance, --bridge-time).
NodeCli define_node_cli(CLI::App& app, NodeOptions& o);

/// A PNG image, or UsageError naming the file.
[[nodiscard]] vision::Image load_image(const std::string& path);

/// The pipeline's configuration from the options: the rig, the mount and the printed target's colour, then
/// --calibration (rig and rectification) and --colour-patch on top. UsageError names a bad file.
[[nodiscard]] vision::PipelineConfig pipeline_config(const NodeOptions& o);
/// --calibration and --colour-patch applied to `base`.
[[nodiscard]] vision::PipelineConfig with_pipeline_options(vision::PipelineConfig base, const NodeOptions& o);

/// The pipeline on its desired pair; a pair it cannot use is UsageError.
[[nodiscard]] vision::StereoPipeline make_pipeline(const vision::PipelineConfig& config,
                                                   const vision::Image& desired_left,
                                                   const vision::Image& desired_right);

}  // namespace diffbot::vision_node
