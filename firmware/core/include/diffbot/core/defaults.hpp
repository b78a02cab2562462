#pragma once
/// The tuned defaults of the controller, planner and reference limits: one set, used by the firmware image,
/// the simulator and the tests alike. How they were chosen: docs/ionc_design.md.

#include "diffbot/core/ionc.hpp"
#include "diffbot/core/planner.hpp"
#include "diffbot/core/reference.hpp"

namespace diffbot::core {

template <typename S>
[[nodiscard]] IoncSettings<S> default_ionc_settings() {
  IoncSettings<S> s;
  // The baselines' tuning procedure applied to IONC (docs/controller_comparison.md, "Tuning").
  s.gains.k1 = Vec3<S>(S(0.7), S(0.7), S(0.7));
  s.gains.k2 = Vec2<S>(S(0.7), S(0.7));
  s.gains.k_lateral = S(3200);
  s.law.P = Mat2<S>::Identity();
  s.law.R = Mat2<S>::Identity() * S(0.01);
  return s;
}

template <typename S>
[[nodiscard]] PlannerSettings<S> default_planner_settings() {
  return PlannerSettings<S>{};
}

template <typename S>
[[nodiscard]] TwistLimits<S> default_twist_limits() {
  return TwistLimits<S>{};
}

}  // namespace diffbot::core
