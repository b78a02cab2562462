#include "diffbot/app/control_task.hpp"

#include <gtest/gtest.h>

#include "diffbot/app/native_drives.hpp"
#include "diffbot/board/control_loop.hpp"

#include <cmath>
#include <cstring>
#include <limits>

#include "diffbot/hal/virtual_can.hpp"

namespace diffbot::app {
namespace {

using protocol::MessageKind;
using Drives = NativeDrives<hal::VirtualCanPort>;
using Task = ControlTask<hal::VirtualCanPort, Drives>;

/// The control task on a virtual bus with a scripted peer playing driver, vision and bench.
struct Rig {
  explicit Rig(const TaskConfig<>& config = TaskConfig<>{})
      : bus(clock, hal::VirtualCanFaults{}, 1),
        fw(bus.attach("controller")),
        peer(bus.attach("peer")),
        drives(fw) {
    EXPECT_TRUE(drives.configure(ids, config.e2e));
    EXPECT_TRUE(task.configure(config));
  }

  void send(const hal::CanFrame& f) { ASSERT_EQ(peer.send(f), hal::CanTxResult::kQueued); }

  template <typename M>
  hal::CanFrame frame(const M& m, protocol::AliveCounter& c) {
    hal::CanFrame f;
    EXPECT_EQ(protocol::encode(m, c.next(), ids, f), protocol::EncodeStatus::kOk);
    return f;
  }

  void feedback() {
    for (int j = 0; j < 2; ++j) {
      protocol::MotorFeedback fb;
      fb.wheel = j == 0 ? protocol::Wheel::kRight : protocol::Wheel::kLeft;
      fb.wheel_speed = 1.0f;
      fb.encoder_count = encoder;
      fb.enabled = true;
      send(frame(fb, feedback_counter[j]));
    }
    encoder = static_cast<std::uint16_t>(encoder + encoder_step);
  }

  void reference(float v, float omega) { send(frame(protocol::Reference{v, omega}, reference_counter)); }
  void command(protocol::CommandCode code) { send(frame(protocol::Command{code}, command_counter)); }

  /// One period: the peer's frames go out at the boundary, the task ticks 0.5 ms later.
  void tick() {
    clock.advance(500);
    task.tick(fw, drives, clock.now_us());
    clock.advance(9500);
  }

  /// Motor commands the task sent since the last call.
  std::vector<protocol::MotorCommand> motor_commands() {
    std::vector<protocol::MotorCommand> out;
    hal::CanRxFrame rx;
    while (peer.receive(rx)) {
      protocol::MotorCommand m;
      std::uint8_t c = 0;
      if (protocol::decode(rx.frame, ids, m, c) == protocol::DecodeStatus::kOk) out.push_back(m);
    }
    return out;
  }

  void run_enabled(int ticks, float v = 0.2f) {
    for (int k = 0; k < ticks; ++k) {
      feedback();
      if (k % 3 == 0) reference(v, 0.0f);
      if (k == 2) command(protocol::CommandCode::kEnable);
      tick();
    }
  }

  hal::ManualClock clock;
  hal::VirtualCanBus bus;
  hal::VirtualCanPort& fw;
  hal::VirtualCanPort& peer;
  protocol::NodeIds ids{};
  Drives drives;
  Task task;
  protocol::AliveCounter feedback_counter[2], reference_counter, command_counter;
  std::uint16_t encoder = 0;
  std::uint16_t encoder_step = 400;  ///< counts per period: 1.5 mm of wheel travel at the defaults
};

/// A reference frame with raw signal codes and a valid CRC: what a broken or hostile sender could put on
/// the wire (the encoder would refuse these values).
hal::CanFrame raw_reference(std::int16_t v_raw, std::int16_t omega_raw, std::uint8_t counter) {
  const protocol::NodeIds ids{};
  hal::CanFrame f;
  EXPECT_EQ(protocol::encode(protocol::Reference{0.0f, 0.0f}, counter, ids, f), protocol::EncodeStatus::kOk);
  std::memcpy(&f.data[2], &v_raw, 2);  // v_r little-endian at byte 2, omega_r at byte 4 (diffbot.dbc)
  std::memcpy(&f.data[4], &omega_raw, 2);
  f.data[0] = protocol::frame_crc(protocol::data_id(f.id), f.data);
  return f;
}

TEST(ControlTask, BootsIdleAndSendsTheHeartbeatAtTenHertz) {
  Rig r;
  int heartbeats = 0;
  for (int k = 0; k < 100; ++k) {
    r.feedback();
    r.tick();
    hal::CanRxFrame rx;
    while (r.peer.receive(rx))
      heartbeats += protocol::identify(rx.frame.id, r.ids) == MessageKind::kHeartbeat;
  }
  EXPECT_EQ(heartbeats, 10);
  EXPECT_EQ(r.task.status().supervisor.state, State::kIdle);
  EXPECT_FALSE(r.task.status().command.enable);
}

TEST(CycleStats, AWindowOfAHundredTicksGivesMinMedianMaxAndTheLateCount) {
  CycleStats c;
  for (int k = 0; k < 99; ++k) c.record(k < 60 ? 1000 : 2500, false);
  EXPECT_EQ(c.last_window().ticks, 0u) << "no window before the hundredth tick";
  c.record(9000, true);
  const CycleSummary& w = c.last_window();
  EXPECT_EQ(w.ticks, 100u);
  EXPECT_EQ(w.age_min_us, 1000u);
  EXPECT_EQ(w.age_median_us, 1000u);
  EXPECT_EQ(w.age_max_us, 9000u);
  EXPECT_EQ(w.late, 1u);
  EXPECT_EQ(c.late_total(), 1u);
  // The next window starts empty; ages at 0 give a median of 0 (the bin's lower edge, within [min, max]), and
  // ages past the histogram's range still give the exact maximum.
  for (int k = 0; k < 100; ++k) c.record(k == 0 ? 50000 : 0, false);
  EXPECT_EQ(c.last_window().age_min_us, 0u);
  EXPECT_EQ(c.last_window().age_median_us, 0u);
  EXPECT_EQ(c.last_window().age_max_us, 50000u);
  EXPECT_EQ(c.last_window().late, 0u);
  EXPECT_EQ(c.ticks_total(), 200u);
}

TEST(ControlTask, TheCycleTimingGoesOutWithTheHeartbeat) {
  // Free-running drives, the task ticking 0.5 ms after the feedback goes out: every tick acts on samples of
  // the same age, and each heartbeat carries the last closed window of the task's statistics.
  TaskConfig<> config;
  config.sync = false;
  Rig r(config);
  std::vector<protocol::TelemetryCycle> sent;
  for (int k = 0; k < 120; ++k) {
    r.feedback();
    r.tick();
    hal::CanRxFrame rx;
    while (r.peer.receive(rx)) {
      protocol::TelemetryCycle t;
      std::uint8_t c = 0;
      if (protocol::decode(rx.frame, r.ids, t, c) == protocol::DecodeStatus::kOk) sent.push_back(t);
    }
  }
  ASSERT_EQ(sent.size(), 12u) << "one per heartbeat";
  EXPECT_EQ(sent[0].age_max_ms, 0.0f) << "no window yet";
  const protocol::TelemetryCycle& last = sent.back();
  const CycleSummary& w = r.task.status().cycle;
  ASSERT_EQ(w.ticks, 100u);
  EXPECT_GT(w.age_min_us, 0u);
  EXPECT_EQ(w.age_min_us, w.age_max_us);
  EXPECT_NEAR(last.age_min_ms, 1e-3f * static_cast<float>(w.age_min_us), 1e-3f);
  EXPECT_NEAR(last.age_median_ms, 1e-3f * static_cast<float>(w.age_median_us), 1e-3f);
  EXPECT_NEAR(last.age_max_ms, 1e-3f * static_cast<float>(w.age_max_us), 1e-3f);
  EXPECT_EQ(last.late, 0u);
}

TEST(ControlTask, EnableStartsTrackingWithFiniteBoundedCommands) {
  Rig r;
  r.run_enabled(50);
  EXPECT_EQ(r.task.status().supervisor.state, State::kRunning);
  const auto cmds = r.motor_commands();
  ASSERT_FALSE(cmds.empty());
  EXPECT_TRUE(cmds.back().enable);
  for (const auto& c : cmds) {
    EXPECT_TRUE(std::isfinite(c.u1) && std::isfinite(c.u2));
    EXPECT_LE(std::abs(c.u1), 24.0f);
  }
  EXPECT_NEAR(r.task.status().twist.v, 0.2f, 1e-6f);
}

TEST(ControlTask, NotFiniteReferenceCodesAreRejectedCountedAndNeverReachTheMotors) {
  Rig r;
  r.run_enabled(30, 0.2f);
  const auto rejected = r.task.counters().decode[protocol::DecodeStatus::kNotFinite];
  // INT16_MIN is the wire's "no valid value" (NaN or Inf at the sender).
  r.send(raw_reference(std::numeric_limits<std::int16_t>::min(), 0, r.reference_counter.next()));
  r.send(raw_reference(100, std::numeric_limits<std::int16_t>::min(), r.reference_counter.next()));
  r.feedback();
  r.tick();
  EXPECT_EQ(r.task.counters().decode[protocol::DecodeStatus::kNotFinite], rejected + 2);
  EXPECT_NEAR(r.task.status().twist.v, 0.2f, 1e-6f) << "the last valid reference still holds";
  EXPECT_TRUE(r.task.status().faults & protocol::kFaultInvalidFrame);
  for (const auto& c : r.motor_commands()) EXPECT_TRUE(std::isfinite(c.u1) && std::isfinite(c.u2));
}

TEST(ControlTask, OutOfRangeReferencesAreRejectedCountedAndNeverReachTheMotors) {
  Rig r;
  r.run_enabled(30, 0.2f);
  const auto rejected = r.task.counters().decode[protocol::DecodeStatus::kOutOfRange];
  r.send(raw_reference(6000, 0, r.reference_counter.next()));    // 6 m/s, beyond the 5 m/s range
  r.send(raw_reference(0, -10001, r.reference_counter.next()));  // -10.001 rad/s
  r.feedback();
  r.tick();
  EXPECT_EQ(r.task.counters().decode[protocol::DecodeStatus::kOutOfRange], rejected + 2);
  EXPECT_NEAR(r.task.status().twist.v, 0.2f, 1e-6f);
  EXPECT_NEAR(r.task.status().twist.omega, 0.0f, 1e-6f);
}

TEST(ControlTask, EncoderRefusesNonFiniteAndOutOfRangeReferences) {
  hal::CanFrame f;
  const protocol::NodeIds ids{};
  EXPECT_EQ(protocol::encode(protocol::Reference{std::nanf(""), 0.0f}, 0, ids, f),
            protocol::EncodeStatus::kNotFinite);
  EXPECT_EQ(protocol::encode(protocol::Reference{0.0f, INFINITY}, 0, ids, f),
            protocol::EncodeStatus::kNotFinite);
  EXPECT_EQ(protocol::encode(protocol::Reference{-INFINITY, 0.0f}, 0, ids, f),
            protocol::EncodeStatus::kNotFinite);
  EXPECT_EQ(protocol::encode(protocol::Reference{5.5f, 0.0f}, 0, ids, f),
            protocol::EncodeStatus::kOutOfRange);
}

TEST(ControlTask, DuplicatedReferencesAreFlaggedAndDoNotFeedTheWatchdog) {
  Rig r;
  r.run_enabled(30, 0.2f);
  const hal::CanFrame last = r.frame(protocol::Reference{0.3f, 0.0f}, r.reference_counter);
  r.send(last);
  r.feedback();
  r.tick();
  ASSERT_NEAR(r.task.status().twist.v, 0.2f + 0.0f, 0.2f);  // accepted once (and being ramped to)
  const auto stale = r.task.counters().stale_frames;
  // Only replays of that frame from now on: each is flagged, none counts as fresh.
  for (int k = 0; k < 40; ++k) {
    r.send(last);
    r.feedback();
    r.tick();
  }
  EXPECT_EQ(r.task.counters().stale_frames, stale + 40);
  EXPECT_EQ(r.task.status().supervisor.state, State::kFault);
  EXPECT_TRUE(r.task.status().supervisor.faults & kFaultReferenceTimeout);
  EXPECT_EQ(r.task.status().actuation, Actuation::kBrake);
}

TEST(ControlTask, CounterJumpIsFlaggedAndTheFrameNotUsed) {
  Rig r;
  r.run_enabled(30, 0.2f);
  for (int i = 0; i < 6; ++i) (void)r.reference_counter.next();  // skip six values: a jump of 7
  r.reference(0.4f, 0.3f);
  r.feedback();
  r.tick();
  EXPECT_NEAR(r.task.status().twist.omega, 0.0f, 1e-6f) << "not acted on";
  EXPECT_TRUE(r.task.status().faults & protocol::kFaultSequence);
  r.reference(0.4f, 0.3f);  // the next one in sequence after the jump is used
  r.feedback();
  r.tick();
  EXPECT_GT(r.task.status().twist.omega, 0.0f);
}

TEST(ControlTask, EstopAlwaysActsEvenWhenRepeated) {
  Rig r;
  r.run_enabled(30);
  const hal::CanFrame estop = r.frame(protocol::Command{protocol::CommandCode::kEstop}, r.command_counter);
  r.send(estop);
  r.feedback();
  r.tick();
  EXPECT_EQ(r.task.status().supervisor.state, State::kEstop);
  EXPECT_FALSE(r.task.status().command.enable);
  r.command(protocol::CommandCode::kClearFaults);
  r.feedback();
  r.tick();
  EXPECT_EQ(r.task.status().supervisor.state, State::kIdle);
  r.send(estop);  // the same frame again: a repeat, still an e-stop
  r.feedback();
  r.tick();
  EXPECT_EQ(r.task.status().supervisor.state, State::kEstop);
}

TEST(ControlTask, CommandRepeatedAfterTheWindowActsAgain) {
  Rig r;
  r.run_enabled(30);
  ASSERT_EQ(r.task.status().supervisor.state, State::kRunning);
  const hal::CanFrame disable =
      r.frame(protocol::Command{protocol::CommandCode::kDisable}, r.command_counter);
  r.send(disable);
  r.feedback();
  r.tick();
  ASSERT_EQ(r.task.status().supervisor.state, State::kIdle);
  r.command(protocol::CommandCode::kEnable);
  r.feedback();
  r.tick();
  ASSERT_EQ(r.task.status().supervisor.state, State::kRunning);
  const auto stale = r.task.counters().stale_frames;
  r.send(disable);  // a late duplicate of the disable frame, 20 ms later: not the operator's intent
  r.feedback();
  r.tick();
  EXPECT_EQ(r.task.counters().stale_frames, stale) << "outside the repeat window it is a new command";
}

TEST(ControlTask, CommandsFromTwoSendersWithTheirOwnCountersBothAct) {
  Rig r;
  r.run_enabled(30);
  protocol::AliveCounter vision_counter;  // starts at 0 like the bench's did
  r.command(protocol::CommandCode::kDisable);
  r.feedback();
  r.tick();
  ASSERT_EQ(r.task.status().supervisor.state, State::kIdle);
  r.send(r.frame(protocol::Command{protocol::CommandCode::kEnable}, vision_counter));
  r.feedback();
  r.tick();
  EXPECT_EQ(r.task.status().supervisor.state, State::kRunning);
}

TEST(ControlTask, BackToBackDuplicateCommandIsFlagged) {
  Rig r;
  r.run_enabled(30);
  const hal::CanFrame clear =
      r.frame(protocol::Command{protocol::CommandCode::kClearFaults}, r.command_counter);
  const auto stale = r.task.counters().stale_frames;
  r.send(clear);
  r.send(clear);
  r.feedback();
  r.tick();
  EXPECT_EQ(r.task.counters().stale_frames, stale + 1);
}

TEST(ControlTask, FeedbackTimeoutTurnsTheMotorsOff) {
  Rig r;
  r.run_enabled(30);
  for (int k = 0; k < 12; ++k) {
    if (k % 3 == 0) r.reference(0.2f, 0.0f);
    r.tick();  // no feedback
  }
  EXPECT_EQ(r.task.status().supervisor.state, State::kFault);
  EXPECT_TRUE(r.task.status().supervisor.faults & kFaultFeedbackTimeout);
  EXPECT_FALSE(r.task.status().command.enable);
  EXPECT_EQ(r.task.status().command.u1, 0.0f);
}

TEST(ControlTask, ARobotThatCannotFollowTheReferenceEndsInTheDivergenceFaultWithTheMotorsOff) {
  // The wheels report no travel (a robot against a wall, or a wrong model): the reference at 0.5 m/s runs
  // away from the pose, 0.25 m after about 0.6 s; 0.25 s later the task gives up.
  Rig r;
  r.encoder_step = 0;
  int tripped_at = -1;
  for (int k = 0; k < 300 && tripped_at < 0; ++k) {
    r.feedback();
    if (k % 3 == 0) r.reference(0.5f, 0.0f);
    if (k == 2) r.command(protocol::CommandCode::kEnable);
    r.tick();
    if (r.task.status().supervisor.faults & kFaultDivergence) tripped_at = k;
  }
  ASSERT_GT(tripped_at, 0) << "never tripped";
  EXPECT_GT(tripped_at, 60) << "tripped before the error could reach its bound";
  EXPECT_LT(tripped_at, 200) << "more than 2 s";
  EXPECT_EQ(r.task.status().supervisor.state, State::kFault);
  EXPECT_FALSE(r.task.status().command.enable);
  EXPECT_EQ(r.task.status().command.u1, 0.0f);
  EXPECT_GT(r.task.divergence().peak(), 1.0f);
  // The heartbeat names it (bit 16, beyond the old 16-bit field).
  hal::CanRxFrame rx;
  while (r.peer.receive(rx)) {
  }
  for (int k = 0; k < 10; ++k) r.tick();
  bool seen = false;
  while (r.peer.receive(rx)) {
    protocol::Heartbeat hb;
    std::uint8_t c = 0;
    if (protocol::decode(rx.frame, r.ids, hb, c) == protocol::DecodeStatus::kOk)
      seen = seen || (hb.faults & protocol::kFaultDivergence) != 0;
  }
  EXPECT_TRUE(seen);
  // Cleared: idle, and a new enable tracks again from the pose it is at.
  r.command(protocol::CommandCode::kClearFaults);
  r.feedback();
  r.tick();
  EXPECT_EQ(r.task.status().supervisor.state, State::kIdle);
  EXPECT_EQ(r.task.status().supervisor.faults, kFaultNone);
}

TEST(ControlTask, AHealthyStartIsNotADivergence) {
  Rig r;
  r.run_enabled(200, 0.147f);  // the reference the wheels' 400 counts per period follow
  EXPECT_EQ(r.task.status().supervisor.state, State::kRunning);
  EXPECT_LT(r.task.divergence().peak(), 0.5f);
}

TEST(ControlTask, CorruptedFeedbackIsRejectedByTheDrivesAndRaisesTheInvalidFrameBit) {
  Rig r;
  r.run_enabled(30);
  ASSERT_EQ(r.task.status().supervisor.state, State::kRunning);
  const auto before = r.task.counters().drives;
  protocol::MotorFeedback fb;
  fb.wheel_speed = 1.0f;
  hal::CanFrame f = r.frame(fb, r.feedback_counter[0]);
  f.data[3] ^= 0x10;  // one flipped bit: the CRC no longer matches
  r.send(f);
  r.reference(0.2f, 0.0f);
  r.tick();
  EXPECT_EQ(r.task.counters().drives.rejected, before.rejected + 1);
  EXPECT_EQ(r.drives.decode_counters()[protocol::DecodeStatus::kWrongCrc], 1u);
  EXPECT_TRUE(r.task.status().faults & protocol::kFaultInvalidFrame);
  EXPECT_FALSE(r.task.status().measured) << "only the right wheel's frame came, and it was broken";
}

/// A release timer that reports whether the next release came while the task ran.
struct FakeReleaseTimer {
  bool pending = false;
  [[nodiscard]] bool release_pending() const { return pending; }
};

TEST(BoardLoop, ALateTickIsReportedAndTheNextTickLatchesTheOverrunFault) {
  Rig r;
  r.run_enabled(30);
  ASSERT_EQ(r.task.status().supervisor.state, State::kRunning);
  board::BoundTask<Task, hal::VirtualCanPort, Drives> bound(r.task, r.fw, r.drives);
  FakeReleaseTimer timer;
  auto period = [&](bool late) {
    r.feedback();
    r.reference(0.2f, 0.0f);
    r.clock.advance(500);
    timer.pending = late;
    const board::PeriodResult p = board::run_period(bound, timer, r.clock.now_us());
    r.clock.advance(9500);
    return p;
  };
  const board::PeriodResult on_time = period(false);
  EXPECT_FALSE(on_time.late);
  EXPECT_TRUE(on_time.feed_watchdog);
  EXPECT_EQ(r.task.counters().overruns, 0u);

  const board::PeriodResult late = period(true);
  EXPECT_TRUE(late.late);
  EXPECT_FALSE(late.feed_watchdog) << "a late tick never feeds the watchdog";
  EXPECT_EQ(r.task.counters().overruns, 1u);

  (void)period(false);
  EXPECT_EQ(r.task.status().supervisor.state, State::kFault);
  EXPECT_TRUE(r.task.status().supervisor.faults & kFaultOverrun);
  EXPECT_FALSE(r.task.status().command.enable) << "an overrun turns the motors off";
}

TEST(ControlTask, InvalidConfigurationKeepsTheTaskIdle) {
  TaskConfig<> c;
  c.ids.controller = 16;
  Task task;
  EXPECT_FALSE(task.configure(c));
  EXPECT_FALSE(task.healthy());
}

TEST(ControlTask, OdometryThatCannotResolveTheWheelSpeedIsAnInvalidConfiguration) {
  TaskConfig<> c;
  c.odometry.counts_per_wheel_rev = 1e9f;
  Task task;
  EXPECT_FALSE(task.configure(c));
  EXPECT_FALSE(task.healthy());
}

}  // namespace
}  // namespace diffbot::app
