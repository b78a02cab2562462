#pragma once
/// The virtual-bus world of run_robot() (runner/robot_loop.hpp): the task's drives are a drive link on the
/// virtual CAN bus with the scenario's faults, and the drive emulator (or two VESC emulators) with the plant
/// sit behind it on their own ports. Host only.

#include <memory>
#include <ostream>

#include "bus/local_time_port.hpp"
#include "diffbot/app/drive_link.hpp"
#include "diffbot/hal/virtual_can.hpp"
#include "runner/node_configs.hpp"
#include "runner/robot.hpp"

namespace diffbot::sim {

/// The virtual-bus world: the drive emulator with the plant on its own port, reached by the task through
/// its drive link: the native protocol (DriveEmulator) or two VESCs (VescEmulator), by drive.protocol; the
/// bus carries the scenario's faults.
class VirtualBusWorld {
 public:
  using Port = hal::VirtualCanPort;
  using TaskPort = LocalTimePort<Port>;  // the controller stamps frames on its own clock
  using Motors = app::DriveLink<TaskPort>;
  static constexpr bool kVirtualBus = true;  ///< the task's schedule and configuration for a real bus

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

}  // namespace diffbot::sim
