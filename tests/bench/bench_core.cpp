// One control tick of the IONC core (float and double) and one plant step, on inputs recorded from the
// paper scenario so the branches and magnitudes are the real ones.

#include <benchmark/benchmark.h>

#include <vector>

#include "plant/plant.hpp"
#include "runner/loop_core.hpp"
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

void BM_ClosedLoopTick(benchmark::State& state) {
  sim::LoopCore<float> loop;
  (void)loop.configure(sim::LoopConfig{});
  int k = 0;
  for (auto _ : state) {
    auto tick = loop.step(loop.truth(), core::Vec2<double>::Zero());
    benchmark::DoNotOptimize(tick);
    if (++k == 3000) {
      k = 0;
      (void)loop.configure(sim::LoopConfig{});
    }
  }
}
BENCHMARK(BM_ClosedLoopTick);

}  // namespace
