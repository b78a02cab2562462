#pragma once
/// The robot in its simulated world: every closed-loop run of the project goes through run_robot(), which
/// drives the firmware's own control task (app::ControlTask) and nothing else computes a control.
///
/// The world is a policy with the drives, the bus and the plant behind them:
///   InProcessWorld    the software plant is the task's motor I/O (PlantDrive, no latency), on an ideal bus;
///   a virtual bus     the drive emulator on the virtual CAN bus with faults, reached through the native
///                     protocol (runner/virtual_bus_world.hpp, host only).
/// Around the task, at the world's step: the bench node (enable, clear, e-stop), the reference node (the
/// planner fed by the truth, or the vision pipeline on rendered images), the drives sampling on the period
/// boundary, the task ticking phase_us after it, the disturbance torque, the plant.
///
/// Header-only, no allocation, no exceptions: the emulated MCU runs the same loop.

#include <cmath>
#include <cstdint>

#include "bus/ideal_bus.hpp"
#include "diffbot/app/control_task.hpp"
#include "diffbot/core/planner.hpp"
#include "nodes/bench_node.hpp"
#include "nodes/reference_source.hpp"
#include "plant/plant_drive.hpp"
#include "runner/tick_record.hpp"

namespace diffbot::sim {

struct LoopSchedule {
  std::uint64_t period_us = 10000;  ///< control period T
  std::uint64_t step_us = 10000;    ///< resolution of the world's event loop; divides the period
  std::uint64_t phase_us = 0;       ///< the task ticks this long after the drives sample; multiple of step
  std::uint64_t ticks = 3000;
  std::uint64_t references_stop_us = 0;    ///< the reference sender goes silent at this time; 0: never
  std::uint64_t references_resume_us = 0;  ///< and comes back; 0: never
  core::Vec3<double> start = core::Vec3<double>::Zero();  ///< world pose of the odometry's origin
};

/// Where in a loop step a probe is called (besides the task's own stages).
enum class LoopStage : std::uint8_t { kStepStart, kTickStart, kTickEnd, kStepEnd };

/// The default probe: nothing.
struct NoLoopProbe {
  void operator()(LoopStage) const {}
  void operator()(app::TaskStage) const {}
};

/// The in-process world: the software plant of model (1) is the task's motor I/O, sampled on the period
/// boundary and reaching the task at once; references and commands travel on an ideal bus.
template <class Noise = NoSensorNoise>
class InProcessWorld {
 public:
  using Bus = IdealCanBus<3>;
  using Port = Bus::Port;
  using Motors = PlantDrive<Noise>;

  explicit InProcessWorld(Noise noise = Noise{}) : drive_(noise) {}

  [[nodiscard]] bool configure(const PlantDriveConfig& c, const PlantState<double>& x0) {
    if (!drive_.configure(c)) return false;
    drive_.set_state(x0);
    sampled_ = x0;
    return true;
  }

  Port& task_port() { return bus_.port(0); }
  Port& reference_port() { return bus_.port(1); }
  Port& bench_port() { return bus_.port(2); }
  Motors& motors() { return drive_; }

  void at(std::uint64_t now_us) { bus_.set_time(now_us); }
  void on_period(std::uint64_t now_us) {
    drive_.sample(now_us);
    sampled_ = drive_.state();
  }
  void poll(std::uint64_t) {}
  void advance(double dt, const core::Vec2<double>& tau_d) { drive_.advance(dt, tau_d); }

  [[nodiscard]] const PlantState<double>& state() const { return drive_.state(); }
  [[nodiscard]] const PlantState<double>& sampled() const { return sampled_; }
  [[nodiscard]] const Bus& bus() const { return bus_; }

 private:
  Bus bus_;
  Motors drive_;
  PlantState<double> sampled_ = PlantState<double>::Zero();
};

/// Composes the world pose of the odometry's origin with a pose in the odometry frame.
[[nodiscard]] inline core::Vec3<double> to_world(const core::Vec3<double>& origin,
                                                 const core::Vec3<double>& p) {
  const double c = std::cos(origin(2)), s = std::sin(origin(2));
  return {origin(0) + c * p(0) - s * p(1), origin(1) + s * p(0) + c * p(1), origin(2) + p(2)};
}

/// The record of the tick the task just ran.
template <class Status>
[[nodiscard]] TickRecord tick_record(const Status& st, double t, const PlantState<double>& sampled,
                                     const core::Vec3<double>& start, const ReferencePoll& refs,
                                     const core::Vec2<double>& tau_d) {
  TickRecord r;
  const auto& c = st.control;
  r.t = t;
  r.plant = sampled;
  r.reference = to_world(start, st.reference.template cast<double>());
  r.measured_pose = to_world(start, st.pose.template cast<double>());
  r.v_ref = static_cast<double>(st.twist.v);
  r.omega_ref = static_cast<double>(st.twist.omega);
  r.v_cmd = static_cast<double>(st.requested.v);
  r.omega_cmd = static_cast<double>(st.requested.omega);
  r.vision_frame = refs.frame;
  r.vision_estimate = refs.estimate;
  r.wheel_desired = c.wheel_desired.template cast<double>();
  r.current_desired = c.current_desired.template cast<double>();
  r.u = core::Vec2<double>(static_cast<double>(st.command.u1), static_cast<double>(st.command.u2));
  r.saturated = c.saturated;
  r.valid = st.actuation == app::Actuation::kOff || c.valid;
  r.running = st.actuation != app::Actuation::kOff;
  for (unsigned i = 0; i < 7; ++i)
    r.identification_error[i] = static_cast<double>(c.identification_error(static_cast<int>(i)));
  r.clf_margin = static_cast<double>(c.clf_margin);
  r.clf_valid = c.clf_valid;
  r.tau_d = tau_d;
  return r;
}

/// Runs s.ticks control periods. `disturbance(t_us)` gives tau_d for the period starting at t_us;
/// `sink(record, task)` is called after every tick of the task; `probe` sees the loop's and the task's
/// stages.
template <class World, class Task, class References, class Disturbance, class Sink, class Probe = NoLoopProbe>
void run_robot(World& world, Task& task, References& references, BenchNode<typename World::Port>& bench,
               const LoopSchedule& s, Disturbance&& disturbance, Sink&& sink, Probe&& probe = Probe{}) {
  const std::uint64_t end = s.ticks * s.period_us;
  core::Vec2<double> tau = core::Vec2<double>::Zero();
  ReferencePoll refs{};
  hal::CanRxFrame ignored;
  for (std::uint64_t t = 0; t < end; t += s.step_us) {
    probe(LoopStage::kStepStart);
    world.at(t);
    bench.poll(world.bench_port(), t);
    const std::uint64_t in_period = t % s.period_us;
    if (in_period == 0) world.on_period(t);
    world.poll(t);
    // The companion computer does not listen to the controller's frames here.
    while (world.reference_port().receive(ignored)) {
    }
    const bool silent = s.references_stop_us > 0 && t >= s.references_stop_us &&
                        !(s.references_resume_us > 0 && t >= s.references_resume_us);
    if (!silent) {
      const ReferencePoll p =
          references.poll(world.reference_port(), t, world.state().template segment<3>(0));
      refs.frame = refs.frame || p.frame;
      refs.estimate = refs.estimate || p.estimate;
    }
    if (in_period == 0) tau = disturbance(t);
    if (in_period == s.phase_us) {
      probe(LoopStage::kTickStart);
      task.tick(world.task_port(), world.motors(), t, probe);
      probe(LoopStage::kTickEnd);
      sink(tick_record(task.status(), static_cast<double>(t - s.phase_us) * 1e-6, world.sampled(), s.start,
                       refs, tau),
           task);
      refs = ReferencePoll{};
    }
    world.advance(static_cast<double>(s.step_us) * 1e-6, tau);
    probe(LoopStage::kStepEnd);
  }
}

}  // namespace diffbot::sim
