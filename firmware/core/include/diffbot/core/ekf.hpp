#pragma once
/// Extended Kalman filter training of one RHONN neuron, (17)-(20).
///
/// The neuron is linear in its weights, so H = phi exactly and the filter is an exact Kalman filter on the
/// weights. The measurement is scalar, so M of (18) is a scalar and no matrix is ever inverted.
///
/// Numerics: the filter is invariant to a common scale of P, Q and R, so it stores P/R and Q/R. That keeps
/// the paper's magnitudes (P0 up to 1e8, R up to 5e4, Q up to 5e5) inside a comfortable float32 range.
/// The covariance update is a rank-1 downdate, symmetric in floating point entry by entry; a non-finite or
/// blown-up covariance (trace above a limit) or a non-positive diagonal resets P to P0 and counts the reset,
/// and non-finite weights are zeroed. Non-finite inputs skip the update.
///
/// Cost: O(L^2) per update, no allocation, no branches on data except the guards.

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace diffbot::core {

/// Tuning of one neuron's filter in the paper's units (unscaled).
template <typename S>
struct EkfSettings {
  S p0 = S(100);            ///< P_i(0): initial weight covariance (diagonal)
  S r = S(10);              ///< R_i: measurement noise covariance
  S q = S(10);              ///< Q_i: process noise covariance (diagonal)
  S eta = S(1);             ///< eta_i: learning rate of (17)
  S trace_limit = S(1e12);  ///< trace(P) above this is a blow-up: P is reset to P0
};

enum class EkfStatus : std::uint8_t {
  kUpdated,  ///< normal update
  kSkipped,  ///< non-finite input, weights and covariance untouched
  kReset,    ///< covariance blew up or lost positivity and was reset to P0
};

template <typename S, int L>
class EkfNeuron {
 public:
  using Vector = Eigen::Matrix<S, L, 1>;
  using Matrix = Eigen::Matrix<S, L, L>;

  /// Sets the tuning and resets the filter. Invalid settings (non-positive or non-finite) are refused.
  /// O(L^2), no allocation.
  [[nodiscard]] bool configure(const EkfSettings<S>& s) {
    if (!(s.p0 > S(0) && s.r > S(0) && s.q >= S(0) && s.eta > S(0) && s.trace_limit > S(0))) return false;
    if (!(std::isfinite(s.p0) && std::isfinite(s.r) && std::isfinite(s.q) && std::isfinite(s.eta)))
      return false;
    r_ = s.r;
    p0_scaled_ = s.p0 / s.r;
    q_scaled_ = s.q / s.r;
    trace_limit_scaled_ = s.trace_limit / s.r;
    eta_ = s.eta;
    reset();
    return true;
  }

  /// Weights to zero, P to P0. O(L^2).
  void reset() {
    w_.setZero();
    p_ = Matrix::Identity() * p0_scaled_;
  }

  /// Sets the weights (the RHONN's random initial draw); non-finite weights are refused. O(L).
  void set_weights(const Vector& w) {
    if (w.allFinite()) w_ = w;
  }

  /// One training step (17)-(19) with regressor h = phi_i and identification error e = chi_i - x_i.
  /// O(L^2), no allocation.
  EkfStatus update(const Vector& h, S e) {
    if (!h.allFinite() || !std::isfinite(e)) return EkfStatus::kSkipped;
    const Vector ph = p_ * h;
    const S m = S(1) / (S(1) + h.dot(ph));  // M = (R + H^T P H)^-1, scaled by R  (18)
    w_ += (eta_ * e * m) * ph;              // w <- w + eta K e, K = P H M  (17)
    // Entries (i, j) and (j, i) of the downdate are the same products, so P stays exactly symmetric from the
    // diagonal P0 without a re-symmetrisation (ekf_test: CovarianceStaysSymmetric...).
    p_ -= (ph * ph.transpose()) * m;     // P <- P - K H^T P  (17)
    p_.diagonal().array() += q_scaled_;  // + Q  (17)
    if (!w_.allFinite()) w_.setZero();
    if (!p_.allFinite() || p_.trace() > trace_limit_scaled_ || p_.diagonal().minCoeff() <= S(0)) {
      p_ = Matrix::Identity() * p0_scaled_;
      ++resets_;
      return EkfStatus::kReset;
    }
    return EkfStatus::kUpdated;
  }

  /// Neuron output w^T phi.  (9)
  [[nodiscard]] S output(const Vector& phi) const { return w_.dot(phi); }

  [[nodiscard]] const Vector& weights() const { return w_; }
  /// Covariance in the paper's units (P, not P/R), for inspection and tests.
  [[nodiscard]] Matrix covariance() const { return p_ * r_; }
  [[nodiscard]] const Matrix& scaled_covariance() const { return p_; }
  [[nodiscard]] std::uint32_t resets() const { return resets_; }

 private:
  Vector w_ = Vector::Zero();
  Matrix p_ = Matrix::Identity();
  S r_ = S(1);
  S p0_scaled_ = S(1);
  S q_scaled_ = S(0);
  S trace_limit_scaled_ = S(1e12);
  S eta_ = S(1);
  std::uint32_t resets_ = 0;
};

}  // namespace diffbot::core
