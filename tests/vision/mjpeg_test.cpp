#include "diffbot/vision/mjpeg.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

namespace diffbot::vision {
namespace {

// A smooth colour gradient with a red disc: what JPEG keeps well, and what the detector looks for.
Image test_picture(int w, int h) {
  Image img(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const int dx = x - w / 2, dy = y - h / 2;
      if (dx * dx + dy * dy < (h / 4) * (h / 4)) {
        img.set(x, y, 220, 20, 20);
      } else {
        img.set(x, y, static_cast<std::uint8_t>(x * 255 / w), static_cast<std::uint8_t>(y * 255 / h), 128);
      }
    }
  }
  return img;
}

double mean_abs_diff(const Image& a, const Image& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.data.size(); ++i) sum += std::abs(a.data[i] - b.data[i]);
  return sum / static_cast<double>(a.data.size());
}

TEST(Mjpeg, DecodesWhatTurboJpegEncoded) {
  const Image in = test_picture(160, 120);
  const std::vector<std::uint8_t> jpeg = encode_jpeg(in, 95);
  ASSERT_GT(jpeg.size(), 100U);
  MjpegDecoder dec;
  Image out;
  ASSERT_EQ(dec.decode(jpeg.data(), jpeg.size(), out, 160, 120), "");
  ASSERT_EQ(out.width, 160);
  ASSERT_EQ(out.height, 120);
  EXPECT_LT(mean_abs_diff(in, out), 3.0);
  const std::uint8_t* centre = out.pixel(80, 60);
  EXPECT_GT(centre[0], 200);
  EXPECT_LT(centre[1], 45);
}

TEST(Mjpeg, AFrameOfAnotherSizeIsRefused) {
  const std::vector<std::uint8_t> jpeg = encode_jpeg(test_picture(64, 48), 80);
  MjpegDecoder dec;
  Image out;
  EXPECT_EQ(dec.decode(jpeg.data(), jpeg.size(), out, 64, 32), "JPEG frame is 64x48, expected 64x32");
}

TEST(Mjpeg, GarbageIsNotAFrame) {
  const std::vector<std::uint8_t> junk(500, 0x5A);
  MjpegDecoder dec;
  Image out;
  EXPECT_NE(dec.decode(junk.data(), junk.size(), out), "");
  std::vector<std::uint8_t> jpeg = encode_jpeg(test_picture(64, 48), 80);
  jpeg.resize(jpeg.size() / 3);  // a frame cut short on the USB link
  const std::string err = dec.decode(jpeg.data(), jpeg.size(), out);
  // libjpeg fills a truncated scan with grey and warns; either outcome leaves a whole 64x48 image or an
  // error.
  if (err.empty()) {
    EXPECT_EQ(out.width, 64);
    EXPECT_EQ(out.height, 48);
  }
}

}  // namespace
}  // namespace diffbot::vision
