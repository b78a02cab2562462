#include "diffbot/vision/vision_node.hpp"

#include <cmath>
#include <utility>

#include "diffbot/core/math.hpp"

namespace diffbot::vision {

VisionNode::VisionNode(StereoPipeline pipeline, const core::PlannerSettings<double>& planner,
                       ReferenceSink& sink, const TargetSearch& search, const OdometryBridge& bridge)
    : pipeline_(std::move(pipeline)), settings_(planner), search_(search), sink_(sink), bridge_(bridge) {
  search_.rate = core::clamp(search_.rate, -settings_.omega_max, settings_.omega_max);
}

void VisionNode::odometry(double x, double y, double theta) {
  if (have_odom_ && have_fix_) travelled_ += std::hypot(x - odom_.x, y - odom_.y);
  odom_ = {x, y, theta};
  have_odom_ = true;
}

bool VisionNode::on_bus_frame(const hal::CanFrame& frame, const protocol::NodeIds& ids) {
  protocol::TelemetryPose pose;
  std::uint8_t counter = 0;
  if (protocol::identify(frame.id, ids) != protocol::MessageKind::kTelemetryPose ||
      protocol::decode(frame, ids, pose, counter) != protocol::DecodeStatus::kOk)
    return false;
  odometry(pose.x, pose.y, pose.theta);
  return true;
}

FrameReport VisionNode::process(const Image& left, const Image& right, double t) {
  FrameReport r;
  r.frame = frame_++;
  r.t = t;
  r.estimate = pipeline_.estimate(left, right);
  if (r.frame == 0) search_start_ = t;
  if (r.estimate.ok) {
    acquired_ = true;
    r.plan = planner_.update(r.estimate.pose, settings_);
    have_fix_ = have_odom_;
    fix_rel_ = r.estimate.pose;
    fix_odom_ = odom_;
    fix_t_ = t;
    travelled_ = 0.0;
  } else if (acquired_ && have_fix_ && bridge_.enabled() && t - fix_t_ <= bridge_.max_time &&
             travelled_ <= bridge_.max_distance) {
    // The robot's motion since the fix, in the robot's frame at the fix, composed onto the fix.
    const double c0 = std::cos(fix_odom_.theta), s0 = std::sin(fix_odom_.theta);
    const double ex = odom_.x - fix_odom_.x, ey = odom_.y - fix_odom_.y;
    const double dx = c0 * ex + s0 * ey, dy = -s0 * ex + c0 * ey;
    const double c = std::cos(fix_rel_.theta), s = std::sin(fix_rel_.theta);
    r.bridged_pose = {fix_rel_.x + c * dx - s * dy, fix_rel_.y + s * dx + c * dy,
                      core::wrap_angle(fix_rel_.theta + (odom_.theta - fix_odom_.theta))};
    r.plan = planner_.update(r.bridged_pose, settings_);
    r.bridged = true;
  } else if (!acquired_ && search_.rate != 0.0 &&
             std::fabs(search_.rate) * (t - search_start_) < search_.max_angle) {
    r.plan.twist = {0.0, search_.rate};  // turn in place to find the target
    r.plan.phase = core::PlannerPhase::kApproach;
    r.searching = true;
  } else {
    return r;  // no estimate: no reference
  }
  ReferenceCommand cmd;
  cmd.frame = r.frame;
  cmd.t = t;
  cmd.twist = r.plan.twist;
  cmd.pose = r.bridged ? r.bridged_pose : r.estimate.pose;
  cmd.phase = r.plan.phase;
  sink_.send(cmd);
  r.sent = true;
  return r;
}

void VisionNode::reset() {
  planner_.reset();
  frame_ = 0;
  acquired_ = false;
  have_fix_ = false;
  travelled_ = 0.0;
}

}  // namespace diffbot::vision
