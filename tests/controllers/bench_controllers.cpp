// One control tick of every controller (float and double) on inputs recorded from the paper scenario, for
// the cost comparison beside IONC's (tests/bench/bench_core.cpp). Not a ctest test.

#include <benchmark/benchmark.h>

#include <vector>

#include "diffbot/core/baseline_defaults.hpp"
#include "runner/loop_core.hpp"

namespace {

using namespace diffbot;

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

template <typename C>
void BM_Tick(benchmark::State& state, const typename C::Settings& settings) {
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

template <typename S>
void BM_NbcTick(benchmark::State& state) {
  BM_Tick<core::Nbc<S>>(state, core::default_nbc_settings<S>());
}
template <typename S>
void BM_HosmTick(benchmark::State& state) {
  BM_Tick<core::Hosm<S>>(state, core::default_hosm_settings<S>());
}
template <typename S>
void BM_PiKanayamaTick(benchmark::State& state) {
  BM_Tick<core::PiKanayama<S>>(state, core::default_pi_settings<S>());
}
template <typename S>
void BM_IoncTick(benchmark::State& state) {
  BM_Tick<core::Ionc<S>>(state, core::default_ionc_settings<S>());
}

BENCHMARK_TEMPLATE(BM_IoncTick, float);
BENCHMARK_TEMPLATE(BM_NbcTick, float);
BENCHMARK_TEMPLATE(BM_HosmTick, float);
BENCHMARK_TEMPLATE(BM_PiKanayamaTick, float);
BENCHMARK_TEMPLATE(BM_IoncTick, double);
BENCHMARK_TEMPLATE(BM_NbcTick, double);
BENCHMARK_TEMPLATE(BM_HosmTick, double);
BENCHMARK_TEMPLATE(BM_PiKanayamaTick, double);

}  // namespace
