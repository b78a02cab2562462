// One control tick of every controller (float and double) on inputs recorded from the paper scenario, for
// the cost comparison beside IONC's (tests/bench/bench_core.cpp). Not a ctest test.

#include <benchmark/benchmark.h>

#include <vector>

#include "diffbot/core/baseline_defaults.hpp"
#include "runner/run.hpp"
#include "tick_benchmark.hpp"

namespace {

using namespace diffbot;

using test::tick_benchmark;

template <typename S>
void BM_NbcTick(benchmark::State& state) {
  tick_benchmark<core::Nbc<S>>(state, core::default_nbc_settings<S>());
}
template <typename S>
void BM_HosmTick(benchmark::State& state) {
  tick_benchmark<core::Hosm<S>>(state, core::default_hosm_settings<S>());
}
template <typename S>
void BM_PiKanayamaTick(benchmark::State& state) {
  tick_benchmark<core::PiKanayama<S>>(state, core::default_pi_settings<S>());
}
template <typename S>
void BM_IoncTick(benchmark::State& state) {
  tick_benchmark<core::Ionc<S>>(state, core::default_ionc_settings<S>());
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
