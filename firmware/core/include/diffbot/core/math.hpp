#pragma once
/// Small scalar helpers shared by the core. No allocation, no I/O.

#include <cmath>
#include <numbers>

#include <Eigen/Core>

namespace diffbot::core {

template <typename S>
inline constexpr S kPi = std::numbers::pi_v<S>;

/// Wraps an angle to (-pi, pi].
template <typename S>
[[nodiscard]] inline S wrap_angle(S a) {
  if (a > -kPi<S> && a <= kPi<S>) return a;  // the common case costs no library call on the MCU
  a = std::remainder(a, S(2) * kPi<S>);
  return a <= -kPi<S> ? a + S(2) * kPi<S> : a;
}

template <typename S>
[[nodiscard]] inline constexpr S clamp(S v, S lo, S hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

template <typename S>
[[nodiscard]] inline bool is_finite(S v) {
  return std::isfinite(v);
}

/// Logistic sigmoid S(v) = 1 / (1 + exp(-beta v)).  (12)
template <typename S>
[[nodiscard]] inline S sigmoid(S v, S beta) {
  return S(1) / (S(1) + std::exp(-beta * v));
}

/// A running sum of vectors with Kahan's compensation, so that a pose integrated tick by tick in float32 does
/// not lose the rounding of every increment (a drift that grows with the run: docs/ionc_design.md,
/// "Float32"). add() is O(N), no allocation.
template <typename S, int N>
class CompensatedSum {
 public:
  using Vector = Eigen::Matrix<S, N, 1>;

  void reset(const Vector& v) {
    sum_ = v;
    compensation_.setZero();
  }

  void add(const Vector& increment) {
    const Vector y = increment - compensation_;
    const Vector t = sum_ + y;
    compensation_ = (t - sum_) - y;
    sum_ = t;
  }

  [[nodiscard]] const Vector& value() const { return sum_; }

 private:
  Vector sum_ = Vector::Zero();
  Vector compensation_ = Vector::Zero();
};

}  // namespace diffbot::core
