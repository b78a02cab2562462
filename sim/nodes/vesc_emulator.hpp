#pragma once
/// Two VESC motor controllers as CAN nodes (protocol/vesc.hpp frames), with the software plant of model (1)
/// behind them (PlantDrive, the same plant as the native drive emulator's). Host code: used by the simulator
/// and by diffbot-drive-emu --protocol vesc.
///
/// Each VESC, as the VESC firmware does (vedderb/bldc):
///   - takes SET_DUTY and SET_CURRENT for its controller id or the broadcast id 255;
///   - ramps its applied duty towards the command at duty_ramp per second (0: steps at once) and clamps it
///     to +-duty_max; its motor sees duty x V_in;
///   - SET_CURRENT 0 releases the motor; so does no command for command_timeout_us, or a SET_CURRENT other
///     than 0 (current control is not modelled: the task never sends one, and a release is the safe reading,
///     counted). Released, the VESC's bridge is off and the motor coasts (no current while its back-EMF is
///     below V_in). PlantDrive's only model of a stage that is off is 0 V on the armature, which brakes
///     through R_a, so an emulated release stops the wheel somewhat sooner than a real one; that is the
///     closest honest model the plant has, and no control result depends on it (the task is off then);
///   - sends STATUS (ERPM, motor current, duty) and then STATUS_5 (tachometer, V_in) on its own timer at
///     status_period_us, each event up to status_jitter_us late (the node's NodeClock), in that order, as
///     comm_can.c's status thread does. ERPM is whole, current in 0.1 A steps, V_in in 0.1 V steps
///     (measurement noise optional; the supply may step at a set time), the tachometer in whole steps of
///     tacho_per_motor_rev per motor turn.
/// The motor runs sign x wheel: a mirrored motor (sign -1) turns backwards for a forward wheel; ERPM is
/// motor rpm x pole_pairs, and the motor turns gear_ratio times per wheel turn. The settings mirror
/// app::VescConfig's so that one scenario configures both sides. Times are on the emulator's own clock.

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "bus/node_clock.hpp"
#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/vesc.hpp"
#include "plant/plant.hpp"
#include "plant/plant_drive.hpp"

namespace diffbot::sim {

struct VescEmulatorConfig {
  PlantConfig plant{};         ///< the true plant; plant.u_max is ignored: the supply is `vin`
  std::uint8_t right_id = 10;  ///< controller id of the right wheel's VESC (0..254)
  std::uint8_t left_id = 11;   ///< and of the left wheel's
  double right_sign = 1.0;     ///< +1 or -1: motor direction per forward wheel direction
  double left_sign = 1.0;
  double pole_pairs = 1.0;           ///< ERPM per mechanical rpm
  double gear_ratio = 62.55;         ///< motor turns per wheel turn
  double tacho_per_motor_rev = 6.0;  ///< tachometer steps per motor turn
  double vin = 24.0;                 ///< the supply both VESCs run from [V]
  double vin_noise = 0.0;            ///< std of the V_in measurement [V]
  std::uint64_t vin_step_at_us = 0;  ///< the supply steps to vin_step_to at this time, own clock; 0: never
  double vin_step_to = 24.0;         ///< [V]
  double duty_max = 0.95;            ///< the VESC's duty limit (VESC Tool, "Maximum Duty Cycle")
  double duty_ramp = 0.0;            ///< duty per second the applied duty may move; 0: no ramp
  std::uint32_t command_timeout_us = 500000;  ///< VESC Tool "Timeout": no command this long releases
  std::uint32_t status_period_us = 2000;      ///< status rate (500 Hz)
  double status_jitter_us = 0.0;              ///< each status event up to this late
  double speed_noise = 0.0;                   ///< std of the wheel-speed measurement [rad/s]
  double current_noise = 0.0;                 ///< std of the current measurement [A]
  std::uint64_t seed = 1;
};

struct VescEmulatorCounters {
  std::uint32_t duty_commands = 0;      ///< SET_DUTY frames applied
  std::uint32_t releases = 0;           ///< SET_CURRENT 0 frames
  std::uint32_t current_commands = 0;   ///< SET_CURRENT other than 0 (not modelled: taken as a release)
  std::uint32_t commands_rejected = 0;  ///< frames of ours the decoder refused (dlc, range)
  std::uint32_t duty_clamped = 0;       ///< commands beyond duty_max
  std::uint32_t timeouts = 0;           ///< transitions into "no command: released"
  std::uint32_t status_sent = 0;        ///< STATUS and STATUS_5 frames
  std::uint32_t tx_dropped = 0;
};

/// Throws std::invalid_argument naming the first bad setting (the emulator's own names, which are the
/// scenario's drive.vesc.* keys without the prefix).
inline void check_vesc_emulator_config(const VescEmulatorConfig& c) {
  const auto bad = [](const std::string& what) { throw std::invalid_argument("VESC emulator: " + what); };
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (c.right_id == c.left_id) bad("right_id and left_id must differ");
  if (c.right_id == protocol::vesc::kBroadcastId || c.left_id == protocol::vesc::kBroadcastId)
    bad("right_id and left_id must be 0..254 (255 is the broadcast id)");
  if (std::fabs(c.right_sign) != 1.0) bad("right_sign must be +1 or -1");
  if (std::fabs(c.left_sign) != 1.0) bad("left_sign must be +1 or -1");
  if (!positive(c.pole_pairs)) bad("pole_pairs must be > 0");
  if (!positive(c.gear_ratio)) bad("gear_ratio must be > 0");
  if (!positive(c.tacho_per_motor_rev)) bad("tacho_per_motor_rev must be > 0");
  if (!positive(c.vin) || c.vin > 3000.0) bad("vin must be in (0, 3000] V (STATUS_5's int16 of 0.1 V)");
  if (!(c.vin_noise >= 0.0) || !std::isfinite(c.vin_noise)) bad("vin_noise must be >= 0");
  if (!positive(c.vin_step_to) || c.vin_step_to > 3000.0) bad("vin_step_to must be in (0, 3000] V");
  if (!positive(c.duty_max) || c.duty_max > 1.0) bad("duty_max must be in (0, 1]");
  if (!(c.duty_ramp >= 0.0) || !std::isfinite(c.duty_ramp)) bad("duty_ramp must be >= 0 (0: no ramp)");
  if (c.command_timeout_us == 0) bad("timeout must be > 0");
  if (c.status_period_us < 1000 || c.status_period_us > 20000)
    bad("status_rate_hz must be in [50, 1000] Hz (status period " + std::to_string(c.status_period_us) +
        " us)");
  if (!(c.status_jitter_us >= 0.0) || c.status_jitter_us >= c.status_period_us)
    bad("status jitter (clock.drive.jitter_us) must be >= 0 and below the status period");
}

template <hal::CanBus Bus>
class VescEmulator {
 public:
  /// Throws std::invalid_argument naming a bad setting.
  explicit VescEmulator(const VescEmulatorConfig& c) : config_(c), drive_(GaussianNoise(c.seed)) {
    check_vesc_emulator_config(c);
    const Plant checked(c.plant);  // the plant's own validation, with its messages
    PlantDriveConfig d;
    d.robot = checked.params();
    d.u_max = 3000.0;  // the supply bounds the voltage (|duty| <= 1 x V_in); this only guards the plant
    d.integrator = c.plant.integrator;
    d.imperfections = c.plant.imperfections;
    d.substeps = c.plant.substeps;
    d.speed_noise = c.speed_noise;
    d.current_noise = c.current_noise;
    if (!drive_.configure(d)) throw std::invalid_argument("VESC emulator: invalid plant settings");
    vesc_[0].id = c.right_id;
    vesc_[0].sign = c.right_sign;
    vesc_[1].id = c.left_id;
    vesc_[1].sign = c.left_sign;
    for (unsigned k = 0; k < 2; ++k) {
      // Independent jitter: two controllers, two timers.
      vesc_[k].jitter = NodeClock(0.0, 0.0, c.status_jitter_us, c.seed ^ (0x2545f4914f6cdd1dULL + k));
    }
    vin_rng_ = GaussianNoise(c.seed ^ 0x7f4a7c159e3779b9ULL);
    vin_ = c.vin;
  }

  /// Drains commands received by now_us, moves the applied duty, then sends each VESC's status if due.
  /// Call before advance().
  void poll(Bus& bus, std::uint64_t now_us) {
    hal::CanRxFrame rx;
    while (bus.receive(rx)) on_frame(rx.frame, now_us);
    const double dt = have_time_ && now_us > last_us_ ? static_cast<double>(now_us - last_us_) * 1e-6 : 0.0;
    have_time_ = true;
    last_us_ = now_us;
    if (config_.vin_step_at_us > 0 && now_us >= config_.vin_step_at_us) vin_ = config_.vin_step_to;
    for (Vesc& v : vesc_) {
      const bool live = v.have_command && now_us - v.command_us <= config_.command_timeout_us;
      if (!live && v.live) {
        ++counters_.timeouts;
        v.released = true;
      }
      v.live = live;
      if (v.released) {
        v.duty = 0.0;  // the VESC firmware zeroes its duty when it releases the motor
      } else if (config_.duty_ramp > 0.0) {
        const double step = config_.duty_ramp * dt;
        v.duty += std::fmax(-step, std::fmin(step, v.target - v.duty));
      } else {
        v.duty = v.target;
      }
    }
    // Wheel voltage: the motor's duty x V_in, turned into the wheel's direction.
    const hal::VoltageCommand u{static_cast<float>(vesc_[0].sign * vesc_[0].duty * vin_),
                                static_cast<float>(vesc_[1].sign * vesc_[1].duty * vin_),
                                !(vesc_[0].released && vesc_[1].released)};
    (void)drive_.write(u);
    for (unsigned k = 0; k < 2; ++k) {
      Vesc& v = vesc_[k];
      // The timer starts at the first poll (a process starts at any time of its clock) and, after a stall
      // of more than a period, restarts from now rather than sending the missed statuses in a burst.
      if (!v.timer_started) {
        v.next_us = now_us;
        v.timer_started = true;
      }
      if (now_us < v.next_us + v.late_us) continue;
      v.next_us += config_.status_period_us;
      if (v.next_us <= now_us) v.next_us = now_us + config_.status_period_us;
      v.late_us = v.jitter.next_jitter();
      if (v.silent_from_us > 0 && now_us >= v.silent_from_us) continue;
      send_status(bus, k, now_us);
    }
  }

  /// Integrates the plant over dt seconds with the applied voltage and a disturbance torque.
  void advance(double dt, const Vec2& tau_d = Vec2::Zero()) { drive_.advance(dt, tau_d); }

  /// The VESC of `wheel` (0 right, 1 left) stops sending from its time from_us on (a dead controller or a
  /// broken CAN transceiver); 0: sends again.
  void silence(unsigned wheel, std::uint64_t from_us) { vesc_[wheel & 1u].silent_from_us = from_us; }

  /// Adds this to the ERPM both VESCs report from now on (a corrupted speed measurement).
  void set_erpm_offset(std::int32_t e) { erpm_offset_ = e; }

  [[nodiscard]] const State7& state() const { return drive_.state(); }
  /// The plant's state at the last status.
  [[nodiscard]] const State7& sampled_state() const { return sampled_; }
  void set_state(const State7& x) {
    drive_.set_state(x);
    sampled_ = x;
  }
  [[nodiscard]] const Vec2& applied_voltage() const { return drive_.applied_voltage(); }
  /// The applied duty of a wheel's VESC (its motor's direction).
  [[nodiscard]] double duty(unsigned wheel) const { return vesc_[wheel & 1u].duty; }
  [[nodiscard]] bool released(unsigned wheel) const { return vesc_[wheel & 1u].released; }
  [[nodiscard]] const VescEmulatorCounters& counters() const { return counters_; }
  [[nodiscard]] const VescEmulatorConfig& config() const { return config_; }

 private:
  struct Vesc {
    std::uint8_t id = 0;
    double sign = 1.0;
    double target = 0.0;  ///< the commanded duty, clamped
    double duty = 0.0;    ///< the applied duty, ramped
    bool released = true;
    bool have_command = false;
    bool live = false;
    std::uint64_t command_us = 0;
    std::uint64_t silent_from_us = 0;
    NodeClock jitter{};  ///< the timer's lateness
    bool timer_started = false;
    std::uint64_t next_us = 0;
    std::uint64_t late_us = 0;
  };

  void on_frame(const hal::CanFrame& f, std::uint64_t now_us) {
    std::uint8_t packet = 0, id = 0;
    if (!protocol::vesc::parse_id(f, packet, id)) return;
    using protocol::vesc::Packet;
    const bool duty = packet == static_cast<std::uint8_t>(Packet::kSetDuty);
    const bool current = packet == static_cast<std::uint8_t>(Packet::kSetCurrent);
    if (!duty && !current) return;
    for (Vesc& v : vesc_) {
      if (id != v.id && id != protocol::vesc::kBroadcastId) continue;
      if (duty) {
        protocol::vesc::SetDuty m;
        if (protocol::vesc::decode(f, v.id, m) != protocol::DecodeStatus::kOk) {
          ++counters_.commands_rejected;
          continue;
        }
        double d = m.duty;
        if (std::fabs(d) > config_.duty_max) {
          d = d > 0.0 ? config_.duty_max : -config_.duty_max;
          ++counters_.duty_clamped;
        }
        v.target = d;
        v.released = false;
        ++counters_.duty_commands;
      } else {
        protocol::vesc::SetCurrent m;
        if (protocol::vesc::decode(f, v.id, m) != protocol::DecodeStatus::kOk) {
          ++counters_.commands_rejected;
          continue;
        }
        if (m.current == 0.0f) {
          ++counters_.releases;
        } else {
          ++counters_.current_commands;
        }
        v.target = 0.0;
        v.released = true;
      }
      // Every command the VESC accepts resets its timeout, a release included.
      v.have_command = true;
      v.command_us = now_us;
    }
  }

  void send_status(Bus& bus, unsigned k, std::uint64_t now_us) {
    const Vesc& v = vesc_[k];
    drive_.sample(now_us);
    sampled_ = drive_.state();
    hal::WheelSample s;
    (void)drive_.take(k, s);
    constexpr double kTwoPi = 2.0 * 3.14159265358979323846;
    const double motor_rpm = v.sign * static_cast<double>(s.speed) * config_.gear_ratio * 60.0 / kTwoPi;
    protocol::vesc::Status st;
    st.erpm = static_cast<std::int32_t>(std::lround(motor_rpm * config_.pole_pairs)) + erpm_offset_;
    st.current = static_cast<float>(v.sign * static_cast<double>(s.current));
    st.duty = static_cast<float>(v.duty);
    protocol::vesc::Status5 st5;
    const double motor_turns = v.sign * drive_.wheel_angle(k) / kTwoPi * config_.gear_ratio;
    // The tachometer is an int32 that wraps; two's complement keeps differences right across the wrap.
    st5.tachometer = static_cast<std::int32_t>(static_cast<std::uint32_t>(
        static_cast<std::int64_t>(std::floor(motor_turns * config_.tacho_per_motor_rev)) & 0xFFFFFFFFLL));
    st5.input_voltage = static_cast<float>(std::fmax(0.0, vin_ + vin_rng_(config_.vin_noise)));
    hal::CanFrame f;
    send(bus, protocol::vesc::encode(st, v.id, f), f);
    send(bus, protocol::vesc::encode(st5, v.id, f), f);
  }

  void send(Bus& bus, protocol::EncodeStatus st, const hal::CanFrame& f) {
    if (st == protocol::EncodeStatus::kOk && bus.send(f) == hal::CanTxResult::kQueued) {
      ++counters_.status_sent;
    } else {
      ++counters_.tx_dropped;
    }
  }

  VescEmulatorConfig config_;
  PlantDrive<GaussianNoise> drive_;
  GaussianNoise vin_rng_{};
  Vesc vesc_[2]{};
  double vin_ = 0.0;  ///< the supply now
  std::int32_t erpm_offset_ = 0;
  bool have_time_ = false;
  std::uint64_t last_us_ = 0;
  State7 sampled_ = State7::Zero();
  VescEmulatorCounters counters_{};
};

}  // namespace diffbot::sim
