#pragma once
/// The colour mask of the paper's section 6: an HSV box (hue window on the circle, saturation and value
/// bounds) learned from a reference patch of the target colour, then applied to every pixel of an HSV image.

#include <optional>

#include "diffbot/vision/hsv.hpp"
#include "diffbot/vision/image.hpp"

namespace diffbot::vision {

/// Accepts a pixel when |hue - hue_centre| <= hue_half_width on the hue circle (steps of 1.5 degrees),
/// s_min <= S <= s_max and v_min <= V <= v_max.
struct HsvRange {
  int hue_centre = 238;     ///< [hue steps] the default is the printed target's red (TargetColour)
  int hue_half_width = 14;  ///< [hue steps] 21 degrees
  int s_min = 100;
  int s_max = 255;
  int v_min = 40;
  int v_max = 255;

  [[nodiscard]] bool valid() const {
    return hue_centre >= 0 && hue_centre < kHueSteps && hue_half_width >= 0 &&
           hue_half_width <= kHueSteps / 2 && s_min >= 0 && s_min <= s_max && s_max <= 255 && v_min >= 0 &&
           v_min <= v_max && v_max <= 255;
  }
  [[nodiscard]] bool contains(const Hsv& p) const {
    const int dh = hue_difference(p.h, hue_centre);
    return dh >= -hue_half_width && dh <= hue_half_width && p.s >= s_min && p.s <= s_max && p.v >= v_min &&
           p.v <= v_max;
  }
};

/// How a range is widened from the statistics of a reference patch. The saturation and value floors are
/// fractions of the patch's low quantile: anti-aliased edge pixels (partly background) lose saturation, and a
/// dimmer scene lowers V but leaves H and S alone, which is why the mask works in HSV.
struct ColourLearning {
  int min_saturation = 40;  ///< patch pixels below this are achromatic and ignored
  double quantile = 0.02;   ///< low quantile of S and V (and 1 - quantile of |hue deviation|)
  int hue_margin = 6;       ///< [hue steps] added to the patch's hue spread
  double saturation_factor = 0.5;
  double value_factor = 0.3;
  int min_pixels = 16;  ///< fewer chromatic pixels than this: no range
};

/// Learns a range from a patch showing only the target colour. O(pixels); the Image overload allocates an HSV
/// copy of the patch.
/// Returns nullopt when the patch has too few chromatic pixels.
[[nodiscard]] std::optional<HsvRange> learn_colour_range(const HsvImage& patch,
                                                         const ColourLearning& how = {});
[[nodiscard]] std::optional<HsvRange> learn_colour_range(const Image& patch, const ColourLearning& how = {});

/// The printed target's circle colour (sRGB): what the board of docs/vision.md is printed in, and what the
/// simulator renders.
struct TargetColour {
  std::uint8_t r = 200, g = 30, b = 40;
};

/// A w x h patch of one colour scaled by `gain`: a reference patch of the target as a camera would show it.
[[nodiscard]] Image uniform_patch(const TargetColour& colour, double gain = 1.0, int w = 16, int h = 16);

/// The range learned from a 16 x 16 uniform_patch() of `colour`; the default range when it is achromatic.
[[nodiscard]] HsvRange target_colour_range(const TargetColour& colour = {}, double gain = 1.0);

/// mask(x, y) = 1 where the pixel lies in `range`, else 0. Resizes `out`. O(pixels), no other allocation.
void compute_mask(const HsvImage& hsv, const HsvRange& range, Mask& out);

}  // namespace diffbot::vision
