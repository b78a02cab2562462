#pragma once
/// A closed-loop scenario: plant, controller, planner, reference limits, sensors and disturbances.
/// Defaults are the paper's section 7 scenario.

#include <cstdint>
#include <limits>
#include <string>

#include <Eigen/Core>

#include "diffbot/app/divergence.hpp"
#include "diffbot/app/drive_link.hpp"
#include "diffbot/core/baseline_defaults.hpp"
#include "diffbot/core/defaults.hpp"
#include "plant/plant.hpp"

namespace diffbot::sim {

enum class Scalar { kDouble, kFloat };

/// Which tracking controller closes the loop (controller.type); the baselines are in
/// docs/controller_comparison.md.
enum class ControllerType { kIonc, kNbc, kHosm, kPi };

struct SensorNoise {
  double pose = 0.0;         ///< std of x, y [m] and theta [rad] measurement noise
  double wheel_speed = 0.0;  ///< std [rad/s]
  double current = 0.0;      ///< std [A]
};

struct Disturbance {
  double pulse_start = 0.0;                                ///< [s]
  double pulse_duration = 0.0;                             ///< [s]; 0 disables the pulse
  Eigen::Vector2d pulse_torque = Eigen::Vector2d::Zero();  ///< tau_d during the pulse [N m]
  double noise = 0.0;                                      ///< std of white torque noise on each wheel [N m]
};

/// The robot over the in-process virtual CAN bus (diffbot-sim --bus virtual): faults and the node schedule.
struct BusSettings {
  double loss = 0.0;              ///< probability a frame is lost, every stream
  double corruption = 0.0;        ///< probability one data bit of a frame is flipped
  double duplication = 0.0;       ///< probability a frame is delivered twice
  double reorder = 0.0;           ///< probability a frame is held back so later ones overtake it
  double latency_us = 300;        ///< send to delivery, wire time included
  double jitter_us = 0;           ///< extra uniform delay
  double bus_off_start = 0.0;     ///< [s] the controller's CAN goes bus-off at this time ...
  double bus_off_duration = 0.0;  ///< ... for this long; 0: never
  double reference_rate =
      100.0;  ///< frames per second of the truth-fed planner (references = truth): every tick
  double reference_stop_at = 0.0;          ///< [s] the reference sender goes silent; 0: never
  double reference_resume_at = 0.0;        ///< [s] and comes back; 0: never
  double enable_at = 0.05;                 ///< [s] the bench node sends enable
  double clear_at = 0.0;                   ///< [s] the bench node sends clear-faults; 0: never
  double estop_at = 0.0;                   ///< [s] the bench node sends e-stop; 0: never
  double counts_per_rev = 4096.0 * 62.55;  ///< encoder counts per wheel revolution
  bool sub_count = true;       ///< odometry.sub_count: the task's odometry resolves a wheel within its count
  double micro_step_us = 500;  ///< resolution of the event loop
  double controller_phase_us = 500;  ///< the controller's period starts this long after the drive's
  /// Synchronous cycle: the task computes when both wheels' samples of its Sync are in, or this long after
  /// it. The default is the round trip on this bus (Sync out, feedback back, on the micro step's grid), so
  /// the task computes at the same point of every period: IONC tracks a regular actuation better than a
  /// late measurement.
  double sync_deadline_us = 1000;
};

/// A node's own oscillator: its time runs at (1 + rate) times the world's, from `offset_us` at the world's
/// zero, and each of its timer events comes up to `jitter_us` late (uniform, seeded).
struct ClockSettings {
  double offset_us = 0.0;
  double rate = 0.0;  ///< fractional frequency error: +0.005 runs 0.5 % fast
  double jitter_us = 0.0;
};

/// The clocks of the nodes on the virtual bus (clock.*). In process every node shares the world's clock.
struct ClockSet {
  ClockSettings controller{};
  ClockSettings drive{};
  ClockSettings vision{};
};

/// Off-the-shelf VESC controllers as the drives (drive.vesc.*, drive.protocol = vesc): the settings of the
/// firmware's link (app::VescConfig) and of the emulated VESCs, one key each where they must agree.
struct VescSettings {
  double right_id = 10;  ///< controller id of the right wheel's VESC
  double left_id = 11;
  double right_sign = 1;  ///< +1 or -1: motor direction per forward wheel direction
  double left_sign = 1;
  double pole_pairs = 1;                                 ///< ERPM per mechanical rpm (1: a brushed DC motor)
  double gear_ratio = 62.55;                             ///< motor turns per wheel turn
  double tacho_per_motor_rev = 6;                        ///< tachometer steps per motor turn
  app::VinSource vin_source = app::VinSource::kStatus5;  ///< where the task takes V_in from
  double vin = 24.0;          ///< the emulated supply [V]; with vin_source = fixed, the task's supply too
  double vin_noise = 0.0;     ///< std of the emulated V_in measurement [V]
  double vin_step_at = 0.0;   ///< [s] the emulated supply steps to vin_step_to (a sag, a surge); 0: never
  double vin_step_to = 24.0;  ///< [V]
  double vin_min = 10.0;      ///< the task's plausible V_in range [V]
  double vin_max = 60.0;
  double status_rate_hz = 500;  ///< STATUS and STATUS_5 per second, per VESC (VESC Tool)
  double duty_max = 0.95;       ///< the VESCs' duty limit, and the task's clamp
  double duty_ramp = 0.0;       ///< the VESCs' duty ramp [1/s]; 0: none
  double timeout_ms = 500;      ///< the VESCs' command timeout
  double left_silent_at = 0.0;  ///< [s] the left VESC stops sending (a dead controller); 0: never
};

/// The motor driver (drive.*).
struct DriveSettings {
  /// native: our motor driver (MotorCommand/MotorFeedback, E2E, the Sync cycle); vesc: two VESCs.
  app::DriveProtocol protocol = app::DriveProtocol::kNative;
  /// true: the driver samples on the controller's Sync frame and answers with its counter (the task's
  /// synchronous cycle); false: it samples and sends on its own timer, and the task ticks on its own.
  /// VESCs always send on their own timers: with drive.protocol = vesc the task runs free whatever this says.
  bool sync = true;
  VescSettings vesc{};
};

/// Which point of the robot the vision references' planner steers (planner.geometry).
enum class PlannerGeometry {
  kAxle,  ///< the wheel-axle centre: the camera fit converted with the rig's mount (ours)
  kRig,   ///< the rig centre: the camera fit (R, t) of (45), (46) taken as it is (the paper as printed)
};

/// Where the reference twist comes from.
enum class ReferenceMode {
  kVision,  ///< the stereo pipeline on rendered images at the camera rate, then the planner (paper section 6)
  kTruth,   ///< the planner fed by the true pose every tick
};

/// Where the target board stands (vision.target.*). By default it is `distance` beyond the goal along the
/// goal's heading, facing back at it, so that the desired pair at any goal sees it; the paper's goal
/// [3.8 -0.8 0] then gives the paper's board at (5.0, -0.8) facing pi. x, y and facing, once set, override
/// that placement one component at a time (target_placement.hpp).
struct TargetSettings {
  double distance = 1.2;  ///< board centre beyond the goal [m]
  double x = 0.0, y = 0.0, facing = 0.0;
  bool x_set = false, y_set = false, facing_set = false;
};

/// The rendered stereo camera and the vision pipeline in the loop (references = vision).
struct VisionSettings {
  double rate = 30.0;          ///< camera frames per second (zero-order hold between frames)
  double noise = 2.0;          ///< image noise, std in grey levels (0: clean)
  double gain = 1.0;           ///< brightness of the scene relative to the desired image's
  double focal_px = 400.0;     ///< f [px]
  double baseline = 0.30;      ///< b [m]
  double lost_start = 0.0;     ///< [s] an obstacle hides the target from this time ...
  double lost_duration = 0.0;  ///< ... for this long; 0: never
  double reference_timeout =
      0.25;           ///< the firmware's reference watchdog: no usable reference this long brakes
  /// Until the target is first seen the node turns in place at this rate to find it (vision::TargetSearch),
  /// for at most search_turn of commanded turn; 0: it waits.
  double search_rate = 0.3;                      ///< [rad/s], positive: to the left
  double search_turn = 2.0 * 3.141592653589793;  ///< [rad]
  /// After the first sighting, frames without an estimate carry the last fix forward with the controller's
  /// odometry (vision::OdometryBridge) for at most this path length and this time; either 0: off.
  double bridge_distance = 0.0;  ///< [m]
  double bridge_time = 0.0;      ///< [s]
  TargetSettings target{};
  /// true: a circle seen by one camera only (at the image border) makes the frame bad; false: it is left out
  /// and the frame still gives a pose from the circles both cameras see, each pairing still checked
  /// (vision::MatchConfig). false keeps the board in use while the image border cuts it (docs/planner.md).
  bool require_equal_counts = false;
};

struct Scenario {
  std::string name = "paper";
  double T = 0.01;
  double duration = 30.0;
  std::uint64_t seed = 1;
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal = Eigen::Vector3d(3.8, -0.8, 0.0);
  PlantConfig plant{};
  Scalar scalar = Scalar::kDouble;
  core::IoncSettings<double> ionc = core::default_ionc_settings<double>();
  ControllerType controller = ControllerType::kIonc;
  /// Baselines. Their T, u_max and nominal parameters are taken from T, controller.u_max and
  /// controller.nominal.* (runner/controller_dispatch.hpp), so every controller knows the same.
  core::NbcSettings<double> nbc = core::default_nbc_settings<double>();
  core::HosmSettings<double> hosm = core::default_hosm_settings<double>();
  core::PiKanayamaSettings<double> pi = core::default_pi_settings<double>();
  core::PlannerSettings<double> planner = core::default_planner_settings<double>();
  core::TwistLimits<double> limits = core::default_twist_limits<double>();
  app::DivergenceSettings<double> divergence{};  ///< the task's divergence monitor (docs/divergence.md)
  SensorNoise noise{};
  Disturbance disturbance{};
  BusSettings bus{};
  ClockSet clock{};
  DriveSettings drive{};
  ReferenceMode references = ReferenceMode::kVision;
  VisionSettings vision{};
  PlannerGeometry planner_geometry = PlannerGeometry::kAxle;
};

/// IONC's settings with the identifier's random initial weights (if any) drawn from the scenario's seed.
[[nodiscard]] inline core::IoncSettings<double> scenario_ionc(const Scenario& s) {
  core::IoncSettings<double> d = s.ionc;
  d.rhonn.weight_seed = s.seed ^ 0x2545f4914f6cdd1dULL;
  return d;
}

/// The planner's settings; without the twist limiter (reference.limit_twist = false) its omega_r is not
/// clamped either, as in (51) printed.
[[nodiscard]] inline core::PlannerSettings<double> scenario_planner(const Scenario& s) {
  core::PlannerSettings<double> p = s.planner;
  if (!s.limits.enabled) p.omega_max = std::numeric_limits<double>::infinity();
  return p;
}

}  // namespace diffbot::sim
