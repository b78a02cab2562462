// Robot profiles: the core's field table, defaults and derived limits, the YAML reader's refusals, the
// shipped profiles, and --robot / --plant in a scenario.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "diffbot/config/robot_profile_file.hpp"
#include "diffbot/core/defaults.hpp"
#include "diffbot/core/ionc_tuning.hpp"
#include "diffbot/core/robot_profile.hpp"
#include "runner/run.hpp"
#include "scenario/robot_profiles.hpp"

namespace diffbot::config {
namespace {

using core::ProfileField;

std::string profiles_dir() { return std::string(DIFFBOT_SOURCE_DIR) + "/firmware/profiles"; }

/// Writes `text` to a file of the test's own and returns its path.
std::string write_profile(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "diffbot_profile_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / (name + ".yaml")).string();
  std::ofstream(path) << text;
  return path;
}

std::string error_of(const std::string& name, const std::string& text) {
  try {
    (void)load_robot_profile(write_profile(name, text));
  } catch (const YamlFileError& e) {
    return e.what();
  }
  return "(accepted)";
}

const char* kGeometry = "schema: 1\nrobot:\n  r: 0.1\n  R: 0.2\n  u_max: 12\n";

TEST(RobotProfile, FieldTableNamesEveryFieldOnceAndFindsItByName) {
  for (std::size_t i = 0; i < core::kProfileFields; ++i) {
    const auto f = static_cast<ProfileField>(i);
    EXPECT_EQ(core::profile_field(core::field_info(f).name), f) << core::field_info(f).name;
  }
  EXPECT_EQ(core::profile_field("no_such"), ProfileField::kCount);
  EXPECT_EQ(core::profile_field("R"), ProfileField::kR);
  EXPECT_EQ(core::profile_field("r"), ProfileField::kRadius);
}

TEST(RobotProfile, GeometryDefaultsMeetTheirDesignPointAndAreValid) {
  const auto p = core::geometry_defaults(0.05, 0.15, 24.0);
  EXPECT_EQ(core::first_invalid_field(p), ProfileField::kCount);
  EXPECT_TRUE(p.has(ProfileField::kRadius) && p.has(ProfileField::kR) && p.has(ProfileField::kUMax));
  EXPECT_FALSE(p.has(ProfileField::kMc));
  EXPECT_DOUBLE_EQ(p.params.KT, p.params.KE);
  // Free speed 1.5 m/s less the damping's share (2 % of the back-EMF's).
  EXPECT_NEAR(p.params.r * core::free_wheel_speed(p), 1.5 / 1.02, 1e-9);
  EXPECT_NEAR(p.params.La / p.params.Ra, 1e-3, 1e-12);
  EXPECT_NEAR(p.params.mc + 2 * p.params.mw, 10.0, 1e-12);
}

TEST(RobotProfile, DerivedLimitsFollowTheMotorsAndKeepGivenOnes) {
  auto p = core::geometry_defaults(0.1, 0.2, 12.0);
  core::derive_limits(p);
  const double nu_free = core::free_wheel_speed(p);
  EXPECT_NEAR(p.limits.wheel_speed_max, 0.6 * nu_free, 1e-12);
  EXPECT_NEAR(p.limits.v_max, 0.75 * 0.1 * 0.6 * nu_free, 1e-12);
  EXPECT_NEAR(p.limits.omega_max, 0.5 * 0.1 * 0.6 * nu_free / 0.2, 1e-12);
  // Motors the profile does not describe accelerate as the weakest plausible ones: 2 m/s^2 at stall, not
  // the defaults' 6.3.
  EXPECT_NEAR(p.limits.wheel_accel_max, 0.5 * core::stall_wheel_acceleration(p) * 2.0 / 6.3, 1e-12);
  p.limits.v_max = 0.3;
  p.mark(ProfileField::kVMax);
  core::derive_limits(p);
  EXPECT_EQ(p.limits.v_max, 0.3);
  // Given R_a and K_T, the stall acceleration is the motors' own.
  p.mark(ProfileField::kRa);
  core::derive_limits(p);
  EXPECT_NEAR(p.limits.wheel_accel_max, 0.5 * core::stall_wheel_acceleration(p) * 2.0 / 6.3, 1e-12);
  p.mark(ProfileField::kKT);
  core::derive_limits(p);
  EXPECT_NEAR(p.limits.wheel_accel_max, 0.5 * core::stall_wheel_acceleration(p), 1e-12);
}

TEST(RobotProfile, ThePapersProfileIsTheDefaultRobotAndTheDefaultLimits) {
  const RobotProfileFile f = load_robot_profile(profiles_dir() + "/paper.yaml");
  const core::RobotParams<double> paper;
  const auto& p = f.profile.params;
  for (const auto& [a, b] : {std::pair{p.R, paper.R},
                             {p.d, paper.d},
                             {p.r, paper.r},
                             {p.mc, paper.mc},
                             {p.mw, paper.mw},
                             {p.Ic, paper.Ic},
                             {p.Iw, paper.Iw},
                             {p.Im, paper.Im},
                             {p.Ra, paper.Ra},
                             {p.La, paper.La},
                             {p.KE, paper.KE},
                             {p.N, paper.N},
                             {p.KT, paper.KT},
                             {p.d11, paper.d11},
                             {p.d22, paper.d22}})
    EXPECT_EQ(a, b);
  const auto lim = core::default_twist_limits<double>();
  EXPECT_EQ(f.profile.limits.v_max, lim.v_max);
  EXPECT_EQ(f.profile.limits.omega_max, lim.omega_max);
  EXPECT_EQ(f.profile.limits.wheel_speed_max, lim.wheel_speed_max);
  EXPECT_EQ(f.profile.limits.wheel_accel_max, lim.wheel_accel_max);
  EXPECT_EQ(f.name, "paper");
}

TEST(RobotProfile, EveryShippedProfileLoadsAndWritesBackExactly) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(profiles_dir())) {
    if (e.path().extension() != ".yaml") continue;
    ++n;
    const RobotProfileFile f = load_robot_profile(e.path().string());
    const RobotProfileFile back = load_robot_profile(write_profile("back_" + f.name, robot_profile_yaml(f)));
    for (std::size_t i = 0; i < core::kProfileFields; ++i) {
      const auto field = static_cast<ProfileField>(i);
      EXPECT_EQ(core::profile_value(back.profile, field), core::profile_value(f.profile, field))
          << e.path() << " " << core::field_info(field).name;
    }
  }
  EXPECT_GE(n, 4) << "the paper's robot and at least three others";
}

TEST(RobotProfile, GeometryOnlyProfileMarksOnlyItsThreeFields) {
  const RobotProfileFile f = load_robot_profile(write_profile("geometry", kGeometry));
  EXPECT_EQ(f.profile.given, (1u << unsigned(ProfileField::kRadius)) | (1u << unsigned(ProfileField::kR)) |
                                 (1u << unsigned(ProfileField::kUMax)));
  EXPECT_EQ(f.profile.params.r, 0.1);
  EXPECT_EQ(f.name, "geometry");
}

TEST(RobotProfile, BadProfilesAreRefusedInOneLineNamingTheKeyAndItsRange) {
  const std::string missing = error_of("missing", "schema: 1\nrobot:\n  r: 0.1\n  u_max: 12\n");
  EXPECT_NE(missing.find("robot.R is missing: the half track (wheel to robot centre) in [0.02, 5] m"),
            std::string::npos)
      << missing;
  const std::string negative = error_of("negative", std::string(kGeometry) + "  mc: -3\n");
  EXPECT_NE(negative.find("negative.yaml:6: robot.mc = -3 is out of range: the body mass in [0.1, 2000] kg"),
            std::string::npos)
      << negative;
  const std::string zero_la = error_of("zero_la", std::string(kGeometry) + "  La: 0\n");
  EXPECT_NE(zero_la.find("robot.La = 0 is out of range: the armature inductance in [1e-06, 10] H"),
            std::string::npos)
      << zero_la;
  const std::string text = error_of("text", std::string(kGeometry) + "  Ra: two ohms\n");
  EXPECT_NE(text.find("robot.Ra = 'two ohms' is not a number: the armature resistance in [0.001, 1000] Ohm"),
            std::string::npos)
      << text;
  const std::string unknown = error_of("unknown", std::string(kGeometry) + "  wheel_diameter: 0.2\n");
  EXPECT_NE(unknown.find("unknown.yaml:6: unknown key 'robot.wheel_diameter'"), std::string::npos) << unknown;
  const std::string twice = error_of("twice", std::string(kGeometry) + "  r: 0.2\n");
  EXPECT_NE(twice.find("twice.yaml:6: key 'robot.r' given twice (first on line 3)"), std::string::npos)
      << twice;
  const std::string sign = error_of("sign", std::string(kGeometry) + "  left_sign: 0.5\n");
  EXPECT_NE(sign.find("robot.left_sign = 0.5 is out of range"), std::string::npos) << sign;
  const std::string schema = error_of("schema", "schema: 2\nrobot:\n  r: 0.1\n  R: 0.2\n  u_max: 12\n");
  EXPECT_NE(schema.find("reads robot profiles of schema 1"), std::string::npos) << schema;
  const std::string no_schema = error_of("no_schema", "robot:\n  r: 0.1\n  R: 0.2\n  u_max: 12\n");
  EXPECT_NE(no_schema.find("schema is missing"), std::string::npos) << no_schema;
  const std::string top = error_of("top", std::string(kGeometry) + "colour: red\n");
  EXPECT_NE(top.find("unknown key 'colour'"), std::string::npos) << top;
  for (const std::string& e :
       {missing, negative, zero_la, text, unknown, twice, sign, schema, no_schema, top})
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
}

}  // namespace
}  // namespace diffbot::config

namespace diffbot::sim {
namespace {

TEST(RobotProfileScenario, RobotSetsWhatTheFirmwareBelievesAndPlantTheSimulatedRobot) {
  const auto robot =
      config::load_robot_profile(std::string(DIFFBOT_SOURCE_DIR) + "/firmware/profiles/mid_9kg.yaml");
  const auto plant =
      config::load_robot_profile(std::string(DIFFBOT_SOURCE_DIR) + "/firmware/profiles/heavy_100kg.yaml");
  Scenario s;
  apply_robot_profile(s, robot.profile);
  apply_plant_profile(s, plant.profile);
  EXPECT_EQ(s.ionc.nominal.mc, 8.0);
  EXPECT_EQ(s.ionc.u_max, 12.0);
  EXPECT_EQ(s.bus.counts_per_rev, 76600.0);
  EXPECT_EQ(s.drive.vesc.gear_ratio, 38.3);
  EXPECT_EQ(s.limits.v_max, robot.profile.limits.v_max);
  EXPECT_EQ(s.plant.robot.mc, 90.0);
  EXPECT_EQ(s.plant.u_max, 48.0);
  EXPECT_EQ(s.drive.vesc.vin, 48.0);
}

TEST(RobotProfileScenario, ThePapersProfileRunsThePaperScenarioBitForBit) {
  Scenario base;
  base.references = ReferenceMode::kTruth;
  base.duration = 5;
  Scenario with = base;
  const auto paper =
      config::load_robot_profile(std::string(DIFFBOT_SOURCE_DIR) + "/firmware/profiles/paper.yaml");
  apply_robot_profile(with, paper.profile);
  apply_plant_profile(with, paper.profile);
  const RunSummary a = run_closed_loop(base).summary;
  const RunSummary b = run_closed_loop(with).summary;
  for (unsigned k = 0; k < 3; ++k) EXPECT_EQ(a.tracking[k].std, b.tracking[k].std) << k;
  EXPECT_EQ(a.goal_error, b.goal_error);
}

TEST(RobotProfileScenario, FastArmaturesRunTheReducedCurrentBlockAndTrackTheirOwnProfile) {
  // small_indoor: La/Ra = 0.5 ms against T = 10 ms. With the paper's three blocks IONC missed the theta bar
  // (sigma 1.5e-2 rad); the reduced block meets the tracking bars.
  const auto small =
      config::load_robot_profile(std::string(DIFFBOT_SOURCE_DIR) + "/firmware/profiles/small_indoor.yaml");
  Scenario s;
  s.references = ReferenceMode::kTruth;
  apply_robot_profile(s, small.profile);
  apply_plant_profile(s, small.profile);
  EXPECT_TRUE(
      core::uses_reduced_current_block(s.ionc.current_block, s.ionc.nominal, s.T, s.ionc.reduced_below));
  const RunSummary reduced = run_closed_loop(s).summary;
  for (unsigned k = 0; k < 3; ++k) {
    EXPECT_LE(reduced.tracking[k].std, 0.004) << k;
    EXPECT_LE(std::abs(reduced.tracking[k].mean), 0.001) << k;
  }
  EXPECT_LT(reduced.saturation_fraction, 0.01);
  EXPECT_LT(reduced.goal_error, 0.02);
  s.ionc.current_block = core::CurrentBlock::kFull;
  const RunSummary full = run_closed_loop(s).summary;
  EXPECT_GT(full.tracking[2].std, 5 * reduced.tracking[2].std) << "the full block on a fast armature";
  // The paper's robot (La/Ra = 19 ms) keeps the three blocks.
  const Scenario paper;
  EXPECT_FALSE(core::uses_reduced_current_block(paper.ionc.current_block, paper.ionc.nominal, paper.T,
                                                paper.ionc.reduced_below));
}

TEST(RobotProfileScenario, IdentifierNoiseScalesWithTheOdometryQuantumAndLeavesThePapersAlone) {
  const auto mid =
      config::load_robot_profile(std::string(DIFFBOT_SOURCE_DIR) + "/firmware/profiles/mid_9kg.yaml");
  const auto paper =
      config::load_robot_profile(std::string(DIFFBOT_SOURCE_DIR) + "/firmware/profiles/paper.yaml");
  Scenario a, b;
  apply_robot_profile(a, paper.profile);
  apply_robot_profile(b, mid.profile);
  const Scenario defaults;
  const double ratio = core::odometry_quantum(mid.profile) / core::paper_odometry_quantum<double>();
  for (unsigned i = 0; i < 3; ++i) {
    EXPECT_EQ(a.ionc.rhonn.ekf[i].r, defaults.ionc.rhonn.ekf[i].r);
    EXPECT_NEAR(b.ionc.rhonn.ekf[i].r, defaults.ionc.rhonn.ekf[i].r * ratio * ratio,
                1e-9 * b.ionc.rhonn.ekf[i].r);
  }
  EXPECT_EQ(b.ionc.rhonn.ekf[3].r, defaults.ionc.rhonn.ekf[3].r) << "only the pose neurons";
}

}  // namespace
}  // namespace diffbot::sim
