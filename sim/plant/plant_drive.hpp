#pragma once
/// The software plant of model (1) as the control task's motor I/O (hal::MotorIo): an ideal drive in the
/// same process. It applies the last commanded voltages (0 V when the power stage is off; clamped to the
/// supply; a non-finite command is 0 V), integrates the plant, and measures on sample(): wheel speed and
/// current with optional seeded noise, the encoder in whole counts modulo 2^16 from the wheel angle. No frame
/// is lost and nothing is delayed: a sample taken at t reaches the task at t.
///
/// The CAN drive emulator (sim/nodes/drive_emulator.hpp) wraps the same drive behind the native protocol.
/// Header-only, no allocation, no exceptions: the host simulator and the emulated MCU run the same code.

#include <cmath>
#include <cstdint>
#include <random>

#include "diffbot/core/math.hpp"
#include "diffbot/hal/motor_io.hpp"
#include "plant/plant_model.hpp"

namespace diffbot::sim {

/// Measurement noise off (the emulated MCU, noise-free runs).
struct NoSensorNoise {
  double operator()(double) { return 0.0; }
};

/// Zero-mean Gaussian measurement noise from a seeded generator.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed = 1) : rng_(seed) {}
  double operator()(double std) {
    if (!(std > 0.0)) return 0.0;
    return std::normal_distribution<double>(0.0, std)(rng_);
  }

 private:
  std::mt19937_64 rng_;
};

struct PlantDriveConfig {
  core::RobotParams<double> robot{};  ///< the TRUE parameters, payload folded in (with_payload)
  double u_max = 24.0;                ///< supply voltage [V]
  Integrator integrator = Integrator::kRk4;
  int substeps = 10;                             ///< integration steps per advance() call
  double counts_per_wheel_rev = 4096.0 * 62.55;  ///< encoder counts per wheel revolution
  double speed_noise = 0.0;                      ///< std of the wheel-speed measurement [rad/s]
  double current_noise = 0.0;                    ///< std of the current measurement [A]
  PlantImperfections<double> imperfections{};    ///< Coulomb friction, motor mismatch
};

template <class Noise = NoSensorNoise>
class PlantDrive {
 public:
  using State = PlantState<double>;

  explicit PlantDrive(Noise noise = Noise{}) : noise_(noise) {}

  /// Returns false on a plant the model refuses, a supply or encoder resolution that is not positive or
  /// fewer than one substep.
  [[nodiscard]] bool configure(const PlantDriveConfig& c) {
    if (!(c.u_max > 0.0) || c.substeps < 1 || !(c.counts_per_wheel_rev > 0.0) ||
        !model_.set_imperfections(c.imperfections) || !model_.configure(c.robot))
      return false;
    config_ = c;
    return true;
  }

  void set_state(const State& x) {
    x_ = x;
    sampled_ = x;
  }
  [[nodiscard]] const State& state() const { return x_; }
  /// The state when the drive last sampled.
  [[nodiscard]] const State& sampled_state() const { return sampled_; }
  [[nodiscard]] const core::Vec2<double>& applied_voltage() const { return u_; }

  // ---- hal::MotorIo
  bool write(const hal::VoltageCommand& c) {
    core::Vec2<double> u = core::Vec2<double>::Zero();
    if (c.enable) {
      u(0) = core::clamp(static_cast<double>(c.u1), -config_.u_max, config_.u_max);
      u(1) = core::clamp(static_cast<double>(c.u2), -config_.u_max, config_.u_max);
      if (!u.allFinite()) u.setZero();  // a broken command never reaches the motors
    }
    u_ = u;
    enabled_ = c.enable;
    return true;
  }

  bool take(unsigned wheel, hal::WheelSample& out) {
    if (wheel > 1 || !fresh_[wheel]) return false;
    fresh_[wheel] = false;
    out = sample_[wheel];
    ++counters_.samples;
    return true;
  }

  [[nodiscard]] hal::MotorIoCounters counters() const { return counters_; }

  /// Samples at once (an ideal synchronous drive).
  bool sync(std::uint8_t cycle, std::uint64_t now_us) {
    sample(now_us, cycle);
    return true;
  }

  // ---- the world's side
  /// Measures both wheels now, as cycle `cycle`; the task takes the samples on its next tick.
  void sample(std::uint64_t now_us, std::uint8_t cycle = 0) {
    sampled_ = x_;
    for (unsigned j = 0; j < 2; ++j) {
      hal::WheelSample& s = sample_[j];
      const int k = static_cast<int>(j);
      s.speed = static_cast<float>(x_(3 + k) + noise_(config_.speed_noise));
      s.current = static_cast<float>(x_(5 + k) + noise_(config_.current_noise));
      s.encoder_count = encoder_count(j);
      s.enabled = enabled_;
      s.fault = false;
      s.received_us = now_us;
      s.cycle = static_cast<std::uint8_t>(cycle % hal::kCycleModulo);
      fresh_[j] = true;
    }
  }

  /// Integrates the plant over dt seconds with the applied voltage and a disturbance torque; the wheel
  /// angles the encoders read follow by the trapezoidal rule on the wheel speeds.
  void advance(double dt, const core::Vec2<double>& tau_d = core::Vec2<double>::Zero()) {
    const core::Vec2<double> before = x_.segment<2>(3);
    model_.step(x_, u_, tau_d, dt, config_.substeps, config_.integrator);
    const core::Vec2<double> after = x_.segment<2>(3);
    for (int j = 0; j < 2; ++j) wheel_angle_[j] += 0.5 * (before(j) + after(j)) * dt;
  }

  /// The encoder reading of a wheel: whole counts of its angle, modulo 2^16.
  [[nodiscard]] std::uint16_t encoder_count(unsigned wheel) const {
    const double counts =
        std::floor(wheel_angle_[wheel] / (2.0 * core::kPi<double>)*config_.counts_per_wheel_rev);
    return static_cast<std::uint16_t>(static_cast<std::int64_t>(counts) & 0xFFFF);
  }

  /// A wheel's angle since the start [rad], unbounded (for encoders of another resolution or width).
  [[nodiscard]] double wheel_angle(unsigned wheel) const { return wheel_angle_[wheel]; }

  [[nodiscard]] const PlantDriveConfig& config() const { return config_; }

 private:
  Noise noise_;
  PlantDriveConfig config_{};
  PlantModel<double> model_{};
  State x_ = State::Zero();
  State sampled_ = State::Zero();
  core::Vec2<double> u_ = core::Vec2<double>::Zero();
  bool enabled_ = false;
  double wheel_angle_[2] = {0.0, 0.0};
  hal::WheelSample sample_[2]{};
  bool fresh_[2] = {false, false};
  hal::MotorIoCounters counters_{};
};

}  // namespace diffbot::sim
