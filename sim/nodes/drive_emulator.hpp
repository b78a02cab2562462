#pragma once
/// The motor driver as a CAN node of the native protocol, with the software plant of model (1) behind it
/// (PlantDrive): it applies the voltages of the latest usable motor command (0 V when disabled, when none
/// arrived within its own timeout, or when the command is invalid), integrates the plant, and sends the
/// feedback of each wheel (speed, current, encoder count) with configurable sensor noise: synchronous (the
/// default), it samples when a Sync frame arrives and answers with the Sync's counter, and keeps the cycle
/// through a lost Sync (a flywheel: it samples on its own one period after the last Sync plus a margin, with
/// the counter that Sync would have had); free-running, it
/// samples and sends on its own timer with its own counter. Quantisation is the protocol's (1 mrad/s,
/// 0.5 mA) and the encoder's (whole counts). Times are on the emulator's own clock. Host code: used by the
/// simulator and by diffbot-drive-emu.

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "bus/node_clock.hpp"
#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/checked_receive.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"
#include "plant/plant.hpp"
#include "plant/plant_drive.hpp"

namespace diffbot::sim {

struct DriveEmulatorConfig {
  protocol::NodeIds ids{};
  PlantConfig plant{};
  std::uint32_t command_timeout_us = 100000;  ///< no usable motor command for this long: 0 V
  bool sync = true;                           ///< sample on Sync frames; false: on the feedback timer
  /// Synchronous: a Sync this much overdue (after the last one plus the measured period) is taken as lost.
  /// 0 suits the simulation's exact clocks; a process on an operating system needs its scheduling jitter.
  std::uint32_t sync_flywheel_margin_us = 0;
  std::uint32_t feedback_period_us = 10000;      ///< free-running: 100 Hz
  double feedback_jitter_us = 0.0;               ///< free-running: each feedback up to this late
  double counts_per_wheel_rev = 4096.0 * 62.55;  ///< encoder counts per wheel revolution
  double speed_noise = 0.0;                      ///< std of the wheel-speed measurement [rad/s]
  double current_noise = 0.0;                    ///< std of the current measurement [A]
  std::uint64_t seed = 1;
};

struct DriveEmulatorCounters {
  std::uint32_t commands_applied = 0;
  std::uint32_t commands_corrupt = 0;  ///< rejected by the decoder (CRC, dlc, range, ...)
  std::uint32_t commands_stale = 0;    ///< intact but not usable by E2E (repeated, wrong sequence)
  std::uint32_t timeouts = 0;          ///< transitions into "no command: 0 V"
  std::uint32_t feedback_sent = 0;
  std::uint32_t tx_dropped = 0;
  std::uint32_t syncs = 0;           ///< usable Sync frames answered
  std::uint32_t syncs_missed = 0;    ///< Syncs taken as lost: sampled on the flywheel instead
  std::uint32_t syncs_rejected = 0;  ///< Sync frames that failed their checks
};

template <hal::CanBus Bus>
class DriveEmulator {
 public:
  /// Throws std::invalid_argument naming a bad plant setting.
  explicit DriveEmulator(const DriveEmulatorConfig& c) : config_(c), drive_(GaussianNoise(c.seed)) {
    const Plant checked(c.plant);  // the plant's own validation, with its messages
    PlantDriveConfig d;
    d.robot = checked.params();
    d.u_max = c.plant.u_max;
    d.integrator = c.plant.integrator;
    d.imperfections = c.plant.imperfections;
    d.substeps = c.plant.substeps;
    d.counts_per_wheel_rev = c.counts_per_wheel_rev;
    d.speed_noise = c.speed_noise;
    d.current_noise = c.current_noise;
    if (!drive_.configure(d))
      throw std::invalid_argument("drive emulator: invalid plant or encoder settings");
    (void)e2e_.configure(protocol::E2eConfig{4});
    (void)e2e_sync_.configure(protocol::E2eConfig{4});
    jitter_ = NodeClock(0.0, 0.0, c.feedback_jitter_us, c.seed ^ 0x2545f4914f6cdd1dULL);
  }

  /// Drains motor commands received by now_us, then sends feedback if it is due. Call before advance().
  void poll(Bus& bus, std::uint64_t now_us) {
    hal::CanRxFrame rx;
    while (bus.receive(rx)) {
      const protocol::MessageKind kind = protocol::identify(rx.frame.id, config_.ids);
      if (kind == protocol::MessageKind::kSync) {
        on_sync(bus, rx.frame, now_us);
        continue;
      }
      if (kind != protocol::MessageKind::kMotorCommand) continue;
      protocol::MotorCommand m;
      std::uint8_t counter = 0;
      const auto st = protocol::decode(rx.frame, config_.ids, m, counter);
      const auto e = protocol::passed_crc(st) ? e2e_.on_frame(counter, true) : e2e_.on_frame(counter, false);
      if (st == protocol::DecodeStatus::kOk && protocol::e2e_usable(e)) {
        command_ = m;
        last_command_us_ = now_us;
        have_command_ = true;
        ++counters_.commands_applied;
      } else if (st != protocol::DecodeStatus::kOk) {
        ++counters_.commands_corrupt;
      } else {
        ++counters_.commands_stale;
      }
    }
    (void)e2e_.on_tick();
    const bool live = have_command_ && now_us - last_command_us_ <= config_.command_timeout_us;
    if (!live && was_live_) ++counters_.timeouts;
    was_live_ = live;
    (void)drive_.write(live ? hal::VoltageCommand{command_.u1, command_.u2, command_.enable}
                            : hal::VoltageCommand{});
    if (config_.sync && sync_period_us_ > 0 && now_us >= next_sync_us_ + config_.sync_flywheel_margin_us) {
      // The Sync of this cycle is overdue: sample as it would have asked, so a lost frame costs no cycle.
      ++counters_.syncs_missed;
      last_sync_counter_ = static_cast<std::uint8_t>((last_sync_counter_ + 1u) & protocol::kAliveCounterMask);
      next_sync_us_ += sync_period_us_;
      send_feedback(bus, now_us, last_sync_counter_);
    }
    if (!config_.sync && now_us >= next_feedback_us_ + late_us_) {
      send_feedback(bus, now_us, own_counter_);
      own_counter_ = static_cast<std::uint8_t>((own_counter_ + 1u) & protocol::kAliveCounterMask);
      next_feedback_us_ += config_.feedback_period_us;
      if (next_feedback_us_ <= now_us) next_feedback_us_ = now_us + config_.feedback_period_us;
      late_us_ = jitter_.next_jitter();
    }
  }

  /// Integrates the plant over dt seconds with the applied voltage and a disturbance torque.
  void advance(double dt, const Vec2& tau_d = Vec2::Zero()) { drive_.advance(dt, tau_d); }

  [[nodiscard]] const State7& state() const { return drive_.state(); }
  /// The plant's state when the feedback last went out.
  [[nodiscard]] const State7& sampled_state() const { return sampled_; }
  void set_state(const State7& x) {
    drive_.set_state(x);
    sampled_ = x;
  }
  [[nodiscard]] const Vec2& applied_voltage() const { return drive_.applied_voltage(); }
  [[nodiscard]] const DriveEmulatorCounters& counters() const { return counters_; }
  [[nodiscard]] const protocol::E2eReceiver& e2e() const { return e2e_; }

 private:
  /// A usable Sync: the drive samples now and answers with the Sync's counter.
  void on_sync(Bus& bus, const hal::CanFrame& f, std::uint64_t now_us) {
    protocol::Sync m;
    const protocol::Receipt r = protocol::receive_checked(f, config_.ids, e2e_sync_, m);
    if (r.decode != protocol::DecodeStatus::kOk) {
      ++counters_.syncs_rejected;
      return;
    }
    if (!config_.sync || !r.usable) return;
    ++counters_.syncs;
    const std::uint8_t counter = protocol::frame_counter(f);
    // The period between two consecutive Syncs, on this clock: what the flywheel runs at. Only a measurement
    // within 10 % of the nominal period counts (a process that starts late reads queued Syncs back to back).
    const auto step = static_cast<std::uint8_t>((counter - last_sync_counter_) & protocol::kAliveCounterMask);
    if (have_sync_ && step >= 1 && step <= 4 && now_us > last_sync_us_) {
      const std::uint64_t period = (now_us - last_sync_us_) / step;
      const std::uint64_t nominal = config_.feedback_period_us;
      if (10 * period >= 9 * nominal && 10 * period <= 11 * nominal) sync_period_us_ = period;
    }
    if (!have_sync_ || sync_period_us_ == 0) sync_period_us_ = config_.feedback_period_us;
    // A Sync for a cycle the flywheel already sampled (its counter, or one behind it) is late: it
    // re-anchors the flywheel but is not answered, since a second frame would repeat or step back the
    // controller's stream.
    const bool already_sampled = have_sync_ && (step == 0 || step > 8);
    have_sync_ = true;
    last_sync_us_ = now_us;
    if (!already_sampled) last_sync_counter_ = counter;
    next_sync_us_ = now_us + sync_period_us_;
    if (!already_sampled) send_feedback(bus, now_us, counter);
  }

  void send_feedback(Bus& bus, std::uint64_t now_us, std::uint8_t counter) {
    drive_.sample(now_us, counter);
    sampled_ = drive_.state();
    for (unsigned j = 0; j < 2; ++j) {
      hal::WheelSample sample;
      (void)drive_.take(j, sample);
      protocol::MotorFeedback fb;
      fb.wheel = j == 0 ? protocol::Wheel::kRight : protocol::Wheel::kLeft;
      fb.wheel_speed = sample.speed;
      fb.current = sample.current;
      fb.encoder_count = sample.encoder_count;
      // The power stage is on while a non-zero voltage is applied.
      fb.enabled = drive_.applied_voltage().squaredNorm() > 0.0;
      hal::CanFrame f;
      if (protocol::encode(fb, counter, config_.ids, f) == protocol::EncodeStatus::kOk &&
          bus.send(f) == hal::CanTxResult::kQueued) {
        ++counters_.feedback_sent;
      } else {
        ++counters_.tx_dropped;
      }
    }
  }

  DriveEmulatorConfig config_;
  PlantDrive<GaussianNoise> drive_;
  protocol::E2eReceiver e2e_{};
  protocol::E2eReceiver e2e_sync_{};
  std::uint8_t own_counter_ = 0;
  bool have_sync_ = false;
  std::uint64_t last_sync_us_ = 0;
  std::uint64_t next_sync_us_ = 0;
  std::uint64_t sync_period_us_ = 0;
  std::uint8_t last_sync_counter_ = 0;
  NodeClock jitter_;
  std::uint64_t late_us_ = 0;
  State7 sampled_ = State7::Zero();
  protocol::MotorCommand command_{};
  std::uint64_t last_command_us_ = 0;
  std::uint64_t next_feedback_us_ = 0;
  bool have_command_ = false;
  bool was_live_ = false;
  DriveEmulatorCounters counters_{};
};

}  // namespace diffbot::sim
