#pragma once
/// Model (1) of the electrically driven differential-drive robot, header-only and templated on the scalar,
/// so the same equations drive the host simulator (double) and the emulated-MCU closed loop.
/// O(substeps) per step, no allocation, no exceptions.
///
/// The step size follows the plant: a step never spans more than kMaxStepPerTimeConstant of the fastest
/// mode of the wheel and current dynamics, whatever substep count is asked for. Real DC gear motors have
/// La/Ra of 0.2-5 ms against a 10 ms control period; RK4 at a fixed 10 substeps diverges on them.

#include <cmath>

#include <Eigen/Core>

#include "diffbot/core/robot_params.hpp"
#include "diffbot/core/types.hpp"

namespace diffbot::sim {

enum class Integrator { kRk4, kEuler };

template <typename S>
using PlantState = Eigen::Matrix<S, 7, 1>;

/// What real robots have and model (1) does not. The defaults leave model (1) exact.
template <typename S>
struct PlantImperfections {
  S coulomb = S(0);                                   ///< Coulomb friction torque at each wheel [N m] ...
  S coulomb_speed = S(0.1);                           ///< ... smoothed as tanh(nu / coulomb_speed) [rad/s]
  core::Vec2<S> motor_scale = core::Vec2<S>::Ones();  ///< right, left motor: K_T and K_E times this
};

/// Body parameters with a payload folded in: m_c grows by the payload and I_c in proportion, as for a payload
/// spread like the body's own mass.
template <typename S>
[[nodiscard]] core::RobotParams<S> with_payload(core::RobotParams<S> p, S payload) {
  if (payload != S(0)) {
    const S scale = (p.mc + payload) / p.mc;
    p.mc *= scale;
    p.Ic *= scale;
  }
  return p;
}

template <typename S>
class PlantModel {
 public:
  using State = PlantState<S>;
  using Vec2 = core::Vec2<S>;

  /// Returns false (and keeps the previous parameters) when a parameter is not positive where it must be.
  [[nodiscard]] bool configure(const core::RobotParams<S>& p) {
    if (!(p.mc > S(0) && p.La > S(0) && p.r > S(0) && p.R > S(0) && p.Ra >= S(0))) return false;
    const core::Mat2<S> m = core::inertia_matrix(p);
    if (!(m.determinant() > S(0))) return false;
    p_ = p;
    m_inverse_ = m.inverse();
    coriolis_ = core::coriolis_coefficient(p);
    fastest_rate_ = fastest_mode_rate(p, m, imperfections_);
    return true;
  }

  /// Coulomb friction and motor mismatch; call before configure(). False (nothing changed) on a negative
  /// friction, a non-positive smoothing speed or motor scale.
  [[nodiscard]] bool set_imperfections(const PlantImperfections<S>& im) {
    if (!(im.coulomb >= S(0) && im.coulomb_speed > S(0) && (im.motor_scale.array() > S(0)).all()))
      return false;
    imperfections_ = im;
    return true;
  }

  /// |lambda| [1/s] of the fastest mode of the wheel-speed and current dynamics, linearised at theta_dot = 0.
  [[nodiscard]] S fastest_rate() const { return fastest_rate_; }

  /// The steps step() takes over dt when asked for `substeps`: at least that many, and enough that no step is
  /// longer than kMaxStepPerTimeConstant / fastest_rate().
  [[nodiscard]] int steps_for(S dt, int substeps) const {
    const S needed = std::ceil(dt * fastest_rate_ / kMaxStepPerTimeConstant);
    if (!(needed < S(kMaxSteps))) return kMaxSteps;
    return needed > S(substeps) ? static_cast<int>(needed) : substeps;
  }

  /// chi_dot of model (1) for state x, voltage u and disturbance torque tau_d.
  [[nodiscard]] State derivative(const State& x, const Vec2& u, const Vec2& tau_d) const {
    const S theta = x(2);
    const Vec2 nu = x.template segment<2>(3);
    const Vec2 i = x.template segment<2>(5);
    const S half_r = S(0.5) * p_.r;
    const S theta_dot = half_r / p_.R * (nu(0) - nu(1));
    State dx;
    dx(0) = half_r * std::cos(theta) * (nu(0) + nu(1));  // chi_1 dot = J(chi_13) chi_2  (1)
    dx(1) = half_r * std::sin(theta) * (nu(0) + nu(1));
    dx(2) = theta_dot;
    core::Mat2<S> c;
    c << S(0), coriolis_ * theta_dot, -coriolis_ * theta_dot, S(0);
    const Vec2 damped(p_.d11 * nu(0), p_.d22 * nu(1));
    const Vec2& scale = imperfections_.motor_scale;
    Vec2 torque = (p_.N * p_.KT) * scale.cwiseProduct(i);
    if (imperfections_.coulomb > S(0)) {
      for (int j = 0; j < 2; ++j)
        torque(j) -= imperfections_.coulomb * std::tanh(nu(j) / imperfections_.coulomb_speed);
    }
    dx.template segment<2>(3) = m_inverse_ * (-(c * nu) - damped - tau_d + torque);  // chi_2 dot  (1)
    dx.template segment<2>(5) =
        (u - p_.Ra * i - (p_.N * p_.KE) * scale.cwiseProduct(nu)) / p_.La;  // chi_3 dot  (1)
    return dx;
  }

  /// Advances x by T with u and tau_d held, in steps_for(T, substeps) steps of the chosen integrator.
  void step(State& x, const Vec2& u, const Vec2& tau_d, S T, int substeps, Integrator integrator) const {
    const int n = steps_for(T, substeps);
    const S h = T / S(n);
    for (int s = 0; s < n; ++s) {
      if (integrator == Integrator::kEuler) {
        x += h * derivative(x, u, tau_d);
      } else {
        const State k1 = derivative(x, u, tau_d);
        const State k2 = derivative(x + (S(0.5) * h) * k1, u, tau_d);
        const State k3 = derivative(x + (S(0.5) * h) * k2, u, tau_d);
        const State k4 = derivative(x + h * k3, u, tau_d);
        x += (h / S(6)) * (k1 + S(2) * k2 + S(2) * k3 + k4);
      }
    }
  }

  [[nodiscard]] const core::RobotParams<S>& params() const { return p_; }

  /// A step spans at most this share of the fastest time constant (measured: a voltage step on plants with
  /// La/Ra 0.1 ms and 50 ms ends 1e-11 m from a 100x finer integration after 1 s, 1e-10 m at 2.0; RK4 is
  /// stable to about 2.8 on the real axis; plant_test.cpp).
  static constexpr S kMaxStepPerTimeConstant = S(1.0);
  /// More steps than this per call are not taken (a plant that needs them is refused by the simulator).
  static constexpr int kMaxSteps = 100000;

 private:
  /// The two wheel modes of M (sum and difference, eigenvalues m11 +- m12), each a 2x2 system in (nu, i):
  /// [-d/J, N K_T/J; -N K_E/L_a, -R_a/L_a]; the largest |lambda| of the four, in closed form.
  /// With Coulomb friction the damping is bounded by its steepest slope, coulomb / coulomb_speed; the motor
  /// constants by the larger scale.
  [[nodiscard]] static S fastest_mode_rate(const core::RobotParams<S>& p, const core::Mat2<S>& m,
                                           const PlantImperfections<S>& im) {
    const S d = (p.d11 > p.d22 ? p.d11 : p.d22) + im.coulomb / im.coulomb_speed;
    const S k = im.motor_scale.maxCoeff();
    S fastest = S(0);
    for (const S J : {m(0, 0) + m(0, 1), m(0, 0) - m(0, 1)}) {
      const S a = -d / J, b = k * p.N * p.KT / J, c = -k * p.N * p.KE / p.La, e = -p.Ra / p.La;
      const S tr = a + e, det = a * e - b * c;
      const S disc = tr * tr - S(4) * det;
      // Real roots: the larger |lambda| is (|tr| + sqrt(disc)) / 2; complex: |lambda| = sqrt(det).
      const S rate = disc >= S(0) ? S(0.5) * (std::abs(tr) + std::sqrt(disc)) : std::sqrt(det);
      if (rate > fastest) fastest = rate;
    }
    return fastest;
  }

  core::RobotParams<S> p_{};
  core::Mat2<S> m_inverse_ = core::Mat2<S>::Identity();
  S coriolis_ = S(0);
  S fastest_rate_ = S(0);
  PlantImperfections<S> imperfections_{};
};

}  // namespace diffbot::sim
