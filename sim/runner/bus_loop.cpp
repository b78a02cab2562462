#include "runner/bus_loop.hpp"

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <stdexcept>

#include "diffbot/app/control_task.hpp"
#include "diffbot/core/settings_cast.hpp"
#include "diffbot/hal/virtual_can.hpp"
#include "nodes/drive_emulator.hpp"
#include "nodes/reference_source.hpp"
#include "nodes/vision_reference_node.hpp"
#include "runner/controller_dispatch.hpp"
#include "scenario/odometry_settings.hpp"

namespace diffbot::sim {
namespace {

using Port = hal::VirtualCanPort;

std::uint64_t us(double seconds) { return static_cast<std::uint64_t>(std::llround(seconds * 1e6)); }

/// Composes the world pose of the odometry origin with a pose in the odometry frame.
Eigen::Vector3d to_world(const Eigen::Vector3d& origin, const Eigen::Vector3d& p) {
  const double c = std::cos(origin(2)), s = std::sin(origin(2));
  return {origin(0) + c * p(0) - s * p(1), origin(1) + s * p(0) + c * p(1), origin(2) + p(2)};
}

void add_can_counters(NodeCounters& n, const hal::CanCounters& c) {
  n.counters.push_back({"tx_frames", c.tx_frames});
  n.counters.push_back({"tx_dropped", c.tx_dropped});
  n.counters.push_back({"rx_frames", c.rx_frames});
  n.counters.push_back({"rx_overruns", c.rx_overruns});
  n.counters.push_back({"rx_filtered", c.rx_filtered});
  n.counters.push_back({"bus_off_events", c.bus_off_events});
  n.counters.push_back({"bus_off_recoveries", c.bus_off_recoveries});
}

template <class Controller>
RunLog run_bus_typed(const Scenario& s, std::ostream* canlog, const typename Controller::Settings& settings) {
  if (!(s.bus.micro_step_us >= 1.0) || !(s.bus.controller_phase_us >= 0.0) || !(s.bus.reference_rate > 0.0))
    throw std::invalid_argument(
        "bus.micro_step_us, bus.controller_phase_us and bus.reference_rate must be > 0");
  const std::uint64_t period = us(s.T);
  const std::uint64_t micro = static_cast<std::uint64_t>(s.bus.micro_step_us);
  if (period % micro != 0 || static_cast<std::uint64_t>(s.bus.controller_phase_us) % micro != 0)
    throw std::invalid_argument("T and bus.controller_phase_us must be multiples of bus.micro_step_us");

  hal::ManualClock clock;
  hal::VirtualCanFaults faults;
  faults.loss = s.bus.loss;
  faults.corruption = s.bus.corruption;
  faults.duplication = s.bus.duplication;
  faults.reorder = s.bus.reorder;
  faults.latency_us = static_cast<std::uint64_t>(s.bus.latency_us);
  faults.jitter_us = static_cast<std::uint64_t>(s.bus.jitter_us);
  hal::VirtualCanBus bus(clock, faults, s.seed ^ 0x5bd1e995ULL);
  if (canlog != nullptr) bus.set_log(canlog, "vbus0");
  Port& fw_port = bus.attach("controller");
  Port& drive_port = bus.attach("driver");
  Port& ref_port = bus.attach("vision");
  Port& bench_port = bus.attach("bench");
  if (s.bus.bus_off_duration > 0.0)
    bus.inject_bus_off(fw_port, us(s.bus.bus_off_start), us(s.bus.bus_off_duration));

  const protocol::NodeIds ids{};
  app::TaskConfig task_config;
  task_config.ids = ids;
  task_config.period_us = static_cast<std::uint32_t>(period);
  task_config.controller = core::cast_settings<float>(s.ionc);
  task_config.limits = core::cast_settings<float>(s.limits);
  task_config.odometry = odometry_settings(s);
  app::ControlTask<Port, Controller> task;
  if (!task.configure(task_config, settings)) throw std::invalid_argument("invalid controller settings");

  DriveEmulatorConfig drive_config;
  drive_config.ids = ids;
  drive_config.plant = s.plant;
  drive_config.plant.substeps =
      std::max(1, static_cast<int>(std::lround(s.plant.substeps * s.bus.micro_step_us / (s.T * 1e6))));
  drive_config.counts_per_wheel_rev = s.bus.counts_per_rev;
  drive_config.speed_noise = s.noise.wheel_speed;
  drive_config.current_noise = s.noise.current;
  drive_config.seed = s.seed;
  DriveEmulator<Port> drive(drive_config);
  State7 x0 = State7::Zero();
  x0.segment<3>(0) = s.start;
  drive.plant().set_state(x0);

  ReferenceSourceConfig ref_config;
  ref_config.ids = ids;
  ref_config.period_us = static_cast<std::uint32_t>(std::llround(1e6 / s.bus.reference_rate));
  ref_config.planner = s.planner;
  ReferenceSource<Port> reference(ref_config);
  std::unique_ptr<VisionReferenceNode<Port>> vision;
  if (s.references == ReferenceMode::kVision) vision = std::make_unique<VisionReferenceNode<Port>>(s, ids);

  protocol::AliveCounter bench_counter;
  auto bench_send = [&](protocol::CommandCode code) {
    hal::CanFrame f;
    if (protocol::encode(protocol::Command{code}, bench_counter.next(), ids, f) ==
        protocol::EncodeStatus::kOk)
      (void)bench_port.send(f);
  };

  std::mt19937_64 torque_rng(s.seed ^ 0x9e3779b97f4a7c15ULL);
  const auto n_ticks = static_cast<std::uint64_t>(std::llround(s.duration / s.T));
  const std::uint64_t end = n_ticks * period;
  const std::uint64_t phase = static_cast<std::uint64_t>(s.bus.controller_phase_us);
  RunLog log;
  log.ticks.reserve(n_ticks);
  BusReport report;
  protocol::NodeState last_state = protocol::NodeState::kBoot;
  std::uint16_t last_faults = 0;
  Eigen::Vector2d tau = Eigen::Vector2d::Zero();
  State7 sampled = x0;
  bool enabled_seen = false;
  std::uint64_t next_enable_us = 0;
  for (std::uint64_t t = 0; t < end; t += micro) {
    clock.set(t);
    bus.poll();
    const double ts = static_cast<double>(t) * 1e-6;
    // The bench node enables the controller and repeats the command every 0.1 s until the heartbeat says
    // running (a lost frame would otherwise leave the robot idle).
    if (!enabled_seen && t >= us(s.bus.enable_at) && t >= next_enable_us) {
      bench_send(protocol::CommandCode::kEnable);
      next_enable_us = t + 100000;
    }
    if (s.bus.clear_at > 0.0 && t == us(s.bus.clear_at)) bench_send(protocol::CommandCode::kClearFaults);
    if (s.bus.estop_at > 0.0 && t == us(s.bus.estop_at)) bench_send(protocol::CommandCode::kEstop);

    if (t % period == 0) sampled = drive.plant().state();
    drive.poll(drive_port, t);
    hal::CanRxFrame rx;  // the companion computer does not listen here; the bench node reads heartbeats
    while (ref_port.receive(rx)) {
    }
    while (bench_port.receive(rx)) {
      protocol::Heartbeat hb;
      std::uint8_t c = 0;
      if (protocol::decode(rx.frame, ids, hb, c) == protocol::DecodeStatus::kOk &&
          hb.state == protocol::NodeState::kRunning)
        enabled_seen = true;
    }

    const bool silent = s.bus.reference_stop_at > 0.0 && ts >= s.bus.reference_stop_at &&
                        !(s.bus.reference_resume_at > 0.0 && ts >= s.bus.reference_resume_at);
    if (!silent) {
      const Eigen::Vector3d pose = drive.plant().state().segment<3>(0);
      if (vision) {
        (void)vision->poll(ref_port, t, pose);
      } else {
        reference.poll(ref_port, t, core::relative_pose<double>(s.goal, pose));
      }
    }

    if (t % period == phase) {
      TickRecord r;
      r.t = static_cast<double>(t - phase) * 1e-6;
      r.plant = sampled;  // the state the feedback of this tick was sampled from
      task.tick(fw_port, t);
      const app::TaskStatus& st = task.status();
      const auto& c = st.control;
      r.reference = to_world(s.start, st.reference.cast<double>());
      r.measured_pose = to_world(s.start, st.pose.cast<double>());
      r.v_ref = st.twist.v;
      r.omega_ref = st.twist.omega;
      r.wheel_desired = c.wheel_desired.cast<double>();
      r.current_desired = c.current_desired.cast<double>();
      r.u = Eigen::Vector2d(st.command.u1, st.command.u2);
      r.saturated = c.saturated;
      for (int i = 0; i < 7; ++i)
        r.identification_error[static_cast<unsigned>(i)] = c.identification_error(i);
      r.clf_margin = c.clf_margin;
      r.clf_valid = c.clf_valid;
      r.tau_d = tau;
      log.ticks.push_back(r);
      if (st.supervisor.state != last_state || st.supervisor.faults != last_faults) {
        std::string e = protocol::node_state_name(st.supervisor.state);
        if (st.supervisor.faults != 0) {
          char bits[16];
          std::snprintf(bits, sizeof bits, " 0x%04X", static_cast<unsigned>(st.supervisor.faults));
          e += bits;
        }
        report.events.push_back({r.t, e});
        last_state = st.supervisor.state;
        last_faults = st.supervisor.faults;
      }
    }

    if (t % period == 0) tau = disturbance_at(s.disturbance, ts, torque_rng);
    drive.advance(static_cast<double>(micro) * 1e-6, tau);
  }

  const hal::VirtualBusStats& bs = bus.stats();
  report.frames = bs.frames;
  report.bits = bs.bits;
  report.lost = bs.lost;
  report.corrupted = bs.corrupted;
  report.duplicated = bs.duplicated;
  report.reordered = bs.reordered;
  report.corrupted_ids = bs.corrupted_ids;
  report.load_500k = bus.load(500000.0, end);

  NodeCounters fw{"controller", {}};
  add_can_counters(fw, fw_port.counters());
  const app::TaskCounters& tc = task.counters();
  for (std::size_t i = 1; i < protocol::kDecodeStatusCount; ++i) {
    const auto st = static_cast<protocol::DecodeStatus>(i);
    fw.counters.push_back({std::string("rejected_") + protocol::to_string(st), tc.decode[st]});
  }
  fw.counters.push_back({"stale_frames", tc.stale_frames});
  fw.counters.push_back({"unknown_frames", tc.unknown_frames});
  fw.counters.push_back({"commands_refused", tc.commands_refused});
  fw.counters.push_back({"tx_dropped_by_task", tc.tx_dropped});
  fw.counters.push_back({"bus_off_seen", tc.bus_off});
  fw.counters.push_back({"saturated_ticks", tc.saturated_ticks});
  report.nodes.push_back(fw);
  NodeCounters dr{"driver", {}};
  add_can_counters(dr, drive_port.counters());
  dr.counters.push_back({"commands_applied", drive.counters().commands_applied});
  dr.counters.push_back({"commands_corrupt", drive.counters().commands_corrupt});
  dr.counters.push_back({"commands_stale", drive.counters().commands_stale});
  dr.counters.push_back({"command_timeouts", drive.counters().timeouts});
  dr.counters.push_back({"feedback_sent", drive.counters().feedback_sent});
  report.nodes.push_back(dr);
  NodeCounters vi{"vision", {}};
  add_can_counters(vi, ref_port.counters());
  vi.counters.push_back({"references_sent", vision ? vision->sent() : reference.sent()});
  if (vision) {
    vi.counters.push_back({"camera_frames", vision->references().frames()});
    vi.counters.push_back({"frames_without_estimate", vision->references().frames_without_estimate()});
    vi.counters.push_back({"rearms", vision->rearms()});
  }
  report.nodes.push_back(vi);
  NodeCounters be{"bench", {}};
  add_can_counters(be, bench_port.counters());
  report.nodes.push_back(be);
  log.bus = report;
  return log;
}

}  // namespace

RunLog run_virtual_bus(const Scenario& s, std::ostream* canlog) {
  return dispatch_controller<float>(s, [&]<class C>(std::type_identity<C>, const typename C::Settings& cs) {
    return run_bus_typed<C>(s, canlog, cs);
  });
}

}  // namespace diffbot::sim
