#include "diffbot/core/pose_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace diffbot::core {
namespace {

PlannerSettings<double> pose_settings() {
  PlannerSettings<double> s;
  s.type = PlannerType::kPose;
  return s;
}

/// The unicycle in the goal frame, integrated with the planner's twist (Euler, small step), until the
/// planner latches arrival or the time runs out. Returns the final relative pose.
template <typename S>
RelativePose<S> drive(RelativePose<S> rel, const PlannerSettings<S>& s, S dt, S t_max, PosePlanner<S>& p,
                      S* v_peak = nullptr, S* omega_peak = nullptr) {
  for (S t = S(0); t < t_max && !p.arrived(); t += dt) {
    const PlannerOutput<S> out = p.update(rel, s);
    if (v_peak) *v_peak = std::fmax(*v_peak, std::fabs(out.twist.v));
    if (omega_peak) *omega_peak = std::fmax(*omega_peak, std::fabs(out.twist.omega));
    rel.x += out.twist.v * std::cos(rel.theta) * dt;
    rel.y += out.twist.v * std::sin(rel.theta) * dt;
    rel.theta = wrap_angle(rel.theta + out.twist.omega * dt);
  }
  return rel;
}

TEST(PosePlanner, PolarErrorIsDistanceAndBearingsToTheGoal) {
  // Behind the goal on its axis, facing it: the goal is straight ahead.
  const PolarError<double> ahead = polar_error<double>({-2.0, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(ahead.e, 2.0);
  EXPECT_NEAR(ahead.theta, 0.0, 1e-12);
  EXPECT_NEAR(ahead.alpha, 0.0, 1e-12);
  // Left of the goal, facing along the goal heading: the goal is to the right (negative alpha).
  const PolarError<double> left = polar_error<double>({0.0, 1.0, 0.0});
  EXPECT_NEAR(left.theta, -kPi<double> / 2, 1e-12);
  EXPECT_NEAR(left.alpha, -kPi<double> / 2, 1e-12);
}

TEST(PosePlanner, SincIsContinuousAtZero) {
  EXPECT_DOUBLE_EQ(sinc(0.0), 1.0);
  EXPECT_NEAR(sinc(0.99e-4), std::sin(0.99e-4) / 0.99e-4, 1e-15);
  EXPECT_NEAR(sinc(0.5), std::sin(0.5) / 0.5, 1e-15);
}

TEST(PosePlanner, LyapunovFunctionDecreasesUnderTheUnboundedLaw) {
  // dV/dt = -gamma e^2 cos^2(alpha) - k alpha^2 along the two laws, checked by finite differences.
  const PosePlannerGains<double> g;
  for (const RelativePose<double> rel0 :
       {RelativePose<double>{-2.0, 1.0, 0.3}, RelativePose<double>{1.0, -0.5, 2.0},
        RelativePose<double>{0.5, 0.5, -1.0}}) {
    auto lyapunov = [&](const RelativePose<double>& r) {
      const PolarError<double> p = polar_error(r);
      return 0.5 * (p.e * p.e + p.alpha * p.alpha + g.h * p.theta * p.theta);
    };
    const PolarError<double> p = polar_error(rel0);
    const double v = polar_speed(p, g.gamma);
    const double w = polar_turn_rate(p, g.gamma, g.k, g.h);
    const double dt = 1e-6;
    RelativePose<double> r1 = rel0;
    r1.x += v * std::cos(rel0.theta) * dt;
    r1.y += v * std::sin(rel0.theta) * dt;
    r1.theta += w * dt;
    const double rate = (lyapunov(r1) - lyapunov(rel0)) / dt;
    const double expected =
        -g.gamma * p.e * p.e * std::cos(p.alpha) * std::cos(p.alpha) - g.k * p.alpha * p.alpha;
    EXPECT_NEAR(rate, expected, 1e-4);
    EXPECT_LT(rate, 0.0);
  }
}

TEST(PosePlanner, ReachesTheGoalFromManyStartPosesWithinTheBounds) {
  const PlannerSettings<double> s = pose_settings();
  for (int i = 0; i < 8; ++i) {
    for (int j = 0; j < 8; ++j) {
      const double bearing = 2.0 * kPi<double> * i / 8.0;
      const double heading = wrap_angle(2.0 * kPi<double> * j / 8.0 + 0.1);
      const double r = 0.3 + 0.5 * (i + j) / 7.0;
      PosePlanner<double> p;
      double v_peak = 0.0, omega_peak = 0.0;
      const auto end = drive<double>({r * std::cos(bearing), r * std::sin(bearing), heading}, s, 0.01, 120.0,
                                     p, &v_peak, &omega_peak);
      ASSERT_TRUE(p.arrived()) << "start bearing " << bearing << " heading " << heading;
      EXPECT_LE(std::hypot(end.x, end.y), s.goal_tolerance + 0.01 * s.v_nominal);
      EXPECT_LE(std::fabs(end.theta), s.pose.heading_tolerance + 0.01 * s.omega_max);
      EXPECT_LE(v_peak, s.v_nominal);
      EXPECT_LE(omega_peak, s.omega_max);
    }
  }
}

TEST(PosePlanner, CruisesAtTheNominalSpeedFarAway) {
  PosePlanner<double> p;
  const PlannerSettings<double> s = pose_settings();
  const auto far = p.update({-3.0, 0.0, 0.0}, s);
  EXPECT_DOUBLE_EQ(far.twist.v, s.v_nominal);
  EXPECT_NEAR(far.twist.omega, 0.0, 1e-12);
  EXPECT_EQ(far.phase, PlannerPhase::kCruise);
  const auto behind = p.update({3.0, 0.0, 0.0}, s);  // past the goal, facing away: it backs up
  EXPECT_LT(behind.twist.v, 0.0);
}

TEST(PosePlanner, ArrivalNeedsBothToleranceAndLatches) {
  PosePlanner<double> p;
  const PlannerSettings<double> s = pose_settings();
  const auto turned = p.update({0.0, 0.0, 0.5}, s);  // on the goal, heading off
  EXPECT_NE(turned.phase, PlannerPhase::kArrived);
  EXPECT_DOUBLE_EQ(turned.twist.v, 0.0);  // turns in place, the polar angles are undefined there
  EXPECT_LT(turned.twist.omega, 0.0);
  EXPECT_FALSE(p.arrived());
  const auto there = p.update({0.001, 0.0, 0.001}, s);
  EXPECT_EQ(there.phase, PlannerPhase::kArrived);
  EXPECT_TRUE(p.arrived());
  const auto later = p.update({-1.0, 0.5, 0.3}, s);  // latched: stays stopped
  EXPECT_EQ(later.phase, PlannerPhase::kArrived);
  EXPECT_DOUBLE_EQ(later.twist.v, 0.0);
  EXPECT_DOUBLE_EQ(later.twist.omega, 0.0);
  p.reset();
  EXPECT_NE(p.update({-1.0, 0.5, 0.3}, s).phase, PlannerPhase::kArrived);
}

TEST(PosePlanner, NonFiniteInputStops) {
  PosePlanner<double> p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const RelativePose<double> bad :
       {RelativePose<double>{nan, 0.0, 0.0}, RelativePose<double>{0.0, inf, 0.0},
        RelativePose<double>{-1.0, 0.0, nan}}) {
    const auto out = p.update(bad, pose_settings());
    EXPECT_DOUBLE_EQ(out.twist.v, 0.0);
    EXPECT_DOUBLE_EQ(out.twist.omega, 0.0);
    EXPECT_FALSE(p.arrived());
  }
}

TEST(PosePlanner, ConvergesInFloat) {
  PlannerSettings<float> s;
  s.type = PlannerType::kPose;
  PosePlanner<float> p;
  const auto end = drive<float>({-2.0f, 1.5f, 2.0f}, s, 0.01f, 120.0f, p);
  ASSERT_TRUE(p.arrived());
  EXPECT_LE(std::hypot(end.x, end.y), s.goal_tolerance + 0.01f * s.v_nominal);
}

TEST(SelectedPlanner, RunsThePlannerTheSettingsName) {
  PlannerSettings<double> paper;
  PlannerSettings<double> pose = pose_settings();
  const RelativePose<double> rel{-2.0, 0.1, 0.05};  // neither planner saturates omega
  SelectedPlanner<double> selected;
  KinematicPlanner<double> k;
  PosePlanner<double> q;
  const auto a = selected.update(rel, paper);
  const auto b = k.update(rel, paper);
  EXPECT_DOUBLE_EQ(a.twist.v, b.twist.v);
  EXPECT_DOUBLE_EQ(a.twist.omega, b.twist.omega);
  const auto c = selected.update(rel, pose);
  const auto d = q.update(rel, pose);
  EXPECT_DOUBLE_EQ(c.twist.v, d.twist.v);
  EXPECT_DOUBLE_EQ(c.twist.omega, d.twist.omega);
  EXPECT_NE(a.twist.omega, c.twist.omega);
  // The paper planner stops at the goal's normal line; the pose planner does not.
  EXPECT_TRUE(selected.update({0.1, 0.5, 0.0}, paper).phase == PlannerPhase::kArrived);
  EXPECT_TRUE(selected.arrived());
  EXPECT_NE(selected.update({0.1, 0.5, 0.0}, pose).phase, PlannerPhase::kArrived);
  EXPECT_FALSE(selected.arrived());
}

}  // namespace
}  // namespace diffbot::core
