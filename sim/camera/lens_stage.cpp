#include "camera/lens_stage.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace diffbot::sim {
namespace {

// s x s samples per output pixel at the oversampling s: about one ideal pixel apart, so that their bilinear
// reads together cover the pixel's area.
std::vector<double> sample_offsets(int s) {
  std::vector<double> o;
  for (int i = 0; i < s; ++i) o.push_back((i + 0.5) / s);
  return o;
}

// The pinhole configuration the ideal image is rendered with: rig-aligned axes, oversampled, no lens, no
// gain or noise (the stage applies them), sized to hold every sample with a margin for the bilinear taps.
StereoCameraConfig ideal_config_for(const StereoCameraConfig& c, const CornerRays* rays[2]) {
  const int s = c.lens.oversampling;
  if (s < 1 || s > 4) throw std::invalid_argument("stereo camera: lens.oversampling must be 1..4");
  double x_min = std::numeric_limits<double>::infinity(), x_max = -x_min, y_min = x_min, y_max = -x_min;
  const std::vector<double> offsets = sample_offsets(s);
  for (int e = 0; e < 2; ++e) {
    for (int y = 0; y < c.height; ++y) {
      for (int x = 0; x < c.width; ++x) {
        // The map is smooth and monotone: its extremes are on the border.
        if (y != 0 && y != c.height - 1 && x != 0) x = c.width - 1;
        for (double oy : offsets) {
          for (double ox : offsets) {
            const Eigen::Vector3d d = rays[e]->at(x + ox, y + oy);
            if (!(d.z() > 1e-6)) throw std::invalid_argument("stereo camera: lens field beyond 90 degrees");
            x_min = std::min(x_min, d.x() / d.z());
            x_max = std::max(x_max, d.x() / d.z());
            y_min = std::min(y_min, d.y() / d.z());
            y_max = std::max(y_max, d.y() / d.z());
          }
        }
      }
    }
  }
  StereoCameraConfig ideal = c;
  ideal.lens = LensModel{};
  ideal.noise_std = 0.0;
  ideal.gain = 1.0;
  ideal.gain_gradient = 0.0;
  ideal.focal_px = s * c.focal_px;
  constexpr double kMargin = 3.0;  // ideal pixels around the outermost sample
  ideal.cx = std::ceil(kMargin - ideal.focal_px * x_min);
  ideal.cy = std::ceil(kMargin - ideal.focal_px * y_min);
  const double w = std::ceil(ideal.cx + ideal.focal_px * x_max + kMargin);
  const double h = std::ceil(ideal.cy + ideal.focal_px * y_max + kMargin);
  if (!(w <= 8192.0 && h <= 8192.0)) throw std::invalid_argument("stereo camera: lens field too wide");
  ideal.width = static_cast<int>(w);
  ideal.height = static_cast<int>(h);
  return ideal;
}

StereoCameraConfig build_ideal(const StereoCameraConfig& c, const EyeLens eyes[2]) {
  const CornerRays left(eyes[0], c.width, c.height), right(eyes[1], c.width, c.height);
  const CornerRays* rays[2] = {&left, &right};
  return ideal_config_for(c, rays);
}

}  // namespace

EyeLens eye_lens(const StereoCameraConfig& c, Eye eye) {
  EyeLens l;
  l.focal_px = c.focal_px;
  l.cx = c.cx;
  l.cy = c.cy;
  l.distortion = eye == Eye::kLeft ? c.lens.left : c.lens.right;
  if (eye == Eye::kRight) l.rotation = rotation_from_vector(c.lens.right_rotation);
  return l;
}

LensStage::LensStage(const StereoCameraConfig& config)
    : config_(config),
      eyes_{eye_lens(config, Eye::kLeft), eye_lens(config, Eye::kRight)},
      ideal_(build_ideal(config, eyes_)),
      rng_(config.seed ^ 0x9e3779b97f4a7c15ULL) {
  const StereoCameraConfig& ic = ideal_.config();
  const int W = config_.width, H = config_.height;
  const std::vector<double> offsets = sample_offsets(config_.lens.oversampling);
  samples_per_pixel_ = static_cast<int>(offsets.size() * offsets.size());
  for (int e = 0; e < 2; ++e) {
    const CornerRays rays(eyes_[e], W, H);
    std::vector<float>& s = samples_[e];
    s.resize(static_cast<std::size_t>(W) * static_cast<std::size_t>(H) * 2U *
             static_cast<std::size_t>(samples_per_pixel_));
    std::size_t k = 0;
    for (int y = 0; y < H; ++y) {
      for (int x = 0; x < W; ++x) {
        for (double oy : offsets) {
          for (double ox : offsets) {
            const Eigen::Vector3d d = rays.at(x + ox, y + oy);
            s[k++] = static_cast<float>(ic.cx + ic.focal_px * d.x() / d.z());
            s[k++] = static_cast<float>(ic.cy + ic.focal_px * d.y() / d.z());
          }
        }
      }
    }
  }
  gain_.resize(static_cast<std::size_t>(W));
  for (int x = 0; x < W; ++x) {
    gain_[static_cast<std::size_t>(x)] =
        static_cast<float>(config_.gain * (1.0 + config_.gain_gradient * ((x + 0.5) / W - 0.5)));
  }
}

void LensStage::render_eye(const Eigen::Vector3d& pose, Eye eye, vision::Image& out) {
  ideal_.render_eye(pose, eye, ideal_image_);
  const int W = config_.width, H = config_.height;
  out.resize(W, H);
  const int iw = ideal_image_.width, ih = ideal_image_.height;
  const std::uint8_t* img = ideal_image_.data.data();
  const float* s = samples_[eye == Eye::kLeft ? 0 : 1].data();
  const bool noisy = config_.noise_std > 0.0;
  const int kSamples = samples_per_pixel_;
  std::uint8_t* o = out.data.data();
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x, s += 2 * kSamples, o += 3) {
      float acc[3] = {0.0f, 0.0f, 0.0f};
      for (int k = 0; k < kSamples; ++k) {
        // Pixel centres of the ideal image are at i + 0.5.
        const float fx = s[2 * k] - 0.5f, fy = s[2 * k + 1] - 0.5f;
        const int x0 = std::clamp(static_cast<int>(std::floor(fx)), 0, iw - 2);
        const int y0 = std::clamp(static_cast<int>(std::floor(fy)), 0, ih - 2);
        const float a = std::clamp(fx - static_cast<float>(x0), 0.0f, 1.0f);
        const float b = std::clamp(fy - static_cast<float>(y0), 0.0f, 1.0f);
        const std::uint8_t* p00 =
            img +
            (static_cast<std::size_t>(y0) * static_cast<std::size_t>(iw) + static_cast<std::size_t>(x0)) * 3U;
        const std::uint8_t* p10 = p00 + 3;
        const std::uint8_t* p01 = p00 + 3U * static_cast<std::size_t>(iw);
        const std::uint8_t* p11 = p01 + 3;
        for (int c = 0; c < 3; ++c) {
          acc[c] += (1.0f - b) * ((1.0f - a) * p00[c] + a * p10[c]) + b * ((1.0f - a) * p01[c] + a * p11[c]);
        }
      }
      const float g = gain_[static_cast<std::size_t>(x)] / static_cast<float>(kSamples);
      for (int c = 0; c < 3; ++c) {
        double v = static_cast<double>(acc[c] * g);
        if (noisy) v += config_.noise_std * normal_(rng_);
        o[c] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
      }
    }
  }
}

std::optional<Eigen::Vector2d> LensStage::project(const Eigen::Vector3d& pose, Eye eye,
                                                  const Eigen::Vector3d& world_point) const {
  const auto ideal = ideal_.project(pose, eye, world_point);
  if (!ideal) return std::nullopt;
  const StereoCameraConfig& ic = ideal_.config();
  const Eigen::Vector3d d((ideal->x() - ic.cx) / ic.focal_px, (ideal->y() - ic.cy) / ic.focal_px, 1.0);
  return eyes_[eye == Eye::kLeft ? 0 : 1].pixel(d);
}

}  // namespace diffbot::sim
