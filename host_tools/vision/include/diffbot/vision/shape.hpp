#pragma once
/// Shape measures of a blob for the circle test m = 4 pi area / perimeter^2 of the paper's section 6.
///
/// Area: the pixel count, the unbiased estimate of the area of a shape sampled at pixel centres.
/// Perimeter: the length of the Moore chain through the boundary-pixel centres by the corner-count formula of
/// Vossepoel and Smeulders (1982), L = 0.980 n_e + 1.406 n_o - 0.091 n_c (even steps, odd steps, direction
/// changes), plus pi: the chain runs about half a pixel inside the region the pixel count measures, and
/// offsetting a closed convex curve outwards by half a pixel lengthens it by exactly pi. A digital disc of
/// radius r then has m ~ 1 from r ~ 3 px up (the estimators' bias and measured values: docs/vision.md, step 5
/// of the pipeline).

#include "diffbot/vision/moore_trace.hpp"

namespace diffbot::vision {

struct ChainCounts {
  int even = 0;     ///< axis-parallel steps
  int odd = 0;      ///< diagonal steps
  int corners = 0;  ///< positions where the step direction changes (cyclic)
};

/// O(chain length), no allocation.
[[nodiscard]] ChainCounts count_chain(const Boundary& b);

/// Vossepoel-Smeulders length of the chain (the centre-line polygon). 0 for a single pixel.
[[nodiscard]] double chain_length(const ChainCounts& c);

/// The perimeter estimate used for circularity: chain_length + pi (see above).
[[nodiscard]] double region_perimeter(const Boundary& b);

/// m = 4 pi area / perimeter^2; 0 when the perimeter is not positive.
[[nodiscard]] double circularity(double area, double perimeter);

}  // namespace diffbot::vision
