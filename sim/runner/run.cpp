#include "runner/run.hpp"

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <type_traits>

#include "bus/local_time_port.hpp"
#include "diffbot/app/drive_link.hpp"
#include "diffbot/hal/virtual_can.hpp"
#include "runner/controller_dispatch.hpp"
#include "runner/robot.hpp"
#include "scenario/node_configs.hpp"

namespace diffbot::sim {
namespace {

/// The virtual-bus world: the drive emulator with the plant on its own port, reached by the task through
/// its drive link: the native protocol (DriveEmulator) or two VESCs (VescEmulator), by drive.protocol; the
/// bus carries the scenario's faults.
class VirtualBusWorld {
 public:
  using Port = hal::VirtualCanPort;
  using TaskPort = LocalTimePort<Port>;  // the controller stamps frames on its own clock
  using Motors = app::DriveLink<TaskPort>;

  VirtualBusWorld(const Scenario& s, std::ostream* canlog, const NodeClock& controller_clock)
      : bus_(clock_, faults(s), s.seed ^ 0x5bd1e995ULL),
        fw_(bus_.attach("controller")),
        driver_(bus_.attach("driver")),
        vision_(bus_.attach("vision")),
        bench_(bus_.attach("bench")),
        task_port_(fw_, controller_clock),
        drive_clock_(node_clock(s.clock.drive, s.seed ^ 0xd1b54a32d192ed03ULL)),
        scenario_(s),
        motors_(task_port_) {
    if (canlog != nullptr) bus_.set_log(canlog, "vbus0");
    if (s.bus.bus_off_duration > 0.0)
      bus_.inject_bus_off(fw_, microseconds(s.bus.bus_off_start), microseconds(s.bus.bus_off_duration));
    State7 x0 = State7::Zero();
    x0.segment<3>(0) = s.start;
    if (s.drive.protocol == app::DriveProtocol::kVesc) {
      vesc_ = std::make_unique<VescEmulator<Port>>(vesc_emulator_config(s, s.bus.micro_step_us));
      vesc_->set_state(x0);
      if (s.drive.vesc.left_silent_at > 0.0)
        vesc_->silence(
            1, std::max<std::uint64_t>(1, drive_clock_.local(microseconds(s.drive.vesc.left_silent_at))));
    } else {
      emulator_ = std::make_unique<DriveEmulator<Port>>(drive_emulator_config(s, s.bus.micro_step_us));
      emulator_->set_state(x0);
    }
  }

  [[nodiscard]] bool configure(const app::TaskConfig<float>& task) {
    return motors_.configure(drive_link_config(scenario_, task));
  }

  TaskPort& task_port() { return task_port_; }
  Port& reference_port() { return vision_; }
  Port& bench_port() { return bench_; }
  Motors& motors() { return motors_; }

  void at(std::uint64_t now_us) {
    clock_.set(now_us);
    bus_.poll();
  }
  void poll(std::uint64_t now_us) {
    if (vesc_) {
      vesc_->poll(driver_, drive_clock_.local(now_us));
    } else {
      emulator_->poll(driver_, drive_clock_.local(now_us));
    }
  }
  void advance(double dt, const core::Vec2<double>& tau_d) {
    if (vesc_) {
      vesc_->advance(dt, tau_d);
    } else {
      emulator_->advance(dt, tau_d);
    }
  }
  [[nodiscard]] const State7& state() const { return vesc_ ? vesc_->state() : emulator_->state(); }
  [[nodiscard]] const State7& sampled() const {
    return vesc_ ? vesc_->sampled_state() : emulator_->sampled_state();
  }

  template <class Task>
  BusReport report(const Task& task, std::uint64_t elapsed_us, std::uint32_t references_sent,
                   const VisionReferenceNode<Port>* vision, std::uint32_t bench_sent) const {
    BusReport report;
    const hal::VirtualBusStats& bs = bus_.stats();
    report.frames = bs.frames;
    report.bits = bs.bits;
    report.lost = bs.lost;
    report.corrupted = bs.corrupted;
    report.duplicated = bs.duplicated;
    report.reordered = bs.reordered;
    report.corrupted_ids = bs.corrupted_ids;
    report.load_500k = bus_.load(500000.0, elapsed_us);
    report.load_1m = bus_.load(1000000.0, elapsed_us);

    NodeCounters fw{"controller", {}};
    add_can_counters(fw, fw_.counters());
    const app::TaskCounters& tc = task.counters();
    const protocol::DecodeCounters& drives = motors_.decode_counters();
    for (std::size_t i = 1; i < protocol::kDecodeStatusCount; ++i) {
      const auto st = static_cast<protocol::DecodeStatus>(i);
      fw.counters.push_back({std::string("rejected_") + protocol::to_string(st), tc.decode[st] + drives[st]});
    }
    fw.counters.push_back({"stale_frames", tc.stale_frames + tc.drives.stale});
    fw.counters.push_back({"unknown_frames", tc.unknown_frames});
    fw.counters.push_back({"commands_refused", tc.commands_refused});
    fw.counters.push_back({"tx_dropped_by_task", tc.tx_dropped});
    fw.counters.push_back({"bus_off_seen", tc.bus_off});
    fw.counters.push_back({"saturated_ticks", tc.saturated_ticks});
    report.nodes.push_back(fw);
    NodeCounters dr{"driver", {}};
    add_can_counters(dr, driver_.counters());
    if (vesc_) {
      const VescEmulatorCounters& vc = vesc_->counters();
      dr.counters.push_back({"duty_commands", vc.duty_commands});
      dr.counters.push_back({"releases", vc.releases});
      dr.counters.push_back({"current_commands", vc.current_commands});
      dr.counters.push_back({"commands_rejected", vc.commands_rejected});
      dr.counters.push_back({"duty_clamped", vc.duty_clamped});
      dr.counters.push_back({"command_timeouts", vc.timeouts});
      dr.counters.push_back({"status_sent", vc.status_sent});
      const app::VescCounters& c = motors_.vesc().vesc_counters();
      report.vesc =
          std::vector<std::pair<std::string, std::uint64_t>>{{"status", c.status},
                                                             {"status5", c.status5},
                                                             {"implausible_speed", c.implausible_speed},
                                                             {"implausible_current", c.implausible_current},
                                                             {"implausible_step", c.implausible_step},
                                                             {"implausible_vin", c.implausible_vin},
                                                             {"stale", c.stale},
                                                             {"gaps", c.gaps},
                                                             {"released_no_vin", c.released_no_vin},
                                                             {"duty_clamped", c.duty_clamped},
                                                             {"other_packets", c.other_packets}};
    } else {
      const DriveEmulatorCounters& ec = emulator_->counters();
      dr.counters.push_back({"commands_applied", ec.commands_applied});
      dr.counters.push_back({"commands_corrupt", ec.commands_corrupt});
      dr.counters.push_back({"commands_stale", ec.commands_stale});
      dr.counters.push_back({"command_timeouts", ec.timeouts});
      dr.counters.push_back({"feedback_sent", ec.feedback_sent});
    }
    report.nodes.push_back(dr);
    NodeCounters vi{"vision", {}};
    add_can_counters(vi, vision_.counters());
    vi.counters.push_back({"references_sent", references_sent});
    if (vision != nullptr) {
      vi.counters.push_back({"camera_frames", vision->references().frames()});
      vi.counters.push_back({"frames_without_estimate", vision->references().frames_without_estimate()});
      vi.counters.push_back({"rearms", vision->rearms()});
    }
    report.nodes.push_back(vi);
    NodeCounters be{"bench", {}};
    add_can_counters(be, bench_.counters());
    be.counters.push_back({"commands_sent", bench_sent});
    report.nodes.push_back(be);
    return report;
  }

 private:
  static hal::VirtualCanFaults faults(const Scenario& s) {
    hal::VirtualCanFaults f;
    f.loss = s.bus.loss;
    f.corruption = s.bus.corruption;
    f.duplication = s.bus.duplication;
    f.reorder = s.bus.reorder;
    f.latency_us = static_cast<std::uint64_t>(s.bus.latency_us);
    f.jitter_us = static_cast<std::uint64_t>(s.bus.jitter_us);
    return f;
  }

  static void add_can_counters(NodeCounters& n, const hal::CanCounters& c) {
    n.counters.push_back({"tx_frames", c.tx_frames});
    n.counters.push_back({"tx_dropped", c.tx_dropped});
    n.counters.push_back({"rx_frames", c.rx_frames});
    n.counters.push_back({"rx_overruns", c.rx_overruns});
    n.counters.push_back({"rx_filtered", c.rx_filtered});
    n.counters.push_back({"bus_off_events", c.bus_off_events});
    n.counters.push_back({"bus_off_recoveries", c.bus_off_recoveries});
  }

  hal::ManualClock clock_;
  hal::VirtualCanBus bus_;
  Port& fw_;
  Port& driver_;
  Port& vision_;
  Port& bench_;
  TaskPort task_port_;
  NodeClock drive_clock_;
  const Scenario& scenario_;
  std::unique_ptr<DriveEmulator<Port>> emulator_;  // drive.protocol = native
  std::unique_ptr<VescEmulator<Port>> vesc_;       // drive.protocol = vesc
  Motors motors_;
};

/// The share of the divergence bound that counts as the onset of a divergence (RunResult::divergence_onset).
constexpr double kDivergenceOnset = 0.5;

/// Follows the supervisor through a run: state changes (with their time) and whether it ever ran.
class OutcomeTracker {
 public:
  template <class Status>
  void observe(const Status& st, double t) {
    const auto& sv = st.supervisor;
    if (sv.state == protocol::NodeState::kRunning) ran_ = true;
    if (onset_ < 0.0 && static_cast<double>(st.divergence) >= kDivergenceOnset) onset_ = t;
    if (first_ || sv.state != state_ || sv.faults != faults_) {
      std::string e = protocol::node_state_name(sv.state);
      if (sv.faults != 0) {
        char bits[16];
        std::snprintf(bits, sizeof bits, " 0x%04X", static_cast<unsigned>(sv.faults));
        e += bits;
      }
      if (!first_ || sv.state != protocol::NodeState::kBoot) events_.push_back({t, e});
      first_ = false;
      state_ = sv.state;
      faults_ = sv.faults;
    }
  }

  void finish(RunResult& r) const {
    r.final_state = protocol::node_state_name(state_);
    r.final_faults = faults_;
    r.divergence_onset = onset_;
    r.events = events_;
    if (!ran_) {
      r.outcome = RunOutcome::kNeverEnabled;
    } else {
      r.outcome = state_ == protocol::NodeState::kRunning ? RunOutcome::kCompleted : RunOutcome::kStopped;
    }
  }

 private:
  bool first_ = true;
  bool ran_ = false;
  protocol::NodeState state_ = protocol::NodeState::kBoot;
  std::uint32_t faults_ = 0;
  double onset_ = -1.0;
  std::vector<std::pair<double, std::string>> events_;
};

/// One run of controller C with the world W.
template <class C, class World>
RunResult run_in(const Scenario& s, World& world, const typename C::Settings& settings, const TickSink& sink,
                 bool virtual_bus) {
  using R = Robot<C, World>;
  auto robot = std::make_unique<R>(s, world, settings, virtual_bus);  // large: not on the stack
  SummaryBuilder summary;
  OutcomeTracker outcome;
  robot->run([&](const TickRecord& r, const typename R::Task& t) {
    summary.add(r);
    outcome.observe(t.status(), r.t);
    if (sink) sink(r);
  });
  RunResult result;
  result.summary = summary.finish(s.goal, controller_covariance_resets(robot->task().controller()));
  outcome.finish(result);
  result.divergence_peak = static_cast<double>(robot->task().divergence().peak());
  if (const auto* v = robot->references().vision();
      v != nullptr && s.vision.bridge_distance > 0.0 && s.vision.bridge_time > 0.0)
    result.vision_bridged_frames = v->references().bridged_frames();
  if constexpr (std::is_same_v<World, VirtualBusWorld>) {
    result.bus =
        world.report(robot->task(), robot->schedule().ticks * robot->schedule().period_us,
                     robot->references().sent(), robot->references().vision(), robot->bench().sent());
  }
  return result;
}

template <class F>
RunResult dispatch(const Scenario& s, F&& f) {
  return s.scalar == Scalar::kFloat ? dispatch_controller<float>(s, f) : dispatch_controller<double>(s, f);
}

void check_times(const Scenario& s) {
  if (!(s.T > 0.0) || !(s.duration > 0.0)) throw std::invalid_argument("T and duration must be > 0");
}

}  // namespace

const char* to_string(RunOutcome o) {
  switch (o) {
    case RunOutcome::kCompleted:
      return "completed";
    case RunOutcome::kNeverEnabled:
      return "never_enabled";
    case RunOutcome::kStopped:
      return "stopped";
  }
  return "unknown";
}

Eigen::Vector2d disturbance_at(const Disturbance& d, double t, std::mt19937_64& rng) {
  Eigen::Vector2d tau = Eigen::Vector2d::Zero();
  if (d.pulse_duration > 0.0 && t >= d.pulse_start && t < d.pulse_start + d.pulse_duration)
    tau = d.pulse_torque;
  if (d.noise > 0.0) {
    std::normal_distribution<double> n(0.0, d.noise);
    tau(0) += n(rng);
    tau(1) += n(rng);
  }
  return tau;
}

RunResult run_closed_loop(const Scenario& s, const TickSink& sink) {
  check_times(s);
  return dispatch(s, [&]<class C>(std::type_identity<C>, const typename C::Settings& cs) {
    const auto world = in_process_world(s);
    return run_in<C>(s, *world, cs, sink, false);
  });
}

RunResult run_virtual_bus(const Scenario& s, std::ostream* canlog, const TickSink& sink) {
  check_times(s);
  if (!(s.bus.reference_rate > 0.0)) throw std::invalid_argument("bus.reference_rate must be > 0");
  return dispatch(s, [&]<class C>(std::type_identity<C>, const typename C::Settings& cs) {
    auto world = std::make_unique<VirtualBusWorld>(s, canlog, loop_schedule(s, true).controller);
    if (!world->configure(task_config<float>(s, true)))
      throw std::invalid_argument("the drives refused their configuration");
    return run_in<C>(s, *world, cs, sink, true);
  });
}

RunLog record_closed_loop(const Scenario& s) {
  RunLog log;
  log.result = run_closed_loop(s, [&](const TickRecord& r) { log.ticks.push_back(r); });
  return log;
}

RunLog record_virtual_bus(const Scenario& s, std::ostream* canlog) {
  RunLog log;
  log.result = run_virtual_bus(s, canlog, [&](const TickRecord& r) { log.ticks.push_back(r); });
  return log;
}

}  // namespace diffbot::sim
