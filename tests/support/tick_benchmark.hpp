#pragma once
// The tick benchmark of a controller, on inputs recorded from the paper scenario (what the task fed its
// controller), so that it sees the real branches and magnitudes.

#include <benchmark/benchmark.h>

#include <vector>

#include "diffbot/core/reference.hpp"
#include "runner/run.hpp"

namespace diffbot::test {

/// The controller inputs of the paper scenario's run with the truth-fed planner: the state the task saw
/// (odometry, the sampled wheel speeds and currents) and its reference window, rebuilt from the records.
template <typename S>
std::vector<core::IoncInput<S>> recorded_inputs() {
  sim::Scenario s;
  s.references = sim::ReferenceMode::kTruth;
  const sim::RunLog log = sim::record_closed_loop(s);
  std::vector<core::IoncInput<S>> inputs;
  for (const sim::TickRecord& r : log.ticks) {
    core::IoncInput<S> in;
    in.chi.pose = r.measured_pose.cast<S>();
    in.chi.wheel = r.plant.segment<2>(3).cast<S>();
    in.chi.current = r.plant.segment<2>(5).cast<S>();
    in.reference_twist = core::Twist<S>{S(r.v_ref), S(r.omega_ref)};
    in.reference[0] = r.reference.cast<S>();
    for (int i = 1; i < core::kReferenceWindow; ++i)
      in.reference[static_cast<unsigned>(i)] =
          core::unicycle_step(in.reference[static_cast<unsigned>(i - 1)], in.reference_twist, S(s.T));
    in.twist_ahead = {in.reference_twist, in.reference_twist};
    in.has_twist_ahead = true;
    inputs.push_back(in);
  }
  return inputs;
}

/// One controller step per iteration over the recorded run; the controller restarts when the run wraps.
template <typename C>
void tick_benchmark(benchmark::State& state, const typename C::Settings& settings) {
  const auto inputs = recorded_inputs<typename C::Scalar>();
  C controller;
  if (!controller.configure(settings)) state.SkipWithError("configure failed");
  std::size_t k = 0;
  for (auto _ : state) {
    auto out = controller.step(inputs[k]);
    benchmark::DoNotOptimize(out);
    if (++k == inputs.size()) {
      k = 0;
      controller.reset();
    }
  }
  state.SetItemsProcessed(state.iterations());
}

}  // namespace diffbot::test
