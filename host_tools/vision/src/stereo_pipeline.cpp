#include "diffbot/vision/stereo_pipeline.hpp"

#include <stdexcept>
#include <string>

namespace diffbot::vision {
namespace {

void check_config(const PipelineConfig& c) {
  if (!c.rig.valid()) throw std::invalid_argument("vision: baseline and focal length must be > 0");
  if (!c.detector.colour.valid()) throw std::invalid_argument("vision: invalid HSV range");
  if (c.min_features < 2) throw std::invalid_argument("vision: min_features must be >= 2");
  if (!(c.match.min_disparity > 0.0)) throw std::invalid_argument("vision: min_disparity must be > 0");
  if (!(c.max_fit_rms > 0.0)) throw std::invalid_argument("vision: max_fit_rms must be > 0");
}

EstimateReason from_match(MatchStatus s) {
  switch (s) {
    case MatchStatus::kOk:
      return EstimateReason::kOk;
    case MatchStatus::kNoFeatures:
      return EstimateReason::kTooFewCircles;
    case MatchStatus::kMismatchedCounts:
      return EstimateReason::kMismatchedCounts;
    case MatchStatus::kUnmatched:
      return EstimateReason::kUnmatchedCircles;
    case MatchStatus::kOrderViolation:
    case MatchStatus::kInconsistentDisparity:
      return EstimateReason::kInconsistentDisparity;
  }
  return EstimateReason::kInconsistentDisparity;
}

}  // namespace

const char* to_string(EstimateReason r) {
  switch (r) {
    case EstimateReason::kOk:
      return "ok";
    case EstimateReason::kBadImage:
      return "bad_image";
    case EstimateReason::kNoTarget:
      return "no_target";
    case EstimateReason::kTooFewCircles:
      return "too_few_circles";
    case EstimateReason::kMismatchedCounts:
      return "mismatched_counts";
    case EstimateReason::kUnmatchedCircles:
      return "unmatched_circles";
    case EstimateReason::kInconsistentDisparity:
      return "inconsistent_disparity";
    case EstimateReason::kUnknownFeature:
      return "unknown_feature";
    case EstimateReason::kTooFewCorrespondences:
      return "too_few_correspondences";
    case EstimateReason::kFitFailed:
      return "fit_failed";
    case EstimateReason::kFitResidual:
      return "fit_residual";
  }
  return "?";
}

StereoPipeline::StereoPipeline(const PipelineConfig& config, const Image& desired_left,
                               const Image& desired_right)
    : config_(config) {
  check_config(config_);
  const EstimateReason r = measure(desired_left, desired_right);
  if (r != EstimateReason::kOk) {
    throw std::invalid_argument(std::string("vision: the desired pair is unusable: ") + to_string(r));
  }
  if (static_cast<int>(frame_.points.size()) < config_.min_features) {
    throw std::invalid_argument("vision: the desired pair has fewer than min_features circles");
  }
  desired_ = frame_.points;
  bands_ = make_height_bands(desired_, config_.correspondence);
}

StereoPipeline::StereoPipeline(const PipelineConfig& config, std::vector<Point3> desired)
    : config_(config), desired_(std::move(desired)) {
  check_config(config_);
  if (static_cast<int>(desired_.size()) < config_.min_features ||
      desired_.size() > static_cast<std::size_t>(kMaxFitPoints)) {
    throw std::invalid_argument("vision: the desired feature set must hold min_features..64 points");
  }
  bands_ = make_height_bands(desired_, config_.correspondence);
}

EstimateReason StereoPipeline::measure(const Image& left, const Image& right) {
  frame_.matches.clear();
  frame_.points.clear();
  frame_.left.clear();
  frame_.right.clear();
  if (left.empty() || right.empty() || left.width != right.width || left.height != right.height ||
      left.data.size() != left.pixel_count() * 3U || right.data.size() != right.pixel_count() * 3U) {
    return EstimateReason::kBadImage;
  }
  const Image* l = &left;
  const Image* r = &right;
  if (config_.pair_transform) {
    if (!config_.pair_transform->apply(left, right, transformed_left_, transformed_right_)) {
      return EstimateReason::kBadImage;
    }
    l = &transformed_left_;
    r = &transformed_right_;
  }
  detector_.detect(*l, config_.detector, frame_.left);
  detector_.detect(*r, config_.detector, frame_.right);
  if (config_.point_transform) {
    for (CircleFeature& f : frame_.left) config_.point_transform->apply(false, f.x, f.y, f.area);
    for (CircleFeature& f : frame_.right) config_.point_transform->apply(true, f.x, f.y, f.area);
  }
  if (frame_.left.empty() && frame_.right.empty()) return EstimateReason::kNoTarget;
  const int n_min = static_cast<int>(std::min(frame_.left.size(), frame_.right.size()));
  if (n_min < config_.min_features) return EstimateReason::kTooFewCircles;

  const MatchStatus ms = match_stereo(frame_.left, frame_.right, config_.match, frame_.matches, match_ws_);
  if (ms != MatchStatus::kOk) return from_match(ms);
  const bool identity = config_.rig_frame.identity();
  for (const StereoMatch& m : frame_.matches) {
    Point3 p = triangulate(config_.rig, m.u_l, m.v_l, m.u_r, m.v_r);
    if (!identity) {
      const Eigen::Vector3d q =
          config_.rig_frame.rotation * Eigen::Vector3d(p.X, p.Y, p.Z) + config_.rig_frame.offset;
      p = {q.x(), q.y(), q.z()};
    }
    frame_.points.push_back(p);
  }
  return EstimateReason::kOk;
}

PoseEstimate StereoPipeline::estimate(const Image& left, const Image& right) {
  PoseEstimate e;
  e.reason = measure(left, right);
  e.left_circles = static_cast<int>(frame_.left.size());
  e.right_circles = static_cast<int>(frame_.right.size());
  if (e.reason != EstimateReason::kOk) return e;

  const CorrespondenceStatus cs =
      match_to_desired(frame_.points, desired_, bands_, config_.correspondence, pairs_, band_of_);
  if (cs != CorrespondenceStatus::kOk) {
    e.reason = EstimateReason::kUnknownFeature;
    return e;
  }
  e.feature_count = static_cast<int>(pairs_.size());
  if (e.feature_count < config_.min_features) {
    e.reason = EstimateReason::kTooFewCorrespondences;
    return e;
  }
  // Q = (Z, X): the floor-plane coordinates of section 6.2.
  q_current_.clear();
  q_desired_.clear();
  for (const FeaturePair& p : pairs_) {
    const Point3& c = frame_.points[static_cast<std::size_t>(p.current)];
    const Point3& d = desired_[static_cast<std::size_t>(p.desired)];
    q_current_.emplace_back(c.Z, c.X);
    q_desired_.emplace_back(d.Z, d.X);
  }
  const auto fit = fit_rigid_2d(q_current_, q_desired_);
  if (!fit) {
    e.reason = EstimateReason::kFitFailed;
    return e;
  }
  e.camera_fit = *fit;
  e.fit_rms = fit->rms;
  if (!(fit->rms <= config_.max_fit_rms)) {
    e.reason = EstimateReason::kFitResidual;
    return e;
  }
  e.pose = robot_relative_pose(*fit, config_.mount);
  e.ok = true;
  e.reason = EstimateReason::kOk;
  return e;
}

}  // namespace diffbot::vision
