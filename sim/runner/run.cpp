#include "runner/run.hpp"

#include <random>

#include "runner/run_in.hpp"

namespace diffbot::sim {

const char* to_string(RunOutcome o) {
  switch (o) {
    case RunOutcome::kCompleted:
      return "completed";
    case RunOutcome::kNeverEnabled:
      return "never_enabled";
    case RunOutcome::kStopped:
      return "stopped";
  }
  return "unknown";
}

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

RunResult run_closed_loop(const Scenario& s, const TickSink& sink) {
  check_times(s);
  return dispatch_scalar(s, [&]<class C>(std::type_identity<C>, const typename C::Settings& cs) {
    const auto world = in_process_world(s);
    return run_in<C>(s, *world, cs, sink);
  });
}

RunLog record_closed_loop(const Scenario& s) {
  RunLog log;
  log.result = run_closed_loop(s, [&](const TickRecord& r) { log.ticks.push_back(r); });
  return log;
}

}  // namespace diffbot::sim
