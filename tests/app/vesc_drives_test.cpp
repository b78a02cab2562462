#include "diffbot/app/vesc_drives.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "diffbot/app/control_task.hpp"
#include "diffbot/app/drive_link.hpp"
#include "diffbot/hal/virtual_can.hpp"

namespace diffbot::app {
namespace {

namespace vesc = protocol::vesc;
using Link = DriveLink<hal::VirtualCanPort>;
using Task = ControlTask<hal::VirtualCanPort, Link>;

constexpr float kTwoPi = 6.2831853f;

/// The task's VESC link on a virtual bus, with a peer playing the two VESCs.
struct VescRig {
  explicit VescRig(const VescConfig& c = VescConfig{})
      : bus(clock, hal::VirtualCanFaults{}, 1),
        fw(bus.attach("controller")),
        peer(bus.attach("vescs")),
        link(fw) {
    DriveLinkConfig d;
    d.protocol = DriveProtocol::kVesc;
    d.vesc = c;
    config = c;
    EXPECT_TRUE(link.configure(d));
  }

  void send(const hal::CanFrame& f) { ASSERT_EQ(peer.send(f), hal::CanTxResult::kQueued); }

  void status(std::uint8_t id, std::int32_t erpm, float current = 0.0f) {
    hal::CanFrame f;
    ASSERT_EQ(vesc::encode(vesc::Status{erpm, current, 0.0f}, id, f), protocol::EncodeStatus::kOk);
    send(f);
  }
  void status5(std::uint8_t id, std::int32_t tacho, float vin) {
    hal::CanFrame f;
    ASSERT_EQ(vesc::encode(vesc::Status5{tacho, vin}, id, f), protocol::EncodeStatus::kOk);
    send(f);
  }

  /// Hands every frame sent so far to the link (after their transfer on the bus).
  void deliver() {
    clock.advance(kTransferUs);
    hal::CanRxFrame rx;
    while (fw.receive(rx)) (void)link.on_frame(rx);
  }

  /// The frames the link sent, decoded as duty (kind 0) or current (kind 1) per VESC id.
  struct Sent {
    std::uint8_t id;
    vesc::Packet packet;
    float value;
  };
  std::vector<Sent> sent() {
    clock.advance(kTransferUs);
    std::vector<Sent> out;
    hal::CanRxFrame rx;
    while (peer.receive(rx)) {
      std::uint8_t packet = 0, id = 0;
      if (!vesc::parse_id(rx.frame, packet, id)) continue;
      vesc::SetDuty d;
      vesc::SetCurrent c;
      if (vesc::decode(rx.frame, id, d) == protocol::DecodeStatus::kOk)
        out.push_back({id, vesc::Packet::kSetDuty, d.duty});
      if (vesc::decode(rx.frame, id, c) == protocol::DecodeStatus::kOk)
        out.push_back({id, vesc::Packet::kSetCurrent, c.current});
    }
    return out;
  }

  static constexpr std::uint64_t kTransferUs = 500;
  hal::ManualClock clock;
  hal::VirtualCanBus bus;
  hal::VirtualCanPort& fw;
  hal::VirtualCanPort& peer;
  Link link;
  VescConfig config;
};

TEST(VescDrives, ConfigurationIsValidatedFieldByField) {
  EXPECT_TRUE(vesc_config_valid(VescConfig{}));
  const auto bad = [](auto&& change) {
    VescConfig c;
    change(c);
    return !vesc_config_valid(c);
  };
  EXPECT_TRUE(bad([](VescConfig& c) { c.left_id = c.right_id; }));
  EXPECT_TRUE(bad([](VescConfig& c) { c.right_id = vesc::kBroadcastId; }));
  EXPECT_TRUE(bad([](VescConfig& c) { c.left_sign = 0.5f; }));
  EXPECT_TRUE(bad([](VescConfig& c) { c.gear_ratio = 0.0f; }));
  EXPECT_TRUE(bad([](VescConfig& c) { c.pole_pairs = NAN; }));
  EXPECT_TRUE(bad([](VescConfig& c) { c.vin_min = 70.0f; }));
  EXPECT_TRUE(bad([](VescConfig& c) { c.duty_max = 1.5f; }));
  EXPECT_TRUE(bad([](VescConfig& c) {
    c.vin_source = VinSource::kFixed;
    c.vin_fixed = 5.0f;
  }));
  EXPECT_TRUE(bad([](VescConfig& c) { c.status_period_us = 0; }));
}

TEST(VescDrives, SpeedCurrentAndPositionAreTheWheelsInTheirOwnSense) {
  VescConfig c;
  c.pole_pairs = 7.0f;
  c.left_sign = -1.0f;
  VescRig r(c);
  const float per_erpm = kTwoPi / (60.0f * 7.0f * c.gear_ratio);
  r.status5(c.right_id, 1000, 24.0f);
  r.status5(c.left_id, 1000, 24.0f);
  r.status(c.right_id, 7000, 1.5f);
  r.status(c.left_id, 7000, 1.5f);
  r.clock.advance(100);
  r.deliver();
  hal::WheelSample right, left;
  ASSERT_TRUE(r.link.take(0, right));
  ASSERT_TRUE(r.link.take(1, left));
  EXPECT_NEAR(right.speed, 7000.0f * per_erpm, 1e-6f);
  EXPECT_NEAR(left.speed, -7000.0f * per_erpm, 1e-6f) << "a mirrored motor's forward is its reverse";
  EXPECT_FLOAT_EQ(right.current, 1.5f);
  EXPECT_FLOAT_EQ(left.current, -1.5f);
  const auto sub = static_cast<std::uint32_t>(vesc_position_substeps(c));
  EXPECT_EQ(sub, 512u) << "375 steps per wheel turn, refined up to 2^18 counts";
  EXPECT_EQ(right.encoder_count, static_cast<std::uint16_t>(1000u * sub));
  EXPECT_EQ(left.encoder_count, static_cast<std::uint16_t>(0u - 1000u * sub));
  EXPECT_FALSE(right.fault);
  EXPECT_FALSE(r.link.take(0, right)) << "one sample per status";
  EXPECT_EQ(r.link.counters().samples, 2u);
}

TEST(VescDrives, ThePositionIsTheIntegratedSpeedHeldWithinOneTachometerStep) {
  VescRig r;
  const std::uint8_t id = r.config.right_id;
  const auto sub = vesc_position_substeps(r.config);
  // 2500 ERPM is 250 tachometer steps per second (6 steps per turn, one pole pair): half a step per status.
  const auto status_at = [&](int k, bool with_tacho, std::int32_t tacho_offset = 0) {
    r.status(id, 2500);
    if (with_tacho) r.status5(id, k / 2 + tacho_offset, 24.0f);
    r.deliver();
    hal::WheelSample w;
    EXPECT_TRUE(r.link.take(0, w));
    r.clock.advance(2000 - VescRig::kTransferUs);
    return w.encoder_count;
  };
  std::uint16_t last = status_at(0, true);
  for (int k = 1; k <= 6; ++k) {
    const std::uint16_t now = status_at(k, true);
    EXPECT_EQ(static_cast<std::uint16_t>(now - last), sub / 2) << "half a step per status, at status " << k;
    last = now;
  }
  // Lost tachometer frames: the speed carries the position on.
  for (int k = 7; k <= 9; ++k) {
    const std::uint16_t now = status_at(k, false);
    EXPECT_EQ(static_cast<std::uint16_t>(now - last), sub / 2) << "without STATUS_5, at status " << k;
    last = now;
  }
  // A tachometer three steps ahead of the integral (the wheel slipped a step count): pulled to one step off.
  const std::uint16_t now = status_at(10, true, 3);
  EXPECT_EQ(static_cast<std::uint16_t>(now - last), sub / 2 + 2 * sub);
}

TEST(VescDrives, DutyIsTheVoltageOverTheVescsOwnInputVoltageAndDisabledIsARelease) {
  VescConfig c;
  c.left_sign = -1.0f;
  VescRig r(c);
  r.status5(c.right_id, 0, 24.0f);
  r.status5(c.left_id, 0, 20.0f);
  r.clock.advance(100);
  r.deliver();
  ASSERT_TRUE(r.link.write(hal::VoltageCommand{6.0f, 5.0f, true}));
  auto s = r.sent();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].packet, vesc::Packet::kSetDuty);
  EXPECT_NEAR(s[0].value, 0.25f, 1e-5f);
  EXPECT_NEAR(s[1].value, -0.25f, 1e-5f);
  // Beyond duty_max: clamped and counted.
  ASSERT_TRUE(r.link.write(hal::VoltageCommand{48.0f, 0.0f, true}));
  s = r.sent();
  EXPECT_NEAR(s[0].value, c.duty_max, 1e-5f);
  EXPECT_EQ(r.link.vesc().vesc_counters().duty_clamped, 1u);
  // Disabled: SET_CURRENT 0 to both (the VESC releases the motor).
  ASSERT_TRUE(r.link.write(hal::VoltageCommand{6.0f, 5.0f, false}));
  s = r.sent();
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].packet, vesc::Packet::kSetCurrent);
  EXPECT_EQ(s[1].packet, vesc::Packet::kSetCurrent);
  EXPECT_EQ(s[0].value, 0.0f);
}

TEST(VescDrives, WithoutAUsableInputVoltageTheCommandIsAReleaseAndTheSamplesAreFaulted) {
  VescRig r;
  r.status(r.config.right_id, 100);
  r.deliver();
  hal::WheelSample w;
  ASSERT_TRUE(r.link.take(0, w));
  EXPECT_TRUE(w.fault) << "no V_in yet: a fault, not a guess";
  ASSERT_TRUE(r.link.write(hal::VoltageCommand{6.0f, 6.0f, true}));
  for (const auto& s : r.sent()) EXPECT_EQ(s.packet, vesc::Packet::kSetCurrent);
  EXPECT_EQ(r.link.vesc().vesc_counters().released_no_vin, 2u);

  // A V_in older than vin_timeout_us is missing again.
  r.status5(r.config.right_id, 0, 24.0f);
  r.deliver();
  r.clock.advance(r.config.vin_timeout_us + 1000);
  r.status(r.config.right_id, 100);
  r.deliver();
  ASSERT_TRUE(r.link.take(0, w));
  EXPECT_TRUE(w.fault);
}

TEST(VescDrives, AnImplausibleInputVoltageIsRejectedCountedAndFaulted) {
  VescRig r;
  r.status5(r.config.right_id, 0, 24.0f);
  r.status(r.config.right_id, 100);
  r.deliver();
  hal::WheelSample w;
  ASSERT_TRUE(r.link.take(0, w));
  EXPECT_FALSE(w.fault);
  r.clock.advance(2000);
  r.status5(r.config.right_id, 0, 80.0f);  // above vin_max
  r.deliver();
  EXPECT_EQ(r.link.vesc().vesc_counters().implausible_vin, 1u);
  EXPECT_EQ(r.link.counters().rejected, 1u);
  ASSERT_TRUE(r.link.take(0, w));
  EXPECT_TRUE(w.fault);
  ASSERT_TRUE(r.link.write(hal::VoltageCommand{6.0f, 6.0f, true}));
  EXPECT_EQ(r.sent()[0].packet, vesc::Packet::kSetCurrent) << "no duty from a V_in we do not trust";
}

TEST(VescDrives, ImplausibleSpeedsCurrentsAndStepsAreRejectedAndFaulted) {
  VescRig r;
  const std::uint8_t id = r.config.right_id;
  r.status5(id, 0, 24.0f);
  r.status(id, 1000);
  r.deliver();
  hal::WheelSample w;
  ASSERT_TRUE(r.link.take(0, w));
  const float speed = w.speed;

  r.clock.advance(2000);
  r.status(id, 100000000);  // far beyond max_wheel_speed
  r.deliver();
  EXPECT_EQ(r.link.vesc().vesc_counters().implausible_speed, 1u);
  ASSERT_TRUE(r.link.take(0, w));
  EXPECT_TRUE(w.fault);
  EXPECT_EQ(w.speed, speed) << "the faulted sample keeps the last good values";

  r.clock.advance(2000);
  r.status(id, 1000, 300.0f);
  r.deliver();
  EXPECT_EQ(r.link.vesc().vesc_counters().implausible_current, 1u);

  // 2000 rad/s^2 over 2 ms is 4 rad/s: a 20 rad/s step in 2 ms is not a wheel.
  r.clock.advance(2000);
  const auto erpm = static_cast<std::int32_t>(20.0f * 60.0f * r.config.gear_ratio / kTwoPi);
  r.status(id, 1000 + erpm);
  r.deliver();
  EXPECT_EQ(r.link.vesc().vesc_counters().implausible_step, 1u);
  EXPECT_EQ(r.link.counters().rejected, 3u);

  // A plausible one is taken again, fault-free.
  (void)r.link.take(0, w);
  r.clock.advance(2000);
  r.status(id, 1010);
  r.deliver();
  ASSERT_TRUE(r.link.take(0, w));
  EXPECT_FALSE(w.fault);
}

TEST(VescDrives, GapsAndShortFramesAreCounted) {
  VescRig r;
  const std::uint8_t id = r.config.right_id;
  r.status5(id, 0, 24.0f);
  r.status(id, 0);
  r.deliver();
  r.clock.advance(10000);  // five periods at 500 Hz
  r.status(id, 0);
  r.deliver();
  EXPECT_EQ(r.link.vesc().vesc_counters().gaps, 1u);
  EXPECT_EQ(r.link.counters().sequence_errors, 1u);

  hal::CanFrame f;
  ASSERT_EQ(vesc::encode(vesc::Status{0, 0.0f, 0.0f}, id, f), protocol::EncodeStatus::kOk);
  f.dlc = 6;
  r.send(f);
  r.deliver();
  EXPECT_EQ(r.link.decode_counters()[protocol::DecodeStatus::kWrongDlc], 1u);
}

TEST(DriveLink, EachProtocolTakesOnlyItsOwnFramesAndFilters) {
  VescRig r;
  hal::CanFilter f[hal::kMaxMotorIoFilters];
  ASSERT_EQ(r.link.filters(f), 2u);
  EXPECT_TRUE(hal::filters_accept(f, 2, vesc::frame_id(vesc::Packet::kStatus, r.config.right_id)));
  EXPECT_TRUE(hal::filters_accept(f, 2, vesc::frame_id(vesc::Packet::kStatus5, r.config.left_id)));
  EXPECT_FALSE(hal::filters_accept(f, 2, vesc::frame_id(vesc::Packet::kStatus, 12)));

  // A native feedback frame is not the VESC link's.
  hal::CanRxFrame native;
  protocol::MotorFeedback fb;
  ASSERT_EQ(protocol::encode(fb, 0, protocol::NodeIds{}, native.frame), protocol::EncodeStatus::kOk);
  EXPECT_FALSE(r.link.on_frame(native));

  // And a VESC status is not the native link's.
  hal::ManualClock clock;
  hal::VirtualCanBus bus(clock, hal::VirtualCanFaults{}, 1);
  Link native_link(bus.attach("controller"));
  ASSERT_TRUE(native_link.configure(DriveLinkConfig{}));
  hal::CanRxFrame status;
  ASSERT_EQ(vesc::encode(vesc::Status{}, 10, status.frame), protocol::EncodeStatus::kOk);
  EXPECT_FALSE(native_link.on_frame(status));
  EXPECT_TRUE(drive_protocol_syncs(DriveProtocol::kNative));
  EXPECT_FALSE(drive_protocol_syncs(DriveProtocol::kVesc));
}

// The board image holds one link, chosen when it is built: configured from the same DriveLinkConfig, it
// refuses the other protocol's configuration, and whether the task syncs is a property of its type.
TEST(DriveLink, ACompileTimeLinkTakesOnlyItsOwnProtocol) {
  static_assert(NativeDrives<hal::VirtualCanPort>::kSyncs && !VescDrives<hal::VirtualCanPort>::kSyncs);
  static_assert(NativeDrives<hal::VirtualCanPort>::kSyncs == drive_protocol_syncs(DriveProtocol::kNative));
  static_assert(VescDrives<hal::VirtualCanPort>::kSyncs == drive_protocol_syncs(DriveProtocol::kVesc));
  hal::ManualClock clock;
  hal::VirtualCanBus bus(clock, hal::VirtualCanFaults{}, 1);
  hal::VirtualCanPort& port = bus.attach("controller");
  NativeDrives<hal::VirtualCanPort> native(port);
  VescDrives<hal::VirtualCanPort> vescs(port);
  DriveLinkConfig n;
  DriveLinkConfig v;
  v.protocol = DriveProtocol::kVesc;
  EXPECT_TRUE(configure_drive_link(native, n));
  EXPECT_FALSE(configure_drive_link(native, v));
  EXPECT_TRUE(configure_drive_link(vescs, v));
  EXPECT_FALSE(configure_drive_link(vescs, n));
  v.vesc.duty_max = 2.0f;  // the link's own validation still applies
  EXPECT_FALSE(configure_drive_link(vescs, v));
  // The task runs on a compile-time link as on DriveLink: it takes the native link's filters.
  ControlTask<hal::VirtualCanPort, NativeDrives<hal::VirtualCanPort>> task;
  EXPECT_TRUE(task.configure(TaskConfig<>{}));
  hal::CanFilter f[hal::kMaxMotorIoFilters];
  EXPECT_GT(native.filters(f), 0u);
}

/// The task over VESCs: free-running, status at 500 Hz, both wheels turning at the duty the task sends.
struct VescTaskRig : VescRig {
  VescTaskRig() {
    TaskConfig<> c;
    c.sync = false;
    c.odometry.counts_per_wheel_rev = vesc_counts_per_wheel_rev(config);
    EXPECT_TRUE(task.configure(c));
  }

  /// One 10 ms period: five statuses per VESC (the right one muted if asked), the tick at the end.
  void period(bool right_alive = true) {
    for (int k = 0; k < 5; ++k) {
      if (right_alive) {
        status(config.right_id, 2000);
        status5(config.right_id, tacho, 24.0f);
      }
      status(config.left_id, 2000);
      status5(config.left_id, tacho, 24.0f);
      tacho += 2;
      clock.advance(2000);
    }
    task.tick(fw, link, clock.now_us());
  }

  void reference_and_enable(protocol::AliveCounter& rc, protocol::AliveCounter& cc, bool enable) {
    hal::CanFrame f;
    ASSERT_EQ(protocol::encode(protocol::Reference{0.2f, 0.0f}, rc.next(), protocol::NodeIds{}, f),
              protocol::EncodeStatus::kOk);
    send(f);
    if (enable) {
      ASSERT_EQ(protocol::encode(protocol::Command{protocol::CommandCode::kEnable}, cc.next(),
                                 protocol::NodeIds{}, f),
                protocol::EncodeStatus::kOk);
      send(f);
    }
  }

  Task task;
  std::int32_t tacho = 0;
};

TEST(VescDrives, TheTaskTracksOverVescsAndTurnsTheMotorsOffWhenOneStopsSending) {
  VescTaskRig r;
  protocol::AliveCounter rc, cc;
  for (int k = 0; k < 20; ++k) {
    r.reference_and_enable(rc, cc, k == 2);
    r.period();
  }
  ASSERT_EQ(r.task.status().supervisor.state, State::kRunning);
  EXPECT_TRUE(r.task.status().command.enable);
  bool duty = false;
  for (const auto& s : r.sent()) duty = duty || s.packet == vesc::Packet::kSetDuty;
  EXPECT_TRUE(duty) << "the running task commands duty";

  // The right VESC goes silent: within the feedback timeout (100 ms) the motors are off and released.
  int ticks_to_off = -1;
  for (int k = 0; k < 20 && ticks_to_off < 0; ++k) {
    r.reference_and_enable(rc, cc, false);
    r.period(false);
    if (!r.task.status().command.enable) ticks_to_off = k + 1;
  }
  ASSERT_GT(ticks_to_off, 0);
  EXPECT_LE(ticks_to_off * 10000, static_cast<int>(TaskConfig<>{}.feedback_timeout_us) + 10000);
  const auto s = r.sent();
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.back().packet, vesc::Packet::kSetCurrent);
}

TEST(VescDrives, AnImplausibleInputVoltageFaultsTheRunningTask) {
  VescTaskRig r;
  protocol::AliveCounter rc, cc;
  for (int k = 0; k < 10; ++k) {
    r.reference_and_enable(rc, cc, k == 2);
    r.period();
  }
  ASSERT_EQ(r.task.status().supervisor.state, State::kRunning);
  r.status5(r.config.left_id, r.tacho, 75.0f);
  r.period();
  EXPECT_EQ(r.task.status().supervisor.state, State::kFault);
  EXPECT_NE(r.task.status().faults & protocol::kFaultDriver, 0);
  EXPECT_FALSE(r.task.status().command.enable);
  EXPECT_EQ(r.link.vesc().vesc_counters().implausible_vin, 1u);
}

}  // namespace
}  // namespace diffbot::app
