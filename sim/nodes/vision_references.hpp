#pragma once
/// The companion computer in the simulator: a rendered stereo camera on the robot's true pose, the stereo
/// pipeline of paper section 6 and the planner of planner.type, at the camera rate. It produces a reference
/// twist only for frames with a pose estimate; a frame without one (target hidden, too few circles...)
/// produces nothing, never a made-up value -- apart from the search turn before the target is first seen
/// (vision.search_rate, vision::TargetSearch) and the odometry bridge after it (vision.bridge_*).

#include <memory>
#include <optional>

#include <Eigen/Core>

#include "camera/stereo_camera.hpp"
#include "diffbot/vision/stereo_pipeline.hpp"
#include "diffbot/vision/vision_node.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// The camera the scenario's vision settings describe: the board where vision.target.* puts it, the mount at
/// the renderer's defaults.
[[nodiscard]] StereoCameraConfig camera_config_for(const Scenario& s);

class VisionReferences {
 public:
  /// Renders the desired-pose pair at the scenario's goal for the desired features. Throws
  /// std::invalid_argument when the camera settings are invalid or the goal does not see the target.
  explicit VisionReferences(const Scenario& s);
  ~VisionReferences();
  VisionReferences(const VisionReferences&) = delete;
  VisionReferences& operator=(const VisionReferences&) = delete;

  /// Takes a frame when one is due at time t [s] (true pose [x, y, theta]); returns its report then.
  std::optional<vision::FrameReport> poll(double t, const Eigen::Vector3d& true_pose);

  /// The robot's odometry, the controller's own estimate (never the true pose): the bridge's input.
  void odometry(double x, double y, double theta);
  /// A frame from the bus, as the shipped node reads it (vision::VisionNode::on_bus_frame: the controller's
  /// TelemetryPose is the odometry). True when it was one.
  bool on_bus_frame(const hal::CanFrame& frame, const protocol::NodeIds& ids);

  /// Where the shipped node sends its references: a vision::CanReferenceSink on a bus, as in diffbot-vision.
  /// Without one they are only reported (FrameReport::plan). `sink` must outlive this object.
  void send_to(vision::ReferenceSink* sink);

  [[nodiscard]] unsigned frames() const { return frames_; }
  /// Frames that sent no reference.
  [[nodiscard]] unsigned frames_without_estimate() const { return misses_; }
  /// Frames whose reference came from the odometry bridge (no estimate of their own).
  [[nodiscard]] unsigned bridged_frames() const { return bridged_; }

 private:
  struct Sink;
  VisionSettings settings_;
  std::unique_ptr<StereoCamera> camera_;
  std::unique_ptr<StereoCamera> hidden_camera_;  ///< the same scene with an obstacle in front of the target
  std::unique_ptr<Sink> sink_;
  std::unique_ptr<vision::VisionNode> node_;
  vision::Image left_, right_;
  double next_frame_ = 0.0;
  unsigned frames_ = 0, misses_ = 0, bridged_ = 0;
};

}  // namespace diffbot::sim
