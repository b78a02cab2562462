// One control tick of the IONC core (float and double) and one plant step, on inputs recorded from the
// paper scenario so the branches and magnitudes are the real ones.

#include <benchmark/benchmark.h>

#include <vector>

#include "plant/plant.hpp"
#include "runner/run.hpp"
#include "tick_benchmark.hpp"

namespace {

using namespace diffbot;

template <typename S>
void BM_ControlTick(benchmark::State& state) {
  test::tick_benchmark<core::Ionc<S>>(state, core::default_ionc_settings<S>());
}
BENCHMARK_TEMPLATE(BM_ControlTick, float);
BENCHMARK_TEMPLATE(BM_ControlTick, double);

void BM_PlantStepRk4TenSubsteps(benchmark::State& state) {
  sim::Plant plant{sim::PlantConfig{}};
  for (auto _ : state) {
    plant.step({2.0, 1.5}, {0.0, 0.0}, 0.01);
    benchmark::DoNotOptimize(plant.state());
  }
}
BENCHMARK(BM_PlantStepRk4TenSubsteps);

/// A whole in-process run of the paper scenario (the firmware task with the plant as its drives, the
/// truth-fed planner, float32 IONC); items are control ticks.
void BM_ClosedLoopTick(benchmark::State& state) {
  sim::Scenario s;
  s.references = sim::ReferenceMode::kTruth;
  s.scalar = sim::Scalar::kFloat;
  for (auto _ : state) {
    const sim::RunResult r = sim::run_closed_loop(s);
    benchmark::DoNotOptimize(r.summary.ticks);
  }
  state.SetItemsProcessed(state.iterations() * 3000);
}
BENCHMARK(BM_ClosedLoopTick)->Unit(benchmark::kMillisecond);

}  // namespace
