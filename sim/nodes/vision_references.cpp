#include "nodes/vision_references.hpp"

#include <cmath>
#include <stdexcept>

#include "camera/camera_bridge.hpp"
#include "diffbot/vision/reference_sink.hpp"
#include "scenario/target_placement.hpp"

namespace diffbot::sim {

/// The shipped node's sink, forwarding to the one the caller chose (none: nothing is sent).
struct VisionReferences::Sink final : vision::ReferenceSink {
  vision::ReferenceSink* target = nullptr;
  void send(const vision::ReferenceCommand& r) override {
    if (target != nullptr) target->send(r);
  }
};

StereoCameraConfig camera_config_for(const Scenario& s) {
  StereoCameraConfig c;
  c.focal_px = s.vision.focal_px;
  c.baseline = s.vision.baseline;
  c.noise_std = s.vision.noise;
  c.gain = s.vision.gain;
  c.seed = s.seed ^ 0xc2b2ae3d27d4eb4fULL;
  const Eigen::Vector3d board = target_placement(s);
  c.target.position = board.head<2>();
  c.target.facing = board(2);
  return c;
}

VisionReferences::VisionReferences(const Scenario& s) : settings_(s.vision) {
  if (!(s.vision.rate > 0.0)) throw std::invalid_argument("vision.rate must be > 0");
  const StereoCameraConfig config = camera_config_for(s);
  camera_ = std::make_unique<StereoCamera>(config);
  // The desired pair is taken at the goal with the scene's nominal brightness (a reference image).
  StereoCameraConfig desired_config = config;
  desired_config.gain = 1.0;
  StereoCamera desired_camera(desired_config);
  vision::Image dl, dr;
  desired_camera.render(s.goal, dl, dr);
  vision::PipelineConfig pipeline = vision::pipeline_config_for(desired_config);
  pipeline.match.require_equal_counts = s.vision.require_equal_counts;
  // The paper's planner reads the camera's (R, t) directly: the pose of the rig centre, not of the axle.
  if (s.planner_geometry == PlannerGeometry::kRig)
    pipeline.mount = vision::CameraMount{0.0, 0.0, pipeline.mount.height};
  if (settings_.lost_duration > 0.0) {
    StereoCameraConfig hidden = config;
    Occluder wall;  // a screen just in front of the board, wider than the target
    const Eigen::Vector2d normal(std::cos(config.target.facing), std::sin(config.target.facing));
    wall.position = config.target.position + 0.1 * normal;
    wall.facing = config.target.facing;
    wall.width = config.target.width + 1.0;
    hidden.occluders.push_back(wall);
    hidden_camera_ = std::make_unique<StereoCamera>(hidden);
  }
  sink_ = std::make_unique<Sink>();
  node_ = std::make_unique<vision::VisionNode>(
      vision::StereoPipeline(pipeline, dl, dr), scenario_planner(s), *sink_,
      vision::TargetSearch{s.vision.search_rate, s.vision.search_turn},
      vision::OdometryBridge{s.vision.bridge_distance, s.vision.bridge_time});
}

VisionReferences::~VisionReferences() = default;

void VisionReferences::odometry(double x, double y, double theta) { node_->odometry(x, y, theta); }

bool VisionReferences::on_bus_frame(const hal::CanFrame& frame, const protocol::NodeIds& ids) {
  return node_->on_bus_frame(frame, ids);
}

void VisionReferences::send_to(vision::ReferenceSink* sink) { sink_->target = sink; }

std::optional<vision::FrameReport> VisionReferences::poll(double t, const Eigen::Vector3d& true_pose) {
  if (t + 1e-9 < next_frame_) return std::nullopt;
  next_frame_ += 1.0 / settings_.rate;
  const bool hidden =
      hidden_camera_ && t >= settings_.lost_start && t < settings_.lost_start + settings_.lost_duration;
  (hidden ? *hidden_camera_ : *camera_).render(true_pose, left_, right_);
  vision::FrameReport report = node_->process(left_, right_, t);
  ++frames_;
  if (!report.sent) ++misses_;
  if (report.bridged) ++bridged_;
  return report;
}

}  // namespace diffbot::sim
