#pragma once
/// Rectification from a StereoCalibration, of points or of images.
///
/// Points (what the pipeline uses by default): the circle centres detected in the raw images are
/// undistorted (Newton's method on OpenCV's model k1, k2, p1, p2, k3), turned by R1 / R2 and projected with
/// P1 / P2. Exact up to the distortion's curvature across one circle, and no pixel is resampled: resampling
/// a small anti-aliased circle moves its coverage centroid by a few hundredths of a pixel (measured:
/// docs/vision.md), which at 5 m is several millimetres of depth.
///
/// Images: the maps are built once (cv::initUndistortRectifyMap), each pair is remapped bilinearly into the
/// caller's images (outside the source: black); O(pixels) per pair, no allocation once the outputs have the
/// calibration's size. For viewing rectified pairs, and as the alternative the figures compare.

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "diffbot/vision/image.hpp"
#include "diffbot/vision/stereo_calibration.hpp"
#include "diffbot/vision/stereo_pipeline.hpp"

namespace diffbot::vision {

class StereoRectifier final : public PairTransform, public PointTransform {
 public:
  /// Throws std::invalid_argument with StereoCalibration::validate()'s message.
  explicit StereoRectifier(const StereoCalibration& calibration);
  ~StereoRectifier() override;
  StereoRectifier(const StereoRectifier&) = delete;
  StereoRectifier& operator=(const StereoRectifier&) = delete;

  /// False (outputs untouched) when a source image is not of the calibration's size.
  bool apply(const Image& left, const Image& right, Image& out_left, Image& out_right) const override;
  /// The centroid of a blob of `area` px^2 in one camera's raw image (this repository's pixel convention) ->
  /// the centroid it has in the rectified image. The map is curved, so the mean of the blob moves by half its
  /// Laplacian times the blob's second moment (a disc's: area / (4 pi) per axis); that is corrected. area 0:
  /// the plain map of the point.
  void apply(bool right, double& x, double& y, double area) const override;
  /// The raw pixel of a rectified pixel of one camera (the forward map: un-rotate, distort, K).
  [[nodiscard]] Eigen::Vector2d raw_from_rectified(bool right, double x, double y) const;

  [[nodiscard]] const StereoCalibration& calibration() const { return calibration_; }

 private:
  struct Tables;
  StereoCalibration calibration_;
  std::unique_ptr<Tables> maps_;
  /// Per eye: K^-1 entries, distortion, and H = P[:, :3] R (rectified homogeneous pixel of a ray).
  struct PointMap {
    double fx = 1, fy = 1, cx = 0, cy = 0, k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
    double H[9] = {};
    double Hinv[9] = {};
  };
  PointMap points_[2];
  void rectify_point(const PointMap& m, double& x, double& y) const;
};

enum class Rectify : std::uint8_t { kPoints, kImages };

/// A pipeline configuration that rectifies with `rectifier` (the detected centres, or the images before
/// detection) and triangulates with its rectified rig in the rig frame.
void use_rectifier(PipelineConfig& config, std::shared_ptr<const StereoRectifier> rectifier,
                   Rectify what = Rectify::kPoints);

}  // namespace diffbot::vision
