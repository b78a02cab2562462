#pragma once
/// Wheel odometry from encoder counts: the pose chi_1 the controller sees on the robot.
/// Counts are wrapping 16-bit values from the motor driver; the difference of two readings is the wheel's
/// rotation over the interval, integrated exactly along the arc it traces. O(1), no allocation.
/// With the drive's wheel speeds, each wheel's position is also resolved within a count: the speeds'
/// integral, kept inside the count the encoder reads (docs/drives.md, "Odometry").

#include <cmath>
#include <cstdint>
#include <limits>

#include "diffbot/core/reference.hpp"

namespace diffbot::app {

template <typename S>
struct OdometrySettings {
  S counts_per_wheel_rev = S(4096) * S(62.55);  ///< encoder counts per wheel revolution (after the gearbox)
  S r = S(0.15);                                ///< nominal wheel radius [m]
  S R = S(0.75);                                ///< nominal half width [m]
  /// Resolve each wheel within its count by the drive's wheel speed (SubCount) where a count is coarse
  /// (sub_count_helps).
  bool sub_count = true;
};

/// Whether the wheel speed places a wheel within its count better than the count alone. The trapezoidal
/// integral of the speeds sampled a period T apart is off by up to a T^2 / 4 for a wheel accelerating at a
/// (the reference limit); a fine encoder's count is smaller than that, and the refinement would only add
/// that error (the paper's 256 205 counts per turn: 20 counts of it at 20 rad/s^2), while a coarse one's is
/// larger (48 counts per motor turn: a twentieth of a count at 5 rad/s^2).
template <typename S>
[[nodiscard]] bool sub_count_helps(const OdometrySettings<S>& s, S wheel_accel_max, S period) {
  const S count = S(2) * core::kPi<S> / s.counts_per_wheel_rev;  // [rad]
  return s.sub_count && wheel_accel_max * period * period / S(4) < count;
}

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

/// A wheel's position within its encoder count: the speed's integral over the interval, kept inside the
/// interval [count, count + 1) the reading allows. It is never further from the truth than the count
/// alone, and with a good speed it removes the count's quantisation, which a coarse encoder (48 counts per
/// motor turn) feeds through the pose block to the voltage as a sawtooth of several volts per tick.
template <typename S>
class SubCount {
 public:
  void reset() {
    fraction_ = S(0.5);  // where in its count the wheel stands is unknown at first
    have_speed_ = false;
  }

  /// The first sample: only its speed, as the left end of the next interval.
  void start(S speed) {
    have_speed_ = std::isfinite(speed);
    speed_ = speed;
  }

  /// The wheel's travel in counts over the interval: `delta` counts read, `speed` [rad/s] sampled now,
  /// `dt` [s] since the last sample. A non-finite speed or interval leaves the counts alone.
  [[nodiscard]] S travel(std::int32_t delta, S speed, S dt, S counts_per_rad) {
    const S read = S(delta);
    if (!std::isfinite(speed) || !std::isfinite(dt) || !(dt > S(0))) {
      have_speed_ = false;
      return read;
    }
    if (!have_speed_) {
      have_speed_ = true;
      speed_ = speed;
      return read;
    }
    const S integral = S(0.5) * (speed_ + speed) * dt * counts_per_rad;  // trapezoidal rule
    speed_ = speed;
    S f = fraction_ + integral - read;
    f = f < S(0) ? S(0) : (f > S(1) ? S(1) : f);
    const S moved = read + f - fraction_;
    fraction_ = f;
    return moved;
  }

 private:
  S fraction_ = S(0.5);
  S speed_ = S(0);
  bool have_speed_ = false;
};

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
    for (SubCount<S>& w : sub_) w.reset();
  }

  /// Integrates the wheel rotation since the last call, from the counts alone.
  void update(std::uint16_t right, std::uint16_t left, const OdometrySettings<S>& s) {
    const S none = std::numeric_limits<S>::quiet_NaN();
    update(right, left, {none, none}, none, s);
  }

  /// The same, each wheel resolved within its count by its speed [rad/s] (right, left) sampled with the
  /// counts, `dt` [s] after the previous sample.
  void update(std::uint16_t right, std::uint16_t left, const core::Vec2<S>& speed, S dt,
              const OdometrySettings<S>& s) {
    if (have_counts_) {
      const S k = S(2) * core::kPi<S> * s.r / s.counts_per_wheel_rev;
      const S per_rad = s.counts_per_wheel_rev / (S(2) * core::kPi<S>);
      const S ds1 = k * sub_[0].travel(count_delta(right, last_right_), speed(0), dt, per_rad);
      const S ds2 = k * sub_[1].travel(count_delta(left, last_left_), speed(1), dt, per_rad);
      // Constant wheel speeds over the interval trace an arc: the exact unicycle step over a unit "time",
      // accumulated with compensation so a float32 pose does not drift by its rounding.
      pose_.add(core::unicycle_increment(
          pose_.value()(2), core::Twist<S>{S(0.5) * (ds1 + ds2), (ds1 - ds2) / (S(2) * s.R)}, S(1)));
    } else {
      sub_[0].start(speed(0));
      sub_[1].start(speed(1));
    }
    last_right_ = right;
    last_left_ = left;
    have_counts_ = true;
  }

  [[nodiscard]] const core::Vec3<S>& pose() const { return pose_.value(); }

 private:
  core::CompensatedSum<S, 3> pose_{};
  SubCount<S> sub_[2]{};
  std::uint16_t last_right_ = 0;
  std::uint16_t last_left_ = 0;
  bool have_counts_ = false;
};

}  // namespace diffbot::app
