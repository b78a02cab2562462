#pragma once
/// The robot zoo (diffbot-sim --zoo N): N robots drawn from realistic ranges, every controller on each, told
/// the exact profile or only the geometry, on two scenarios; pass rates against the tracking bars of
/// SPEC section 8. docs/robot_zoo.md.
///
/// Determinism: robot i draws from its own generator seeded by (zoo seed, i); runs are independent jobs, so
/// results do not depend on the thread count.

#include <cstdint>
#include <functional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "diffbot/core/robot_profile.hpp"
#include "plant/plant_model.hpp"
#include "runner/run.hpp"
#include "scenario/controller_dispatch.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// A drawn robot: its true profile, what model (1) does not have, and the design figures it was drawn from.
struct ZooRobot {
  unsigned index = 0;
  core::RobotProfile<double> truth{};
  PlantImperfections<double> imperfections{};
  double mass = 0.0;         ///< total [kg]
  double free_speed = 0.0;   ///< at u_max [m/s]
  double stall_accel = 0.0;  ///< straight ahead at u_max [m/s^2]
  double tau_e = 0.0;        ///< La / Ra [s]
};

/// Robot `index` of the zoo with this seed (docs/robot_zoo.md lists the ranges).
[[nodiscard]] ZooRobot draw_zoo_robot(std::uint64_t seed, unsigned index);

/// What the controller is told.
enum class ZooMode {
  kExact,            ///< the true profile (without the friction and mismatch model (1) does not have)
  kGeometry,         ///< r, R, u_max and the encoder resolution; the rest geometry_defaults()
  kGeometryNoLearn,  ///< the same with the identifier's learning off (IONC only)
};
[[nodiscard]] const char* to_string(ZooMode m);

/// The two scenarios per robot: the paper's, and the paper's at 60 % of the robot's own speed limit.
enum class ZooScenario { kPaper, kFast };
[[nodiscard]] const char* to_string(ZooScenario z);

/// The tracking bars of SPEC section 8, and why a run missed them.
struct ZooVerdict {
  bool stopped = false;     ///< never enabled, or ended in a fault or an e-stop
  bool non_finite = false;  ///< a NaN/Inf figure or input the controller rejected
  bool sigma = false;       ///< sigma of x, y or theta above 0.004
  bool mean = false;        ///< |mean| of x, y or theta above 0.001
  bool saturation = false;  ///< saturated on 1 % of the ticks or more
  bool smoothness = false;  ///< mean |du| above 0.5 V
  bool goal = false;        ///< ended 2 cm or more from the goal
  bool drive_off = false;   ///< more than 0.5 m from the goal without a fault
  [[nodiscard]] bool passed() const {
    return !(stopped || non_finite || sigma || mean || saturation || smoothness || goal);
  }
  [[nodiscard]] std::string reason() const;
};
[[nodiscard]] ZooVerdict judge_zoo_run(const RunResult& r);

struct ZooRun {
  unsigned robot = 0;
  ZooMode mode = ZooMode::kExact;
  ZooScenario scenario = ZooScenario::kPaper;
  ControllerType controller = ControllerType::kIonc;
  RunResult result{};
  ZooVerdict verdict{};
};

struct ZooSpec {
  unsigned n = 20;
  std::uint64_t seed = 1;
  bool bus = false;  ///< over the virtual bus instead of in process
};

/// The scenario of one run: `base` with the robot as the plant and the controller told what `mode` says.
[[nodiscard]] Scenario zoo_scenario(const Scenario& base, const ZooRobot& robot, ZooMode mode, ZooScenario z);

/// Every run of the zoo on `threads` threads; `progress` after each run (serialised) with (done, total).
[[nodiscard]] std::vector<ZooRun> run_zoo(const ZooSpec& spec, const Scenario& base, unsigned threads,
                                          const std::function<void(std::size_t, std::size_t)>& progress = {});

/// Pass rates per controller and mode, sigma quantiles, saturation, IONC against PI, every run.
[[nodiscard]] nlohmann::ordered_json zoo_json(const ZooSpec& spec, const std::vector<ZooRobot>& robots,
                                              const std::vector<ZooRun>& runs, double seconds);
void write_zoo_csv(std::ostream& out, const std::vector<ZooRobot>& robots, const std::vector<ZooRun>& runs);
void print_zoo_table(std::ostream& out, const ZooSpec& spec, const std::vector<ZooRun>& runs, double seconds);

/// diffbot-sim --zoo: returns the exit code (0; 2 on a file that cannot be written).
int run_zoo_command(const Scenario& base, const ZooSpec& spec, unsigned threads, const std::string& csv_path,
                    const std::string& json_path);

}  // namespace diffbot::sim
