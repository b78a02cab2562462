// diffbot-render-chessboards: chessboard pairs seen by the simulator's example rig (distorted lenses, a
// misaligned right camera), for trying diffbot-calibrate without cameras, and the rig's truth in OpenCV's
// conventions (truth.json) to compare the calibration with.
//
//   diffbot-render-chessboards --dir pairs/ [--count 20] [--board 9x6] [--square 0.03] [--seed 1] [--noise 1]
//   diffbot-calibrate --dir pairs/ --board 9x6 --square 0.03 --out stereo.yaml
//
// Exit status 0, 2 for bad usage or input (one line naming it), 1 otherwise.
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "camera/chessboard.hpp"
#include "diffbot/bench/node_cli.hpp"
#include "diffbot/vision/png_io.hpp"
#include "diffbot/vision/stereo_calibration.hpp"
#include "diffbot/vision_node/program.hpp"

namespace {

namespace fs = std::filesystem;
using diffbot::vision::Image;

using diffbot::vision_node::UsageError;

struct Options {
  std::string dir, board = "9x6";
  double square = 0.03;
  int count = 20;
  std::uint64_t seed = 1;
  double noise = 1.0;
};

/// The example rig's truth: image size, intrinsics (OpenCV's pixel convention), distortion, R and T.
nlohmann::json rig_truth(const diffbot::sim::StereoCameraConfig& rig,
                         const diffbot::vision::ChessboardSpec& spec) {
  const Eigen::Matrix3d rot = diffbot::sim::rotation_from_vector(rig.lens.right_rotation);
  const Eigen::Matrix3d R = rot.transpose();
  const Eigen::Vector3d T = -R * Eigen::Vector3d(rig.baseline, 0.0, 0.0);
  const auto dist = [](const diffbot::sim::LensDistortion& d) {
    return nlohmann::json::array({d.k1, d.k2, d.p1, d.p2, d.k3});
  };
  return {
      {"image_width", rig.width},
      {"image_height", rig.height},
      {"focal_px", rig.focal_px},
      {"cx_opencv", rig.cx - 0.5},
      {"cy_opencv", rig.cy - 0.5},
      {"D1", dist(rig.lens.left)},
      {"D2", dist(rig.lens.right)},
      {"R", {{R(0, 0), R(0, 1), R(0, 2)}, {R(1, 0), R(1, 1), R(1, 2)}, {R(2, 0), R(2, 1), R(2, 2)}}},
      {"T", {T.x(), T.y(), T.z()}},
      {"baseline", rig.baseline},
      {"board", std::to_string(spec.cols) + "x" + std::to_string(spec.rows)},
      {"square", spec.square},
  };
}

/// The pairs as left_<n>.png / right_<n>.png (the names diffbot-calibrate --dir reads), then truth.json.
int render_pairs(const Options& o, const diffbot::vision::ChessboardSpec& spec) {
  diffbot::sim::StereoCameraConfig rig = diffbot::sim::example_lens_rig();
  rig.noise_std = o.noise;
  rig.seed = o.seed;
  diffbot::sim::Chessboard board;
  board.cols = spec.cols;
  board.rows = spec.rows;
  board.square = spec.square;
  board.border = spec.square;
  diffbot::sim::ChessboardRenderer renderer(rig, board);
  const auto poses = renderer.spread_poses(o.count, o.seed);
  if (static_cast<int>(poses.size()) < o.count)
    throw UsageError("--count: only " + std::to_string(poses.size()) + " board poses fit the images");
  fs::create_directories(o.dir);
  Image l, r;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    renderer.render(poses[k], diffbot::sim::Eye::kLeft, l);
    renderer.render(poses[k], diffbot::sim::Eye::kRight, r);
    char name[32];
    std::snprintf(name, sizeof name, "_%03zu.png", k);
    diffbot::vision::write_png((fs::path(o.dir) / ("left" + std::string(name))).string(), l);
    diffbot::vision::write_png((fs::path(o.dir) / ("right" + std::string(name))).string(), r);
  }
  const fs::path truth_path = fs::path(o.dir) / "truth.json";
  std::FILE* f = std::fopen(truth_path.string().c_str(), "w");
  if (!f) throw std::runtime_error("cannot write " + truth_path.string());
  const std::string text = rig_truth(rig, spec).dump(2) + "\n";
  std::fputs(text.c_str(), f);
  std::fclose(f);
  std::cout << "wrote " << poses.size() << " pairs and truth.json to " << o.dir << '\n';
  return 0;
}

int run(int argc, char** argv) {
  CLI::App app{"diffbot chessboard pairs of the simulator's distorted example rig, and its truth.json"};
  Options o;
  app.add_option("--dir", o.dir, "write the pairs there (left_<n>.png, right_<n>.png) and truth.json")
      ->required();
  app.add_option("--count", o.count, "pairs to render")->check(CLI::Range(1, 500))->capture_default_str();
  app.add_option("--board", o.board, "inner corners COLSxROWS")->capture_default_str();
  app.add_option("--square", o.square, "square size [m]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--seed", o.seed, "seed of the board poses and the noise")->capture_default_str();
  app.add_option("--noise", o.noise, "image noise, std [grey levels]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  if (const std::optional<int> done = diffbot::tools::parse_or_exit(app, argc, argv)) return *done;
  return render_pairs(o, diffbot::vision_node::board_option(o.board, o.square));
}

}  // namespace

int main(int argc, char** argv) {
  return diffbot::vision_node::run_guarded("diffbot-render-chessboards", run, argc, argv);
}
