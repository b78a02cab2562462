#pragma once
/// One side-by-side stereo frame (left eye in the left half) split into its two eyes.

#include "diffbot/vision/image.hpp"

namespace diffbot::vision {

/// `frame` is 2w x h: left gets columns [0, w), right [w, 2w). An odd width leaves its last column out.
/// Allocates only when the outputs grow.
void split_side_by_side(const Image& frame, Image& left, Image& right);

}  // namespace diffbot::vision
