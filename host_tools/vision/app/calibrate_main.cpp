// diffbot-calibrate: stereo calibration from chessboard pairs, written as OpenCV YAML for
// diffbot-vision --calibration.
//
//   diffbot-calibrate --dir pairs/ --board 9x6 --square 0.03 --out stereo.yaml
//   diffbot-calibrate --left 'cap/left_*.png' --right 'cap/right_*.png' --out stereo.yaml --json
//   diffbot-calibrate --left /dev/video0 --right /dev/video2 --capture-count 20 --save-dir pairs/ --out
//   stereo.yaml diffbot-calibrate --stereo /dev/video0 --width 640 --capture-count 20 --save-dir pairs/   #
//   capture only
//
// Pairs without cameras: diffbot-render-chessboards (the simulator's distorted example rig).
//
// Exit status 0, 2 for bad usage or input (one line naming it), 1 otherwise.
#include <CLI/CLI.hpp>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "diffbot/bench/node_cli.hpp"
#include "diffbot/hal/stop_signal.hpp"
#include "diffbot/vision/frame_pair_source.hpp"
#include "diffbot/vision/live_pair_source.hpp"
#include "diffbot/vision/png_io.hpp"
#include "diffbot/vision/stereo_calibration.hpp"
#include "diffbot/vision_node/program.hpp"

namespace {

namespace fs = std::filesystem;
using diffbot::vision::Image;

using diffbot::vision_node::UsageError;

struct Options {
  std::string left, right, dir, out, board = "9x6";
  double square = 0.03;
  double alpha = 0.0;
  bool json = false;
  bool fix_k3 = false;
  // Live capture (V4L2): --left/--right naming /dev/ devices, or --stereo.
  std::string stereo, save_dir, format = "yuyv";
  int width = 640, height = 480;
  double fps = 30.0, max_skew_ms = 10.0;
  int capture_count = 20;
  double capture_interval = 2.0;
};

bool is_device(const std::string& path) { return path.rfind("/dev/", 0) == 0; }

/// left_<n>.png / right_<n>.png, the names FilePairSource::from_dir reads back.
void save_pair(const std::string& dir, std::size_t k, const diffbot::vision::FramePair& p) {
  char name[32];
  std::snprintf(name, sizeof name, "_%03zu.png", k);
  diffbot::vision::write_png((fs::path(dir) / ("left" + std::string(name))).string(), p.left);
  diffbot::vision::write_png((fs::path(dir) / ("right" + std::string(name))).string(), p.right);
}

double angle_deg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / std::numbers::pi; }

/// The calibration's figures: per pair, the RMS errors, both cameras, the baseline and the rectified rig.
template <class Result>
void print_calibration(const Options& o, const std::vector<std::string>& names, const Result& result) {
  const auto& c = result.calibration;
  const auto rig = c.rectified_rig();
  if (o.json) {
    nlohmann::json pairs = nlohmann::json::array();
    for (std::size_t k = 0; k < names.size(); ++k)
      pairs.push_back({{"pair", names[k]}, {"rms_px", result.pair_rms[k]}});
    const nlohmann::json j = {
        {"pairs", pairs},
        {"rms_px", c.rms},
        {"left_rms_px", result.left_rms},
        {"right_rms_px", result.right_rms},
        {"left",
         {{"fx", c.K1(0, 0)}, {"fy", c.K1(1, 1)}, {"cx", c.K1(0, 2)}, {"cy", c.K1(1, 2)}, {"D", c.D1}}},
        {"right",
         {{"fx", c.K2(0, 0)}, {"fy", c.K2(1, 1)}, {"cx", c.K2(0, 2)}, {"cy", c.K2(1, 2)}, {"D", c.D2}}},
        {"baseline_m", c.T.norm()},
        {"rotation_deg", angle_deg(c.R)},
        {"rectified",
         {{"focal_px", rig.focal_px},
          {"cx", rig.cx - 0.5},
          {"cy", rig.cy - 0.5},
          {"baseline_m", rig.baseline}}},
        {"output", o.out},
    };
    std::cout << j.dump() << '\n';
    return;
  }
  for (std::size_t k = 0; k < names.size(); ++k) {
    std::printf("pair %zu %s: rms %.4f px\n", k, names[k].c_str(), result.pair_rms[k]);
  }
  std::printf("pairs %zu, RMS reprojection error %.4f px (single-camera: left %.4f, right %.4f)\n",
              names.size(), c.rms, result.left_rms, result.right_rms);
  std::printf("left  f = %.3f %.3f px, c = %.3f %.3f px\n", c.K1(0, 0), c.K1(1, 1), c.K1(0, 2), c.K1(1, 2));
  std::printf("right f = %.3f %.3f px, c = %.3f %.3f px\n", c.K2(0, 0), c.K2(1, 1), c.K2(0, 2), c.K2(1, 2));
  std::printf("baseline |T| = %.5f m, right camera turned by %.4f deg\n", c.T.norm(), angle_deg(c.R));
  std::printf("rectified f = %.3f px, c = %.3f %.3f px, baseline %.5f m\n", rig.focal_px, rig.cx - 0.5,
              rig.cy - 0.5, rig.baseline);
  std::printf("written %s\n", o.out.c_str());
}

/// Files: every pair must show the board. Live: pairs without the board in both images are skipped, and
/// capture stops after capture_count pairs with it; with --save-dir they are written there.
int calibrate(const Options& o, const diffbot::vision::ChessboardSpec& spec,
              diffbot::vision::FramePairSource& source, bool live) {
  std::vector<std::vector<Eigen::Vector2d>> left, right;
  std::vector<std::string> names;
  int width = 0, height = 0;
  std::size_t skipped = 0;
  while (!live || static_cast<int>(names.size()) < o.capture_count) {
    std::optional<diffbot::vision::FramePair> p;
    try {
      p = source.next();
    } catch (const std::exception& e) {
      throw UsageError(e.what());
    }
    if (!p) break;
    if (p->left.width != p->right.width || p->left.height != p->right.height)
      throw UsageError("size mismatch: left and right differ in " + p->name);
    if (names.empty()) {
      width = p->left.width;
      height = p->left.height;
    } else if (p->left.width != width || p->left.height != height) {
      throw UsageError("size mismatch: " + p->name + " is " + std::to_string(p->left.width) + "x" +
                       std::to_string(p->left.height) + ", the first pair " + std::to_string(width) + "x" +
                       std::to_string(height));
    }
    const auto cl = diffbot::vision::find_chessboard(p->left, spec);
    const auto cr = cl ? diffbot::vision::find_chessboard(p->right, spec) : std::nullopt;
    if ((!cl || !cr) && live) {
      ++skipped;
      std::fprintf(stderr, "diffbot-calibrate: %s: no %dx%d chessboard in the %s image, skipped\n",
                   p->name.c_str(), spec.cols, spec.rows, cl ? "right" : "left");
      continue;
    }
    if (!cl || !cr) {
      throw UsageError("no " + std::to_string(spec.cols) + "x" + std::to_string(spec.rows) +
                       " chessboard in the " + (cl ? "right" : "left") + " image of " + p->name);
    }
    if (live && !o.save_dir.empty()) save_pair(o.save_dir, names.size(), *p);
    left.push_back(*cl);
    right.push_back(*cr);
    names.push_back(p->name);
    if (live)
      std::fprintf(stderr, "diffbot-calibrate: %s: board found (%zu of %d)\n", p->name.c_str(), names.size(),
                   o.capture_count);
  }
  if (live) {
    std::fprintf(stderr, "diffbot-calibrate: captured %zu pairs with the board, %zu without\n", names.size(),
                 skipped);
    if (o.out.empty()) {
      std::printf("saved %zu pairs to %s\n", names.size(), o.save_dir.c_str());
      return 0;
    }
  }
  if (names.size() < 3) throw UsageError("need at least 3 pairs, got " + std::to_string(names.size()));

  const auto result = diffbot::vision::calibrate_stereo(left, right, spec, width, height, o.alpha, o.fix_k3);
  const auto& c = result.calibration;
  diffbot::vision::write_calibration(o.out, c);
  print_calibration(o, names, result);
  return 0;
}

/// The flags, in the order --help lists them, and the combinations CLI11 rejects by itself.
void define_cli(CLI::App& app, Options& o) {
  auto* o_left = app.add_option("--left", o.left,
                                "left images, a glob pattern (quote it), sorted by name; or a /dev/ camera");
  auto* o_right =
      app.add_option("--right", o.right, "right images, a glob pattern, paired in order; or a /dev/ camera");
  auto* o_stereo =
      app.add_option("--stereo", o.stereo, "one side-by-side stereo camera (V4L2), left eye left");
  app.add_option("--width", o.width, "live: image width per eye [px]")->check(CLI::PositiveNumber);
  app.add_option("--height", o.height, "live: image height [px]")->check(CLI::PositiveNumber);
  app.add_option("--fps", o.fps, "live: frame rate to ask for")->check(CLI::PositiveNumber);
  app.add_option("--format", o.format, "live: pixel format")->check(CLI::IsMember({"yuyv", "mjpeg"}));
  app.add_option("--max-skew", o.max_skew_ms, "live, two cameras: pairing limit [ms]")
      ->check(CLI::PositiveNumber);
  app.add_option("--capture-count", o.capture_count, "live: pairs with the board to capture")
      ->check(CLI::Range(1, 500))
      ->capture_default_str();
  app.add_option("--capture-interval", o.capture_interval,
                 "live: driver time between captured pairs, to move the board [s]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--save-dir", o.save_dir, "live: write the pairs with the board there (left_<n>.png ...)");
  auto* o_dir = app.add_option("--dir", o.dir, "directory of pairs left_<n>.png, right_<n>.png");
  app.add_option("--board", o.board, "inner corners COLSxROWS")->capture_default_str();
  app.add_option("--square", o.square, "square size [m]")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--out", o.out, "calibration file to write (OpenCV YAML)");
  app.add_option("--alpha", o.alpha, "stereoRectify free scaling: 0 valid pixels only, 1 all pixels")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_flag("--json", o.json, "one JSON object instead of text");
  app.add_flag("--fix-k3", o.fix_k3,
               "hold the sixth-order radial term k3 at 0 (lenses that are not wide-angle)");
  o_left->needs(o_right);
  o_right->needs(o_left);
  o_dir->excludes(o_left);
  o_stereo->excludes(o_left)->excludes(o_dir);
}

/// Live capture from the V4L2 cameras of --left/--right or --stereo, then the calibration.
int calibrate_live(const Options& o, const diffbot::vision::ChessboardSpec& spec) {
  if (!o.save_dir.empty()) fs::create_directories(o.save_dir);
  diffbot::vision::LivePairSourceConfig c;
  c.capture.left = o.stereo.empty() ? o.left : "";
  c.capture.right = o.stereo.empty() ? o.right : "";
  c.capture.stereo = o.stereo;
  c.capture.settings.width = o.width;
  c.capture.settings.height = o.height;
  c.capture.settings.fps = o.fps;
  c.capture.settings.format =
      o.format == "mjpeg" ? diffbot::vision::PixelFormat::kMjpeg : diffbot::vision::PixelFormat::kYuyv;
  c.capture.max_skew_ms = o.max_skew_ms;
  c.interval_s = o.capture_interval;
  std::optional<diffbot::vision::LivePairSource> camera;
  try {
    camera.emplace(c);
  } catch (const diffbot::vision::CaptureError& e) {
    throw UsageError(e.what());
  }
  if (!diffbot::hal::install_stop_signal_handlers())
    throw std::runtime_error("cannot install signal handlers");
  for (const std::string& line : camera->capture().describe())
    std::fprintf(stderr, "diffbot-calibrate: %s\n", line.c_str());
  return calibrate(o, spec, *camera, true);
}

int run(int argc, char** argv) {
  CLI::App app{
      "diffbot stereo calibration: chessboard pairs -> OpenCV YAML (intrinsics, distortion, R, T, "
      "rectification)"};
  Options o;
  define_cli(app, o);
  if (const std::optional<int> done = diffbot::tools::parse_or_exit(app, argc, argv)) return *done;
  const auto spec = diffbot::vision_node::board_option(o.board, o.square);
  if (o.left.empty() && o.dir.empty() && o.stereo.empty())
    throw UsageError("give --left/--right, --dir or --stereo");
  const bool live = !o.stereo.empty() || is_device(o.left);
  if (!o.left.empty() && is_device(o.left) != is_device(o.right))
    throw UsageError("--left and --right: two /dev/ cameras or two glob patterns");
  if (o.out.empty() && !(live && !o.save_dir.empty()))
    throw UsageError("give --out FILE (or, capturing live, --save-dir DIR to capture only)");
  if (live) return calibrate_live(o, spec);
  std::unique_ptr<diffbot::vision::FramePairSource> source;
  try {
    source = std::make_unique<diffbot::vision::FilePairSource>(
        o.dir.empty() ? diffbot::vision::FilePairSource::from_globs(o.left, o.right)
                      : diffbot::vision::FilePairSource::from_dir(o.dir));
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  return calibrate(o, spec, *source, false);
}

}  // namespace

int main(int argc, char** argv) {
  return diffbot::vision_node::run_guarded("diffbot-calibrate", run, argc, argv);
}
