#pragma once
/// Stereo calibration from chessboard pairs (OpenCV calib3d: findChessboardCorners, cornerSubPix,
/// calibrateCamera, stereoCalibrate, stereoRectify) and its file, OpenCV's YAML (cv::FileStorage).
///
/// Matrices are OpenCV's and so is their pixel convention: pixel centres at integer coordinates, so a
/// principal point cx here is cx + 0.5 in the rest of this repository (pixel (0, 0) covers [0, 1)^2).
/// Extrinsics: a point X1 in the left camera's frame is X2 = R X1 + T in the right one's. R1, R2 turn each
/// camera's frame into its rectified frame; P1, P2 are the rectified projections (the right camera at
/// x = -P2(0,3) / P2(0,0), the rectified baseline).
///
/// The library target diffbot_stereo_calibration carries the OpenCV dependency; this header does not.

#include <Eigen/Core>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "diffbot/vision/image.hpp"
#include "diffbot/vision/stereo_pipeline.hpp"
#include "diffbot/vision/triangulation.hpp"

namespace diffbot::vision {

struct StereoCalibration {
  int width = 0, height = 0;  ///< image size [px]
  Eigen::Matrix3d K1 = Eigen::Matrix3d::Identity(), K2 = Eigen::Matrix3d::Identity();
  std::vector<double> D1, D2;  ///< k1, k2, p1, p2, k3 (OpenCV's order; any length OpenCV accepts)
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d T = Eigen::Vector3d::Zero();
  Eigen::Matrix3d E = Eigen::Matrix3d::Zero(), F = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d R1 = Eigen::Matrix3d::Identity(), R2 = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 4> P1 = Eigen::Matrix<double, 3, 4>::Zero(),
                              P2 = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  double rms = 0.0;  ///< [px] RMS reprojection error of stereoCalibrate

  /// The rig of the rectified images, in this repository's pixel convention. Baseline |T| as rectified.
  [[nodiscard]] StereoRig rectified_rig() const;
  /// Rectified frame (origin at the rig centre, as triangulate() gives it) -> rig frame (left camera's axes,
  /// origin midway between the two optical centres): undo R1 and move to the midpoint.
  [[nodiscard]] RigFrame rig_frame() const;
  /// Empty when usable (sizes positive, a horizontal rectified rig with the right camera to the right,
  /// matrices finite), else what is wrong.
  [[nodiscard]] std::string validate() const;
};

/// c with R1, R2, P1, P2, Q (and E, F) computed from its K1 D1 K2 D2 R T by cv::stereoRectify
/// (CALIB_ZERO_DISPARITY, the given alpha): a calibration from known intrinsics and extrinsics.
[[nodiscard]] StereoCalibration with_rectification(StereoCalibration c, double alpha = 0.0);

/// Writes OpenCV YAML: image_width, image_height, K1 D1 K2 D2 R T E F R1 R2 P1 P2 Q, rms. Throws
/// std::runtime_error naming the file.
void write_calibration(const std::string& path, const StereoCalibration& c);
/// Reads what write_calibration (or OpenCV's stereo_calib sample, same keys) writes. Throws
/// std::runtime_error naming the file and the missing or bad entry.
[[nodiscard]] StereoCalibration read_calibration(const std::string& path);

struct ChessboardSpec {
  int cols = 9;          ///< inner corners per row (OpenCV's pattern width)
  int rows = 6;          ///< inner corners per column
  double square = 0.03;  ///< [m]
};

/// "COLSxROWS" inner corners (2..64 each, e.g. "9x6") with squares of `square` metres; nullopt otherwise.
[[nodiscard]] inline std::optional<ChessboardSpec> parse_chessboard_spec(const std::string& text,
                                                                         double square) {
  int cols = 0, rows = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &cols, &x, &rows, &extra) != 3 || (x != 'x' && x != 'X') ||
      cols < 2 || rows < 2 || cols > 64 || rows > 64) {
    return std::nullopt;
  }
  return ChessboardSpec{cols, rows, square};
}

/// The inner corners of the board, refined to sub-pixel (OpenCV convention, row by row as OpenCV orders
/// them); nullopt when the whole pattern is not found.
[[nodiscard]] std::optional<std::vector<Eigen::Vector2d>> find_chessboard(const Image& image,
                                                                          const ChessboardSpec& spec);

struct CalibrationResult {
  StereoCalibration calibration;
  std::vector<double> pair_rms;            ///< [px] per pair: RMS over its left and right reprojection errors
  double left_rms = 0.0, right_rms = 0.0;  ///< [px] of the single-camera calibrations
};

/// Calibrates both cameras, then the pair (intrinsics refined jointly), then rectifies with
/// CALIB_ZERO_DISPARITY and the given alpha (0: only valid pixels in the rectified images; 1: every source
/// pixel kept). fix_k3: k3 held at 0 (OpenCV's advice for lenses that are not wide-angle: fewer parameters
/// to share the corners' information). Throws std::invalid_argument with fewer than 3 pairs or corner counts
/// that do not match.
[[nodiscard]] CalibrationResult calibrate_stereo(const std::vector<std::vector<Eigen::Vector2d>>& left,
                                                 const std::vector<std::vector<Eigen::Vector2d>>& right,
                                                 const ChessboardSpec& spec, int width, int height,
                                                 double alpha = 0.0, bool fix_k3 = false);

}  // namespace diffbot::vision
