#pragma once
/// Left/right correspondence of detected circles on a rectified rig:
///   - epipolar constraint: |y_L - y_R| <= max_row_difference;
///   - positive disparity: min_disparity <= x_L - x_R <= max_disparity (the left camera is at X = -b/2);
///   - similar size: area ratio <= max_area_ratio;
///   - uniqueness, and ordering: circles that compete for the same partners (a connected group of candidate
///     pairs, e.g. several circles on one image row) are paired in left-to-right order, and pairs on
///     overlapping rows must keep their order in both images;
///   - consistency: the disparity of points on one plane is an affine function of (x, y), so with four or
///     more pairs the residual of the least-squares plane d = a + b x + c y must stay within
///     max_plane_residual.

#include <cstdint>
#include <vector>

#include "diffbot/vision/circle_detector.hpp"

namespace diffbot::vision {

struct MatchConfig {
  double max_row_difference = 1.5;  ///< [px]
  double min_disparity = 1.0;       ///< [px] > 0; 1 px is 120 m of depth on the default rig
  double max_disparity = 400.0;     ///< [px] 0.3 m on the default rig
  double max_area_ratio = 1.6;
  double max_plane_residual = 0.5;   ///< [px] 0 disables the planarity check
  bool require_equal_counts = true;  ///< a circle seen by one camera only makes the frame bad
};

struct StereoMatch {
  int left = 0;                                       ///< index into the left features
  int right = 0;                                      ///< index into the right features
  double u_l = 0.0, v_l = 0.0, u_r = 0.0, v_r = 0.0;  ///< [px]
  [[nodiscard]] double disparity() const { return u_l - u_r; }
};

enum class MatchStatus : std::uint8_t {
  kOk,
  kNoFeatures,            ///< one image has no circle
  kMismatchedCounts,      ///< the images have different numbers of circles (require_equal_counts)
  kUnmatched,             ///< a circle has no partner satisfying the constraints, or a group is ambiguous
  kOrderViolation,        ///< pairs on the same rows are in different order in the two images
  kInconsistentDisparity  ///< the disparities do not lie on a plane
};

[[nodiscard]] const char* to_string(MatchStatus s);

/// Workspace so that matching does not allocate per frame.
struct MatchWorkspace {
  std::vector<int> parent;
  std::vector<int> group_left, group_right;
  std::vector<std::uint8_t> candidate;  ///< n_left x n_right
};

/// Matches the circles; on kOk `out` holds one pair per matched circle, in left-feature order.
/// O(n_left * n_right).
[[nodiscard]] MatchStatus match_stereo(const std::vector<CircleFeature>& left,
                                       const std::vector<CircleFeature>& right, const MatchConfig& config,
                                       std::vector<StereoMatch>& out, MatchWorkspace& ws);

/// Largest |residual| [px] of the least-squares plane d = a + b u + c v through the disparities of `m`
/// (0 when fewer than four pairs or degenerate geometry).
[[nodiscard]] double disparity_plane_residual(const std::vector<StereoMatch>& m);

}  // namespace diffbot::vision
