#pragma once
/// Rectification of stereo pairs from a StereoCalibration: the maps are built once
/// (cv::initUndistortRectifyMap, fixed-point CV_16SC2 with interpolation tables, the fast form of
/// cv::remap), each pair is remapped bilinearly into the caller's images (outside the source: black).
/// O(pixels) per pair; no allocation once the outputs have the calibration's size.

#include <memory>

#include "diffbot/vision/image.hpp"
#include "diffbot/vision/stereo_calibration.hpp"
#include "diffbot/vision/stereo_pipeline.hpp"

namespace diffbot::vision {

class StereoRectifier final : public PairTransform {
 public:
  /// Throws std::invalid_argument with StereoCalibration::validate()'s message.
  explicit StereoRectifier(const StereoCalibration& calibration);
  ~StereoRectifier() override;
  StereoRectifier(const StereoRectifier&) = delete;
  StereoRectifier& operator=(const StereoRectifier&) = delete;

  /// False (outputs untouched) when a source image is not of the calibration's size.
  bool apply(const Image& left, const Image& right, Image& out_left, Image& out_right) const override;

  [[nodiscard]] const StereoCalibration& calibration() const { return calibration_; }

 private:
  struct Maps;
  StereoCalibration calibration_;
  std::unique_ptr<Maps> maps_;
};

/// A pipeline configuration that rectifies with `rectifier` and triangulates with its rectified rig in the
/// rig frame.
void use_rectifier(PipelineConfig& config, std::shared_ptr<const StereoRectifier> rectifier);

}  // namespace diffbot::vision
