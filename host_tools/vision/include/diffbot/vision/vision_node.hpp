#pragma once
/// The companion vision node: stereo pair -> StereoPipeline -> the planner PlannerSettings::type names (the
/// paper's (47)-(52) or the pose planner) -> sink.
/// One call per image pair; a good frame updates the planner and sends (v_r, omega_r); a bad frame leaves the
/// planner untouched and sends nothing (see reference_sink.hpp) -- except while searching (TargetSearch) or
/// bridging with odometry (OdometryBridge).

#include <cstdint>

#include "diffbot/core/pose_planner.hpp"
#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/messages.hpp"
#include "diffbot/vision/reference_sink.hpp"
#include "diffbot/vision/stereo_pipeline.hpp"

namespace diffbot::vision {

/// Until the target is first seen, the node may turn the robot in place to bring it into view: a goal whose
/// board is outside the field of view at the start is otherwise never reached. The robot only rotates (it
/// never translates on a guess), at a bounded rate, for at most max_angle of commanded turn; then the
/// node falls silent and the firmware's reference watchdog brakes. After the first good frame a lost target
/// is never searched for again (until reset()): the estimate stopped for a reason, e.g. an obstacle.
struct TargetSearch {
  double rate = 0.0;                           ///< omega_r while searching [rad/s], sign = direction; 0: off
  double max_angle = 2.0 * 3.141592653589793;  ///< give up after this much commanded turn [rad]
};

/// After the target has been acquired, a frame without an estimate may be bridged: the last vision fix is
/// carried forward with the robot's own wheel odometry since that fix (rel = rel_fix o (odom_fix^-1 o
/// odom_now)) and the planner keeps running on it, so that the robot can turn through a stretch where the
/// board is out of view. Odometry drifts, so the bridge is bounded by the path length the odometry reports
/// and by the time since the fix; past either limit the node falls silent and the firmware's watchdog brakes.
/// Either limit 0 disables bridging. A good frame replaces the fix.
struct OdometryBridge {
  double max_distance = 0.0;  ///< [m] odometry path length since the fix
  double max_time = 0.0;      ///< [s] since the fix
  [[nodiscard]] bool enabled() const { return max_distance > 0.0 && max_time > 0.0; }
};

struct FrameReport {
  std::uint64_t frame = 0;
  double t = 0.0;  ///< [s]
  PoseEstimate estimate{};
  bool sent = false;       ///< a reference went to the sink
  bool searching = false;  ///< ... and it was a search turn (TargetSearch), not the planner's
  bool bridged = false;    ///< ... and it came from the odometry bridge (OdometryBridge)
  core::RelativePose<double> bridged_pose{};  ///< the propagated fix the plan used, valid when bridged
  core::PlannerOutput<double> plan{};         ///< valid when sent
};

class VisionNode {
 public:
  /// `sink` must outlive the node. |search.rate| is bounded by planner.omega_max.
  VisionNode(StereoPipeline pipeline, const core::PlannerSettings<double>& planner, ReferenceSink& sink,
             const TargetSearch& search = {}, const OdometryBridge& bridge = {});

  /// The robot's latest wheel odometry [x, y, theta] in its odometry frame (the controller's TelemetryPose).
  /// A fix pairs its frame with the latest odometry given before process(): the sample at or before the
  /// frame's time.
  void odometry(double x, double y, double theta);
  /// A frame from the bus: the controller's TelemetryPose (its CRC and counter checked) is the odometry
  /// above; every other frame is ignored. The one place the node decodes it. True when it was taken.
  bool on_bus_frame(const hal::CanFrame& frame, const protocol::NodeIds& ids);

  /// Processes the pair taken at time t. O(pixels).
  FrameReport process(const Image& left, const Image& right, double t);

  /// Forgets the planner's arrival latch, the first sighting and the fix, and restarts the frame count.
  void reset();

  [[nodiscard]] StereoPipeline& pipeline() { return pipeline_; }
  [[nodiscard]] const core::SelectedPlanner<double>& planner() const { return planner_; }

 private:
  StereoPipeline pipeline_;
  core::PlannerSettings<double> settings_;
  core::SelectedPlanner<double> planner_;
  TargetSearch search_;
  ReferenceSink& sink_;
  std::uint64_t frame_ = 0;
  bool acquired_ = false;  ///< a good frame since reset(): no more searching
  double search_start_ = 0.0;
  OdometryBridge bridge_;
  struct Odometry {
    double x = 0.0, y = 0.0, theta = 0.0;
  };
  Odometry odom_{};
  bool have_odom_ = false;
  core::RelativePose<double> fix_rel_{};  ///< the last good frame's estimate ...
  Odometry fix_odom_{};                   ///< ... the odometry then ...
  double fix_t_ = 0.0;                    ///< ... and its time
  bool have_fix_ = false;
  double travelled_ = 0.0;  ///< odometry path length since the fix [m]
};

}  // namespace diffbot::vision
