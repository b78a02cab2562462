#pragma once
/// RGB -> HSV, the first step of the pipeline of the paper's section 6. Hue is stored in 1.5-degree steps
/// (kHueSteps = 240 per turn, 40 per 60-degree sector) so that it fits a byte; S and V are 0..255 with
/// V = max(R, G, B) and S = 255 (max - min) / max, rounded. Achromatic pixels (max == min) get H = 0, S = 0.

#include <algorithm>
#include <cstdint>

#include "diffbot/vision/image.hpp"

namespace diffbot::vision {

inline constexpr int kHueSteps = 240;

struct Hsv {
  std::uint8_t h = 0;
  std::uint8_t s = 0;
  std::uint8_t v = 0;
};

/// Planar HSV image: one Plane8 per channel (planar so that the mask step reads contiguous bytes).
struct HsvImage {
  Plane8 h, s, v;
  void resize(int w, int rows) {
    h.resize(w, rows);
    s.resize(w, rows);
    v.resize(w, rows);
  }
  [[nodiscard]] int width() const { return h.width; }
  [[nodiscard]] int height() const { return h.height; }
};

namespace detail {
/// The conversion on int lanes, written without branches (selections are arithmetic) so that the image loop
/// vectorizes; the single-pixel and the image function share it and give identical bytes.
inline void hsv_lanes(int r, int g, int b, int& h_out, int& s_out, int& v_out) {
  const int mx = std::max(r, std::max(g, b));
  const int mn = std::min(r, std::min(g, b));
  const int c = mx - mn;
  const int red_max = static_cast<int>(r == mx);
  const int green_max = (1 - red_max) & static_cast<int>(g == mx);
  const int blue_max = 1 - red_max - green_max;
  const int num = red_max * (g - b) + green_max * (b - r) + blue_max * (r - g);
  const int off = green_max * 80 + blue_max * 160;
  const float h =
      static_cast<float>(off) + 40.0f * static_cast<float>(num) / static_cast<float>(c + (c == 0));
  int hi = static_cast<int>(h + 240.5f);  // h is in [-40, 200]: shifted positive, truncation rounds
  hi -= kHueSteps * static_cast<int>(hi >= kHueSteps);
  h_out = hi * static_cast<int>(c > 0);
  s_out = static_cast<int>(255.0f * static_cast<float>(c) / static_cast<float>(mx + (mx == 0)) + 0.5f);
  v_out = mx;
}
}  // namespace detail

/// One pixel. O(1).
[[nodiscard]] inline Hsv rgb_to_hsv(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  int h = 0, s = 0, v = 0;
  detail::hsv_lanes(r, g, b, h, s, v);
  return {static_cast<std::uint8_t>(h), static_cast<std::uint8_t>(s), static_cast<std::uint8_t>(v)};
}

/// Converts a whole image into `out` (resized; allocates only when it grows). O(pixels); measured throughput:
/// docs/vision.md, "Throughput".
void rgb_to_hsv(const Image& in, HsvImage& out);

/// Signed shortest difference a - b between two hues, in steps, in [-120, 120).
[[nodiscard]] inline int hue_difference(int a, int b) {
  int d = (a - b) % kHueSteps;
  if (d < -kHueSteps / 2) d += kHueSteps;
  if (d >= kHueSteps / 2) d -= kHueSteps;
  return d;
}

}  // namespace diffbot::vision
