#pragma once
/// Wheel odometry from encoder counts: the pose chi_1 the controller sees on the robot.
/// Counts are wrapping 16-bit values from the motor driver; the difference of two readings is the wheel's
/// rotation over the interval, integrated exactly along the arc it traces. O(1), no allocation.

#include <cmath>
#include <cstdint>

#include "diffbot/core/reference.hpp"

namespace diffbot::app {

template <typename S>
struct OdometrySettings {
  S counts_per_wheel_rev = S(4096) * S(62.55);  ///< encoder counts per wheel revolution (after the gearbox)
  S r = S(0.15);                                ///< nominal wheel radius [m]
  S R = S(0.75);                                ///< nominal half width [m]
};

/// Settings the odometry can resolve: positive geometry, and fewer than 2^15 counts per feedback period at
/// the wheel-speed limit, or the wrapping 16-bit count is ambiguous (kept to half of that for margin:
/// the wheels may overshoot the reference limit).
template <typename S>
[[nodiscard]] bool odometry_settings_valid(const OdometrySettings<S>& s, S wheel_speed_max, S period) {
  const auto positive = [](S v) { return v > S(0) && std::isfinite(v); };
  if (!positive(s.counts_per_wheel_rev) || !positive(s.r) || !positive(s.R) || !positive(wheel_speed_max) ||
      !positive(period))
    return false;
  const S counts_per_period = s.counts_per_wheel_rev * wheel_speed_max * period / (S(2) * core::kPi<S>);
  return std::isfinite(counts_per_period) && counts_per_period < S(16384);
}

/// Signed difference of two wrapping 16-bit counter readings.
[[nodiscard]] constexpr std::int32_t count_delta(std::uint16_t now, std::uint16_t before) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(now - before));
}

template <typename S>
class Odometry {
 public:
  /// Starts at a pose; the next update() only records the counts.
  void reset(const core::Vec3<S>& pose) {
    pose_.reset(pose);
    have_counts_ = false;
  }

  /// Integrates the wheel rotation since the last call.
  void update(std::uint16_t right, std::uint16_t left, const OdometrySettings<S>& s) {
    if (have_counts_) {
      const S k = S(2) * core::kPi<S> * s.r / s.counts_per_wheel_rev;
      const S ds1 = k * S(count_delta(right, last_right_));
      const S ds2 = k * S(count_delta(left, last_left_));
      // Constant wheel speeds over the interval trace an arc: the exact unicycle step over a unit "time",
      // accumulated with compensation so a float32 pose does not drift by its rounding.
      pose_.add(core::unicycle_increment(
          pose_.value()(2), core::Twist<S>{S(0.5) * (ds1 + ds2), (ds1 - ds2) / (S(2) * s.R)}, S(1)));
    }
    last_right_ = right;
    last_left_ = left;
    have_counts_ = true;
  }

  [[nodiscard]] const core::Vec3<S>& pose() const { return pose_.value(); }

 private:
  core::CompensatedSum<S, 3> pose_{};
  std::uint16_t last_right_ = 0;
  std::uint16_t last_left_ = 0;
  bool have_counts_ = false;
};

}  // namespace diffbot::app
