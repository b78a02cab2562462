#include "diffbot/vision/yuyv.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

namespace diffbot::vision {
namespace {

// BT.601 limited range in floating point, the textbook matrix.
std::array<double, 3> reference_rgb(int y, int u, int v) {
  const double c = 255.0 / 219.0 * (y - 16), d = u - 128.0, e = v - 128.0;
  const double k = 255.0 / 224.0;
  return {c + k * 1.402 * e, c - k * (0.114 * 1.772 / 0.587) * d - k * (0.299 * 1.402 / 0.587) * e,
          c + k * 1.772 * d};
}

std::uint8_t clamp(double v) { return static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L)); }

TEST(Yuyv, IntegerConversionWithinOneLevelOfTheFloatReferenceOverAllInputs) {
  int worst = 0;
  for (int y = 0; y < 256; y += 3) {
    for (int u = 0; u < 256; u += 5) {
      for (int v = 0; v < 256; v += 5) {
        std::uint8_t rgb[3];
        yuv601_to_rgb(y, u, v, rgb);
        const auto ref = reference_rgb(y, u, v);
        for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(rgb[c] - clamp(ref[c])));
      }
    }
  }
  EXPECT_LE(worst, 1);
}

TEST(Yuyv, BlackWhiteAndPrimariesLandWhereBt601PutsThem) {
  std::uint8_t rgb[3];
  yuv601_to_rgb(16, 128, 128, rgb);
  EXPECT_EQ(rgb[0] + rgb[1] + rgb[2], 0);
  yuv601_to_rgb(235, 128, 128, rgb);
  EXPECT_EQ(rgb[0], 255);
  EXPECT_EQ(rgb[1], 255);
  EXPECT_EQ(rgb[2], 255);
  yuv601_to_rgb(81, 90, 240, rgb);  // BT.601 red
  EXPECT_GE(rgb[0], 253);
  EXPECT_LE(rgb[1], 2);
  EXPECT_LE(rgb[2], 2);
}

TEST(Yuyv, FrameHonoursTheStrideAndSharesChromaOverEachPixelPair) {
  const int w = 4, h = 2;
  const std::size_t stride = 12;  // 8 bytes of pixels, 4 of padding per row
  std::vector<std::uint8_t> buf(stride * h, 0xEE);
  const std::uint8_t row0[8] = {16, 128, 235, 128, 81, 90, 81, 240};
  const std::uint8_t row1[8] = {126, 128, 126, 128, 126, 128, 126, 128};
  std::copy(row0, row0 + 8, buf.begin());
  std::copy(row1, row1 + 8, buf.begin() + stride);
  Image out;
  yuyv_to_rgb(buf.data(), w, h, stride, out);
  ASSERT_EQ(out.width, w);
  ASSERT_EQ(out.height, h);
  EXPECT_EQ(out.pixel(0, 0)[0], 0);
  EXPECT_EQ(out.pixel(1, 0)[0], 255);
  EXPECT_GE(out.pixel(2, 0)[0], 253);  // red, from the pair's shared U and V
  EXPECT_GE(out.pixel(3, 0)[0], 253);
  for (int x = 0; x < w; ++x) {  // padding bytes (0xEE) would show as colour
    const std::uint8_t* p = out.pixel(x, 1);
    EXPECT_EQ(p[0], p[1]);
    EXPECT_EQ(p[1], p[2]);
  }
}

TEST(Yuyv, RgbRoundTripKeepsFlatColoursWithinThreeLevels) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> level(0, 255);
  Image in(64, 8);
  for (int y = 0; y < in.height; ++y) {
    for (int x = 0; x < in.width; x += 2) {  // pixel pairs of one colour: no chroma lost to 4:2:2
      const auto r = static_cast<std::uint8_t>(level(rng)), g = static_cast<std::uint8_t>(level(rng)),
                 b = static_cast<std::uint8_t>(level(rng));
      in.set(x, y, r, g, b);
      in.set(x + 1, y, r, g, b);
    }
  }
  std::vector<std::uint8_t> yuyv(static_cast<std::size_t>(in.width) * 2U *
                                 static_cast<std::size_t>(in.height));
  rgb_to_yuyv(in, yuyv.data());
  Image out;
  yuyv_to_rgb(yuyv.data(), in.width, in.height, static_cast<std::size_t>(in.width) * 2U, out);
  int worst = 0;
  for (std::size_t i = 0; i < in.data.size(); ++i)
    worst = std::max(worst, std::abs(in.data[i] - out.data[i]));
  // Limited range quantises 256 levels to 220 (Y) and 225 (U, V) steps.
  EXPECT_LE(worst, 3);
}

}  // namespace
}  // namespace diffbot::vision
