#pragma once
/// YUYV 4:2:2 (V4L2_PIX_FMT_YUYV: Y0 U Y1 V per two pixels) to RGB8, BT.601 limited range, in integer
/// arithmetic (8 fractional bits), as webcams and vivid deliver it.

#include <cstddef>
#include <cstdint>

#include "diffbot/vision/image.hpp"

namespace diffbot::vision {

/// One pixel: luma y and chroma u, v (limited range, 16..235 / 16..240) to clamped R, G, B.
void yuv601_to_rgb(int y, int u, int v, std::uint8_t rgb[3]);

/// Converts a width x height YUYV frame whose rows are `stride` bytes apart (V4L2's bytesperline) into
/// `out` (resized). width must be even. Allocates only when `out` grows.
void yuyv_to_rgb(const std::uint8_t* yuyv, int width, int height, std::size_t stride, Image& out);

/// The inverse, for the feeder and the tests: RGB8 to YUYV (chroma averaged over each pixel pair), rows
/// packed (stride 2 x width). width must be even.
void rgb_to_yuyv(const Image& in, std::uint8_t* yuyv);

}  // namespace diffbot::vision
