#pragma once
/// Circles of the target colour in one image: RGB -> HSV -> mask -> components -> Moore boundary ->
/// circularity -> coverage-weighted centroid. Each step is its own function (hsv.hpp, colour_mask.hpp,
/// segmentation.hpp, moore_trace.hpp, shape.hpp, centroid.hpp); this class only owns their workspaces so
/// that a stream of frames does not allocate once the buffers have grown, and converts/masks/labels each
/// image exactly once.

#include <cstdint>
#include <vector>

#include "diffbot/vision/centroid.hpp"
#include "diffbot/vision/colour_mask.hpp"
#include "diffbot/vision/hsv.hpp"
#include "diffbot/vision/image.hpp"
#include "diffbot/vision/moore_trace.hpp"
#include "diffbot/vision/segmentation.hpp"

namespace diffbot::vision {

struct DetectorConfig {
  HsvRange colour{};
  int min_area = 12;      ///< [px] smaller blobs are noise (a 5 m circle of the default target is ~90 px)
  int max_area = 200000;  ///< [px]
  /// Accepts digital discs from a radius of 3 px and circles seen up to 45 degrees off their normal (ellipses
  /// of axis ratio 0.7); rejects squares and lines. What shape.hpp measures for such shapes: docs/vision.md,
  /// step 5 of the pipeline.
  double min_circularity = 0.85;
  double max_circularity = 1.15;
  int border_margin = 1;  ///< [px] blobs within this of the image border are cut off: rejected
  int centroid_ring = 2;  ///< [px] see coverage_centroid
};

/// One detected circle.
struct CircleFeature {
  double x = 0.0;  ///< [px] sub-pixel centroid, image coordinates
  double y = 0.0;
  int area = 0;  ///< [px] mask pixel count
  double perimeter = 0.0;
  double circularity = 0.0;
};

/// Why blobs were dropped in the last image, for logs and tests.
struct DetectionStats {
  int components = 0;
  int too_small = 0;
  int too_large = 0;
  int at_border = 0;
  int not_round = 0;
  int trace_failed = 0;
};

class CircleDetector {
 public:
  /// Detects the circles of `image`, in the raster order of their first pixel. O(pixels); allocates only
  /// while its buffers grow.
  void detect(const Image& image, const DetectorConfig& config, std::vector<CircleFeature>& out);

  [[nodiscard]] const DetectionStats& stats() const { return stats_; }
  [[nodiscard]] const HsvImage& hsv() const { return hsv_; }
  [[nodiscard]] const Mask& mask() const { return mask_; }
  [[nodiscard]] const Segmentation& segmentation() const { return segmentation_; }

 private:
  HsvImage hsv_;
  Mask mask_;
  Segmentation segmentation_;
  Boundary boundary_;
  CentroidWorkspace centroid_ws_;
  DetectionStats stats_;
};

}  // namespace diffbot::vision
