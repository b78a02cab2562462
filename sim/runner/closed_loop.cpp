#include "runner/closed_loop.hpp"

#include <cmath>
#include <memory>
#include <optional>
#include <random>
#include <stdexcept>

#include "plant/plant.hpp"
#include "runner/controller_dispatch.hpp"
#include "runner/loop_core.hpp"
#include "runner/vision_references.hpp"

namespace diffbot::sim {
namespace {

template <typename S, typename Controller>
RunLog run_typed(const Scenario& s, const typename Controller::Settings& settings) {
  const Plant plant_check(s.plant);  // validates the plant settings with a clear message
  LoopConfig c;
  c.T = s.T;
  c.start = s.start;
  c.goal = s.goal;
  c.plant = plant_check.params();
  c.u_max = s.plant.u_max;
  c.substeps = s.plant.substeps;
  c.integrator = s.plant.integrator;
  c.ionc = s.ionc;
  c.planner = s.planner;
  c.limits = s.limits;
  LoopCore<S, Controller> loop;
  if (!loop.configure(c, settings)) throw std::invalid_argument("invalid controller settings");

  std::mt19937_64 sensor_rng(s.seed);
  std::mt19937_64 torque_rng(s.seed ^ 0x9e3779b97f4a7c15ULL);
  auto noisy = [&](double value, double std) {
    if (std <= 0.0) return value;
    std::normal_distribution<double> n(0.0, std);
    return value + n(sensor_rng);
  };

  std::unique_ptr<VisionReferences> vision;
  if (s.references == ReferenceMode::kVision) vision = std::make_unique<VisionReferences>(s);
  core::Twist<double> held{};  // the last twist vision produced (zero-order hold between frames)
  double held_at = -1.0;

  const auto n_ticks = static_cast<std::size_t>(std::llround(s.duration / s.T));
  RunLog log;
  log.ticks.reserve(n_ticks);
  for (std::size_t k = 0; k < n_ticks; ++k) {
    const double t = static_cast<double>(k) * s.T;
    const core::BlockState<double> truth = loop.truth();
    core::BlockState<double> meas = truth;
    for (int i = 0; i < 3; ++i) meas.pose(i) = noisy(truth.pose(i), s.noise.pose);
    for (int j = 0; j < 2; ++j) {
      meas.wheel(j) = noisy(truth.wheel(j), s.noise.wheel_speed);
      meas.current(j) = noisy(truth.current(j), s.noise.current);
    }
    TickRecord r;
    r.t = t;
    r.plant = loop.plant_state();
    r.tau_d = disturbance_at(s.disturbance, t, torque_rng);
    std::optional<core::Twist<double>> command;
    if (vision) {
      if (const auto frame = vision->poll(t, truth.pose)) {
        r.vision_frame = true;
        r.vision_estimate = frame->sent;
        if (frame->sent) {
          held = frame->plan.twist;
          held_at = t;
        }
      }
      // As the firmware does: a reference older than the timeout is no reference, and the robot brakes.
      const bool fresh = held_at >= 0.0 && t - held_at <= s.vision.reference_timeout + 1e-9;
      command = fresh ? held : core::Twist<double>{};
    }
    const LoopTick<S> tick = loop.step(meas, r.tau_d, command);
    const core::IoncOutput<S>& out = tick.control;
    if (!out.valid) ++log.invalid_ticks;
    r.reference = tick.reference.template cast<double>();
    r.measured_pose = meas.pose;
    r.v_ref = double(tick.twist.v);
    r.omega_ref = double(tick.twist.omega);
    r.v_cmd = double(tick.command.v);
    r.omega_cmd = double(tick.command.omega);
    r.wheel_desired = out.wheel_desired.template cast<double>();
    r.current_desired = out.current_desired.template cast<double>();
    r.saturated = out.saturated;
    for (int i = 0; i < 7; ++i)
      r.identification_error[static_cast<unsigned>(i)] = double(out.identification_error(i));
    r.clf_margin = double(out.clf_margin);
    r.clf_valid = out.clf_valid;
    r.u = tick.u_applied;
    log.ticks.push_back(r);
  }
  log.covariance_resets = controller_covariance_resets(loop.controller());
  return log;
}

}  // namespace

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

RunLog run_closed_loop(const Scenario& s) {
  if (!(s.T > 0.0) || !(s.duration > 0.0)) throw std::invalid_argument("T and duration must be > 0");
  auto run = [&s]<class C>(std::type_identity<C>, const typename C::Settings& cs) {
    return run_typed<typename C::Scalar, C>(s, cs);
  };
  return s.scalar == Scalar::kFloat ? dispatch_controller<float>(s, run)
                                    : dispatch_controller<double>(s, run);
}

}  // namespace diffbot::sim
