#pragma once
/// One run of a controller in a world (run_in) and what follows it through the run; shared by the in-process
/// runs (run.cpp) and the virtual-bus runs (run_virtual_bus.cpp), which instantiate it in two units.

#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "runner/robot.hpp"
#include "runner/run.hpp"
#include "scenario/controller_dispatch.hpp"

namespace diffbot::sim {

/// The share of the divergence bound that counts as the onset of a divergence (RunResult::divergence_onset).
inline constexpr double kDivergenceOnset = 0.5;

/// Follows the supervisor through a run: state changes (with their time) and whether it ever ran.
class OutcomeTracker {
 public:
  template <class Status>
  void observe(const Status& st, double t) {
    const auto& sv = st.supervisor;
    if (sv.state == protocol::NodeState::kRunning) ran_ = true;
    if (onset_ < 0.0 && static_cast<double>(st.divergence) >= kDivergenceOnset) onset_ = t;
    if (first_ || sv.state != state_ || sv.faults != faults_) {
      std::string e = protocol::node_state_name(sv.state);
      if (sv.faults != 0) {
        char bits[16];
        std::snprintf(bits, sizeof bits, " 0x%04X", static_cast<unsigned>(sv.faults));
        e += bits;
      }
      if (!first_ || sv.state != protocol::NodeState::kBoot) events_.push_back({t, e});
      first_ = false;
      state_ = sv.state;
      faults_ = sv.faults;
    }
  }

  void finish(RunResult& r) const {
    r.final_state = protocol::node_state_name(state_);
    r.final_faults = faults_;
    r.divergence_onset = onset_;
    r.events = events_;
    if (!ran_) {
      r.outcome = RunOutcome::kNeverEnabled;
    } else {
      r.outcome = state_ == protocol::NodeState::kRunning ? RunOutcome::kCompleted : RunOutcome::kStopped;
    }
  }

 private:
  bool first_ = true;
  bool ran_ = false;
  protocol::NodeState state_ = protocol::NodeState::kBoot;
  std::uint32_t faults_ = 0;
  double onset_ = -1.0;
  std::vector<std::pair<double, std::string>> events_;
};

/// One run of controller C with the world W.
template <class C, class World>
RunResult run_in(const Scenario& s, World& world, const typename C::Settings& settings,
                 const TickSink& sink) {
  using R = Robot<C, World>;
  auto robot = std::make_unique<R>(s, world, settings);  // large: not on the stack
  SummaryBuilder summary;
  OutcomeTracker outcome;
  robot->run([&](const TickRecord& r, const typename R::Task& t) {
    summary.add(r);
    outcome.observe(t.status(), r.t);
    if (sink) sink(r);
  });
  RunResult result;
  result.summary = summary.finish(s.goal, controller_covariance_resets(robot->task().controller()));
  outcome.finish(result);
  result.divergence_peak = static_cast<double>(robot->task().divergence().peak());
  if (const auto* v = robot->references().vision();
      v != nullptr && s.vision.bridge_distance > 0.0 && s.vision.bridge_time > 0.0)
    result.vision_bridged_frames = v->references().bridged_frames();
  if constexpr (World::kVirtualBus) {
    result.bus =
        world.report(robot->task(), robot->schedule().ticks * robot->schedule().period_us,
                     robot->references().sent(), robot->references().vision(), robot->bench().sent());
  }
  return result;
}

template <class F>
RunResult dispatch_scalar(const Scenario& s, F&& f) {
  return s.scalar == Scalar::kFloat ? dispatch_controller<float>(s, f) : dispatch_controller<double>(s, f);
}

inline void check_times(const Scenario& s) {
  if (!(s.T > 0.0) || !(s.duration > 0.0)) throw std::invalid_argument("T and duration must be > 0");
}

}  // namespace diffbot::sim
