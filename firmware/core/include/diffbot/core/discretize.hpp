#pragma once
/// Zero-order-hold discretisation of the linear wheel-and-current part of model (1), used for the nominal
/// fixed weights w'_2 and w'_3. Runs at configuration time only. O(1) (fixed 6x6), no allocation.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "diffbot/core/robot_params.hpp"
#include "diffbot/core/types.hpp"

namespace diffbot::core {

/// exp(A) by scaling and squaring of a truncated Taylor series: A is scaled by 2^-s to a norm below 1/2,
/// so stiff systems (fast modes that decay within the step) stay finite; accurate to rounding.
template <typename S, int N>
[[nodiscard]] Eigen::Matrix<S, N, N> matrix_exponential(const Eigen::Matrix<S, N, N>& a) {
  const S norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  if (!std::isfinite(norm)) return Eigen::Matrix<S, N, N>::Constant(std::numeric_limits<S>::quiet_NaN());
  int squarings = 0;
  for (S n = norm; n > S(0.5) && squarings < 120; n *= S(0.5)) ++squarings;
  Eigen::Matrix<S, N, N> scaled = a;
  for (int i = 0; i < squarings; ++i) scaled *= S(0.5);
  Eigen::Matrix<S, N, N> result = Eigen::Matrix<S, N, N>::Identity();
  Eigen::Matrix<S, N, N> term = Eigen::Matrix<S, N, N>::Identity();
  for (int i = 1; i <= 12; ++i) {
    term = (term * scaled) / S(i);
    result += term;
  }
  for (int i = 0; i < squarings; ++i) result = result * result;
  return result;
}

/// One-tick gains of the linearised drive (model (1) with theta_dot = 0, i.e. without the Coriolis term):
///   nu_k+1 = ... + current_to_wheel i_k + voltage_to_wheel u_k
///   i_k+1  = ... + voltage_to_current u_k
template <typename S>
struct DriveGains {
  Mat2<S> current_to_wheel = Mat2<S>::Zero();
  Mat2<S> voltage_to_wheel = Mat2<S>::Zero();
  Mat2<S> voltage_to_current = Mat2<S>::Zero();
};

/// The linearised drive of model (1) (theta_dot = 0) as one continuous-time system d/dt [nu; i; u] = Z [nu;
/// i; u] with the voltage held (its rows zero): exp(Z t) is the exact zero-order-hold step over t.  (1)
template <typename S>
[[nodiscard]] Eigen::Matrix<S, 6, 6> drive_system_matrix(const RobotParams<S>& p) {
  const Mat2<S> m_inv = inertia_matrix(p).inverse();
  Eigen::Matrix<S, 6, 6> z = Eigen::Matrix<S, 6, 6>::Zero();
  const Vec2<S> damping(p.d11, p.d22);
  z.template block<2, 2>(0, 0) = -(m_inv * damping.asDiagonal());
  z.template block<2, 2>(0, 2) = m_inv * (p.N * p.KT);
  z.template block<2, 2>(2, 0) = Mat2<S>::Identity() * (-p.N * p.KE / p.La);
  z.template block<2, 2>(2, 2) = Mat2<S>::Identity() * (-p.Ra / p.La);
  z.template block<2, 2>(2, 4) = Mat2<S>::Identity() / p.La;
  return z;
}

template <typename S>
[[nodiscard]] DriveGains<S> zoh_drive_gains(const RobotParams<S>& p, S T) {
  const Eigen::Matrix<S, 6, 6> e = matrix_exponential<S, 6>(drive_system_matrix(p) * T);
  DriveGains<S> g;
  g.current_to_wheel = e.template block<2, 2>(0, 2);
  g.voltage_to_wheel = e.template block<2, 2>(0, 4);
  g.voltage_to_current = e.template block<2, 2>(2, 4);
  return g;
}

}  // namespace diffbot::core
