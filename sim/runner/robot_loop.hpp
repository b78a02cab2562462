#pragma once
/// The robot in its simulated world: every closed-loop run of the project goes through run_robot(), which
/// drives the firmware's own control task (app::ControlTask) and nothing else computes a control.
///
/// The world is a policy with the drives, the bus and the plant behind them:
///   InProcessWorld    the software plant is the task's motor I/O (PlantDrive, no latency), on an ideal bus;
///   a virtual bus     the drive emulator on the virtual CAN bus with faults, reached through the native
///                     protocol (runner/virtual_bus_world.hpp, host only).
/// Around the task, at the world's step: the bench node (enable, clear, e-stop), the reference node (the
/// planner of planner.type fed by the truth, or the vision pipeline on rendered images), the drives sampling
/// on the period boundary, the task ticking phase_us after it, the disturbance torque, the plant. The
/// synchronous period is the board's (board/control_loop.hpp's await_sync_due), its wait one world step.
///
/// Header-only, no allocation, no exceptions: the emulated MCU runs the same loop.

#include <cmath>
#include <cstdint>

#include "bus/ideal_bus.hpp"
#include "bus/node_clock.hpp"
#include "diffbot/app/control_task.hpp"
#include "diffbot/board/control_loop.hpp"
#include "diffbot/core/pose_planner.hpp"
#include "nodes/bench_node.hpp"
#include "nodes/reference_source.hpp"
#include "plant/plant_drive.hpp"
#include "runner/tick_record.hpp"

namespace diffbot::sim {

struct LoopSchedule {
  std::uint64_t period_us = 10000;  ///< control period T
  std::uint64_t step_us = 10000;    ///< resolution of the world's event loop; divides the period
  /// The controller's periods start this long after the drive's (on equal clocks); a multiple of step.
  std::uint64_t phase_us = 0;
  std::uint64_t ticks = 3000;
  /// The task's synchronous cycle: at each period start it asks the drives to sample and computes when
  /// poll() says so; false: it computes at each period start (free-running drives).
  bool sync = true;
  NodeClock controller{};                  ///< the controller's oscillator; its periods run on it
  NodeClock vision{};                      ///< the companion computer's
  std::uint64_t references_stop_us = 0;    ///< the reference sender goes silent at this time; 0: never
  std::uint64_t references_resume_us = 0;  ///< and comes back; 0: never
  core::Vec3<double> start = core::Vec3<double>::Zero();  ///< world pose of the odometry's origin
  /// A tick's voltage takes effect this long after it computed (the command's trip to the drives); its
  /// record holds the plant's state at that moment, the instant the tick's reference is for.
  std::uint64_t actuation_delay_us = 0;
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
  using TaskPort = Port;
  using Motors = PlantDrive<Noise>;
  static constexpr bool kVirtualBus = false;  ///< the task's schedule and configuration for an ideal bus

  explicit InProcessWorld(Noise noise = Noise{}) : drive_(noise) {}

  /// `sync`: the drive samples when the task asks (begin_period()); false: at each period start.
  [[nodiscard]] bool configure(const PlantDriveConfig& c, const PlantState<double>& x0, bool sync = true,
                               std::uint64_t period_us = 10000) {
    if (!drive_.configure(c) || period_us == 0) return false;
    drive_.set_state(x0);
    sync_ = sync;
    period_us_ = period_us;
    return true;
  }

  Port& task_port() { return bus_.port(0); }
  Port& reference_port() { return bus_.port(1); }
  Port& bench_port() { return bus_.port(2); }
  Motors& motors() { return drive_; }

  void at(std::uint64_t now_us) { bus_.set_time(now_us); }
  /// Free-running: the drive samples at each period start (on the world's clock, which it shares).
  void poll(std::uint64_t now_us) {
    if (!sync_ && now_us % period_us_ == 0) drive_.sample(now_us, static_cast<std::uint8_t>(cycle_++));
  }
  void advance(double dt, const core::Vec2<double>& tau_d) { drive_.advance(dt, tau_d); }

  [[nodiscard]] const PlantState<double>& state() const { return drive_.state(); }
  /// The plant's state when the drive last sampled.
  [[nodiscard]] const PlantState<double>& sampled() const { return drive_.sampled_state(); }
  [[nodiscard]] const Bus& bus() const { return bus_; }

 private:
  Bus bus_;
  Motors drive_;
  bool sync_ = true;
  std::uint64_t period_us_ = 10000;
  unsigned cycle_ = 0;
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
  r.feedback_age_us = static_cast<double>(st.feedback_age_us);
  r.late = st.late;
  r.measured = st.measured;
  for (unsigned i = 0; i < 7; ++i)
    r.identification_error[i] = static_cast<double>(c.identification_error(static_cast<int>(i)));
  r.clf_margin = static_cast<double>(c.clf_margin);
  r.clf_valid = c.clf_valid;
  r.tau_d = tau_d;
  return r;
}

/// The synchronous period of board/control_loop.hpp in the simulated world: the task on the world's ports,
/// the controller's oscillator as the clock, and one world step (`step()`) as the wait for an interrupt.
template <class Task, class World, class Step>
struct SimulatedPeriod {
  Task& task;
  World& world;
  const LoopSchedule& schedule;
  Step step;
  const std::uint64_t& t;  ///< the world's time [us]

  void begin_period(std::uint64_t now_us) { task.begin_period(world.motors(), now_us); }
  bool poll(std::uint64_t now_us) { return task.poll(world.task_port(), world.motors(), now_us); }
  [[nodiscard]] bool sync() const { return true; }
  [[nodiscard]] std::uint32_t sync_deadline_us() const { return task.config().sync_deadline_us; }
  [[nodiscard]] std::uint64_t now_us() const { return schedule.controller.local(t); }
  void wait_until(std::uint64_t /*deadline_us*/) { step(); }
};

/// Runs s.ticks control periods. Each loop step: the bus delivers what is due, the bench node and the
/// drives act, the reference node sends on its own clock, and the controller, on its own clock, starts a
/// period (synchronous: asks the drives to sample) and computes when it is due. `disturbance(t_us)` gives
/// tau_d for the period starting at t_us; `sink(record, task)` is called after every computation; `probe`
/// sees the loop's and the task's stages.
template <class World, class Task, class References, class Disturbance, class Sink, class Probe = NoLoopProbe>
void run_robot(World& world, Task& task, References& references, BenchNode<typename World::Port>& bench,
               LoopSchedule& s, Disturbance&& disturbance, Sink&& sink, Probe&& probe = Probe{}) {
  core::Vec2<double> tau = core::Vec2<double>::Zero();
  ReferencePoll refs{};
  hal::CanRxFrame ignored;
  NodeTimer release(s.period_us, s.phase_us);
  std::uint64_t ticks = 0;
  std::uint64_t t = 0;  // the world's time
  TickRecord pending{};
  bool has_pending = false;
  std::uint64_t pending_at = 0;
  const auto flush = [&] {
    pending.plant = world.state();
    sink(pending, task);
    has_pending = false;
  };
  const auto compute = [&](std::uint64_t now) {
    probe(LoopStage::kTickStart);
    task.tick(world.task_port(), world.motors(), now, probe);
    probe(LoopStage::kTickEnd);
    if (has_pending) flush();
    const double t_tick = static_cast<double>(ticks) * 1e-6 * static_cast<double>(s.period_us);
    pending = tick_record(task.status(), t_tick, world.state(), s.start, refs, tau);
    has_pending = true;
    pending_at = t + s.actuation_delay_us;
    if (s.actuation_delay_us == 0) flush();
    refs = ReferencePoll{};
    ++ticks;
  };
  // A world step up to the controller: the bus delivers, the bench node and the drives act, the command
  // pending since the last tick reaches the drives, and the companion computer hears and sends on its clock.
  const auto step_begin = [&] {
    probe(LoopStage::kStepStart);
    world.at(t);
    bench.poll(world.bench_port(), t);
    world.poll(t);
    if (has_pending && t >= pending_at) flush();  // the command has reached the drives
    // The companion computer hears the controller's frames (its odometry) if its node takes them.
    while (world.reference_port().receive(ignored)) {
      if constexpr (requires { references.observe(ignored); }) references.observe(ignored);
    }
    const bool silent = s.references_stop_us > 0 && t >= s.references_stop_us &&
                        !(s.references_resume_us > 0 && t >= s.references_resume_us);
    if (!silent) {
      const ReferencePoll p =
          references.poll(world.reference_port(), s.vision.local(t), world.state().template segment<3>(0));
      refs.frame = refs.frame || p.frame;
      refs.estimate = refs.estimate || p.estimate;
    }
  };
  // ... and after it: the plant moves on by one step.
  const auto step_end = [&] {
    world.advance(static_cast<double>(s.step_us) * 1e-6, tau);
    probe(LoopStage::kStepEnd);
    t += s.step_us;
  };
  SimulatedPeriod period{task, world, s,
                         [&] {
                           step_end();
                           step_begin();
                         },
                         t};
  for (; ticks < s.ticks; step_end()) {
    step_begin();
    const std::uint64_t now = s.controller.local(t);
    if (!release.due(now, s.controller)) continue;
    tau = disturbance(t);
    // The synchronous period through the board's driver: the Sync goes out, the world steps until the
    // task says its computation is due (both samples in, or the deadline); free-running: at the release.
    compute(s.sync ? board::await_sync_due(period, period, period, now) : now);
  }
  if (has_pending) flush();
}

}  // namespace diffbot::sim
