#pragma once
/// High-order neural unit (HONN output) y = (w_0 + w)^T phi, with the adapted part w trained by its own EKF
/// (ekf.hpp, (17)-(20)). The regressor phi holds the high-order terms (products of the block's signals); the
/// network is linear in its weights, so H = phi and the EKF is exact. w_0 is a fixed prior (the sign and an
/// order of magnitude of the control direction, see nbc.hpp); the EKF starts from w = 0. The first weight
/// (the control direction) is projected onto [floor, inf): a known sign of the control direction is the
/// standard condition of direct adaptive control, and the projection keeps a transient of the estimate from
/// reversing it.
///
/// Cost: O(L^2) per train(), O(L) per output(); no allocation, non-blocking.

#include <cmath>
#include <cstdint>

#include "diffbot/core/ekf.hpp"

namespace diffbot::core {

template <typename S, int L>
class HighOrderUnit {
 public:
  using Vector = Eigen::Matrix<S, L, 1>;

  /// Sets the EKF tuning and the prior, then resets. False on invalid settings or a non-finite prior.
  [[nodiscard]] bool configure(const EkfSettings<S>& ekf, const Vector& prior, S floor) {
    if (!prior.allFinite() || !std::isfinite(floor)) return false;
    if (!ekf_.configure(ekf)) return false;
    prior_ = prior;
    floor_ = floor;
    return true;
  }

  /// Adapted weights to zero (w = w_0), covariance to P0.
  void reset() { ekf_.reset(); }

  [[nodiscard]] S output(const Vector& phi) const { return weights().dot(phi); }

  /// One EKF step toward `target` for the regressor `phi`: e = target - (w_0 + w)^T phi, the estimate
  /// itself unprojected so that it never winds up against the floor.  (17)-(19)
  EkfStatus train(const Vector& phi, S target) {
    if (!phi.allFinite() || !std::isfinite(target)) return EkfStatus::kSkipped;
    return ekf_.update(phi, target - (prior_ + ekf_.weights()).dot(phi));
  }

  /// w_0 + w, with the first weight projected onto [floor, inf).
  [[nodiscard]] Vector weights() const {
    Vector w = prior_ + ekf_.weights();
    if (w(0) < floor_) w(0) = floor_;
    return w;
  }
  [[nodiscard]] std::uint32_t resets() const { return ekf_.resets(); }

 private:
  EkfNeuron<S, L> ekf_{};
  Vector prior_ = Vector::Zero();
  S floor_ = S(0);
};

}  // namespace diffbot::core
