// Throughput of the vision pipeline on 640 x 480 stereo pairs rendered with the default camera (noise on),
// full frame every time (no region of interest from the previous frame). One core.
#include <benchmark/benchmark.h>

#include <memory>
#include <opencv2/core.hpp>

#include "camera/camera_bridge.hpp"
#include "camera/chessboard.hpp"
#include "camera/stereo_camera.hpp"
#include "diffbot/vision/stereo_pipeline.hpp"
#include "diffbot/vision/stereo_rectifier.hpp"
#include "lens_truth.hpp"

namespace {

using namespace diffbot;

const Eigen::Vector3d kGoal(3.8, -0.8, 0.0);

// Robot poses: the paper's start (target 4.8 m away), half way, and near the goal (target 1.1 m away).
Eigen::Vector3d pose_of(int i) {
  switch (i) {
    case 0:
      return {0.0, 0.0, 0.0};
    case 1:
      return {2.5, -0.6, -0.35};
    default:
      return {3.7, -0.8, 0.0};
  }
}

struct Frames {
  sim::StereoCamera camera{sim::StereoCameraConfig{}};
  vision::Image desired_left, desired_right, left, right;
  explicit Frames(int pose, const sim::StereoCameraConfig& config = sim::StereoCameraConfig{})
      : camera(config) {
    camera.render(kGoal, desired_left, desired_right);
    camera.render(pose_of(pose), left, right);
  }
};

void BM_PipelineEstimate(benchmark::State& state) {
  Frames f(static_cast<int>(state.range(0)));
  vision::StereoPipeline pipe(vision::pipeline_config_for(f.camera.config()), f.desired_left,
                              f.desired_right);
  for (auto _ : state) {
    auto e = pipe.estimate(f.left, f.right);
    benchmark::DoNotOptimize(e);
    if (!e.ok) state.SkipWithError("no estimate");
  }
  state.SetItemsProcessed(state.iterations());  // stereo pairs
}
BENCHMARK(BM_PipelineEstimate)->ArgName("pose")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// The same on pairs of the distorted, misaligned example rig (default noise), rectified with its
// calibration: rectify = 0 the detected centres, 1 the images (cv::remap, one thread).
void BM_PipelineEstimateRectified(benchmark::State& state) {
  cv::setNumThreads(0);
  sim::StereoCameraConfig rig = sim::example_lens_rig();
  Frames f(static_cast<int>(state.range(0)), rig);
  vision::PipelineConfig config = vision::pipeline_config_for(rig);
  vision::use_rectifier(config,
                        std::make_shared<const vision::StereoRectifier>(vision::true_calibration(rig)),
                        state.range(1) == 0 ? vision::Rectify::kPoints : vision::Rectify::kImages);
  vision::StereoPipeline pipe(config, f.desired_left, f.desired_right);
  for (auto _ : state) {
    auto e = pipe.estimate(f.left, f.right);
    benchmark::DoNotOptimize(e);
    if (!e.ok) state.SkipWithError("no estimate");
  }
  state.SetItemsProcessed(state.iterations());  // stereo pairs
}
BENCHMARK(BM_PipelineEstimateRectified)
    ->ArgNames({"pose", "rectify"})
    ->ArgsProduct({{0, 1, 2}, {0, 1}})
    ->Unit(benchmark::kMicrosecond);

void BM_RgbToHsv(benchmark::State& state) {
  Frames f(0);
  vision::HsvImage hsv;
  for (auto _ : state) {
    vision::rgb_to_hsv(f.left, hsv);
    benchmark::DoNotOptimize(hsv.h.data.data());
  }
  state.SetItemsProcessed(state.iterations());  // images
}
BENCHMARK(BM_RgbToHsv)->Unit(benchmark::kMicrosecond);

void BM_ComputeMask(benchmark::State& state) {
  Frames f(0);
  vision::HsvImage hsv;
  vision::rgb_to_hsv(f.left, hsv);
  vision::Mask mask;
  const vision::HsvRange range;
  for (auto _ : state) {
    vision::compute_mask(hsv, range, mask);
    benchmark::DoNotOptimize(mask.data.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ComputeMask)->Unit(benchmark::kMicrosecond);

void BM_LabelComponents(benchmark::State& state) {
  Frames f(static_cast<int>(state.range(0)));
  vision::HsvImage hsv;
  vision::rgb_to_hsv(f.left, hsv);
  vision::Mask mask;
  vision::compute_mask(hsv, vision::HsvRange{}, mask);
  vision::Segmentation seg;
  for (auto _ : state) {
    vision::label_components(mask, seg);
    benchmark::DoNotOptimize(seg.components.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_LabelComponents)->ArgName("pose")->Arg(0)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_DetectCircles(benchmark::State& state) {
  Frames f(static_cast<int>(state.range(0)));
  vision::CircleDetector detector;
  std::vector<vision::CircleFeature> out;
  const vision::DetectorConfig config;
  for (auto _ : state) {
    detector.detect(f.left, config, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DetectCircles)->ArgName("pose")->Arg(0)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
