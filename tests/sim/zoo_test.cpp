// The robot zoo: the drawn robots are physically consistent and inside the documented ranges; a small zoo
// runs deterministically, whatever the thread count, and says why a run failed.

#include "runner/zoo.hpp"

#include "runner/run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace diffbot::sim {
namespace {

TEST(Zoo, DrawnRobotsAreConsistentAndInsideTheDocumentedRanges) {
  for (const std::uint64_t seed : {1u, 2u}) {
    for (unsigned i = 0; i < 200; ++i) {
      const ZooRobot z = draw_zoo_robot(seed, i);
      const core::RobotProfile<double>& p = z.truth;
      const auto& m = p.params;
      EXPECT_EQ(core::first_invalid_field(p), core::ProfileField::kCount) << "robot " << i;
      EXPECT_EQ(m.KT, m.KE) << "SI units";
      EXPECT_GE(z.mass, 1.0);
      EXPECT_LE(z.mass, 150.0);
      EXPECT_NEAR(m.mc + 2 * m.mw, z.mass, 1e-9 * z.mass);
      EXPECT_GE(m.r, 0.03);
      EXPECT_LE(m.r, 0.2);
      EXPECT_TRUE(p.u_max == 12 || p.u_max == 24 || p.u_max == 48);
      EXPECT_GE(m.La / m.Ra, 0.2e-3 * (1 - 1e-9));
      EXPECT_LE(m.La / m.Ra, 5e-3 * (1 + 1e-9));
      // Free speed at u_max within 0.8-2.5 m/s less the damping's share (at most 5 % of the back-EMF's).
      const double v_free = m.r * core::free_wheel_speed(p);
      EXPECT_GE(v_free, 0.8 / 1.05) << "robot " << i;
      EXPECT_LE(v_free, 2.5) << "robot " << i;
      const double a_stall = m.r * core::stall_wheel_acceleration(p);
      EXPECT_NEAR(a_stall, z.stall_accel, 1e-9 * z.stall_accel);
      EXPECT_GE(a_stall, 2.0 * (1 - 1e-9));
      EXPECT_LE(a_stall, 20.0 * (1 + 1e-9));
      EXPECT_GT(z.imperfections.coulomb, 0.0);
      EXPECT_NEAR(z.imperfections.motor_scale.sum(), 2.0, 1e-12);
      EXPECT_LE(std::abs(z.imperfections.motor_scale(0) - 1.0), 0.03);
    }
  }
  EXPECT_NE(draw_zoo_robot(1, 0).truth.params.mc, draw_zoo_robot(2, 0).truth.params.mc);
  EXPECT_EQ(draw_zoo_robot(1, 7).truth.params.Ra, draw_zoo_robot(1, 7).truth.params.Ra);
}

TEST(Zoo, GeometryModeTellsOnlyRRAndTheSupplyPlusTheEncoder) {
  const ZooRobot z = draw_zoo_robot(1, 3);
  const Scenario base;
  const Scenario exact = zoo_scenario(base, z, ZooMode::kExact, ZooScenario::kPaper);
  const Scenario geometry = zoo_scenario(base, z, ZooMode::kGeometry, ZooScenario::kFast);
  const Scenario frozen = zoo_scenario(base, z, ZooMode::kGeometryNoLearn, ZooScenario::kPaper);
  EXPECT_EQ(exact.ionc.nominal.Ra, z.truth.params.Ra);
  EXPECT_EQ(geometry.plant.robot.Ra, z.truth.params.Ra);
  EXPECT_NE(geometry.ionc.nominal.Ra, z.truth.params.Ra);
  EXPECT_EQ(geometry.ionc.nominal.r, z.truth.params.r);
  EXPECT_EQ(geometry.ionc.nominal.R, z.truth.params.R);
  EXPECT_EQ(geometry.ionc.u_max, z.truth.u_max);
  EXPECT_EQ(geometry.bus.counts_per_rev, z.truth.counts_per_rev);
  EXPECT_TRUE(geometry.ionc.rhonn.learning);
  EXPECT_FALSE(frozen.ionc.rhonn.learning);
  EXPECT_DOUBLE_EQ(geometry.planner.v_nominal, 0.6 * z.truth.limits.v_max);
  // The same path per metre: the heading law's gains and bound scale with the speed.
  const double speedup = geometry.planner.v_nominal / base.planner.v_nominal;
  EXPECT_DOUBLE_EQ(geometry.planner.k_d, base.planner.k_d * speedup);
  EXPECT_DOUBLE_EQ(geometry.planner.k_o, base.planner.k_o * speedup);
  EXPECT_DOUBLE_EQ(geometry.planner.omega_max, base.planner.omega_max * speedup);
  EXPECT_EQ(exact.planner.v_nominal, base.planner.v_nominal);
  EXPECT_EQ(exact.plant.imperfections.coulomb, z.imperfections.coulomb);
}

TEST(Zoo, SmallZooIsDeterministicAcrossThreadCountsAndNamesWhyRunsFail) {
  Scenario base;
  base.references = ReferenceMode::kTruth;
  base.duration = 10;
  const ZooSpec spec{3, 5, false};
  const auto one = run_zoo(spec, base, 1);
  const auto two = run_zoo(spec, base, 2);
  ASSERT_EQ(one.size(), 3u * 2u * 9u) << "3 robots x 2 scenarios x (4 controllers x 2 modes + IONC frozen)";
  ASSERT_EQ(one.size(), two.size());
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].result.summary.tracking[0].std, two[i].result.summary.tracking[0].std) << i;
    EXPECT_EQ(one[i].verdict.reason(), two[i].verdict.reason()) << i;
    EXPECT_EQ(one[i].verdict.passed(), one[i].verdict.reason().empty()) << i;
  }
  std::vector<ZooRobot> robots;
  for (unsigned i = 0; i < spec.n; ++i) robots.push_back(draw_zoo_robot(spec.seed, i));
  const auto j = zoo_json(spec, robots, one, 0.0);
  EXPECT_EQ(j["runs"].size(), one.size());
  EXPECT_TRUE(j["runs"][0].contains("outcome"));
  EXPECT_TRUE(j["runs"][0].contains("final_faults"));
  EXPECT_TRUE(j["runs"][0].contains("why"));
  EXPECT_EQ(j["summary"].size(), 9u);
  // Every CSV row has the header's columns, whatever the reasons a run failed for.
  std::ostringstream csv;
  write_zoo_csv(csv, robots, one);
  std::istringstream lines(csv.str());
  std::string line;
  std::getline(lines, line);
  const auto columns = std::count(line.begin(), line.end(), ',');
  std::size_t rows = 0, multiple = 0;
  while (std::getline(lines, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), columns) << line;
    std::istringstream fields(line);
    std::string why;
    for (int k = 0; k <= 14; ++k) std::getline(fields, why, ',');  // robot, ..., passed, why
    multiple += why.find('+') != std::string::npos;
    ++rows;
  }
  EXPECT_EQ(rows, one.size());
  EXPECT_GT(multiple, 0u) << "some run of this zoo misses more than one bar";
}

// Robot 153 of seed 1: 138 kg, 48 V, a 48-count encoder on a 40:1 gear (0.65 mm of travel per count). On
// the counts alone its pose is a staircase, and IONC's voltage jumps by volts every tick.
TEST(Zoo, ACoarseEncodersCountIsResolvedByTheWheelSpeed) {
  const ZooRobot z = draw_zoo_robot(1, 153);
  ASSERT_LT(z.truth.counts_per_rev, 2000.0);
  Scenario base;
  base.references = ReferenceMode::kTruth;
  Scenario s = zoo_scenario(base, z, ZooMode::kExact, ZooScenario::kPaper);
  s.controller = ControllerType::kIonc;
  const RunResult resolved = run_closed_loop(s);
  s.bus.sub_count = false;
  const RunResult counts = run_closed_loop(s);
  EXPECT_LT(resolved.summary.mean_abs_du, 0.2);
  EXPECT_GT(counts.summary.mean_abs_du, 0.5) << "the bar, missed on the counts alone";
  EXPECT_TRUE(judge_zoo_run(resolved).passed()) << judge_zoo_run(resolved).reason();
}

}  // namespace
}  // namespace diffbot::sim
