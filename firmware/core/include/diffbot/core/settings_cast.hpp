#pragma once
/// Conversion of the controller's settings between scalar types, so one configuration (kept in double)
/// drives both the float32 and the double build of the core.

#include "diffbot/core/ionc.hpp"

namespace diffbot::core {

template <typename T, typename S>
[[nodiscard]] EkfSettings<T> cast_settings(const EkfSettings<S>& s) {
  return {T(s.p0), T(s.r), T(s.q), T(s.eta), T(s.trace_limit)};
}

template <typename T, typename S>
[[nodiscard]] RhonnSettings<T> cast_settings(const RhonnSettings<S>& s) {
  RhonnSettings<T> o;
  o.T = T(s.T);
  o.beta = T(s.beta);
  for (unsigned i = 0; i < o.ekf.size(); ++i) o.ekf[i] = cast_settings<T>(s.ekf[i]);
  o.known_structure = s.known_structure;
  o.learning = s.learning;
  o.random_initial_weights = s.random_initial_weights;
  o.initial_weight_bound = T(s.initial_weight_bound);
  o.weight_seed = s.weight_seed;
  return o;
}

template <typename T, typename S>
[[nodiscard]] IoncSettings<T> cast_settings(const IoncSettings<S>& s) {
  IoncSettings<T> o;
  o.T = T(s.T);
  o.nominal = s.nominal.template cast<T>();
  o.rhonn = cast_settings<T>(s.rhonn);
  o.gains.k1 = s.gains.k1.template cast<T>();
  o.gains.k2 = s.gains.k2.template cast<T>();
  o.gains.k_lateral = T(s.gains.k_lateral);
  o.law.P = s.law.P.template cast<T>();
  o.law.R = s.law.R.template cast<T>();
  o.u_max = T(s.u_max);
  o.feedforward = s.feedforward;
  o.look_ahead = s.look_ahead;
  o.twist_ahead = s.twist_ahead;
  o.input_gains = s.input_gains;
  o.predict_to_actuation = s.predict_to_actuation;
  o.structure = s.structure;
  o.current_block = s.current_block;
  o.reduced_below = T(s.reduced_below);
  o.reduced_weight = T(s.reduced_weight);
  return o;
}

template <typename T, typename S>
[[nodiscard]] TwistLimits<T> cast_settings(const TwistLimits<S>& s) {
  return {T(s.v_max), T(s.omega_max), T(s.wheel_speed_max), T(s.wheel_accel_max), T(s.r), T(s.R), s.enabled};
}

template <typename T, typename S>
[[nodiscard]] PlannerSettings<T> cast_settings(const PlannerSettings<S>& s) {
  const PosePlannerGains<T> pose{T(s.pose.gamma), T(s.pose.k), T(s.pose.h), T(s.pose.heading_tolerance)};
  return {T(s.k_d), T(s.k_o), T(s.v_nominal), T(s.kappa_v), T(s.omega_max), T(s.goal_tolerance),
          s.type,   pose};
}

}  // namespace diffbot::core
