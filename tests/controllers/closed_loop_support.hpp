#pragma once
// Closed-loop runs of the paper scenario for the controller tests.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "runner/metrics.hpp"
#include "runner/run.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim::test {

/// A controller input at rest at the origin: IoncInput leaves its reference window uninitialised (Eigen).
template <typename S>
core::IoncInput<S> input_at_rest() {
  core::IoncInput<S> in;
  for (auto& r : in.reference) r.setZero();
  return in;
}

inline Scenario scenario(const std::string& controller, const std::vector<std::string>& overrides = {}) {
  Scenario s;
  s.references = ReferenceMode::kTruth;  // the controllers' own tracking, as Table 1 runs it
  set_scenario_key(s, "controller.type", controller);
  for (const auto& o : overrides) apply_override(s, o);
  return s;
}

inline RunSummary run(const std::string& controller, const std::vector<std::string>& overrides = {}) {
  const Scenario s = scenario(controller, overrides);
  return run_closed_loop(s).summary;
}

inline RunSummary run_bus(const std::string& controller, const std::vector<std::string>& overrides = {}) {
  const Scenario s = scenario(controller, overrides);
  return run_virtual_bus(s).summary;
}

/// The smoothness bars (saturated on < 1 % of the ticks, mean |du| <= du_max, 0.5 V for IONC) and arrival
/// at the goal.
inline void expect_smooth_and_arrives(const RunSummary& m, const char* what, double du_max = 0.5) {
  EXPECT_LT(m.saturation_fraction, 0.01) << what;
  EXPECT_LE(m.mean_abs_du, du_max) << what;
  EXPECT_LE(m.goal_error, 0.02) << what;
  for (unsigned a = 0; a < 3; ++a) EXPECT_TRUE(std::isfinite(m.tracking[a].std)) << what;
}

/// sigma and |mean| of every axis below the given bounds (x, y [m], theta [rad]).
inline void expect_tracking_within(const RunSummary& m, const std::array<double, 3>& sigma,
                                   const std::array<double, 3>& mean, const char* what) {
  for (unsigned a = 0; a < 3; ++a) {
    EXPECT_LE(m.tracking[a].std, sigma[a]) << what << " axis " << a;
    EXPECT_LE(std::abs(m.tracking[a].mean), mean[a]) << what << " axis " << a;
  }
}

/// 5 % relative, or 1 um / 1 urad absolute: below that the float32 pose (about 4 m, one ulp is 0.24 um)
/// cannot resolve the error.
inline void expect_float_within_five_percent(const RunSummary& d, const RunSummary& f) {
  for (unsigned a = 0; a < 3; ++a) {
    EXPECT_NEAR(f.tracking[a].std, d.tracking[a].std, std::max(0.05 * d.tracking[a].std, 1e-6))
        << "axis " << a;
    EXPECT_NEAR(f.tracking[a].rmse, d.tracking[a].rmse, std::max(0.05 * d.tracking[a].rmse, 1e-6))
        << "axis " << a;
  }
}

}  // namespace diffbot::sim::test
