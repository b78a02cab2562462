#pragma once
/// Divergence: the controller cannot track. The task compares the pose (odometry) with the reference pose
/// chi_1delta it is tracking; a robot that spins or drives off, or is stuck against an obstacle, leaves it
/// for good, while a healthy run comes back (docs/divergence.md gives the measurements behind the bounds).
/// The monitor trips when the pose error stays beyond its bound for the hold time; the task then latches
/// kFaultDivergence and turns the motors off. O(1), no allocation.

#include <cmath>
#include <cstdint>
#include <limits>

#include "diffbot/core/math.hpp"
#include "diffbot/core/types.hpp"

namespace diffbot::app {

template <typename S>
struct DivergenceSettings {
  S position = S(0.25);  ///< bound of |(x, y) - (x, y)_delta| [m]
  S heading = S(0.5);    ///< bound of |theta - theta_delta| [rad]
  S hold = S(0.25);      ///< the error beyond its bound this long trips [s]
  bool enabled = true;
};

template <typename S>
[[nodiscard]] bool divergence_settings_valid(const DivergenceSettings<S>& s) {
  const auto positive = [](S v) { return v > S(0) && std::isfinite(v); };
  return positive(s.position) && positive(s.heading) && s.hold >= S(0) && std::isfinite(s.hold);
}

template <typename S>
class DivergenceMonitor {
 public:
  /// The pose error of this tick as a share of its bound: max(|e_xy| / position, |e_theta| / heading).
  [[nodiscard]] static S ratio(const core::Vec3<S>& pose, const core::Vec3<S>& reference,
                               const DivergenceSettings<S>& s) {
    const S ex = pose(0) - reference(0), ey = pose(1) - reference(1);
    const S e_xy = std::sqrt(ex * ex + ey * ey);
    const S e_theta = std::abs(core::wrap_angle(pose(2) - reference(2)));
    const S a = e_xy / s.position, b = e_theta / s.heading;
    if (!(std::isfinite(a) && std::isfinite(b))) return std::numeric_limits<S>::infinity();
    return a > b ? a : b;
  }

  /// One tracking tick of period T. Returns true once the error has been beyond its bound on the ticks of
  /// the hold time (hold / T of them, at least one), and on every tick after until reset(); a non-finite
  /// error counts as beyond.
  bool update(const core::Vec3<S>& pose, const core::Vec3<S>& reference, const DivergenceSettings<S>& s,
              S T) {
    last_ = ratio(pose, reference, s);
    const bool beyond = !(last_ <= S(1));
    if (std::isfinite(last_) && last_ > peak_) peak_ = last_;
    beyond_ticks_ = beyond ? beyond_ticks_ + 1u : 0u;
    // Ticks, not a sum of periods: 50 periods of 10 ms are 0.5 s exactly.
    const S hold_ticks = std::ceil(s.hold / T - S(1e-3));
    if (s.enabled && beyond && static_cast<S>(beyond_ticks_) >= hold_ticks) tripped_ = true;
    return tripped_;
  }

  /// Not tracking (motors off, idle): nothing to compare, the error and the hold start again.
  void reset() {
    beyond_ticks_ = 0;
    last_ = S(0);
    tripped_ = false;
  }

  [[nodiscard]] S last() const { return last_; }  ///< this tick's ratio
  [[nodiscard]] S peak() const { return peak_; }  ///< the largest finite ratio since configuration
  [[nodiscard]] bool tripped() const { return tripped_; }

 private:
  std::uint32_t beyond_ticks_ = 0;
  S last_ = S(0);
  S peak_ = S(0);
  bool tripped_ = false;
};

}  // namespace diffbot::app
