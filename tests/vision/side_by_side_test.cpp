#include "diffbot/vision/side_by_side.hpp"

#include <gtest/gtest.h>

namespace diffbot::vision {
namespace {

TEST(SideBySide, LeftHalfIsTheLeftEyeRightHalfTheRight) {
  Image frame(8, 3);
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 8; ++x)
      frame.set(x, y, static_cast<std::uint8_t>(x), static_cast<std::uint8_t>(y), 7);
  Image l, r;
  split_side_by_side(frame, l, r);
  ASSERT_EQ(l.width, 4);
  ASSERT_EQ(r.width, 4);
  ASSERT_EQ(l.height, 3);
  ASSERT_EQ(r.height, 3);
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      EXPECT_EQ(l.pixel(x, y)[0], x);
      EXPECT_EQ(r.pixel(x, y)[0], x + 4);
      EXPECT_EQ(l.pixel(x, y)[1], y);
      EXPECT_EQ(r.pixel(x, y)[1], y);
    }
  }
}

TEST(SideBySide, OddWidthDropsTheLastColumn) {
  Image frame(5, 1);
  for (int x = 0; x < 5; ++x) frame.set(x, 0, static_cast<std::uint8_t>(10 * x), 0, 0);
  Image l, r;
  split_side_by_side(frame, l, r);
  ASSERT_EQ(l.width, 2);
  EXPECT_EQ(r.pixel(0, 0)[0], 20);
  EXPECT_EQ(r.pixel(1, 0)[0], 30);
}

}  // namespace
}  // namespace diffbot::vision
