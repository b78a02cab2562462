#pragma once
/// Rendered chessboard pairs with known truth, through the same rig and lens model as the stereo camera, for
/// testing stereo calibration (and for writing such pairs as PNGs: diffbot-calibrate --render-dir).
///
/// Frames: the rig frame of camera/lens.hpp (origin at the rig centre, the left camera's axes: X right, Y
/// down, Z forward); the left optical centre is at (-b/2, 0, 0), the right one at (+b/2, 0, 0) with the
/// right camera's rotation. The board frame has its origin at the first inner corner, x along the `cols`
/// inner corners, y along the `rows`, z into the board; inner corner (i, j) is at (i, j, 0) * square.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "camera/lens.hpp"
#include "camera/stereo_camera.hpp"
#include "diffbot/vision/image.hpp"

namespace diffbot::sim {

struct Chessboard {
  int cols = 9;          ///< inner corners along x (OpenCV's pattern width)
  int rows = 6;          ///< inner corners along y
  double square = 0.06;  ///< [m]
  double border = 0.06;  ///< [m] white margin beyond the outer squares
  std::uint8_t dark = 25, light = 230, background = 110;
};

/// Board frame -> rig frame: p_rig = rotation p_board + position.
struct BoardPose {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position{0.0, 0.0, 1.0};
};

/// A rig with lens distortion and misalignment, as a real pair would have it: barrel distortion of about 8 %
/// at the image corners, slightly different per eye, a little decentring; the right camera turned by
/// (0.3, -0.4, 0.25) degrees; a true baseline of 0.302 m against the nominal 0.30; the lens stage at 4 x
/// oversampling. The calibration tests and
/// diffbot-calibrate --render-dir use it; the rest is StereoCameraConfig's defaults.
[[nodiscard]] StereoCameraConfig example_lens_rig();

class ChessboardRenderer {
 public:
  /// Uses the image size, f, principal point, baseline, lens, noise_std and seed of `rig`; samples per axis
  /// per pixel for the anti-aliasing. Throws std::invalid_argument on an invalid rig or board.
  ChessboardRenderer(const StereoCameraConfig& rig, Chessboard board, int samples = 4);

  /// One eye's image of the board (grey, as RGB). About 0.1-0.2 s at 640 x 480 and 4 x 4 samples.
  void render(const BoardPose& pose, Eye eye, vision::Image& out);
  /// The true image points of the inner corners, index j * cols + i; nullopt entries are behind the eye.
  [[nodiscard]] std::vector<Eigen::Vector2d> corners(const BoardPose& pose, Eye eye) const;
  /// n board poses spread over the field (0.9-1.8 board widths away, tilted up to 30 degrees), each with the
  /// whole board inside both images by margin_px. Seeded: the same seed gives the same poses.
  [[nodiscard]] std::vector<BoardPose> spread_poses(int n, std::uint64_t seed, double margin_px = 8.0) const;

  [[nodiscard]] const Chessboard& board() const { return board_; }

 private:
  [[nodiscard]] std::uint8_t shade(const Eigen::Vector3d& centre, const Eigen::Vector3d& ray,
                                   const BoardPose& pose) const;
  [[nodiscard]] Eigen::Vector3d eye_centre(Eye eye) const;
  [[nodiscard]] bool board_inside(const BoardPose& pose, double margin_px) const;

  StereoCameraConfig rig_;
  Chessboard board_;
  int samples_ = 4;
  EyeLens lenses_[2];
  CornerRays rays_[2];
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace diffbot::sim
