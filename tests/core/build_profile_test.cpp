// The board's build-time robot profile (docs/firmware.md): the header CMake generates from each shipped
// profile, completed at compile time by the firmware's own functions, equals what the host's YAML reader
// gives for the same file in every field; and the paper's profile configures the task exactly as
// TaskConfig<>{} does, so the paper image behaves as before the profile.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "diffbot/app/control_task.hpp"
#include "diffbot/app/task_profile.hpp"
#include "diffbot/config/robot_profile_file.hpp"
#include "diffbot/hal/virtual_can.hpp"
#include "diffbot/robot/shipped/geometry_only.hpp"
#include "diffbot/robot/shipped/heavy_100kg.hpp"
#include "diffbot/robot/shipped/mid_9kg.hpp"
#include "diffbot/robot/shipped/paper.hpp"
#include "diffbot/robot/shipped/small_indoor.hpp"

namespace {

using namespace diffbot;
using core::ProfileField;

struct Shipped {
  const char* stem;
  const core::GivenProfile& given;
  const core::RobotProfile<double>& robot_double;
  const core::RobotProfile<float>& robot_float;
};

const std::vector<Shipped>& shipped_profiles() {
  namespace p = robot::shipped;
  static const std::vector<Shipped> all = {
      {"paper", p::paper::kProfile, p::paper::kRobot<double>, p::paper::kRobot<float>},
      {"small_indoor", p::small_indoor::kProfile, p::small_indoor::kRobot<double>,
       p::small_indoor::kRobot<float>},
      {"mid_9kg", p::mid_9kg::kProfile, p::mid_9kg::kRobot<double>, p::mid_9kg::kRobot<float>},
      {"heavy_100kg", p::heavy_100kg::kProfile, p::heavy_100kg::kRobot<double>,
       p::heavy_100kg::kRobot<float>},
      {"geometry_only", p::geometry_only::kProfile, p::geometry_only::kRobot<double>,
       p::geometry_only::kRobot<float>},
  };
  return all;
}

std::string path_of(const Shipped& s) {
  return std::string(DIFFBOT_SOURCE_DIR) + "/firmware/profiles/" + s.stem + ".yaml";
}

TEST(BuildProfile, EveryShippedProfileCompletesAsTheHostReaderDoesInEveryField) {
  ASSERT_EQ(shipped_profiles().size(), 5u);
  for (const Shipped& s : shipped_profiles()) {
    SCOPED_TRACE(s.stem);
    const config::RobotProfileFile host = config::load_robot_profile(path_of(s));
    EXPECT_EQ(std::string(s.given.name), host.name);
    EXPECT_EQ(std::string(s.given.file), std::string("firmware/profiles/") + s.stem + ".yaml");
    EXPECT_EQ(s.given.given, host.profile.given);
    EXPECT_EQ(s.robot_double.given, host.profile.given);
    for (std::size_t i = 0; i < core::kProfileFields; ++i) {
      const auto f = static_cast<ProfileField>(i);
      SCOPED_TRACE(core::field_info(f).name);
      // Bit for bit: the compiler's reading of the literal and its constant evaluation against strtod and
      // the same functions at run time.
      EXPECT_EQ(core::profile_value(s.robot_double, f), core::profile_value(host.profile, f));
      if (host.profile.has(f)) {
        EXPECT_EQ(s.given.value[i], core::profile_value(host.profile, f));
      }
    }
  }
}

TEST(BuildProfile, TheBoardsFloatProfileIsTheSameCompletionInFloat) {
  for (const Shipped& s : shipped_profiles()) {
    SCOPED_TRACE(s.stem);
    const core::RobotProfile<float> run_time = core::complete_profile<float>(s.given);
    const config::RobotProfileFile host = config::load_robot_profile(path_of(s));
    EXPECT_EQ(s.robot_float.given, host.profile.given);
    for (std::size_t i = 0; i < core::kProfileFields; ++i) {
      const auto f = static_cast<ProfileField>(i);
      SCOPED_TRACE(core::field_info(f).name);
      const float v = core::profile_value(s.robot_float, f);
      EXPECT_EQ(v, core::profile_value(run_time, f));  // compile time = run time
      const double h = core::profile_value(host.profile, f);
      if (host.profile.has(f)) {
        EXPECT_EQ(v, static_cast<float>(h));
      } else {  // derived in float: a few roundings from the double result
        EXPECT_NEAR(v, h, 1e-6 * std::abs(h));
      }
    }
    EXPECT_EQ(core::first_invalid_field(s.robot_float), ProfileField::kCount);
  }
}

TEST(BuildProfile, EveryShippedProfileConfiguresTheBoardsTaskWithEitherDrive) {
  using Port = hal::VirtualCanPort;
  static app::ControlTask<Port, app::NativeDrives<Port>> native_task;  // large: not on the stack
  static app::ControlTask<Port, app::VescDrives<Port>> vesc_task;
  for (const Shipped& s : shipped_profiles()) {
    SCOPED_TRACE(s.stem);
    // The board's compile-time profile, and the file as diffbot-fw --robot reads it (double, then float).
    const core::RobotProfile<float> from_file =
        core::cast_profile<float>(config::load_robot_profile(path_of(s)).profile);
    EXPECT_EQ(from_file.given, s.robot_float.given);
    for (std::size_t i = 0; i < core::kProfileFields; ++i) {
      const auto f = static_cast<ProfileField>(i);
      if (!s.robot_float.has(f)) continue;
      EXPECT_EQ(core::profile_value(from_file, f), core::profile_value(s.robot_float, f));
    }
    for (const core::RobotProfile<float>* robot : {&s.robot_float, &from_file}) {
      const app::BoardConfig<float> native = app::board_config(*robot, app::DriveProtocol::kNative);
      EXPECT_TRUE(native.task.sync);
      EXPECT_EQ(native.link.protocol, app::DriveProtocol::kNative);
      EXPECT_EQ(native.task.odometry.counts_per_wheel_rev, robot->counts_per_rev);
      EXPECT_TRUE(native_task.configure(native.task));
      const app::BoardConfig<float> vesc = app::board_config(*robot, app::DriveProtocol::kVesc);
      EXPECT_FALSE(vesc.task.sync) << "VESCs send on their own timers";
      EXPECT_EQ(vesc.task.odometry.counts_per_wheel_rev, app::vesc_counts_per_wheel_rev(vesc.link.vesc));
      EXPECT_EQ(vesc.link.vesc.gear_ratio, robot->params.N);
      EXPECT_TRUE(app::vesc_config_valid(vesc.link.vesc));
      EXPECT_TRUE(vesc_task.configure(vesc.task));
    }
  }
}

TEST(BuildProfile, ThePapersProfileConfiguresTheTaskAsItsDefaults) {
  const app::TaskConfig<float> defaults{};
  app::TaskConfig<float> c{};
  app::configure_task(c, robot::shipped::paper::kRobot<float>);
  const core::RobotParams<float>& n = c.controller.nominal;
  const core::RobotParams<float>& d = defaults.controller.nominal;
  for (const auto& [a, b] : {std::pair{n.R, d.R},
                             {n.d, d.d},
                             {n.r, d.r},
                             {n.mc, d.mc},
                             {n.mw, d.mw},
                             {n.Ic, d.Ic},
                             {n.Iw, d.Iw},
                             {n.Im, d.Im},
                             {n.Ra, d.Ra},
                             {n.La, d.La},
                             {n.KE, d.KE},
                             {n.N, d.N},
                             {n.KT, d.KT},
                             {n.d11, d.d11},
                             {n.d22, d.d22}})
    EXPECT_EQ(a, b);
  EXPECT_EQ(c.controller.u_max, defaults.controller.u_max);
  for (std::size_t i = 0; i < c.controller.rhonn.ekf.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(c.controller.rhonn.ekf[i].p0, defaults.controller.rhonn.ekf[i].p0);
    EXPECT_EQ(c.controller.rhonn.ekf[i].r, defaults.controller.rhonn.ekf[i].r);
    EXPECT_EQ(c.controller.rhonn.ekf[i].q, defaults.controller.rhonn.ekf[i].q);
  }
  EXPECT_EQ(c.limits.v_max, defaults.limits.v_max);
  EXPECT_EQ(c.limits.omega_max, defaults.limits.omega_max);
  EXPECT_EQ(c.limits.wheel_speed_max, defaults.limits.wheel_speed_max);
  EXPECT_EQ(c.limits.wheel_accel_max, defaults.limits.wheel_accel_max);
  EXPECT_EQ(c.limits.r, defaults.limits.r);
  EXPECT_EQ(c.limits.R, defaults.limits.R);
  EXPECT_EQ(c.odometry.r, defaults.odometry.r);
  EXPECT_EQ(c.odometry.R, defaults.odometry.R);
  EXPECT_EQ(c.odometry.counts_per_wheel_rev, defaults.odometry.counts_per_wheel_rev);
  EXPECT_EQ(c.current_limit, defaults.current_limit);

  const app::DriveLinkConfig drive_defaults{};
  app::DriveLinkConfig drives{};
  app::configure_drives(drives, robot::shipped::paper::kRobot<float>);
  EXPECT_EQ(drives.vesc.gear_ratio, drive_defaults.vesc.gear_ratio);
  EXPECT_EQ(drives.vesc.right_sign, drive_defaults.vesc.right_sign);
  EXPECT_EQ(drives.vesc.left_sign, drive_defaults.vesc.left_sign);
}

TEST(BuildProfile, ThePapersProfileIsThePlantTheSimulatorDefaultsTo) {
  const core::RobotProfile<double>& p = robot::shipped::paper::kRobot<double>;
  EXPECT_EQ(p.u_max, 24.0);
  EXPECT_EQ(p.counts_per_rev, 4096.0 * 62.55);  // PlantDriveConfig's default
  const core::RobotParams<double> paper{};
  EXPECT_EQ(p.params.KT, paper.KT);
  EXPECT_EQ(p.params.Ic, paper.Ic);
}

}  // namespace
