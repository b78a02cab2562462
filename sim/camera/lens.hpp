#pragma once
/// Lens distortion and rig misalignment of the rendered camera, so that calibration and rectification can be
/// tested on images whose truth is known.
///
/// Distortion is Brown-Conrady in OpenCV's convention (k1, k2, p1, p2, k3) on normalized image coordinates
/// (x, y) = (X / Z, Y / Z) of the eye's own frame:
///   x_d = x (1 + k1 r^2 + k2 r^4 + k3 r^6) + 2 p1 x y + p2 (r^2 + 2 x^2)
///   y_d = y (1 + k1 r^2 + k2 r^4 + k3 r^6) + p1 (r^2 + 2 y^2) + 2 p2 x y
/// and the pixel is (cx + f x_d, cy + f y_d) with this repository's pixel convention (pixel (0, 0) covers
/// [0, 1) x [0, 1); OpenCV's principal point is cx - 0.5, cy - 0.5).
///
/// Misalignment: the left camera defines the rig frame (aligned with the robot); the right camera's axes are
/// turned by the rotation vector `right_rotation` relative to the left's: a ray d in the right camera's frame
/// is R d in rig-aligned axes, R = exp([right_rotation]x). OpenCV's stereo extrinsics are then R^T and
/// T = -R^T (b, 0, 0).

#include <Eigen/Core>
#include <optional>
#include <vector>

namespace diffbot::sim {

struct LensDistortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  [[nodiscard]] bool is_zero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0; }
};

/// The distorted normalized coordinates of (x, y). O(1).
[[nodiscard]] Eigen::Vector2d distort(const LensDistortion& d, const Eigen::Vector2d& xy);

/// The inverse of distort() by Newton's method on the 2 x 2 Jacobian; converges to < 1e-12 for the mild
/// distortion of real lenses within their field. O(iterations).
[[nodiscard]] Eigen::Vector2d undistort(const LensDistortion& d, const Eigen::Vector2d& xy_distorted);

/// The rotation of the rotation vector w (angle |w| about w / |w|).
[[nodiscard]] Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& w);

struct LensModel {
  LensDistortion left{}, right{};
  Eigen::Vector3d right_rotation = Eigen::Vector3d::Zero();  ///< [rad] rotation vector, see above
  /// The ideal image is rendered at this multiple of the focal length and resampled through the lens.
  int oversampling = 2;

  /// False for the default (no distortion, no misalignment): the renderer then takes its exact pinhole path.
  [[nodiscard]] bool active() const {
    return !left.is_zero() || !right.is_zero() || !right_rotation.isZero(0.0);
  }
};

/// One eye's intrinsics, distortion and orientation (rig-aligned ray = rotation * ray in the eye's frame).
struct EyeLens {
  double focal_px = 400.0, cx = 320.0, cy = 240.0;
  LensDistortion distortion{};
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();

  /// The rig-aligned direction (not normalized, z = 1 before the rotation) seen at image point (u, v).
  [[nodiscard]] Eigen::Vector3d ray(double u, double v) const;
  /// The image point of a rig-aligned direction; nullopt behind the eye.
  [[nodiscard]] std::optional<Eigen::Vector2d> pixel(const Eigen::Vector3d& direction) const;
};

/// EyeLens::ray at every pixel corner of a W x H image, bilinearly interpolated in between: one Newton
/// solve per corner instead of per sample (the map is smooth: across one pixel the interpolation is off by
/// far less than 1e-4 px for real lenses, and exact for a pinhole, whose rays are affine in (u, v)).
class CornerRays {
 public:
  CornerRays(const EyeLens& lens, int width, int height);
  /// The ray at image point (u, v), 0 <= u <= W, 0 <= v <= H. O(1), no allocation.
  [[nodiscard]] Eigen::Vector3d at(double u, double v) const;

 private:
  int width_ = 0, height_ = 0;
  std::vector<Eigen::Vector3d> rays_;  ///< (W + 1) x (H + 1), row-major
};

}  // namespace diffbot::sim
