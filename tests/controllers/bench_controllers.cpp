// One control tick of every controller (float and double) on inputs recorded from the paper scenario, for
// the cost comparison beside IONC's (tests/bench/bench_core.cpp). Not a ctest test.

#include <benchmark/benchmark.h>

#include <vector>

#include "diffbot/core/baseline_defaults.hpp"
#include "recorded_inputs.hpp"
#include "runner/loop_core.hpp"

namespace {

using namespace diffbot;

using test::recorded_inputs;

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
