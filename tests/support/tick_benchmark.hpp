#pragma once
// The tick benchmark of a controller, on inputs recorded from the paper scenario (the true state, the
// planner's reference window), so that it sees the real branches and magnitudes.

#include <benchmark/benchmark.h>

#include <vector>

#include "runner/loop_core.hpp"

namespace diffbot::test {

template <typename S>
std::vector<core::IoncInput<S>> recorded_inputs() {
  sim::LoopCore<double> loop;
  (void)loop.configure(sim::LoopConfig{});
  core::ReferenceGenerator<S> ref;
  ref.reset(core::Vec3<S>::Zero());
  core::KinematicPlanner<S> planner;
  const auto planner_settings = core::default_planner_settings<S>();
  const auto limits = core::default_twist_limits<S>();
  std::vector<core::IoncInput<S>> inputs;
  for (int k = 0; k < 3000; ++k) {
    const auto truth = loop.truth();
    const auto plan = planner.update(
        core::relative_pose<S>(core::Vec3<S>(S(3.8), S(-0.8), S(0)), truth.pose.template cast<S>()),
        planner_settings);
    ref.update(plan.twist, limits, S(0.01));
    core::IoncInput<S> in;
    in.chi = truth.template cast<S>();
    in.reference = ref.window();
    in.reference_twist = ref.twist();
    inputs.push_back(in);
    loop.step(truth, core::Vec2<double>::Zero());
    ref.advance();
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
