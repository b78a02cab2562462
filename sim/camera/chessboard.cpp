#include "camera/chessboard.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "camera/lens_stage.hpp"

namespace diffbot::sim {
namespace {

StereoCameraConfig checked(const StereoCameraConfig& rig, const Chessboard& b, int samples) {
  if (const std::string err = rig.validate(); !err.empty()) throw std::invalid_argument("chessboard: " + err);
  if (b.cols < 2 || b.rows < 2 || !(b.square > 0.0) || !(b.border >= 0.0) || samples < 1 || samples > 16) {
    throw std::invalid_argument("chessboard: need >= 2 x 2 inner corners, square > 0, 1..16 samples");
  }
  return rig;
}

}  // namespace

StereoCameraConfig example_lens_rig() {
  constexpr double kDeg = std::numbers::pi / 180.0;
  StereoCameraConfig c;
  c.baseline = 0.302;
  c.lens.left = LensDistortion{-0.12, 0.05, 4e-4, -3e-4, 0.0};
  c.lens.right = LensDistortion{-0.10, 0.03, -2e-4, 5e-4, 0.0};
  c.lens.right_rotation = Eigen::Vector3d(0.3, -0.4, 0.25) * kDeg;
  // Resampling the ideal image moves the centroids of small circles; at 4 x it is below the pipeline's own
  // error (the pose grid with the true calibration: 1.4 mm, 0.017 deg RMS against 2.5 mm, 0.029 deg at 2 x).
  c.lens.oversampling = 4;
  return c;
}

ChessboardRenderer::ChessboardRenderer(const StereoCameraConfig& rig, Chessboard board, int samples)
    : rig_(checked(rig, board, samples)),
      board_(board),
      samples_(samples),
      lenses_{eye_lens(rig, Eye::kLeft), eye_lens(rig, Eye::kRight)},
      rays_{CornerRays(lenses_[0], rig.width, rig.height), CornerRays(lenses_[1], rig.width, rig.height)},
      rng_(rig.seed ^ 0xc2b2ae3d27d4eb4fULL) {}

Eigen::Vector3d ChessboardRenderer::eye_centre(Eye eye) const {
  return Eigen::Vector3d(eye == Eye::kLeft ? -0.5 * rig_.baseline : 0.5 * rig_.baseline, 0.0, 0.0);
}

std::uint8_t ChessboardRenderer::shade(const Eigen::Vector3d& centre, const Eigen::Vector3d& ray,
                                       const BoardPose& pose) const {
  const Eigen::Vector3d n = pose.rotation.col(2);
  const double den = n.dot(ray);
  if (std::abs(den) < 1e-12) return board_.background;
  const double s = n.dot(pose.position - centre) / den;
  if (!(s > 0.0)) return board_.background;
  const Eigen::Vector3d local = pose.rotation.transpose() * (centre + s * ray - pose.position);
  const double q = board_.square;
  const double bx = local.x() / q, by = local.y() / q;
  // Squares span [-1, cols] x [-1, rows] (in squares), the white border beyond.
  const double m = board_.border / q;
  if (bx < -1.0 - m || bx > board_.cols + m || by < -1.0 - m || by > board_.rows + m)
    return board_.background;
  if (bx < -1.0 || bx > board_.cols || by < -1.0 || by > board_.rows) return board_.light;
  const auto parity = static_cast<long>(std::floor(bx)) + static_cast<long>(std::floor(by));
  return (parity & 1L) == 0 ? board_.dark : board_.light;
}

void ChessboardRenderer::render(const BoardPose& pose, Eye eye, vision::Image& out) {
  const int W = rig_.width, H = rig_.height, n = samples_;
  out.resize(W, H);
  const int e = eye == Eye::kLeft ? 0 : 1;
  const Eigen::Vector3d c = eye_centre(eye);
  const double inv = 1.0 / (n * n);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      double sum = 0.0;
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          sum += shade(c, rays_[e].at(x + (i + 0.5) / n, y + (j + 0.5) / n), pose);
        }
      }
      double v = sum * inv;
      if (rig_.noise_std > 0.0) v += rig_.noise_std * normal_(rng_);
      const auto g = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      out.set(x, y, g, g, g);
    }
  }
}

std::vector<Eigen::Vector2d> ChessboardRenderer::corners(const BoardPose& pose, Eye eye) const {
  std::vector<Eigen::Vector2d> out;
  const Eigen::Vector3d c = eye_centre(eye);
  for (int j = 0; j < board_.rows; ++j) {
    for (int i = 0; i < board_.cols; ++i) {
      const Eigen::Vector3d p =
          pose.rotation * Eigen::Vector3d(i * board_.square, j * board_.square, 0.0) + pose.position;
      const auto uv = lenses_[eye == Eye::kLeft ? 0 : 1].pixel(p - c);
      out.push_back(uv ? *uv : Eigen::Vector2d(-1e9, -1e9));
    }
  }
  return out;
}

bool ChessboardRenderer::board_inside(const BoardPose& pose, double margin_px) const {
  const double q = board_.square;
  const double x0 = -q - board_.border, x1 = board_.cols * q + board_.border;
  const double y0 = -q - board_.border, y1 = board_.rows * q + board_.border;
  for (Eye eye : {Eye::kLeft, Eye::kRight}) {
    const Eigen::Vector3d c = eye_centre(eye);
    // The board's outline, sampled densely: distortion bends its edges.
    for (int k = 0; k <= 40; ++k) {
      const double t = k / 40.0;
      for (const Eigen::Vector2d& b :
           {Eigen::Vector2d(x0 + t * (x1 - x0), y0), Eigen::Vector2d(x0 + t * (x1 - x0), y1),
            Eigen::Vector2d(x0, y0 + t * (y1 - y0)), Eigen::Vector2d(x1, y0 + t * (y1 - y0))}) {
        const Eigen::Vector3d p = pose.rotation * Eigen::Vector3d(b.x(), b.y(), 0.0) + pose.position;
        const auto uv = lenses_[eye == Eye::kLeft ? 0 : 1].pixel(p - c);
        if (!uv || uv->x() < margin_px || uv->y() < margin_px || uv->x() > rig_.width - margin_px ||
            uv->y() > rig_.height - margin_px) {
          return false;
        }
      }
    }
  }
  return true;
}

std::vector<BoardPose> ChessboardRenderer::spread_poses(int n, std::uint64_t seed, double margin_px) const {
  std::mt19937_64 gen(seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  constexpr double kDeg = std::numbers::pi / 180.0;
  const Eigen::Vector3d half(0.5 * (board_.cols - 1) * board_.square, 0.5 * (board_.rows - 1) * board_.square,
                             0.0);
  std::vector<BoardPose> out;
  for (int attempt = 0; attempt < 200 * n && static_cast<int>(out.size()) < n; ++attempt) {
    // Distances of 0.9-1.8 board widths: the board fills a quarter to half of the image width.
    const double z = (0.9 + 0.9 * unit(gen)) * (board_.cols + 1) * board_.square;
    // The board centre's direction, anywhere in the left image.
    const double u = rig_.width * unit(gen), v = rig_.height * unit(gen);
    const Eigen::Vector3d dir((u - rig_.cx) / rig_.focal_px, (v - rig_.cy) / rig_.focal_px, 1.0);
    const Eigen::Matrix3d r = (Eigen::AngleAxisd((60.0 * unit(gen) - 30.0) * kDeg, Eigen::Vector3d::UnitY()) *
                               Eigen::AngleAxisd((60.0 * unit(gen) - 30.0) * kDeg, Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd((30.0 * unit(gen) - 15.0) * kDeg, Eigen::Vector3d::UnitZ()))
                                  .toRotationMatrix();
    BoardPose p;
    p.rotation = r;
    p.position = eye_centre(Eye::kLeft) + z * dir - r * half;
    if (board_inside(p, margin_px)) out.push_back(p);
  }
  return out;
}

}  // namespace diffbot::sim
