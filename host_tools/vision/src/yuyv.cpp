#include "diffbot/vision/yuyv.hpp"

#include <algorithm>

namespace diffbot::vision {

namespace {

std::uint8_t clamp8(int v) { return static_cast<std::uint8_t>(std::clamp(v, 0, 255)); }

}  // namespace

void yuv601_to_rgb(int y, int u, int v, std::uint8_t rgb[3]) {
  // BT.601 limited range: R = 1.164 (Y-16) + 1.596 (V-128), G = 1.164 (Y-16) - 0.392 (U-128) - 0.813 (V-128),
  // B = 1.164 (Y-16) + 2.017 (U-128); coefficients x 256, rounded at the end.
  const int c = 298 * (y - 16);
  const int d = u - 128;
  const int e = v - 128;
  rgb[0] = clamp8((c + 409 * e + 128) >> 8);
  rgb[1] = clamp8((c - 100 * d - 208 * e + 128) >> 8);
  rgb[2] = clamp8((c + 516 * d + 128) >> 8);
}

void yuyv_to_rgb(const std::uint8_t* yuyv, int width, int height, std::size_t stride, Image& out) {
  out.resize(width, height);
  for (int row = 0; row < height; ++row) {
    const std::uint8_t* s = yuyv + static_cast<std::size_t>(row) * stride;
    std::uint8_t* d = out.pixel(0, row);
    for (int x = 0; x + 1 < width; x += 2, s += 4, d += 6) {
      yuv601_to_rgb(s[0], s[1], s[3], d);
      yuv601_to_rgb(s[2], s[1], s[3], d + 3);
    }
  }
}

void rgb_to_yuyv(const Image& in, std::uint8_t* yuyv) {
  // Y = 16 + (66 R + 129 G + 25 B) / 256, U = 128 + (-38 R - 74 G + 112 B) / 256,
  // V = 128 + (112 R - 94 G - 18 B) / 256.
  const auto luma = [](const std::uint8_t* p) {
    return 16 + ((66 * p[0] + 129 * p[1] + 25 * p[2] + 128) >> 8);
  };
  for (int row = 0; row < in.height; ++row) {
    for (int x = 0; x + 1 < in.width; x += 2, yuyv += 4) {
      const std::uint8_t* a = in.pixel(x, row);
      const std::uint8_t* b = a + 3;
      const int r = (a[0] + b[0] + 1) / 2, g = (a[1] + b[1] + 1) / 2, bl = (a[2] + b[2] + 1) / 2;
      yuyv[0] = clamp8(luma(a));
      yuyv[1] = clamp8(128 + ((-38 * r - 74 * g + 112 * bl + 128) >> 8));
      yuyv[2] = clamp8(luma(b));
      yuyv[3] = clamp8(128 + ((112 * r - 94 * g - 18 * bl + 128) >> 8));
    }
  }
}

}  // namespace diffbot::vision
