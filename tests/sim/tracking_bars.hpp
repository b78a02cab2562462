#pragma once
// The tracking and smoothness bars the closed loop must meet, shared by the closed-loop test suites.

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "runner/metrics.hpp"

namespace diffbot::sim {

/// sigma <= 0.004 and |mean| <= 0.001 on x, y and theta, each times `tracking_scale` (a faulted bus is
/// held to twice the bars); saturation < 1 %; mean |du| <= 0.5 V.
inline void expect_tracking_bars(const RunSummary& m, const std::string& what, double tracking_scale = 1.0) {
  for (unsigned a = 0; a < 3; ++a) {
    EXPECT_LE(m.tracking[a].std, tracking_scale * 0.004) << what << " axis " << a;
    EXPECT_LE(std::abs(m.tracking[a].mean), tracking_scale * 0.001) << what << " axis " << a;
  }
  EXPECT_LT(m.saturation_fraction, 0.01) << what;
  EXPECT_LE(m.mean_abs_du, 0.5) << what;
}

}  // namespace diffbot::sim
