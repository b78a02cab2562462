#pragma once
/// The firmware's odometry settings from a scenario: bus.counts_per_rev and the controller's nominal r and R.

#include <cmath>
#include <string>

#include "diffbot/app/odometry.hpp"
#include "runner/scenario.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {

/// The task's odometry: bus.counts_per_rev and the controller's nominal r and R. Throws ScenarioError naming
/// bus.counts_per_rev when the 16-bit encoder count cannot resolve the wheel speed limit in one period.
template <typename S = float>
[[nodiscard]] app::OdometrySettings<S> odometry_settings(const Scenario& s) {
  const app::OdometrySettings<S> o{static_cast<S>(s.bus.counts_per_rev), static_cast<S>(s.ionc.nominal.r),
                                   static_cast<S>(s.ionc.nominal.R)};
  if (!app::odometry_settings_valid(o, static_cast<S>(s.limits.wheel_speed_max), static_cast<S>(s.T))) {
    const double per_period = s.bus.counts_per_rev * s.limits.wheel_speed_max * s.T / (2.0 * M_PI);
    throw ScenarioError("scenario key 'bus.counts_per_rev': " + std::to_string(s.bus.counts_per_rev) +
                        " counts per revolution give " + std::to_string(per_period) +
                        " counts per control period at reference.wheel_speed_max; the 16-bit encoder count "
                        "resolves fewer than 16384 (and needs a positive value, r and R)");
  }
  return o;
}

}  // namespace diffbot::sim
