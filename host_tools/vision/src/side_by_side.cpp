#include "diffbot/vision/side_by_side.hpp"

#include <algorithm>

namespace diffbot::vision {

void split_side_by_side(const Image& frame, Image& left, Image& right) {
  const int w = frame.width / 2;
  left.resize(w, frame.height);
  right.resize(w, frame.height);
  const auto row_bytes = static_cast<std::ptrdiff_t>(w) * 3;
  for (int y = 0; y < frame.height; ++y) {
    const std::uint8_t* s = frame.pixel(0, y);
    std::copy(s, s + row_bytes, left.pixel(0, y));
    std::copy(s + row_bytes, s + 2 * row_bytes, right.pixel(0, y));
  }
}

}  // namespace diffbot::vision
