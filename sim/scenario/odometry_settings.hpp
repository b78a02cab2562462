#pragma once
/// The firmware's odometry settings from a scenario: the encoder's counts per wheel revolution and the
/// controller's nominal r and R.

#include <cmath>
#include <string>

#include "diffbot/app/odometry.hpp"
#include "diffbot/app/vesc_drives.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {

/// The task's odometry: bus.counts_per_rev and the controller's nominal r and R. Throws ScenarioError naming
/// bus.counts_per_rev when the 16-bit encoder count cannot resolve the wheel speed limit in one period.
/// With VESC drives the counts are the tachometer's: drive.vesc.tacho_per_motor_rev x drive.vesc.gear_ratio.
template <typename S = float>
[[nodiscard]] app::OdometrySettings<S> odometry_settings(const Scenario& s) {
  const bool vesc = s.drive.protocol == app::DriveProtocol::kVesc;
  app::VescConfig link;  // the link's own product, in its float, so that odometry and link agree exactly
  link.tacho_per_motor_rev = static_cast<float>(s.drive.vesc.tacho_per_motor_rev);
  link.gear_ratio = static_cast<float>(s.drive.vesc.gear_ratio);
  const double counts =
      vesc ? static_cast<double>(app::vesc_counts_per_wheel_rev(link)) : s.bus.counts_per_rev;
  const app::OdometrySettings<S> o{static_cast<S>(counts), static_cast<S>(s.ionc.nominal.r),
                                   static_cast<S>(s.ionc.nominal.R), s.bus.sub_count};
  if (!app::odometry_settings_valid(o, static_cast<S>(s.limits.wheel_speed_max), static_cast<S>(s.T))) {
    const double per_period = counts * s.limits.wheel_speed_max * s.T / (2.0 * M_PI);
    const char* key =
        vesc ? "drive.vesc.tacho_per_motor_rev' x 'drive.vesc.gear_ratio" : "bus.counts_per_rev";
    throw ScenarioError(std::string("scenario key '") + key + "': " + std::to_string(counts) +
                        " counts per revolution give " + std::to_string(per_period) +
                        " counts per control period at reference.wheel_speed_max; the 16-bit encoder count "
                        "resolves fewer than 16384 (and needs a positive value, r and R)");
  }
  return o;
}

}  // namespace diffbot::sim
