#include "diffbot/app/divergence.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "diffbot/app/supervisor.hpp"

namespace diffbot::app {
namespace {

using V = core::Vec3<float>;
constexpr float kT = 0.01f;

TEST(DivergenceMonitor, RatioIsTheLargerOfThePositionAndHeadingShares) {
  const DivergenceSettings<float> s{0.5f, 1.0f, 0.5f, true};
  EXPECT_FLOAT_EQ(DivergenceMonitor<float>::ratio(V(0.3f, 0.4f, 0.0f), V::Zero(), s), 1.0f);
  EXPECT_FLOAT_EQ(DivergenceMonitor<float>::ratio(V(0.1f, 0.0f, 0.8f), V::Zero(), s), 0.8f);
  // The heading error wraps: 2 pi - 0.1 rad is 0.1 rad away.
  EXPECT_NEAR(DivergenceMonitor<float>::ratio(V(0.0f, 0.0f, 6.1831853f), V::Zero(), s), 0.1f, 1e-4f);
}

TEST(DivergenceMonitor, TripsOnlyAfterTheErrorStaysBeyondItsBoundForTheHoldTime) {
  const DivergenceSettings<float> s{0.5f, 1.0f, 0.5f, true};
  DivergenceMonitor<float> m;
  const V far(0.6f, 0.0f, 0.0f);
  for (int k = 0; k < 49; ++k) ASSERT_FALSE(m.update(far, V::Zero(), s, kT)) << k;
  // Back inside for one tick: the hold starts again.
  EXPECT_FALSE(m.update(V(0.1f, 0.0f, 0.0f), V::Zero(), s, kT));
  for (int k = 0; k < 49; ++k) ASSERT_FALSE(m.update(far, V::Zero(), s, kT)) << k;
  EXPECT_TRUE(m.update(far, V::Zero(), s, kT)) << "the 50th tick of 10 ms beyond: 0.5 s";
  EXPECT_TRUE(m.update(V::Zero(), V::Zero(), s, kT)) << "latched until reset";
  EXPECT_NEAR(m.peak(), 1.2f, 1e-6f);
  m.reset();
  EXPECT_FALSE(m.tripped());
  EXPECT_NEAR(m.peak(), 1.2f, 1e-6f) << "the peak is the run's";
}

TEST(DivergenceMonitor, ANonFiniteErrorCountsAsBeyondAndDisabledNeverTrips) {
  DivergenceSettings<float> s{0.5f, 1.0f, 0.0f, true};
  DivergenceMonitor<float> m;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_TRUE(m.update(V(nan, 0.0f, 0.0f), V::Zero(), s, kT));
  s.enabled = false;
  DivergenceMonitor<float> off;
  for (int k = 0; k < 500; ++k) ASSERT_FALSE(off.update(V(5.0f, 0.0f, 3.0f), V::Zero(), s, kT));
  EXPECT_GT(off.peak(), 9.9f) << "measured even when it may not trip";
}

TEST(DivergenceMonitor, SettingsMustBePositiveAndFinite) {
  EXPECT_TRUE(divergence_settings_valid(DivergenceSettings<float>{}));
  EXPECT_FALSE(divergence_settings_valid(DivergenceSettings<float>{0.0f, 1.0f, 0.5f, true}));
  EXPECT_FALSE(divergence_settings_valid(DivergenceSettings<float>{0.5f, -1.0f, 0.5f, true}));
  EXPECT_FALSE(divergence_settings_valid(
      DivergenceSettings<float>{0.5f, 1.0f, std::numeric_limits<float>::infinity(), true}));
}

TEST(Supervisor, DivergenceWhileRunningLatchesAndTurnsTheMotorsOff) {
  SupervisorInputs in;
  in.reference_fresh = true;
  in.feedback_fresh = true;
  in.diverged = true;
  const SupervisorResult r = supervise(SupervisorState{State::kRunning, kFaultNone}, in);
  EXPECT_EQ(r.next.state, State::kFault);
  EXPECT_EQ(r.next.faults, kFaultDivergence);
  EXPECT_EQ(actuation(r.next), Actuation::kOff);
  // Cleared once the monitor is reset (motors off), and back to idle: the next enable resets the controller.
  in.diverged = false;
  in.command = Command::kClearFaults;
  const SupervisorResult c = supervise(r.next, in);
  EXPECT_EQ(c.next.state, State::kIdle);
  EXPECT_EQ(c.next.faults, kFaultNone);
}

}  // namespace
}  // namespace diffbot::app
