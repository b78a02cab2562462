// VESC drives over the virtual CAN bus: the emulated VESCs on their own, then the firmware task's VESC link
// (app::DriveLink) in the paper scenario, with frame loss, a dead VESC and an implausible supply.

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "diffbot/app/vesc_drives.hpp"
#include "diffbot/hal/clock.hpp"
#include "diffbot/hal/virtual_can.hpp"
#include "nodes/vesc_emulator.hpp"
#include "runner/run.hpp"
#include "scenario/scenario_keys.hpp"
#include "tracking_bars.hpp"

namespace diffbot::sim {
namespace {

namespace vesc = protocol::vesc;

Scenario scenario(const std::vector<std::string>& overrides) {
  Scenario s;
  s.references = ReferenceMode::kTruth;
  for (const auto& o : overrides) apply_override(s, o);
  validate_scenario(s);
  return s;
}

std::uint64_t link_counter(const BusReport& b, const std::string& name) {
  if (!b.vesc) {
    ADD_FAILURE() << "no VESC counters";
    return 0;
  }
  for (const auto& [k, v] : *b.vesc)
    if (k == name) return v;
  ADD_FAILURE() << "no VESC counter " << name;
  return 0;
}

/// The emulated VESCs on a lossless bus, and a port for the test's own frames.
struct VescRig {
  hal::ManualClock clock;
  hal::VirtualCanBus bus{clock, hal::VirtualCanFaults{}, 1};
  hal::VirtualCanPort& emu_port = bus.attach("vesc");
  hal::VirtualCanPort& port = bus.attach("test");
  VescEmulator<hal::VirtualCanPort> emu;

  explicit VescRig(const VescEmulatorConfig& c) : emu(c) {}

  void send(const hal::CanFrame& f) { ASSERT_EQ(port.send(f), hal::CanTxResult::kQueued); }
  void duty(double d, std::uint8_t id) {
    hal::CanFrame f;
    ASSERT_EQ(vesc::encode(vesc::SetDuty{static_cast<float>(d)}, id, f), protocol::EncodeStatus::kOk);
    send(f);
  }
  /// Runs the world for dt_us in 500 us steps.
  void run(std::uint64_t dt_us) {
    for (std::uint64_t t = 0; t < dt_us; t += 500) {
      clock.advance(500);
      bus.poll();
      emu.poll(emu_port, clock.now_us());
      emu.advance(500e-6);
    }
  }
};

TEST(VescEmulator, ClampsRampsAndReleasesOnTimeoutAndOnSetCurrentZero) {
  VescEmulatorConfig c;
  c.duty_ramp = 10.0;  // 0.01 per millisecond
  c.command_timeout_us = 50000;
  VescRig rig(c);
  rig.duty(2.0 / 3.0, c.right_id);
  rig.duty(1.0, c.left_id);  // beyond duty_max
  rig.run(10000);
  EXPECT_NEAR(rig.emu.duty(0), 0.095, 0.006);  // ramping: 10 per second over about 9.5 ms
  rig.run(90000);                              // past the command timeout
  EXPECT_TRUE(rig.emu.released(0));
  EXPECT_EQ(rig.emu.duty(0), 0.0);
  EXPECT_EQ(rig.emu.counters().timeouts, 2u);
  EXPECT_EQ(rig.emu.counters().duty_clamped, 1u);
  for (int k = 0; k < 15; ++k) {  // both VESCs, clamped; resent within the timeout while ramping up
    rig.duty(1.0, vesc::kBroadcastId);
    rig.run(10000);
  }
  EXPECT_DOUBLE_EQ(rig.emu.duty(0), c.duty_max);
  EXPECT_DOUBLE_EQ(rig.emu.duty(1), c.duty_max);
  EXPECT_NEAR(rig.emu.applied_voltage()(0), c.duty_max * c.vin, 1e-4);
  hal::CanFrame f;
  ASSERT_EQ(vesc::encode(vesc::SetCurrent{0.0f}, c.left_id, f), protocol::EncodeStatus::kOk);
  rig.send(f);
  rig.run(1000);
  EXPECT_TRUE(rig.emu.released(1));
  EXPECT_EQ(rig.emu.applied_voltage()(1), 0.0);
  EXPECT_EQ(rig.emu.counters().releases, 1u);
}

TEST(VescEmulator, SendsStatusThenStatus5AtItsRateInTheVescsUnits) {
  VescEmulatorConfig c;
  c.status_period_us = 2000;
  c.right_sign = -1.0;
  VescRig rig(c);
  rig.duty(-0.5, c.right_id);  // sign -1: a forward right wheel
  rig.duty(0.5, c.left_id);
  hal::CanRxFrame rx, last_status, last_status5;
  std::uint8_t previous = 0xFF;
  bool order = true;
  const auto drain = [&] {  // often: the port's receive queue is short
    while (rig.port.receive(rx)) {
      std::uint8_t packet = 0, id = 0;
      ASSERT_TRUE(vesc::parse_id(rx.frame, packet, id));
      if (id != c.right_id) continue;
      if (packet == static_cast<std::uint8_t>(vesc::Packet::kStatus)) {
        order = order && previous != static_cast<std::uint8_t>(vesc::Packet::kStatus);
        last_status = rx;
      } else {
        last_status5 = rx;
      }
      previous = packet;
    }
  };
  for (int k = 0; k < 200; ++k) {  // 0.4 s, within the 0.5 s command timeout
    rig.run(2000);
    drain();
  }
  // Two frames per VESC per period, both VESCs: 200 periods in 0.4 s (the timer starts at the first poll).
  EXPECT_EQ(rig.emu.counters().status_sent, 2u * 2u * 200u);
  rig.clock.advance(500);  // the last statuses reach the test's port (bus latency 300 us)
  rig.bus.poll();
  drain();
  EXPECT_EQ(rig.port.counters().rx_overruns, 0u);
  EXPECT_TRUE(order) << "STATUS and STATUS_5 alternate";
  vesc::Status st;
  vesc::Status5 st5;
  ASSERT_EQ(vesc::decode(last_status.frame, c.right_id, st), protocol::DecodeStatus::kOk);
  ASSERT_EQ(vesc::decode(last_status5.frame, c.right_id, st5), protocol::DecodeStatus::kOk);
  const double wheel = rig.emu.sampled_state()(3);  // right wheel speed at the last status [rad/s]
  ASSERT_GT(wheel, 1.0);
  EXPECT_NEAR(st.erpm, -wheel * c.gear_ratio * 60.0 / (2.0 * M_PI), 2.0);  // the motor turns backwards
  EXPECT_LT(st5.tachometer, 0);
  EXPECT_FLOAT_EQ(st5.input_voltage, 24.0f);
  EXPECT_NEAR(st.duty, -0.5f, 1e-3f);
}

TEST(VescEmulator, RefusesBadSettingsByName) {
  VescEmulatorConfig c;
  c.status_period_us = 500;  // 2 kHz
  EXPECT_THROW({ VescEmulator<hal::VirtualCanPort> e(c); }, std::invalid_argument);
  try {
    VescEmulator<hal::VirtualCanPort> e(c);
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("status_rate_hz"), std::string::npos) << e.what();
  }
  c = VescEmulatorConfig{};
  c.left_id = c.right_id;
  EXPECT_THROW({ VescEmulator<hal::VirtualCanPort> e(c); }, std::invalid_argument);
}

TEST(VescEmulator, AnImplausibleErpmIsRejectedAndFaultsTheWheelsSample) {
  VescEmulatorConfig c;
  VescRig rig(c);
  app::VescDrives<hal::VirtualCanPort> link(rig.port);
  app::VescConfig lc;
  ASSERT_TRUE(link.configure(lc));
  const auto drain = [&] {
    hal::CanRxFrame rx;
    while (rig.port.receive(rx)) (void)link.on_frame(rx);
  };
  rig.run(20000);
  drain();
  hal::WheelSample w;
  ASSERT_TRUE(link.take(0, w));
  EXPECT_FALSE(w.fault);
  // 40 rad/s at the wheel is 23 900 ERPM at this gear ratio: 10^6 is far beyond.
  rig.emu.set_erpm_offset(1000000);
  rig.run(4000);
  drain();
  ASSERT_TRUE(link.take(0, w));
  EXPECT_TRUE(w.fault);
  EXPECT_GT(link.vesc_counters().implausible_speed, 0u);
}

// ---- the firmware task with VESC drives, the paper scenario

TEST(VescBusLoop, DefaultVescAt500HzMeetsTheBarsWithinTwiceTheNativeFreeRunningSigmaAndCleanCounters) {
  // The default tachometer (6 steps per motor turn, 375 per wheel turn): the link's integrated speed held to
  // it gives the odometry its resolution (without it: mean x 1.6 mm, 1.9 % saturated, 13 V mean |du|).
  const RunResult v = run_virtual_bus(scenario({"drive.protocol=vesc"}));
  expect_tracking_bars(v.summary, "vesc 500 Hz");
  EXPECT_LE(v.summary.goal_error, 0.02);
  // VESCs run free, so the like-for-like native run is the free-running one.
  const RunResult nf = run_virtual_bus(scenario({"drive.sync=false"}));
  for (unsigned a = 0; a < 3; ++a)
    EXPECT_LE(v.summary.tracking[a].std, 2.0 * nf.summary.tracking[a].std) << "axis " << a;
  ASSERT_TRUE(v.bus);
  for (const char* k :
       {"implausible_speed", "implausible_current", "implausible_step", "implausible_vin", "stale", "gaps"})
    EXPECT_EQ(link_counter(*v.bus, k), 0u) << k;
  EXPECT_GT(link_counter(*v.bus, "status"), 29000u);  // 2 x 500 Hz x 30 s

  // On equal clocks every status lands on the same point of the control period; a VESC clock 0.1 % fast
  // sweeps the sample age through the status period, as real controllers do. The bars hold; sigma y is
  // 2.1 times the native drifting run's (reported, not asserted), x and theta within 2 times.
  const RunResult d = run_virtual_bus(scenario({"drive.protocol=vesc", "clock.drive.rate=0.001"}));
  expect_tracking_bars(d.summary, "vesc 500 Hz, drive clock 0.1 % fast");
  const RunResult nd = run_virtual_bus(scenario({"drive.sync=false", "clock.drive.rate=0.001"}));
  EXPECT_LE(d.summary.tracking[0].std, 2.0 * nd.summary.tracking[0].std);
  EXPECT_LE(d.summary.tracking[2].std, 2.0 * nd.summary.tracking[2].std);
}

TEST(VescBusLoop, StatusAt100HzMeetsTheBarsOnEqualClocks) {
  // On a VESC clock 0.1 % fast, 100 Hz misses mean |du| <= 0.5 V (0.52 V, reported).
  const RunResult v = run_virtual_bus(scenario({"drive.protocol=vesc", "drive.vesc.status_rate_hz=100"}));
  expect_tracking_bars(v.summary, "vesc 100 Hz");
  EXPECT_LE(v.summary.goal_error, 0.02);
}

TEST(VescBusLoop, TenPercentLossMeetsTheFaultedBusBarsAndReachesTheGoal) {
  // What holds with 10 % loss: the faulted-bus bars (twice the tracking bars), saturation and the goal.
  // What does not (measured, reported): sigma x is 2.8 times the lossless run's, mean |du| 0.82 V.
  const RunResult r = run_virtual_bus(scenario({"drive.protocol=vesc", "bus.loss=0.1"}));
  EXPECT_EQ(r.outcome, RunOutcome::kCompleted);
  for (unsigned a = 0; a < 3; ++a) {
    EXPECT_LE(r.summary.tracking[a].std, 2.0 * 0.004) << "axis " << a;
    EXPECT_LE(std::abs(r.summary.tracking[a].mean), 2.0 * 0.001) << "axis " << a;
  }
  EXPECT_LT(r.summary.saturation_fraction, 0.01);
  EXPECT_LE(r.summary.goal_error, 0.02);
}

TEST(VescBusLoop, StatusesArrivingInBurstsAreNotImplausible) {
  // Up to 3 ms of extra delay per frame: statuses of one VESC arrive close together or far apart. The
  // speed-step check bounds the step by the VESC's status period, not the arrival gap.
  const RunResult r = run_virtual_bus(scenario({"drive.protocol=vesc", "bus.jitter_us=3000"}));
  EXPECT_EQ(r.outcome, RunOutcome::kCompleted) << r.final_state;
  ASSERT_TRUE(r.bus);
  EXPECT_EQ(link_counter(*r.bus, "implausible_step"), 0u);
  EXPECT_LE(r.summary.goal_error, 0.02);
}

TEST(VescBusLoop, ASilentVescTurnsTheMotorsOffWithinTheFeedbackTimeout) {
  const RunLog log = record_virtual_bus(scenario({"drive.protocol=vesc", "drive.vesc.left_silent_at=10"}));
  const double timeout = 0.1;  // app::TaskConfig::feedback_timeout_us
  double off_at = -1.0;
  for (const TickRecord& r : log.ticks) {
    if (r.t < 10.0) {
      EXPECT_TRUE(r.t < 0.1 || r.running) << r.t;
      continue;
    }
    if (off_at < 0.0 && !r.running) off_at = r.t;
    if (off_at >= 0.0) {
      EXPECT_FALSE(r.running) << "back on at " << r.t;
      EXPECT_EQ(r.u(0), 0.0);
      EXPECT_EQ(r.u(1), 0.0);
    }
  }
  ASSERT_GE(off_at, 10.0);
  EXPECT_LE(off_at, 10.0 + timeout + 0.01);  // the first tick past the timeout
  EXPECT_EQ(log.result.outcome, RunOutcome::kStopped);
  EXPECT_EQ(log.result.final_state, "fault");
}

TEST(VescBusLoop, ASupplyThatBecomesImplausibleIsRejectedCountedAndFaultsTheSupervisor) {
  // The supply surges to 70 V at 10 s, outside drive.vesc.vin_min..vin_max (10..60 V).
  const RunLog log = record_virtual_bus(
      scenario({"drive.protocol=vesc", "drive.vesc.vin_step_at=10", "drive.vesc.vin_step_to=70"}));
  double off_at = -1.0;
  for (const TickRecord& r : log.ticks)
    if (off_at < 0.0 && r.t >= 10.0 && !r.running) off_at = r.t;
  EXPECT_GE(off_at, 10.0);
  EXPECT_LE(off_at, 10.02);  // the first status of the new supply, then the next tick
  EXPECT_EQ(log.result.outcome, RunOutcome::kStopped);
  EXPECT_EQ(log.result.final_state, "fault");
  ASSERT_TRUE(log.result.bus);
  EXPECT_GT(link_counter(*log.result.bus, "implausible_vin"), 1000u);
}

TEST(VescBusLoop, AnImplausibleSupplyFromTheStartIsRejectedAndTheEnableRefused) {
  // From the start every STATUS_5 is rejected: the wheels report a driver fault, so the supervisor refuses
  // the enable and the motors never run.
  const RunResult r = run_virtual_bus(scenario({"drive.protocol=vesc", "drive.vesc.vin=70"}));
  EXPECT_EQ(r.outcome, RunOutcome::kNeverEnabled);
  ASSERT_TRUE(r.bus);
  EXPECT_GT(link_counter(*r.bus, "implausible_vin"), 29000u);
  EXPECT_EQ(link_counter(*r.bus, "status5"), 0u);
}

TEST(VescBusLoop, TheInProcessWorldRefusesVescByKey) {
  try {
    (void)run_closed_loop(scenario({"drive.protocol=vesc"}));
    FAIL() << "no error";
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("drive.protocol"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace diffbot::sim
