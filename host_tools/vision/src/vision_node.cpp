#include "diffbot/vision/vision_node.hpp"

#include <cmath>
#include <utility>

#include "diffbot/core/math.hpp"

namespace diffbot::vision {

VisionNode::VisionNode(StereoPipeline pipeline, const core::PlannerSettings<double>& planner,
                       ReferenceSink& sink, const TargetSearch& search)
    : pipeline_(std::move(pipeline)), settings_(planner), search_(search), sink_(sink) {
  search_.rate = core::clamp(search_.rate, -settings_.omega_max, settings_.omega_max);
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
  cmd.pose = r.estimate.pose;
  cmd.phase = r.plan.phase;
  sink_.send(cmd);
  r.sent = true;
  return r;
}

void VisionNode::reset() {
  planner_.reset();
  frame_ = 0;
  acquired_ = false;
}

}  // namespace diffbot::vision
