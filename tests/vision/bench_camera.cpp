// Speed of the rendered stereo camera (640 x 480 pair) at three distances, with and without noise, and with
// the screen diffbot-sim puts in front of the target while it is lost (an occluder over the whole board).
#include <benchmark/benchmark.h>

#include <cmath>

#include "camera/stereo_camera.hpp"

namespace {

using namespace diffbot;

Eigen::Vector3d pose_of(int i) {
  switch (i) {
    case 0:
      return {0.0, 0.0, 0.0};  // target 4.8 m away
    case 1:
      return {2.5, -0.6, -0.35};
    default:
      return {3.8, -0.8, 0.0};  // the desired pose, target 1.0 m away
  }
}

void BM_RenderPair(benchmark::State& state) {
  sim::StereoCameraConfig c;
  c.noise_std = state.range(1) != 0 ? 2.0 : 0.0;
  sim::StereoCamera cam(c);
  vision::Image l, r;
  const Eigen::Vector3d pose = pose_of(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    cam.render(pose, l, r);
    benchmark::DoNotOptimize(l.data.data());
  }
  state.SetItemsProcessed(state.iterations());  // stereo pairs
}
void BM_RenderPairHidden(benchmark::State& state) {
  sim::StereoCameraConfig c;
  sim::Occluder screen;  // as sim/nodes/vision_references.cpp: 0.1 m in front of the board, 1 m wider
  const Eigen::Vector2d normal(std::cos(c.target.facing), std::sin(c.target.facing));
  screen.position = c.target.position + 0.1 * normal;
  screen.facing = c.target.facing;
  screen.width = c.target.width + 1.0;
  c.occluders.push_back(screen);
  sim::StereoCamera cam(c);
  vision::Image l, r;
  const Eigen::Vector3d pose = pose_of(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    cam.render(pose, l, r);
    benchmark::DoNotOptimize(l.data.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_RenderPairHidden)->ArgName("pose")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

BENCHMARK(BM_RenderPair)
    ->ArgNames({"pose", "noise"})
    ->Args({0, 1})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({0, 0})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Unit(benchmark::kMillisecond);

}  // namespace
