#pragma once
/// Two VESC motor controllers on the task's CAN bus, as the task's motor I/O (protocol/vesc.hpp frames).
///
/// Command: SET_DUTY = sign * u / V_in per wheel, with V_in the VESC's own input voltage from STATUS_5 (or a
/// configured fixed supply); a disabled command, or one without a usable V_in, is SET_CURRENT 0 (the VESC
/// releases the motor). Feedback: wheel speed from STATUS's ERPM, current from STATUS, the wheel position
/// from the integrated speed held to STATUS_5's tachometer (below). The VESC sends its status on its own
/// timer, so the task runs free (TaskConfig::sync false) and ages each sample from its arrival.
///
/// The frames carry no CRC and no counter, so plausibility checks stand in for the E2E checks, each counted:
/// a speed, current or V_in out of its range, or a speed step faster than max_wheel_accel allows, rejects
/// the frame and marks that wheel's next sample as faulted (the supervisor latches the fault); a gap of more
/// than 2.5 status periods counts as a sequence error; a status older than the last one is stale. Every
/// sample carries fault = true while V_in is missing (none yet, or older than vin_timeout_us) or implausible.
///
/// Wheel position. The tachometer is coarse (6 steps per electrical turn: 375 per wheel turn with one pole
/// pair and the 62.55 gear, 2.5 mm of travel a step) and STATUS_5 is a separate frame from the speed's, so
/// either may be lost or arrive at another time. The link therefore integrates the STATUS speed (ERPM, fine)
/// to the STATUS's arrival and holds that integral within one step of each tachometer reading, extrapolated
/// to the reading's arrival; the sample's position is then that of its own speed's instant, in
/// vesc_position_substeps() sub-steps per tachometer step (vesc_counts_per_wheel_rev() per wheel turn).
///
/// Contract: configure() at init; the task hands every frame it drains to on_frame() and takes the samples
/// with take(). Every call O(1), allocation-free, non-blocking; the bus is used from the task only.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "diffbot/hal/can.hpp"
#include "diffbot/hal/motor_io.hpp"
#include "diffbot/protocol/counters.hpp"
#include "diffbot/protocol/vesc.hpp"

namespace diffbot::app {

/// Where the duty conversion takes the supply voltage from.
enum class VinSource : std::uint8_t {
  kStatus5,  ///< each VESC's measured input voltage (STATUS_5 enabled in VESC Tool)
  kFixed,    ///< a configured supply voltage (a regulated supply; STATUS_5 not sent)
};

struct VescConfig {
  std::uint8_t right_id = 10;  ///< VESC controller id of the right wheel (0..254)
  std::uint8_t left_id = 11;   ///< and of the left wheel
  /// +1 or -1 per wheel: the motor's positive direction as the wheel's forward (mirrored motors: one -1).
  float right_sign = 1.0f;
  float left_sign = 1.0f;
  float pole_pairs = 1.0f;           ///< ERPM / mechanical rpm of the motor (1 for a brushed DC motor)
  float gear_ratio = 62.55f;         ///< motor revolutions per wheel revolution
  float tacho_per_motor_rev = 6.0f;  ///< tachometer steps per motor revolution (6 per electrical rev)
  VinSource vin_source = VinSource::kStatus5;
  float vin_fixed = 24.0f;  ///< [V], kFixed only
  float vin_min = 10.0f;    ///< a V_in outside [vin_min, vin_max] is implausible [V]
  float vin_max = 60.0f;
  std::uint32_t vin_timeout_us = 100000;  ///< no usable V_in for this long: missing
  float duty_max = 0.95f;                 ///< commands beyond it are clamped and counted (VESC Tool's limit)
  float max_wheel_speed = 40.0f;          ///< |wheel speed| above this is implausible [rad/s]
  float max_current = 60.0f;              ///< |motor current| above this is implausible [A]
  float max_wheel_accel = 2000.0f;  ///< a faster speed step between two statuses is implausible [rad/s^2]
  std::uint32_t status_period_us = 2000;  ///< the status rate set in VESC Tool (500 Hz)
};

[[nodiscard]] inline bool vesc_config_valid(const VescConfig& c) {
  const auto positive = [](float v) { return std::isfinite(v) && v > 0.0f; };
  const auto unit = [](float s) { return s == 1.0f || s == -1.0f; };
  return c.right_id != c.left_id && c.right_id != protocol::vesc::kBroadcastId &&
         c.left_id != protocol::vesc::kBroadcastId && unit(c.right_sign) && unit(c.left_sign) &&
         positive(c.pole_pairs) && positive(c.gear_ratio) && positive(c.tacho_per_motor_rev) &&
         positive(c.vin_min) && positive(c.vin_max) && c.vin_min < c.vin_max &&
         (c.vin_source == VinSource::kStatus5 ||
          (c.vin_source == VinSource::kFixed && c.vin_fixed >= c.vin_min && c.vin_fixed <= c.vin_max)) &&
         c.vin_timeout_us > 0 && positive(c.duty_max) && c.duty_max <= protocol::vesc::kMaxDuty &&
         positive(c.max_wheel_speed) && positive(c.max_current) && positive(c.max_wheel_accel) &&
         c.status_period_us > 0;
}

/// Sub-steps of the position per tachometer step: the most (a power of two, up to 1024) that keep a wheel
/// turn within 2^18 counts, the native encoder's order (the odometry's 16-bit differences need it).
[[nodiscard]] inline std::int32_t vesc_position_substeps(const VescConfig& c) {
  std::int32_t sub = 1;
  while (sub < 1024 && c.tacho_per_motor_rev * c.gear_ratio * static_cast<float>(2 * sub) <= 262144.0f)
    sub *= 2;
  return sub;
}

/// Position counts per wheel revolution (the odometry's counts per revolution with VESC drives).
[[nodiscard]] inline float vesc_counts_per_wheel_rev(const VescConfig& c) {
  return c.tacho_per_motor_rev * c.gear_ratio * static_cast<float>(vesc_position_substeps(c));
}

/// The plausibility checks' and the command path's counts, cumulative.
struct VescCounters {
  std::uint32_t status = 0;   ///< STATUS frames accepted
  std::uint32_t status5 = 0;  ///< STATUS_5 frames accepted
  std::uint32_t implausible_speed = 0;
  std::uint32_t implausible_current = 0;
  std::uint32_t implausible_step = 0;  ///< speed steps faster than max_wheel_accel
  std::uint32_t implausible_vin = 0;
  std::uint32_t stale = 0;            ///< statuses older than the last one
  std::uint32_t gaps = 0;             ///< status gaps over 2.5 periods
  std::uint32_t released_no_vin = 0;  ///< enabled commands sent as a release: no usable V_in
  std::uint32_t duty_clamped = 0;
  std::uint32_t other_packets = 0;  ///< frames of our VESCs we do not use (STATUS_2, _4, _6, ...)
};

template <hal::CanBus Bus>
class VescDrives {
 public:
  /// VESCs send their status on their own timers: the task ticks at its release.
  static constexpr bool kSyncs = false;

  explicit VescDrives(Bus& bus) : bus_(&bus) {}

  /// Returns false on an invalid configuration (the drives then reject every frame and send releases only).
  [[nodiscard]] bool configure(const VescConfig& c) {
    config_ = c;
    configured_ = vesc_config_valid(c);
    for (auto& w : wheel_) w = Wheel{};
    wheel_[0].id = c.right_id;
    wheel_[0].sign = c.right_sign;
    wheel_[1].id = c.left_id;
    wheel_[1].sign = c.left_sign;
    rpm_to_wheel_ = 2.0f * 3.14159265358979f / (60.0f * c.pole_pairs * c.gear_ratio);
    steps_per_rad_ = c.tacho_per_motor_rev * c.gear_ratio / (2.0f * 3.14159265358979f);
    substeps_ = vesc_position_substeps(c);
    return configured_;
  }

  bool on_frame(const hal::CanRxFrame& rx) {
    std::uint8_t packet = 0, id = 0;
    if (!protocol::vesc::parse_id(rx.frame, packet, id)) return false;
    unsigned w = 2;
    for (unsigned k = 0; k < 2; ++k) {
      if (id == wheel_[k].id) w = k;
    }
    if (w == 2) return false;
    if (!configured_) return true;
    using protocol::vesc::Packet;
    if (packet == static_cast<std::uint8_t>(Packet::kStatus)) {
      on_status(wheel_[w], rx);
    } else if (packet == static_cast<std::uint8_t>(Packet::kStatus5)) {
      on_status5(wheel_[w], rx);
    } else {
      ++vesc_.other_packets;
    }
    return true;
  }

  bool take(unsigned wheel, hal::WheelSample& out) {
    if (wheel > 1 || !wheel_[wheel].fresh) return false;
    Wheel& w = wheel_[wheel];
    const Wheel& other = wheel_[1u - wheel];
    w.fresh = false;
    out = w.sample;
    out.encoder_count = position_count(w);
    // The controller treats the two wheels as sampled at one instant. When the other wheel's latest status
    // is older (lost, or its VESC's timer lags), this wheel's previous status, if not used yet, may be
    // closer to it in time: take that one, and the sample's age covers the rest.
    if (w.have_previous && other.have_status && other.last_status_us < w.last_status_us &&
        w.previous.received_us > w.taken_us) {
      const std::uint64_t t = other.last_status_us;
      const std::uint64_t d_prev =
          w.previous.received_us > t ? w.previous.received_us - t : t - w.previous.received_us;
      if (d_prev < w.last_status_us - t) out = w.previous;
    }
    w.taken_us = out.received_us;
    out.fault = w.sample.fault || w.fault_pending || !vin_usable(w, w.sample.received_us);
    w.fault_pending = false;
    return true;
  }

  bool write(const hal::VoltageCommand& c) {
    bool ok = true;
    const float u[2] = {c.u1, c.u2};
    for (unsigned k = 0; k < 2; ++k) {
      Wheel& w = wheel_[k];
      hal::CanFrame f;
      protocol::EncodeStatus st;
      const bool vin = configured_ && vin_usable(w, now_us_);
      if (c.enable && vin && std::isfinite(u[k])) {
        float duty = w.sign * u[k] / vin_of(w);
        if (std::fabs(duty) > config_.duty_max) {
          duty = duty > 0.0f ? config_.duty_max : -config_.duty_max;
          ++vesc_.duty_clamped;
        }
        st = protocol::vesc::encode(protocol::vesc::SetDuty{duty}, w.id, f);
      } else {
        if (c.enable) ++vesc_.released_no_vin;
        st = protocol::vesc::encode(protocol::vesc::SetCurrent{0.0f}, w.id, f);
      }
      if (st != protocol::EncodeStatus::kOk || bus_->send(f) != hal::CanTxResult::kQueued) {
        ++counters_.commands_dropped;
        ok = false;
      }
    }
    return ok;
  }

  /// The VESC has no sync: it sends on its own timer. The request only moves this link's clock (V_in
  /// freshness counts on the latest time seen: this, or a status frame's arrival).
  bool sync(std::uint8_t, std::uint64_t now_us) {
    now_us_ = now_us;
    return true;
  }

  /// One filter per VESC: every packet it sends (bits 15..8 free, bits 28..16 zero).
  std::size_t filters(hal::CanFilter* out) const {
    out[0] = {wheel_[0].id, 0x1FFF00FFu};
    out[1] = {wheel_[1].id, 0x1FFF00FFu};
    return 2;
  }

  [[nodiscard]] hal::MotorIoCounters counters() const { return counters_; }
  [[nodiscard]] const VescCounters& vesc_counters() const { return vesc_; }
  [[nodiscard]] const protocol::DecodeCounters& decode_counters() const { return decode_; }
  [[nodiscard]] const VescConfig& config() const { return config_; }

 private:
  struct Wheel {
    std::uint8_t id = 0;
    float sign = 1.0f;
    hal::WheelSample sample{};
    bool have_status = false;
    std::uint64_t last_status_us = 0;
    // The position at the last STATUS's arrival: base + frac tachometer steps (wheel-forward sense).
    std::int32_t base = 0;
    float frac = 0.0f;
    bool have_position = false;
    hal::WheelSample previous{};  ///< the status before the latest, with its position
    bool have_previous = false;
    std::uint64_t taken_us = 0;  ///< the arrival of the last sample take() returned
    float vin = 0.0f;
    bool have_vin = false;
    std::uint64_t vin_us = 0;
    bool fresh = false;
    bool fault_pending = false;
    std::uint8_t cycle = 0;
  };

  void reject(Wheel& w, std::uint32_t& cause) {
    ++cause;
    ++counters_.rejected;
    w.fault_pending = true;
    // The wheel's next take() reports the fault with its last good values.
    if (w.have_status) w.fresh = true;
  }

  void on_status(Wheel& w, const hal::CanRxFrame& rx) {
    if (rx.timestamp_us > now_us_) now_us_ = rx.timestamp_us;
    protocol::vesc::Status m;
    const protocol::DecodeStatus st = protocol::vesc::decode(rx.frame, w.id, m);
    if (st != protocol::DecodeStatus::kOk) {
      decode_.count(st);
      ++counters_.rejected;
      return;
    }
    if (w.have_status && rx.timestamp_us < w.last_status_us) {
      ++vesc_.stale;
      ++counters_.stale;
      return;
    }
    const float speed = w.sign * static_cast<float>(m.erpm) * rpm_to_wheel_;
    const float current = w.sign * m.current;
    if (!(std::fabs(speed) <= config_.max_wheel_speed)) return reject(w, vesc_.implausible_speed);
    if (!(std::fabs(current) <= config_.max_current)) return reject(w, vesc_.implausible_current);
    if (w.have_status) {
      // The VESC samples one status period apart however close the frames arrive (queued behind other
      // traffic, or read in one burst): a shorter arrival gap must not tighten the bound.
      const std::uint64_t gap_us = rx.timestamp_us - w.last_status_us;
      const float dt =
          static_cast<float>(gap_us > config_.status_period_us ? gap_us : config_.status_period_us) * 1e-6f;
      // One ERPM step of slack: the integer speed may step by one count at any rate.
      const float allowed = config_.max_wheel_accel * dt + rpm_to_wheel_;
      if (std::fabs(speed - w.sample.speed) > allowed) return reject(w, vesc_.implausible_step);
      if (rx.timestamp_us - w.last_status_us > 5u * config_.status_period_us / 2u) {
        ++vesc_.gaps;
        ++counters_.sequence_errors;
      }
    }
    if (w.have_status) {
      w.previous = w.sample;
      w.previous.encoder_count = position_count(w);
      w.have_previous = true;
    }
    if (w.have_status && w.have_position) {
      // Trapezoidal: the speed is sampled at both ends of the interval.
      const float dt = static_cast<float>(rx.timestamp_us - w.last_status_us) * 1e-6f;
      w.frac += 0.5f * (w.sample.speed + speed) * steps_per_rad_ * dt;
      // Whole steps move to the base, so the float part stays precise without tachometer readings.
      if (w.frac > 1024.0f || w.frac < -1024.0f) {
        const auto whole = static_cast<std::int32_t>(w.frac);
        w.base =
            static_cast<std::int32_t>(static_cast<std::uint32_t>(w.base) + static_cast<std::uint32_t>(whole));
        w.frac -= static_cast<float>(whole);
      }
    }
    w.have_status = true;
    w.last_status_us = rx.timestamp_us;
    w.cycle = static_cast<std::uint8_t>((w.cycle + 1u) % hal::kCycleModulo);
    w.sample.speed = speed;
    w.sample.current = current;
    w.sample.enabled = true;
    w.sample.fault = false;
    w.sample.received_us = rx.timestamp_us;
    w.sample.cycle = w.cycle;
    w.fresh = true;
    ++vesc_.status;
    ++counters_.samples;
  }

  void on_status5(Wheel& w, const hal::CanRxFrame& rx) {
    if (rx.timestamp_us > now_us_) now_us_ = rx.timestamp_us;
    protocol::vesc::Status5 m;
    const protocol::DecodeStatus st = protocol::vesc::decode(rx.frame, w.id, m);
    if (st != protocol::DecodeStatus::kOk) {
      decode_.count(st);
      ++counters_.rejected;
      return;
    }
    // The sign turns the tachometer into wheel-forward steps; differences are taken modulo 2^32.
    const std::int32_t tacho = w.sign > 0.0f
                                   ? m.tachometer
                                   : static_cast<std::int32_t>(0u - static_cast<std::uint32_t>(m.tachometer));
    hold_to_tachometer(w, tacho, rx.timestamp_us);
    if (config_.vin_source != VinSource::kStatus5) {
      ++vesc_.status5;
      return;
    }
    if (!(m.input_voltage >= config_.vin_min && m.input_voltage <= config_.vin_max)) {
      w.have_vin = false;
      return reject(w, vesc_.implausible_vin);
    }
    w.vin = m.input_voltage;
    w.vin_us = rx.timestamp_us;
    w.have_vin = true;
    ++vesc_.status5;
  }

  /// Holds the integrated position within one step of a tachometer reading taken at t_us, and re-bases it
  /// there. The first reading, or one far off (the VESC restarted), sets the position.
  void hold_to_tachometer(Wheel& w, std::int32_t tacho, std::uint64_t t_us) {
    const std::int32_t offset =
        static_cast<std::int32_t>(static_cast<std::uint32_t>(w.base) - static_cast<std::uint32_t>(tacho));
    if (!w.have_position || offset > kRebaseSteps || offset < -kRebaseSteps) {
      w.base = tacho;
      w.frac = 0.0f;
      w.have_position = true;
      return;
    }
    float ahead = 0.0f;  // the speed's travel from the last STATUS to this reading
    if (w.have_status && t_us > w.last_status_us)
      ahead = w.sample.speed * steps_per_rad_ * static_cast<float>(t_us - w.last_status_us) * 1e-6f;
    float e = static_cast<float>(offset) + w.frac + ahead;  // estimate - reading, in steps
    if (e > 1.0f) e = 1.0f;
    if (e < -1.0f) e = -1.0f;
    w.base = tacho;
    w.frac = e - ahead;
  }

  /// The position of the last STATUS's instant, in sub-steps, modulo 2^16.
  [[nodiscard]] std::uint16_t position_count(const Wheel& w) const {
    const auto whole = static_cast<std::uint32_t>(w.base) * static_cast<std::uint32_t>(substeps_);
    const auto part = static_cast<std::int32_t>(std::lround(w.frac * static_cast<float>(substeps_)));
    return static_cast<std::uint16_t>(whole + static_cast<std::uint32_t>(part));
  }

  [[nodiscard]] bool vin_usable(const Wheel& w, std::uint64_t now_us) const {
    if (config_.vin_source == VinSource::kFixed) return true;
    return w.have_vin && (now_us < w.vin_us || now_us - w.vin_us <= config_.vin_timeout_us);
  }

  [[nodiscard]] float vin_of(const Wheel& w) const {
    return config_.vin_source == VinSource::kFixed ? config_.vin_fixed : w.vin;
  }

  Bus* bus_;
  VescConfig config_{};
  bool configured_ = false;
  static constexpr std::int32_t kRebaseSteps = 1 << 20;
  float rpm_to_wheel_ = 0.0f;
  float steps_per_rad_ = 0.0f;
  std::int32_t substeps_ = 1;
  Wheel wheel_[2]{};
  std::uint64_t now_us_ = 0;
  hal::MotorIoCounters counters_{};
  VescCounters vesc_{};
  protocol::DecodeCounters decode_{};
};

}  // namespace diffbot::app
