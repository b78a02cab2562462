#pragma once
/// Physical parameters of the robot of model (1) and the quantities derived from them.
/// Header-only, constexpr, no allocation. The controller only ever sees nominal values;
/// the simulator's plant may hold perturbed ones.

#include <Eigen/Core>
#include <Eigen/LU>

namespace diffbot::core {

template <typename S>
struct RobotParams {
  S R = S(0.75);     ///< half of the robot width [m]
  S d = S(0.3);      ///< centre of mass P_c to wheel-axle midpoint P_0 [m]
  S r = S(0.15);     ///< wheel radius [m]
  S mc = S(30.0);    ///< body mass [kg]
  S mw = S(1.0);     ///< wheel-with-motor mass [kg]
  S Ic = S(15.625);  ///< body inertia about the vertical axis through P_c [kg m^2]
  S Iw = S(0.005);   ///< wheel inertia about the wheel axis [kg m^2]
  S Im = S(0.0025);  ///< wheel inertia about a wheel diameter [kg m^2]
  S Ra = S(2.5);     ///< armature resistance [Ohm]
  S La = S(0.048);   ///< armature inductance [H]
  S KE = S(0.02);    ///< back-EMF constant [V s/rad]
  S N = S(62.55);    ///< gear ratio
  S KT = S(0.2613);  ///< torque constant [N m/A]
  S d11 = S(0.5);    ///< right wheel damping [N m s/rad]
  S d22 = S(0.5);    ///< left wheel damping [N m s/rad]

  template <typename T>
  [[nodiscard]] RobotParams<T> cast() const {
    return RobotParams<T>{T(R),  T(d),  T(r),  T(mc), T(mw), T(Ic),  T(Iw), T(Im),
                          T(Ra), T(La), T(KE), T(N),  T(KT), T(d11), T(d22)};
  }
};

/// Total mass m and inertia I of model (1).
template <typename S>
[[nodiscard]] constexpr S total_mass(const RobotParams<S>& p) {
  return p.mc + S(2) * p.mw;  // m = m_c + 2 m_w  (1)
}

template <typename S>
[[nodiscard]] constexpr S total_inertia(const RobotParams<S>& p) {
  return p.mc * p.d * p.d + S(2) * p.mw * p.R * p.R + p.Ic +
         S(2) * p.Im;  // I = m_c d^2 + 2 m_w R^2 + I_c + 2 I_m  (1)
}

/// The two distinct entries of the inertia matrix M of model (1), M = [[m11, m12], [m12, m11]], by the same
/// expressions as inertia_matrix(); constexpr for the board's build-time profile (derive_limits). Kept apart
/// from inertia_matrix(): building M from it changed GCC's code for the controller step on the Cortex-M4F.
template <typename S>
struct InertiaEntries {
  S m11;
  S m12;
};

template <typename S>
[[nodiscard]] constexpr InertiaEntries<S> inertia_entries(const RobotParams<S>& p) {
  const S m = total_mass(p);
  const S inertia = total_inertia(p);
  const S k = S(0.25) * p.r * p.r / (p.R * p.R);
  return {k * (m * p.R * p.R + inertia) + p.Iw, k * (m * p.R * p.R - inertia)};  // (1)
}

/// Inertia matrix M of model (1).
template <typename S>
[[nodiscard]] Eigen::Matrix<S, 2, 2> inertia_matrix(const RobotParams<S>& p) {
  const S m = total_mass(p);
  const S inertia = total_inertia(p);
  const S k = S(0.25) * p.r * p.r / (p.R * p.R);
  const S m11 = k * (m * p.R * p.R + inertia) + p.Iw;  // (1)
  const S m12 = k * (m * p.R * p.R - inertia);         // (1)
  Eigen::Matrix<S, 2, 2> M;
  M << m11, m12, m12, m11;
  return M;
}

/// Coriolis coefficient c such that C(chi) = c * [[0, theta_dot], [-theta_dot, 0]] in model (1).
template <typename S>
[[nodiscard]] constexpr S coriolis_coefficient(const RobotParams<S>& p) {
  return S(0.5) * p.r * p.r * p.mc * p.d / p.R;  // 0.5 R^-1 r^2 m_c d  (1)
}

}  // namespace diffbot::core
