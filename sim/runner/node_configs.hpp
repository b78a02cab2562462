#pragma once
/// The configuration of every node of a simulated run, from a scenario, written once: the firmware task
/// (diffbot-sim, diffbot-fw), the software plant as the task's drives, the CAN drive emulator
/// (diffbot-sim --bus virtual, diffbot-drive-emu), the bench node, the truth-fed reference node and the
/// loop's schedule. Errors name the scenario key.

#include <cmath>
#include <cstdint>
#include <string>

#include "diffbot/app/control_task.hpp"
#include "diffbot/core/settings_cast.hpp"
#include "nodes/bench_node.hpp"
#include "nodes/drive_emulator.hpp"
#include "nodes/reference_source.hpp"
#include "nodes/vesc_emulator.hpp"
#include "plant/plant.hpp"
#include "plant/plant_drive.hpp"
#include "runner/robot_loop.hpp"
#include "scenario/odometry_settings.hpp"
#include "scenario/scenario.hpp"
#include "scenario/scenario_keys.hpp"

namespace diffbot::sim {

[[nodiscard]] inline std::uint64_t microseconds(double seconds) {
  return static_cast<std::uint64_t>(std::llround(seconds * 1e6));
}

/// A node's oscillator from its clock.* keys.
[[nodiscard]] inline NodeClock node_clock(const ClockSettings& c, std::uint64_t seed) {
  return NodeClock(c.offset_us, c.rate, c.jitter_us, seed);
}

/// Whether the task runs the synchronous cycle: drive.sync, and only with drives that answer a Sync.
[[nodiscard]] inline bool task_syncs(const Scenario& s) {
  return s.drive.sync && app::drive_protocol_syncs(s.drive.protocol);
}

/// The firmware's VESC link from drive.vesc.* (vesc_config_valid() judges it; validate_scenario() names the
/// keys).
[[nodiscard]] inline app::VescConfig vesc_config(const Scenario& s) {
  const VescSettings& v = s.drive.vesc;
  app::VescConfig c;
  c.right_id = static_cast<std::uint8_t>(v.right_id);
  c.left_id = static_cast<std::uint8_t>(v.left_id);
  c.right_sign = static_cast<float>(v.right_sign);
  c.left_sign = static_cast<float>(v.left_sign);
  c.pole_pairs = static_cast<float>(v.pole_pairs);
  c.gear_ratio = static_cast<float>(v.gear_ratio);
  c.tacho_per_motor_rev = static_cast<float>(v.tacho_per_motor_rev);
  c.vin_source = v.vin_source;
  c.vin_fixed = static_cast<float>(v.vin);
  c.vin_min = static_cast<float>(v.vin_min);
  c.vin_max = static_cast<float>(v.vin_max);
  c.duty_max = static_cast<float>(v.duty_max);
  c.status_period_us = static_cast<std::uint32_t>(std::llround(1e6 / v.status_rate_hz));
  return c;
}

/// The task's drive link: the native protocol with the task's ids and E2E, or the VESC link.
template <typename S = float>
[[nodiscard]] app::DriveLinkConfig drive_link_config(const Scenario& s, const app::TaskConfig<S>& task) {
  app::DriveLinkConfig d;
  d.protocol = s.drive.protocol;
  d.ids = task.ids;
  d.e2e = task.e2e;
  d.vesc = vesc_config(s);
  return d;
}

/// The firmware task: period T, the reference watchdog (vision.reference_timeout), IONC's settings, the
/// reference limits, the odometry and the cycle (drive.sync, bus.sync_deadline_us), in the controller's
/// scalar. Over the bus a free-running sample's age counts its transfer (bus.latency_us).
template <typename S = float>
[[nodiscard]] app::TaskConfig<S> task_config(const Scenario& s, bool virtual_bus = true) {
  app::TaskConfig<S> c;
  c.sync = task_syncs(s);
  c.sync_deadline_us = static_cast<std::uint32_t>(std::llround(s.bus.sync_deadline_us));
  c.feedback_transfer_us = virtual_bus ? static_cast<std::uint32_t>(std::llround(s.bus.latency_us)) : 0u;
  c.period_us = static_cast<std::uint32_t>(microseconds(s.T));
  c.reference_timeout_us = static_cast<std::uint32_t>(microseconds(s.vision.reference_timeout));
  c.controller = core::cast_settings<S>(scenario_ionc(s));
  c.limits = core::cast_settings<S>(s.limits);
  // The limiter converts a twist to wheel speeds with the robot the controller is told about.
  c.limits.r = static_cast<S>(s.ionc.nominal.r);
  c.limits.R = static_cast<S>(s.ionc.nominal.R);
  c.odometry = odometry_settings<S>(s);
  c.divergence =
      app::DivergenceSettings<S>{static_cast<S>(s.divergence.position), static_cast<S>(s.divergence.heading),
                                 static_cast<S>(s.divergence.hold), s.divergence.enabled};
  return c;
}

/// The software plant as the task's drives: the TRUE plant (payload folded in), the supply, the encoder
/// and the sensor noise. Throws std::invalid_argument naming a bad plant setting.
[[nodiscard]] inline PlantDriveConfig plant_drive_config(const Scenario& s) {
  const Plant checked(s.plant);
  PlantDriveConfig d;
  d.robot = checked.params();
  d.u_max = s.plant.u_max;
  d.integrator = s.plant.integrator;
  d.imperfections = s.plant.imperfections;
  d.substeps = s.plant.substeps;
  d.counts_per_wheel_rev = s.bus.counts_per_rev;
  d.speed_noise = s.noise.wheel_speed;
  d.current_noise = s.noise.current;
  return d;
}

/// The drive emulator, advanced in steps of step_us: as many plant substeps per second as the in-process
/// plant, at least one per step.
[[nodiscard]] inline DriveEmulatorConfig drive_emulator_config(const Scenario& s, double step_us) {
  DriveEmulatorConfig d;
  d.plant = s.plant;
  d.plant.substeps = std::max(1, static_cast<int>(std::lround(s.plant.substeps * step_us / (s.T * 1e6))));
  d.sync = s.drive.sync;
  d.feedback_jitter_us = s.clock.drive.jitter_us;
  d.feedback_period_us = static_cast<std::uint32_t>(microseconds(s.T));
  d.counts_per_wheel_rev = s.bus.counts_per_rev;
  d.speed_noise = s.noise.wheel_speed;
  d.current_noise = s.noise.current;
  d.seed = s.seed;
  return d;
}

/// The two emulated VESCs from drive.vesc.*, with the scenario's true plant, sensor noise and the drive's
/// timer jitter (clock.drive.jitter_us), advanced in steps of step_us as drive_emulator_config().
[[nodiscard]] inline VescEmulatorConfig vesc_emulator_config(const Scenario& s, double step_us) {
  const VescSettings& v = s.drive.vesc;
  VescEmulatorConfig e;
  e.plant = s.plant;
  e.plant.substeps = std::max(1, static_cast<int>(std::lround(s.plant.substeps * step_us / (s.T * 1e6))));
  e.right_id = static_cast<std::uint8_t>(v.right_id);
  e.left_id = static_cast<std::uint8_t>(v.left_id);
  e.right_sign = v.right_sign;
  e.left_sign = v.left_sign;
  e.pole_pairs = v.pole_pairs;
  e.gear_ratio = v.gear_ratio;
  e.tacho_per_motor_rev = v.tacho_per_motor_rev;
  e.vin = v.vin;
  e.vin_noise = v.vin_noise;
  e.vin_step_at_us = microseconds(v.vin_step_at);
  e.vin_step_to = v.vin_step_to;
  e.duty_max = v.duty_max;
  e.duty_ramp = v.duty_ramp;
  e.command_timeout_us = static_cast<std::uint32_t>(std::llround(v.timeout_ms * 1e3));
  e.status_period_us = static_cast<std::uint32_t>(std::llround(1e6 / v.status_rate_hz));
  e.status_jitter_us = s.clock.drive.jitter_us;
  e.speed_noise = s.noise.wheel_speed;
  e.current_noise = s.noise.current;
  e.seed = s.seed;
  return e;
}

[[nodiscard]] inline BenchSchedule bench_schedule(const Scenario& s) {
  BenchSchedule b;
  b.enable_at_us = microseconds(s.bus.enable_at);
  b.clear_at_us = microseconds(s.bus.clear_at);
  b.estop_at_us = microseconds(s.bus.estop_at);
  return b;
}

[[nodiscard]] inline ReferenceSourceConfig reference_source_config(const Scenario& s) {
  ReferenceSourceConfig r;
  r.period_us = static_cast<std::uint32_t>(std::llround(1e6 / s.bus.reference_rate));
  r.planner = scenario_planner(s);
  return r;
}

/// The loop's schedule. In process the world steps once per period and the task ticks as the drives
/// sample; over the virtual bus it steps at bus.micro_step_us and the task ticks bus.controller_phase_us
/// after the sample. Throws ScenarioError when the times do not fit the step.
[[nodiscard]] inline LoopSchedule loop_schedule(const Scenario& s, bool virtual_bus) {
  LoopSchedule l;
  l.period_us = microseconds(s.T);
  l.sync = task_syncs(s);
  if (virtual_bus) {  // in process every node shares the world's clock
    l.controller = node_clock(s.clock.controller, s.seed ^ 0x94d049bb133111ebULL);
    l.vision = node_clock(s.clock.vision, s.seed ^ 0xbf58476d1ce4e5b9ULL);
  }
  l.ticks = static_cast<std::uint64_t>(std::llround(s.duration / s.T));
  l.start = s.start;
  l.references_stop_us = microseconds(s.bus.reference_stop_at);
  l.references_resume_us = microseconds(s.bus.reference_resume_at);
  if (virtual_bus) {
    l.step_us = microseconds(s.bus.micro_step_us * 1e-6);
    l.phase_us = microseconds(s.bus.controller_phase_us * 1e-6);
    l.actuation_delay_us = microseconds(s.bus.latency_us * 1e-6);
    if (l.step_us == 0 || l.period_us % l.step_us != 0 || l.phase_us % l.step_us != 0 ||
        l.phase_us >= l.period_us)
      throw ScenarioError(
          "scenario keys 'bus.micro_step_us' and 'bus.controller_phase_us': T and the phase must be "
          "multiples of the micro step, and the phase below T");
  } else {
    l.step_us = l.period_us;
    l.phase_us = 0;
  }
  return l;
}

}  // namespace diffbot::sim
