// The robot over the virtual CAN bus: the firmware task, the driver emulator and the reference source, for
// the paper scenario with and without faults.

#include "runner/run.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <sstream>
#include <vector>

#include "diffbot/hal/virtual_can.hpp"
#include "diffbot/protocol/messages.hpp"
#include "nodes/drive_emulator.hpp"
#include "runner/metrics.hpp"
#include "scenario/scenario_keys.hpp"
#include "tracking_bars.hpp"

namespace diffbot::sim {
namespace {

Scenario scenario(const std::vector<std::string>& overrides) {
  Scenario s;
  s.references = ReferenceMode::kTruth;  // the vision chain over the bus: vision_loop_test.cpp
  for (const auto& o : overrides) apply_override(s, o);
  return s;
}

std::uint64_t counter(const BusReport& b, const std::string& node, const std::string& name) {
  for (const auto& n : b.nodes) {
    if (n.name != node) continue;
    for (const auto& [k, v] : n.counters)
      if (k == name) return v;
  }
  ADD_FAILURE() << "no counter " << node << "." << name;
  return 0;
}

TEST(BusLoop, PaperScenarioTracksAsTheInProcessLoopDoesWithinTheMeasuredGap) {
  const Scenario s = scenario({});
  const RunSummary direct = run_closed_loop(s).summary;
  const RunLog log = record_virtual_bus(s);
  const RunSummary bus = log.result.summary;
  // Both runs are the firmware task with odometry from encoder counts and references every tick; they differ
  // in the drives. In process the plant is sampled as the task ticks and its voltage applies at once; over
  // the bus the task ticks 0.5 ms after the sample (bus.controller_phase_us), the command reaches the
  // driver after the bus latency, and speed and current arrive quantised by the protocol. Measured: sigma x
  // +0.3 %, theta +4 %, y +59 % (6.6e-6 against 4.2e-6 m: the delay acts on the lateral error, which is a
  // few micrometres). Checked as measured, so that a regression shows: the bus no more than 10 % worse on x
  // and theta and 75 % on y, and not 20 % better (that would hint at a broken comparison); the means within
  // the worse-side share of the in-process RMSE.
  const std::array<double, 3> worse_by{0.10, 0.75, 0.10};
  for (unsigned a = 0; a < 3; ++a) {
    EXPECT_LE(bus.tracking[a].std, (1 + worse_by[a]) * direct.tracking[a].std) << "axis " << a;
    EXPECT_GE(bus.tracking[a].std, 0.8 * direct.tracking[a].std) << "axis " << a;
    EXPECT_LE(bus.tracking[a].rmse, (1 + worse_by[a]) * direct.tracking[a].rmse) << "axis " << a;
    EXPECT_GE(bus.tracking[a].rmse, 0.8 * direct.tracking[a].rmse) << "axis " << a;
    EXPECT_NEAR(bus.tracking[a].mean, direct.tracking[a].mean, worse_by[a] * direct.tracking[a].rmse)
        << "axis " << a;
  }
  EXPECT_LT(bus.saturation_fraction, 0.01);
  EXPECT_LE(bus.mean_abs_du, 0.5);
  EXPECT_LE(bus.goal_error, 0.02);
  ASSERT_TRUE(log.result.bus);
  EXPECT_EQ(counter(*log.result.bus, "controller", "rejected_wrong_crc"), 0u);
  EXPECT_EQ(counter(*log.result.bus, "controller", "stale_frames"), 0u);
  EXPECT_LT(log.result.bus->load_500k, 0.2);
}

TEST(BusLoop, FreeRunningDrivesAnyFeedbackAgeMeetsTheBarsWithinThreeTimesTheHalfMillisecondSigma) {
  // Free-running drives: the task computes 0.5, 5 and 9.5 ms after the drive's sample. IONC predicts the
  // sample forward to actuation (docs/ionc_design.md, "Sample age"); without that it saturates on most ticks
  // from 5 ms on, which the last run pins.
  const RunSummary near =
      run_virtual_bus(scenario({"drive.sync=false", "bus.controller_phase_us=500"})).summary;
  expect_tracking_bars(near, "phase 0.5 ms");
  for (const char* phase : {"bus.controller_phase_us=5000", "bus.controller_phase_us=9500"}) {
    const RunSummary m = run_virtual_bus(scenario({"drive.sync=false", phase})).summary;
    expect_tracking_bars(m, phase);
    EXPECT_LE(m.goal_error, 0.02) << phase;
    for (unsigned a = 0; a < 3; ++a) EXPECT_LE(m.tracking[a].std, 3.0 * near.tracking[a].std) << phase << a;
  }
  const RunSummary off = run_virtual_bus(scenario({"drive.sync=false", "bus.controller_phase_us=9500",
                                                   "controller.predict_to_actuation=false"}))
                             .summary;
  EXPECT_GT(off.saturation_fraction, 0.2);
}

TEST(BusLoop, SyncCycleTracksAsTheInProcessLoopAtEveryDriveClockError) {
  // The drives sample on the task's Sync whatever their own oscillator does: a drive clock 1 % slow or fast,
  // started 3.7 ms out of phase, tracks within 1.5x of the in-process loop's sigma.
  const RunSummary direct = run_closed_loop(scenario({})).summary;
  for (const char* rate : {"clock.drive.rate=-0.01", "clock.drive.rate=0.01"}) {
    const RunSummary m = run_virtual_bus(scenario({rate, "clock.drive.offset_us=3700"})).summary;
    expect_tracking_bars(m, rate);
    EXPECT_LE(m.goal_error, 0.02) << rate;
    EXPECT_EQ(m.late_ticks, 0u) << rate;
    for (unsigned a = 0; a < 3; ++a) EXPECT_LE(m.tracking[a].std, 1.5 * direct.tracking[a].std) << rate << a;
  }
}

TEST(BusLoop, TenPercentLossAndOnePercentCorruptionStillMeetTheBarsWithinTwiceAndEveryCorruptionIsCaught) {
  const Scenario s = scenario({"bus.loss=0.1", "bus.corruption=0.01"});
  const RunLog log = record_virtual_bus(s);
  const RunSummary m = log.result.summary;
  expect_tracking_bars(m, "10 % loss, 1 % corruption", 2.0);
  EXPECT_LE(m.goal_error, 0.02);
  ASSERT_TRUE(log.result.bus);
  const BusReport& b = *log.result.bus;
  EXPECT_GT(b.lost, 1000u);
  ASSERT_GT(b.corrupted, 50u);
  // The controller listens to commands, feedback and references; the driver to motor commands.
  const protocol::NodeIds ids{};
  std::uint64_t to_controller = 0, to_driver = 0;
  for (std::uint32_t id : b.corrupted_ids) {
    const auto kind = protocol::identify(id, ids);
    if (kind == protocol::MessageKind::kMotorFeedbackRight ||
        kind == protocol::MessageKind::kMotorFeedbackLeft || kind == protocol::MessageKind::kReference ||
        kind == protocol::MessageKind::kCommand)
      ++to_controller;
    if (kind == protocol::MessageKind::kMotorCommand) ++to_driver;
  }
  EXPECT_EQ(counter(b, "controller", "rejected_wrong_crc"), to_controller)
      << "every corrupted frame detected";
  EXPECT_EQ(counter(b, "driver", "commands_corrupt"), to_driver);
  for (const auto& [t, state] : log.result.events)
    EXPECT_FALSE(state.starts_with("fault")) << state << " at " << t << " s";
}

struct StopRun {
  RunLog log;
  std::string canlog;
};

StopRun run_with_stop(const std::vector<std::string>& extra) {
  std::vector<std::string> o = {"bus.reference_stop_at=8", "duration=12"};
  o.insert(o.end(), extra.begin(), extra.end());
  const Scenario s = scenario(o);
  std::ostringstream canlog;
  StopRun r{record_virtual_bus(s, &canlog), canlog.str()};
  return r;
}

/// Times [s] of the reference frames in a candump -L log.
std::vector<double> reference_times(const std::string& canlog) {
  const auto id = protocol::frame_id(protocol::MessageKind::kReference, protocol::NodeIds{});
  char want[8];
  std::snprintf(want, sizeof want, " %03X#", static_cast<unsigned>(id));
  std::vector<double> t;
  std::istringstream in(canlog);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(want) != std::string::npos) t.push_back(std::stod(line.substr(1, 17)));
  }
  return t;
}

TEST(BusLoop, StoppedReferenceStreamBrakesWithinOneTickOfTheDeadlineAndTheRobotStops) {
  const StopRun r = run_with_stop({});
  const auto refs = reference_times(r.canlog);
  ASSERT_FALSE(refs.empty());
  const double last = refs.back();
  EXPECT_LT(last, 8.0);
  const double deadline = last + 300e-6 + 0.25;  // arrival (send + bus latency) plus the timeout
  // The first tick of the fault, from the event list.
  double fault_at = -1;
  for (const auto& [t, state] : r.log.result.events)
    if (state == "fault 0x0001") fault_at = t;  // reference timeout
  ASSERT_GT(fault_at, 0) << "no fault state";
  const double tick_time = fault_at + 0.0005;  // the task runs half a millisecond after the period boundary
  EXPECT_GT(tick_time, deadline);
  EXPECT_LE(tick_time - deadline, 0.01) << "braking starts within one tick after the deadline";
  // From that tick on the reference twist only falls, and the wheels come to rest.
  const auto& ticks = r.log.ticks;
  const auto k0 = static_cast<std::size_t>(std::llround(fault_at / 0.01));
  ASSERT_LT(k0 + 150, ticks.size());
  EXPECT_LT(std::abs(ticks[k0].v_ref), std::abs(ticks[k0 - 1].v_ref)) << "commanded to rest at once";
  for (std::size_t k = k0 + 1; k < ticks.size(); ++k)
    ASSERT_LE(std::abs(ticks[k].v_ref), std::abs(ticks[k - 1].v_ref) + 1e-9) << "tick " << k;
  EXPECT_LT(ticks.back().plant.segment<2>(3).cwiseAbs().maxCoeff(), 0.05) << "the wheels are at rest";
  for (std::size_t k = k0; k < ticks.size(); ++k) ASSERT_TRUE(ticks[k].u.allFinite());
}

TEST(BusLoop, HeartbeatReportsTheReferenceTimeout) {
  const StopRun r = run_with_stop({});
  const protocol::NodeIds ids{};
  const auto hb_id = protocol::frame_id(protocol::MessageKind::kHeartbeat, ids);
  char want[8];
  std::snprintf(want, sizeof want, " %03X#", static_cast<unsigned>(hb_id));
  std::istringstream in(r.canlog);
  std::string line;
  bool seen_fault = false;
  while (std::getline(in, line)) {
    const auto at = line.find(want);
    if (at == std::string::npos) continue;
    hal::CanFrame f;
    f.id = hb_id;
    f.dlc = 8;
    const std::string hex = line.substr(at + 5);
    for (unsigned i = 0; i < 8; ++i)
      f.data[i] = static_cast<std::uint8_t>(std::stoul(hex.substr(2 * i, 2), nullptr, 16));
    protocol::Heartbeat hb;
    std::uint8_t c = 0;
    ASSERT_EQ(protocol::decode(f, ids, hb, c), protocol::DecodeStatus::kOk) << line;
    if (hb.state == protocol::NodeState::kFault && (hb.faults & protocol::kFaultReferenceTimeout))
      seen_fault = true;
  }
  EXPECT_TRUE(seen_fault);
}

TEST(BusLoop, ResumesOnlyAfterClearAndFreshFrames) {
  // Fresh frames alone (from 9 s) do not resume; the clear at 10 s does.
  const StopRun r = run_with_stop({"bus.reference_resume_at=9", "bus.clear_at=10", "duration=30"});
  std::vector<std::pair<double, std::string>> ev = r.log.result.events;
  ASSERT_GE(ev.size(), 4u);
  EXPECT_EQ(ev[1].second, "running");
  EXPECT_EQ(ev[2].second, "fault 0x0001");
  EXPECT_EQ(ev[3].second, "running");
  EXPECT_GE(ev[3].first, 10.0);
  EXPECT_LT(ev[3].first, 10.02);
  const auto& last = r.log.ticks.back();
  EXPECT_LT((last.plant.segment<2>(0) - Eigen::Vector2d(3.8, -0.8)).norm(), 0.05)
      << "reaches the goal after all";
}

TEST(BusLoop, ClearWithoutFreshFramesIsRefused) {
  const StopRun r = run_with_stop({"bus.clear_at=9"});
  for (const auto& [t, state] : r.log.result.events) {
    if (t > 8.3) {
      EXPECT_NE(state, "running") << "at " << t;
    }
  }
  EXPECT_GE(counter(*r.log.result.bus, "controller", "commands_refused"), 1u);
}

TEST(BusLoop, BusOffIsRecoveredAndCounted) {
  const Scenario s = scenario({"bus.bus_off_start=5", "bus.bus_off_duration=0.02", "duration=10"});
  const RunLog log = record_virtual_bus(s);
  EXPECT_EQ(counter(*log.result.bus, "controller", "bus_off_events"), 1u);
  EXPECT_EQ(counter(*log.result.bus, "controller", "bus_off_recoveries"), 1u);
  EXPECT_GE(counter(*log.result.bus, "controller", "bus_off_seen"), 1u);
}

TEST(BusLoop, SameSeedSameCanLog) {
  const Scenario s = scenario({"bus.loss=0.05", "bus.corruption=0.01", "bus.jitter_us=200", "duration=3"});
  std::ostringstream a, b;
  (void)run_virtual_bus(s, &a);
  (void)run_virtual_bus(s, &b);
  EXPECT_EQ(a.str(), b.str());
  EXPECT_FALSE(a.str().empty());
}

}  // namespace
}  // namespace diffbot::sim

namespace diffbot::sim {
namespace {

/// The drive emulator alone on a virtual bus, with a port that plays the controller's Sync stream.
struct SyncRig {
  SyncRig()
      : bus(clock, hal::VirtualCanFaults{}, 7),
        controller(bus.attach("controller")),
        drive_port(bus.attach("drive")) {
    DriveEmulatorConfig c;
    c.sync_flywheel_margin_us = 2000;
    drive.emplace(c);
  }
  void sync(std::uint8_t counter) {
    hal::CanFrame f;
    ASSERT_EQ(protocol::encode(protocol::Sync{}, counter, protocol::NodeIds{}, f),
              protocol::EncodeStatus::kOk);
    ASSERT_EQ(controller.send(f), hal::CanTxResult::kQueued);
  }
  /// Runs the emulator every 500 us up to `until_us`, collecting the right wheel's feedback counters.
  void run_until(std::uint64_t until_us) {
    while (clock.now_us() < until_us) {
      clock.advance(500);
      drive->poll(drive_port, clock.now_us());
      drive->advance(500e-6, core::Vec2<double>::Zero());
      hal::CanRxFrame rx;
      while (controller.receive(rx))
        if (protocol::identify(rx.frame.id, protocol::NodeIds{}) ==
            protocol::MessageKind::kMotorFeedbackRight)
          counters.push_back(protocol::frame_counter(rx.frame));
    }
  }
  hal::ManualClock clock;
  hal::VirtualCanBus bus;
  hal::VirtualCanPort& controller;
  hal::VirtualCanPort& drive_port;
  std::optional<DriveEmulator<hal::VirtualCanPort>> drive;
  std::vector<std::uint8_t> counters;
};

void expect_consecutive(const std::vector<std::uint8_t>& c) {
  for (std::size_t i = 1; i < c.size(); ++i)
    EXPECT_EQ(c[i], (c[i - 1] + 1) & protocol::kAliveCounterMask) << "feedback " << i;
}

TEST(DriveEmulatorSync, SyncsReadCloseTogetherByALateStartKeepTheFeedbackInSequence) {
  // A process that starts late reads its first two Syncs 2 ms apart (they were queued): that spacing is not
  // the controller's period, so the flywheel must not run at it and sample ahead of the stream.
  SyncRig r;
  r.sync(1);
  r.run_until(2000);
  r.sync(2);
  for (std::uint8_t k = 3; k <= 8; ++k) {
    r.run_until(10000u * (k - 2u));
    r.sync(k);
  }
  r.run_until(70000);
  ASSERT_EQ(r.counters.size(), 8u);
  expect_consecutive(r.counters);
  EXPECT_EQ(r.drive->counters().syncs_missed, 0u);
}

TEST(DriveEmulatorSync, ALostSyncIsSampledOnTheFlywheelAndItsLateArrivalIsNotAnsweredAgain) {
  SyncRig r;
  std::uint8_t k = 0;
  for (; k < 6; ++k) {
    r.sync(k);
    r.run_until(10000u * (k + 1u));
  }
  // The Sync of cycle 6 is 3 ms late: past the 2 ms margin, the flywheel has sampled cycle 6 already.
  r.run_until(63000);
  r.sync(6);
  r.run_until(70000);
  r.sync(7);
  r.run_until(80000);
  ASSERT_EQ(r.counters.size(), 8u);
  expect_consecutive(r.counters);
  EXPECT_EQ(r.counters.back(), 7u);
  EXPECT_EQ(r.drive->counters().syncs_missed, 1u);
}

}  // namespace
}  // namespace diffbot::sim
