#pragma once
/// The lens stage of StereoCamera (used only when StereoCameraConfig::lens is active): the exact pinhole
/// renderer draws an oversampled ideal image with rig-aligned axes, covering the whole distorted field with a
/// margin; every output pixel then takes the mean of s x s sub-pixel samples (s the oversampling), each
/// mapped distorted pixel -> undistorted ray -> the eye's rotation -> ideal projection and read bilinearly
/// (the samples are about one ideal pixel apart: together about the output pixel's area). Gain and noise are
/// applied to the output pixels, as a sensor would.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "camera/lens.hpp"
#include "camera/stereo_camera.hpp"

namespace diffbot::sim {

class LensStage {
 public:
  /// Builds the sample maps of both eyes (a few tens of ms at 640 x 480). Throws std::invalid_argument when
  /// the ideal image would exceed the renderer's limits (distortion too strong for the field).
  explicit LensStage(const StereoCameraConfig& config);

  /// Renders one eye through the lens. Allocates only on the first call.
  void render_eye(const Eigen::Vector3d& pose, Eye eye, vision::Image& out);
  /// The distorted pixel of a world point; nullopt behind the eye.
  [[nodiscard]] std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& pose, Eye eye,
                                                       const Eigen::Vector3d& world_point) const;
  [[nodiscard]] const StereoCameraConfig& ideal_config() const { return ideal_.config(); }

 private:
  StereoCameraConfig config_;
  EyeLens eyes_[2];
  StereoCamera ideal_;
  int samples_per_pixel_ = 4;
  std::vector<float> samples_[2];  ///< per eye, per output pixel: (u, v) positions in the ideal image
  std::vector<float> gain_;        ///< per output column
  vision::Image ideal_image_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

/// The lens of one eye of a configuration (the focal length and principal point of the config, the eye's
/// distortion, and the right eye's rotation).
[[nodiscard]] EyeLens eye_lens(const StereoCameraConfig& config, Eye eye);

}  // namespace diffbot::sim
