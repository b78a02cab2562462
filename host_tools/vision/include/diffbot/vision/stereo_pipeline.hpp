#pragma once
/// The pipeline of the paper's section 6 for one stereo pair: circles in both images -> left/right matching
/// -> triangulation (42)-(44) -> floor-plane points Q = (Z, X) -> identification against the desired feature
/// set -> rigid fit (46) -> the robot's RelativePose in the desired frame, for core::KinematicPlanner.
///
/// A frame that cannot be trusted gives ok = false and a reason, never a pose: no target, too few circles,
/// different circle counts, circles without a consistent partner, disparities off the target plane,
/// features that are not part of the desired set, too few identified features, or a fit whose residual shows
/// a wrong correspondence.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "diffbot/core/planner.hpp"
#include "diffbot/vision/circle_detector.hpp"
#include "diffbot/vision/correspondence.hpp"
#include "diffbot/vision/image.hpp"
#include "diffbot/vision/pose_conversion.hpp"
#include "diffbot/vision/rigid_fit.hpp"
#include "diffbot/vision/stereo_match.hpp"
#include "diffbot/vision/triangulation.hpp"

namespace diffbot::vision {

/// Where the triangulated points go: p_rig = rotation p + offset. Triangulation (42)-(44) works in the frame
/// of the (rectified) images; a calibrated rig maps that back to the rig frame (the left camera's axes, the
/// origin midway between the optical centres), so that the pose stays aligned with the robot. Identity for a
/// rig that is rectified already.
struct RigFrame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  [[nodiscard]] bool identity() const {
    return rotation == Eigen::Matrix3d::Identity() && offset.isZero(0.0);
  }
};

/// A step applied to every pair before detection, e.g. rectification (diffbot/vision/stereo_rectifier.hpp).
/// Implementations are immutable after construction (shared by copies of a config) and must not allocate
/// once the outputs have their size.
class PairTransform {
 public:
  virtual ~PairTransform() = default;
  /// Writes the transformed pair into out_left / out_right (resized); false when the pair does not fit the
  /// transform (e.g. another image size).
  virtual bool apply(const Image& left, const Image& right, Image& out_left, Image& out_right) const = 0;

 protected:
  PairTransform() = default;
  PairTransform(const PairTransform&) = default;
  PairTransform& operator=(const PairTransform&) = default;
};

/// A map applied to the detected circle centres of each image before matching, e.g. undistortion and
/// rectification of the points (diffbot/vision/stereo_rectifier.hpp). Immutable after construction; O(1)
/// per point, no allocation.
class PointTransform {
 public:
  virtual ~PointTransform() = default;
  /// (x, y) in pixels of the left (right = false) or right image, replaced by the transformed point. `area`
  /// [px^2] is the blob's: a centroid is the mean over the blob, which a curved map does not keep exactly.
  virtual void apply(bool right, double& x, double& y, double area) const = 0;

 protected:
  PointTransform() = default;
  PointTransform(const PointTransform&) = default;
  PointTransform& operator=(const PointTransform&) = default;
};

struct PipelineConfig {
  StereoRig rig{};  ///< of the images detection sees (after pair_transform)
  RigFrame rig_frame{};
  std::shared_ptr<const PairTransform> pair_transform;    ///< null: the pairs are used as they are
  std::shared_ptr<const PointTransform> point_transform;  ///< null: the centres are used as detected
  CameraMount mount{};
  DetectorConfig detector{};
  MatchConfig match{};
  CorrespondenceConfig correspondence{};
  int min_features = 3;  ///< identified circles needed for a pose (2 determine it; 3 let the residual vote)
  double max_fit_rms = 0.02;  ///< [m] larger residuals mean a wrong correspondence
};

enum class EstimateReason : std::uint8_t {
  kOk,
  kBadImage,               ///< empty images, left and right differ in size, or the pair_transform refuses it
  kNoTarget,               ///< no circle in either image
  kTooFewCircles,          ///< fewer than min_features circles in one image
  kMismatchedCounts,       ///< left and right see different numbers of circles
  kUnmatchedCircles,       ///< a circle has no partner under the epipolar / disparity / size constraints
  kInconsistentDisparity,  ///< pairs out of order, or disparities not on one plane
  kUnknownFeature,         ///< a triangulated circle matches no desired circle (or one twice)
  kTooFewCorrespondences,  ///< fewer than min_features circles identified
  kFitFailed,              ///< degenerate geometry
  kFitResidual,            ///< fit residual above max_fit_rms
};

[[nodiscard]] const char* to_string(EstimateReason r);

struct PoseEstimate {
  bool ok = false;
  EstimateReason reason = EstimateReason::kNoTarget;
  core::RelativePose<double> pose{};  ///< valid only when ok
  int feature_count = 0;              ///< identified features used by the fit
  int left_circles = 0;
  int right_circles = 0;
  double fit_rms = 0.0;    ///< [m]
  RigidFit2 camera_fit{};  ///< the fit in the camera's (Z, X) plane
};

/// Features of one stereo pair, kept for diagnostics.
struct StereoFrame {
  std::vector<CircleFeature> left, right;
  std::vector<StereoMatch> matches;
  std::vector<Point3> points;  ///< one per match
};

class StereoPipeline {
 public:
  /// Builds the desired feature set from the pair taken at the desired pose. Throws std::invalid_argument
  /// (with the reason) when that pair does not give at least config.min_features identified circles, or when
  /// the configuration is invalid.
  StereoPipeline(const PipelineConfig& config, const Image& desired_left, const Image& desired_right);
  /// Uses a known desired feature set (3-D points in the desired camera frame).
  StereoPipeline(const PipelineConfig& config, std::vector<Point3> desired);

  /// The pose of the current pair relative to the desired one. O(pixels); allocates only while its
  /// buffers grow (the first frames).
  [[nodiscard]] PoseEstimate estimate(const Image& left, const Image& right);

  [[nodiscard]] const PipelineConfig& config() const { return config_; }
  [[nodiscard]] const std::vector<Point3>& desired_features() const { return desired_; }
  [[nodiscard]] const StereoFrame& last_frame() const { return frame_; }

 private:
  /// Detection, matching and triangulation; kOk or the reason the pair is unusable.
  EstimateReason measure(const Image& left, const Image& right);

  PipelineConfig config_;
  std::vector<Point3> desired_;
  HeightBands bands_;
  CircleDetector detector_;
  MatchWorkspace match_ws_;
  StereoFrame frame_;
  std::vector<FeaturePair> pairs_;
  std::vector<int> band_of_;
  std::vector<Eigen::Vector2d> q_current_, q_desired_;
  Image transformed_left_, transformed_right_;
};

}  // namespace diffbot::vision
