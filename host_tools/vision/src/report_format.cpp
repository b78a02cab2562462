#include "diffbot/vision/report_format.hpp"

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>

namespace diffbot::vision {

const char* to_string(core::PlannerPhase p) {
  switch (p) {
    case core::PlannerPhase::kCruise:
      return "cruise";
    case core::PlannerPhase::kApproach:
      return "approach";
    case core::PlannerPhase::kArrived:
      return "arrived";
  }
  return "?";
}

std::string format_text(const FrameReport& r) {
  char buf[512];
  const PoseEstimate& e = r.estimate;
  if (!e.ok && r.bridged) {
    std::snprintf(
        buf, sizeof buf,
        "frame %llu t=%.3f no-estimate reason=%s bridged x=%+.4f y=%+.4f theta=%+.3fdeg -> v_r=%+.4f "
        "omega_r=%+.4f %s",
        static_cast<unsigned long long>(r.frame), r.t, to_string(e.reason), r.bridged_pose.x,
        r.bridged_pose.y, r.bridged_pose.theta * 180.0 / std::numbers::pi, r.plan.twist.v, r.plan.twist.omega,
        to_string(r.plan.phase));
    return buf;
  }
  if (!e.ok) {
    std::snprintf(
        buf, sizeof buf, "frame %llu t=%.3f no-estimate reason=%s left=%d right=%d -> no reference sent",
        static_cast<unsigned long long>(r.frame), r.t, to_string(e.reason), e.left_circles, e.right_circles);
    return buf;
  }
  std::snprintf(buf, sizeof buf,
                "frame %llu t=%.3f ok x=%+.4f y=%+.4f theta=%+.3fdeg features=%d rms=%.5f -> v_r=%+.4f "
                "omega_r=%+.4f %s",
                static_cast<unsigned long long>(r.frame), r.t, e.pose.x, e.pose.y,
                e.pose.theta * 180.0 / std::numbers::pi, e.feature_count, e.fit_rms, r.plan.twist.v,
                r.plan.twist.omega, to_string(r.plan.phase));
  return buf;
}

std::string format_json(const FrameReport& r, const std::string& source) {
  const PoseEstimate& e = r.estimate;
  nlohmann::json j;
  j["frame"] = r.frame;
  j["t"] = r.t;
  j["source"] = source;
  j["ok"] = e.ok;
  j["reason"] = to_string(e.reason);
  j["left_circles"] = e.left_circles;
  j["right_circles"] = e.right_circles;
  j["features"] = e.feature_count;
  j["sent"] = r.sent;
  if (e.ok) {
    j["pose"] = {{"x", e.pose.x}, {"y", e.pose.y}, {"theta", e.pose.theta}};
    j["fit_rms"] = e.fit_rms;
  } else {
    j["pose"] = nullptr;
    j["fit_rms"] = nullptr;
  }
  if (r.bridged)  // only then, so that the output without the odometry bridge stays as it was
    j["bridged"] = {{"x", r.bridged_pose.x}, {"y", r.bridged_pose.y}, {"theta", r.bridged_pose.theta}};
  if (r.sent) {
    j["v_r"] = r.plan.twist.v;
    j["omega_r"] = r.plan.twist.omega;
    j["phase"] = to_string(r.plan.phase);
  } else {
    j["v_r"] = nullptr;
    j["omega_r"] = nullptr;
    j["phase"] = nullptr;
  }
  return j.dump();
}

}  // namespace diffbot::vision
