#include "diffbot/vision_node/node_options.hpp"

#include <memory>

#include "diffbot/vision/colour_mask.hpp"
#include "diffbot/vision/png_io.hpp"
#include "diffbot/vision/stereo_calibration.hpp"
#include "diffbot/vision/stereo_rectifier.hpp"

namespace diffbot::vision_node {

namespace {

/// The rig's flags.
void add_rig_options(CLI::App& app, RigOptions& rig) {
  app.add_option("--width", rig.width, "image width [px]")->check(CLI::PositiveNumber);
  app.add_option("--height", rig.height, "image height [px]")->check(CLI::PositiveNumber);
  app.add_option("--baseline", rig.rig.baseline, "stereo baseline b [m]")->check(CLI::PositiveNumber);
  app.add_option("--focal", rig.rig.focal_px, "focal length f [px]")->check(CLI::PositiveNumber);
  app.add_option("--cx", rig.rig.cx, "principal point x [px]");
  app.add_option("--cy", rig.rig.cy, "principal point y [px]");
  app.add_option("--mount-forward", rig.mount.forward, "rig centre ahead of the axle [m]");
  app.add_option("--mount-left", rig.mount.left, "rig centre left of the axle [m]");
}

/// The planner's flags: the gains of (47)-(52) and the planner type.
void add_planner_options(CLI::App& app, core::PlannerSettings<double>& planner) {
  app.add_option("--kd", planner.k_d, "planner K_d (49)");
  app.add_option("--ko", planner.k_o, "planner K_o (50)");
  app.add_option("--v-nominal", planner.v_nominal, "planner v_r far from the goal [m/s]");
  app.add_option("--kappa-v", planner.kappa_v, "planner kappa_v (52)");
  app.add_option("--omega-max", planner.omega_max, "|omega_r| bound [rad/s]");
  app.add_option("--goal-tolerance", planner.goal_tolerance, "arrival radius [m]");
  app.add_option_function<std::string>(
         "--planner",
         [&planner](const std::string& v) {
           planner.type = v == "pose" ? core::PlannerType::kPose : core::PlannerType::kPaper;
         },
         "paper (default): the line follower (47)-(52), which stops at the goal's normal line; pose: the "
         "polar pose controller of Aicardi et al. 1995 (docs/planner.md), which reaches any pose")
      ->check(CLI::IsMember({"paper", "pose"}));
}

}  // namespace

std::string RigOptions::validate() const {
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192) return "image size must be 1..8192";
  if (!rig.valid()) return "baseline and focal length must be > 0";
  if (!(rig.cx >= 0.0 && rig.cx <= width && rig.cy >= 0.0 && rig.cy <= height))
    return "principal point outside the image";
  return {};
}

NodeCli define_node_cli(CLI::App& app, NodeOptions& o) {
  NodeCli cli;
  cli.desired_left = app.add_option("--desired-left", o.desired_left, "left image taken at the desired pose");
  cli.desired_right =
      app.add_option("--desired-right", o.desired_right, "right image taken at the desired pose");
  cli.desired_left->needs(cli.desired_right);
  cli.desired_right->needs(cli.desired_left);
  app.add_flag("--json", o.json, "one JSON object per frame instead of text");
  app.add_option("--fps", o.fps, "frame rate for time stamps; the rate asked of a V4L2 device [Hz]")
      ->check(CLI::PositiveNumber);
  app.add_option("--colour-patch", o.colour_patch,
                 "PNG patch of the target colour to learn the HSV mask from");
  app.add_option("--calibration", o.calibration,
                 "stereo calibration (OpenCV YAML from diffbot-calibrate): rectify every pair, use its rig");
  app.add_option("--rectify", o.rectify,
                 "with --calibration: rectify the detected centres (points, exact) or the images (images)")
      ->check(CLI::IsMember({"points", "images"}));
  add_rig_options(app, o.rig);
  add_planner_options(app, o.planner);
  tools::add_bus_options(app, o.bus, protocol::NodeRole::kVision, false);
  app.add_option(
         "--bridge-distance", o.bridge.max_distance,
         "with --can: after the first sighting, bridge frames without an estimate with the controller's "
         "odometry (TelemetryPose) for at most this path length [m]; 0: off (docs/planner.md)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--bridge-time", o.bridge.max_time,
                 "with --can: ... and at most this long after the last fix [s]; 0: off")
      ->check(CLI::Range(0.0, 3600.0));
  return cli;
}

vision::Image load_image(const std::string& path) {
  try {
    return vision::read_png(path);
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
}

vision::PipelineConfig with_pipeline_options(vision::PipelineConfig config, const NodeOptions& o) {
  if (!o.calibration.empty()) {
    try {
      vision::use_rectifier(
          config, std::make_shared<const vision::StereoRectifier>(vision::read_calibration(o.calibration)),
          o.rectify == "images" ? vision::Rectify::kImages : vision::Rectify::kPoints);
    } catch (const std::exception& e) {
      throw UsageError(std::string("--calibration: ") + e.what());
    }
  }
  if (!o.colour_patch.empty()) {
    const auto range = vision::learn_colour_range(load_image(o.colour_patch));
    if (!range) throw UsageError("--colour-patch: no chromatic pixels in " + o.colour_patch);
    config.detector.colour = *range;
  }
  return config;
}

vision::PipelineConfig pipeline_config(const NodeOptions& o) {
  vision::PipelineConfig c;
  c.rig = o.rig.rig;
  c.mount = o.rig.mount;
  c.detector.colour = vision::target_colour_range();
  return with_pipeline_options(c, o);
}

vision::StereoPipeline make_pipeline(const vision::PipelineConfig& config, const vision::Image& desired_left,
                                     const vision::Image& desired_right) {
  try {
    return vision::StereoPipeline(config, desired_left, desired_right);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

}  // namespace diffbot::vision_node
