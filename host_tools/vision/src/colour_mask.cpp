#include "diffbot/vision/colour_mask.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace diffbot::vision {
namespace {

// Smallest value v such that at least `q` of the histogram's mass lies at or below v.
int histogram_quantile(const std::array<int, 256>& hist, int total, double q) {
  const double target = q * static_cast<double>(total);
  int acc = 0;
  for (int v = 0; v < 256; ++v) {
    acc += hist[static_cast<std::size_t>(v)];
    if (static_cast<double>(acc) > target) return v;
  }
  return 255;
}

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void mask_kernel(const std::uint8_t* __restrict h, const std::uint8_t* __restrict s,
                 const std::uint8_t* __restrict v, std::uint8_t* __restrict m, std::size_t n, int centre, int half,
                 int s_lo, int s_hi, int v_lo, int v_hi) {
  for (std::size_t i = 0; i < n; ++i) {
    // Circular hue distance without a branch: shift the window centre to 120 and compare on [0, 240).
    int d = static_cast<int>(h[i]) - centre + kHueSteps / 2;
    d += kHueSteps * static_cast<int>(d < 0);
    d -= kHueSteps * static_cast<int>(d >= kHueSteps);
    const int in_hue =
        static_cast<int>(d >= kHueSteps / 2 - half) & static_cast<int>(d <= kHueSteps / 2 + half);
    const int in_s = static_cast<int>(s[i] >= s_lo) & static_cast<int>(s[i] <= s_hi);
    const int in_v = static_cast<int>(v[i] >= v_lo) & static_cast<int>(v[i] <= v_hi);
    m[i] = static_cast<std::uint8_t>(in_hue & in_s & in_v);
  }
}

}  // namespace

std::optional<HsvRange> learn_colour_range(const HsvImage& patch, const ColourLearning& how) {
  const std::size_t n = patch.h.data.size();
  // Circular mean of the hue of the chromatic pixels.
  double sx = 0.0, sy = 0.0;
  int count = 0;
  std::array<int, 256> s_hist{}, v_hist{};
  for (std::size_t i = 0; i < n; ++i) {
    if (patch.s.data[i] < how.min_saturation) continue;
    const double a = 2.0 * std::numbers::pi * patch.h.data[i] / kHueSteps;
    sx += std::cos(a);
    sy += std::sin(a);
    ++s_hist[patch.s.data[i]];
    ++v_hist[patch.v.data[i]];
    ++count;
  }
  if (count < how.min_pixels || (sx == 0.0 && sy == 0.0)) return std::nullopt;
  double mean = std::atan2(sy, sx) * kHueSteps / (2.0 * std::numbers::pi);
  if (mean < 0.0) mean += kHueSteps;
  const int centre = static_cast<int>(std::lround(mean)) % kHueSteps;

  std::array<int, 256> dev_hist{};
  for (std::size_t i = 0; i < n; ++i) {
    if (patch.s.data[i] < how.min_saturation) continue;
    ++dev_hist[static_cast<std::size_t>(std::abs(hue_difference(patch.h.data[i], centre)))];
  }
  HsvRange r;
  r.hue_centre = centre;
  r.hue_half_width =
      std::min(kHueSteps / 2, histogram_quantile(dev_hist, count, 1.0 - how.quantile) + how.hue_margin);
  r.s_min = static_cast<int>(how.saturation_factor * histogram_quantile(s_hist, count, how.quantile));
  r.s_min = std::max(r.s_min, how.min_saturation);
  r.v_min = static_cast<int>(how.value_factor * histogram_quantile(v_hist, count, how.quantile));
  r.s_max = 255;
  r.v_max = 255;
  return r;
}

std::optional<HsvRange> learn_colour_range(const Image& patch, const ColourLearning& how) {
  HsvImage hsv;
  rgb_to_hsv(patch, hsv);
  return learn_colour_range(hsv, how);
}

Image uniform_patch(const TargetColour& colour, double gain, int w, int h) {
  const auto scale = [gain](std::uint8_t c) {
    return static_cast<std::uint8_t>(std::clamp(std::lround(c * gain), 0L, 255L));
  };
  Image patch(w, h);
  patch.fill(scale(colour.r), scale(colour.g), scale(colour.b));
  return patch;
}

HsvRange target_colour_range(const TargetColour& colour, double gain) {
  return learn_colour_range(uniform_patch(colour, gain)).value_or(HsvRange{});
}

void compute_mask(const HsvImage& hsv, const HsvRange& range, Mask& out) {
  out.resize(hsv.width(), hsv.height());
  mask_kernel(hsv.h.data.data(), hsv.s.data.data(), hsv.v.data.data(), out.data.data(), out.data.size(),
              range.hue_centre, range.hue_half_width, range.s_min, range.s_max, range.v_min, range.v_max);
}

}  // namespace diffbot::vision
