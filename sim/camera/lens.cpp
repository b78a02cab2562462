#include "camera/lens.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace diffbot::sim {

Eigen::Vector2d distort(const LensDistortion& d, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

Eigen::Vector2d undistort(const LensDistortion& d, const Eigen::Vector2d& target) {
  Eigen::Vector2d p = target;
  for (int it = 0; it < 20; ++it) {
    const double x = p.x(), y = p.y();
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
    const double dradial = d.k1 + r2 * (2.0 * d.k2 + 3.0 * r2 * d.k3);  // d radial / d r2
    const Eigen::Vector2d f = distort(d, p) - target;
    Eigen::Matrix2d J;
    J(0, 0) = radial + 2.0 * x * x * dradial + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
    J(0, 1) = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    J(1, 0) = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    J(1, 1) = radial + 2.0 * y * y * dradial + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
    const Eigen::Vector2d step = J.inverse() * f;
    p -= step;
    if (step.squaredNorm() < 1e-28) break;
  }
  return p;
}

Eigen::Matrix3d rotation_from_vector(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a == 0.0) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(a, w / a).toRotationMatrix();
}

Eigen::Vector3d EyeLens::ray(double u, double v) const {
  const Eigen::Vector2d xy = undistort(distortion, Eigen::Vector2d((u - cx) / focal_px, (v - cy) / focal_px));
  return rotation * Eigen::Vector3d(xy.x(), xy.y(), 1.0);
}

std::optional<Eigen::Vector2d> EyeLens::pixel(const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d d = rotation.transpose() * direction;
  if (!(d.z() > 1e-12)) return std::nullopt;
  const Eigen::Vector2d xy = distort(distortion, Eigen::Vector2d(d.x() / d.z(), d.y() / d.z()));
  return Eigen::Vector2d(cx + focal_px * xy.x(), cy + focal_px * xy.y());
}

CornerRays::CornerRays(const EyeLens& lens, int width, int height) : width_(width), height_(height) {
  rays_.resize(static_cast<std::size_t>(width + 1) * static_cast<std::size_t>(height + 1));
  std::size_t k = 0;
  for (int v = 0; v <= height; ++v) {
    for (int u = 0; u <= width; ++u) rays_[k++] = lens.ray(u, v);
  }
}

Eigen::Vector3d CornerRays::at(double u, double v) const {
  const int x = std::clamp(static_cast<int>(std::floor(u)), 0, width_ - 1);
  const int y = std::clamp(static_cast<int>(std::floor(v)), 0, height_ - 1);
  const double a = u - x, b = v - y;
  const auto w = static_cast<std::size_t>(width_ + 1);
  const std::size_t i = static_cast<std::size_t>(y) * w + static_cast<std::size_t>(x);
  return (1.0 - b) * ((1.0 - a) * rays_[i] + a * rays_[i + 1]) +
         b * ((1.0 - a) * rays_[i + w] + a * rays_[i + w + 1]);
}

}  // namespace diffbot::sim
