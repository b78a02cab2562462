// diffbot-vision: the companion vision node on its cameras or on recorded pairs, optionally on a CAN bus.
//
//   diffbot-vision --desired-left d_l.png --desired-right d_r.png --left /dev/video0 --right /dev/video2
//   --can can0 diffbot-vision --desired-left d_l.png --desired-right d_r.png --stereo /dev/video0 --width 640
//   diffbot-vision --desired-left d_l.png --desired-right d_r.png --dir frames/ --json
//
// Per frame it prints the estimated relative pose and the planner's (v_r, omega_r), or "no-estimate" with the
// reason. With --can IFACE every reference goes out as a Reference frame (docs/protocol.md); recorded pairs
// are paced at --fps. Frames without an estimate send nothing. Logs to stderr; SIGINT/SIGTERM or --duration
// stop a CAN run. The simulation's renderings of the same node are diffbot-vision-sim (docs/vision.md).
// Exit status: 0 done, 2 bad usage or input (including an interface that cannot be opened), 1 other errors.

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <optional>
#include <string>

#include "diffbot/vision_node/frame_source.hpp"
#include "diffbot/vision_node/live_run.hpp"
#include "diffbot/vision_node/node_options.hpp"
#include "diffbot/vision_node/node_run.hpp"

namespace {

namespace vn = diffbot::vision_node;
constexpr const char* kProgram = "diffbot-vision";

/// The shipped program's options: the node's, and where its pairs come from.
struct Options {
  vn::NodeOptions node;
  std::string left, right, dir;
  diffbot::tools::LiveRun live;  ///< --left/--right naming /dev/ devices, or --stereo
  std::string capture_format = "yuyv";
};

/// --left/--right name V4L2 devices rather than PNG files when they are under /dev/.
bool is_device(const std::string& path) { return path.rfind("/dev/", 0) == 0; }

/// Live capture flags: --stereo, --format, --max-skew, --frames, --exposure (--width, --height, --fps are the
/// rig's).
CLI::Option* define_capture_cli(CLI::App& app, Options& o) {
  auto* stereo =
      app.add_option("--stereo", o.live.capture.stereo,
                     "V4L2 side-by-side stereo device, 2 x --width wide (--left/--right under /dev/: "
                     "two V4L2 cameras)");
  app.add_option("--format", o.capture_format, "V4L2 pixel format")
      ->check(CLI::IsMember({"yuyv", "mjpeg"}))
      ->capture_default_str();
  app.add_option("--max-skew", o.live.capture.max_skew_ms,
                 "two V4L2 cameras: largest time stamp difference of a pair [ms]; other frames are dropped")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--frames", o.live.frames, "V4L2: stop after this many pairs (0: until SIGINT/SIGTERM)");
  app.add_option("--exposure", o.live.capture.settings.exposure,
                 "V4L2: fixed exposure time, V4L2_CID_EXPOSURE_ABSOLUTE units (100 us)")
      ->check(CLI::NonNegativeNumber);
  return stereo;
}

/// The flags, in the order --help lists them, and the combinations CLI11 rejects by itself.
void define_cli(CLI::App& app, Options& o) {
  auto* o_left =
      app.add_option("--left", o.left, "left image of one pair (PNG), or a V4L2 camera under /dev/");
  auto* o_right =
      app.add_option("--right", o.right, "right image of one pair (PNG), or a V4L2 camera under /dev/");
  auto* o_dir = app.add_option("--dir", o.dir, "directory of numbered pairs left_<n>.png, right_<n>.png");
  const vn::NodeCli node = vn::define_node_cli(app, o.node);
  node.desired_left->required();
  o_left->needs(o_right);
  o_right->needs(o_left);
  o_dir->excludes(o_left);
  define_capture_cli(app, o)->excludes(o_left)->excludes(o_dir);
}

/// What CLI11 cannot express: a source of pairs, a usable rig.
void validate(const Options& o) {
  if (const std::string err = o.node.rig.validate(); !err.empty()) throw vn::UsageError("camera: " + err);
  if (o.left.empty() && o.dir.empty() && o.live.capture.stereo.empty())
    throw vn::UsageError("give --left/--right, --dir or --stereo");
  if (!o.left.empty() && is_device(o.left) != is_device(o.right))
    throw vn::UsageError("--left and --right: two /dev/ devices or two PNG files");
}

/// Live V4L2 pairs: the capture settings from the options, then the capture loop.
int run_live(const Options& o, diffbot::vision::StereoPipeline pipeline, diffbot::hal::SocketCanBus* socket) {
  diffbot::tools::LiveRun live = o.live;
  if (is_device(o.left)) {
    live.capture.left = o.left;
    live.capture.right = o.right;
  }
  live.capture.settings.width = o.node.rig.width;
  live.capture.settings.height = o.node.rig.height;
  live.capture.settings.fps = o.node.fps;
  live.capture.settings.format = o.capture_format == "mjpeg" ? diffbot::vision::PixelFormat::kMjpeg
                                                             : diffbot::vision::PixelFormat::kYuyv;
  live.json = o.node.json;
  live.duration_s = o.node.bus.duration_s;
  return diffbot::tools::run_live(live, std::move(pipeline), o.node.planner, socket, o.node.bus.ids);
}

int run(int argc, char** argv) {
  CLI::App app{"diffbot companion vision node: stereo pairs -> relative pose -> planner references"};
  Options o;
  define_cli(app, o);
  if (const std::optional<int> done = diffbot::tools::parse_or_exit(app, argc, argv)) return *done;
  validate(o);

  // An interface that cannot be opened is reported before any image work.
  std::optional<diffbot::hal::SocketCanBus> socket;
  if (!diffbot::tools::open_optional_bus(kProgram, o.node.bus.iface, socket))
    return diffbot::tools::kExitUsage;
  diffbot::vision::StereoPipeline pipeline = vn::make_pipeline(
      vn::pipeline_config(o.node), vn::load_image(o.node.desired_left), vn::load_image(o.node.desired_right));
  if (!o.live.capture.stereo.empty() || is_device(o.left))
    return run_live(o, std::move(pipeline), socket ? &*socket : nullptr);

  vn::FileFrames frames = o.dir.empty() ? vn::FileFrames(o.left, o.right) : vn::FileFrames::from_dir(o.dir);
  if (!socket) return vn::run_offline(frames, std::move(pipeline), o.node.planner, o.node.fps, o.node.json);
  vn::CanRun can{kProgram, o.node.bus, o.node.fps, o.node.json, o.node.bridge};
  vn::start_can_run(can, frames, "paced by the timer");
  return vn::run_paced(can, *socket, diffbot::tools::ScaledTime(1.0), frames, std::move(pipeline),
                       o.node.planner);
}

}  // namespace

int main(int argc, char** argv) { return vn::run_guarded(kProgram, run, argc, argv); }
