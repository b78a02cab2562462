// diffbot-vision-sim: the shipped companion vision node (diffbot-vision's node, pipeline and bus run) on
// pairs the simulator renders: at given poses, or on a CAN bus at the robot's true pose that the driver
// emulator sends (SimTruthPose), so the whole robot runs as processes on one bus (docs/bench.md).
//
//   diffbot-vision-sim --desired-render 3.8,-0.8,0 --render 0,0,0
//   diffbot-vision-sim --desired-render 3.8,-0.8,0 --render 2,-0.6,-0.3 --save-dir pairs/
//   diffbot-vision-sim --can vcan0 --desired-render 3.8,-0.8,0 --render-from-can [--lockstep-fifo F]
//
// The node's flags and output are diffbot-vision's; --save-dir also writes the desired pair
// (desired_left.png, desired_right.png), so that diffbot-vision --dir can replay a run. Simulated time
// (--time-scale) and lock-step (--lockstep-fifo) pace a bus run as the other simulated processes do.
// Exit status: 0 done, 2 bad usage or input (including an interface that cannot be opened), 1 other errors.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "camera/camera_bridge.hpp"
#include "camera/chessboard.hpp"
#include "diffbot/hal/stop_signal.hpp"
#include "diffbot/vision/png_io.hpp"
#include "diffbot/vision_node/node_options.hpp"
#include "diffbot/vision_node/node_run.hpp"
#include "lockstep/lockstep.hpp"
#include "lockstep/time_scale_option.hpp"
#include "lockstep/truth_pose.hpp"

namespace {

namespace fs = std::filesystem;
namespace vn = diffbot::vision_node;
using diffbot::vision::Image;
constexpr const char* kProgram = "diffbot-vision-sim";

Eigen::Vector3d parse_pose(const std::string& text, const char* option) {
  std::stringstream ss(text);
  std::vector<double> v;
  std::string item;
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw vn::UsageError(std::string(option) + ": not a number: '" + item + "' in '" + text + "'");
    }
  }
  if (v.size() != 3)
    throw vn::UsageError(std::string(option) + ": expected x,y,theta (m, m, rad), got '" + text + "'");
  return {v[0], v[1], v[2]};
}

/// A pair as <prefix>left<suffix> and <prefix>right<suffix> in `dir`.
void write_pair(const std::string& dir, const std::string& prefix, const std::string& suffix, const Image& l,
                const Image& r) {
  diffbot::vision::write_png((fs::path(dir) / (prefix + "left" + suffix)).string(), l);
  diffbot::vision::write_png((fs::path(dir) / (prefix + "right" + suffix)).string(), r);
}

/// Pairs rendered at a list of poses, kept in --save-dir when given.
class PoseFrames final : public vn::FrameSource {
 public:
  PoseFrames(diffbot::sim::StereoCamera& cam, std::vector<Eigen::Vector3d> poses, std::string save_dir)
      : cam_(cam), poses_(std::move(poses)), save_dir_(std::move(save_dir)) {}

  Next next(std::size_t k, std::uint64_t, Image& l, Image& r, std::string& label) override {
    if (k >= poses_.size()) return Next::kEnd;
    const Eigen::Vector3d& p = poses_[k];
    cam_.render(p, l, r);
    char buf[96];
    std::snprintf(buf, sizeof buf, "render:%g,%g,%g", p.x(), p.y(), p.z());
    label = buf;
    if (!save_dir_.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "_%06zu.png", k);
      write_pair(save_dir_, "", name, l, r);
    }
    return Next::kFrame;
  }
  [[nodiscard]] std::string describe() const override { return "frames from the list"; }

 private:
  diffbot::sim::StereoCamera& cam_;
  std::vector<Eigen::Vector3d> poses_;
  std::string save_dir_;
};

/// Pairs rendered at the latest SimTruthPose on the bus, both eyes on two threads (the render dominates a
/// frame's cost; the right eye's camera is seeded apart so that the two images keep independent noise).
class TruthFrames final : public vn::FrameSource {
 public:
  TruthFrames(diffbot::sim::StereoCamera& cam, const diffbot::protocol::NodeIds& ids, double max_age_ms)
      : cam_(cam),
        right_cam_(right_config(cam.config())),
        ids_(ids),
        truth_(ids),
        max_age_us_(static_cast<std::uint64_t>(max_age_ms * 1000.0)) {}

  Next next(std::size_t, std::uint64_t now_us, Image& l, Image& r, std::string& label) override {
    const auto pose = truth_.fresh(now_us, max_age_us_);
    if (!pose) {
      label = "no SimTruthPose within " + std::to_string(max_age_us_ / 1000) + " ms: no frame";
      ++no_truth_;
      return Next::kNone;
    }
    std::thread right([&] { right_cam_.render_eye(*pose, diffbot::sim::Eye::kRight, r); });
    cam_.render_eye(*pose, diffbot::sim::Eye::kLeft, l);
    right.join();
    return Next::kFrame;
  }
  void on_frame(const diffbot::hal::CanRxFrame& rx) override { (void)truth_.on_frame(rx); }
  [[nodiscard]] std::vector<std::uint32_t> bus_ids() const override {
    return {diffbot::protocol::frame_id(diffbot::protocol::MessageKind::kSimTruthPose, ids_)};
  }
  [[nodiscard]] std::string describe() const override { return "rendering from SimTruthPose"; }
  [[nodiscard]] std::string summary() const override {
    char b[160];
    std::snprintf(b, sizeof b, ", frames without a true pose %zu, SimTruthPose accepted %u rejected %u",
                  no_truth_, truth_.accepted(), truth_.rejected());
    return b;
  }

 private:
  static diffbot::sim::StereoCameraConfig right_config(diffbot::sim::StereoCameraConfig c) {
    c.seed += 1;
    return c;
  }
  diffbot::sim::StereoCamera& cam_;
  diffbot::sim::StereoCamera right_cam_;
  diffbot::protocol::NodeIds ids_;
  diffbot::tools::TruthPoseReceiver truth_;
  std::uint64_t max_age_us_;
  std::size_t no_truth_ = 0;
};

struct Options {
  vn::NodeOptions node;
  std::string desired_render, save_dir;
  std::vector<std::string> renders;
  diffbot::sim::StereoCameraConfig camera;
  bool lens_example = false;
  bool render_from_can = false;
  double truth_max_age_ms = 100.0, time_scale = 1.0;
  std::string lockstep_fifo;
};

/// The renderer's own flags (the rig's are the node's).
void add_camera_options(CLI::App& app, diffbot::sim::StereoCameraConfig& camera) {
  app.add_option("--supersampling", camera.supersampling, "rendered samples per axis on circle edges")
      ->check(CLI::PositiveNumber);
  app.add_option("--noise", camera.noise_std, "rendered image noise, std [grey levels]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--gain", camera.gain, "rendered brightness gain")->check(CLI::PositiveNumber);
  app.add_option("--seed", camera.seed, "rendered noise seed");
}

void define_cli(CLI::App& app, Options& o) {
  auto* o_render =
      app.add_option("--render", o.renders, "render the pair at world pose x,y,theta (repeatable)");
  const vn::NodeCli node = vn::define_node_cli(app, o.node);
  auto* o_drender =
      app.add_option("--desired-render", o.desired_render, "render the desired pair at x,y,theta");
  o_drender->excludes(node.desired_left);
  app.add_option("--save-dir", o.save_dir,
                 "write the rendered pairs there as left_<n>.png / right_<n>.png, and the desired pair as "
                 "desired_left.png / desired_right.png");
  app.add_flag("--render-lens-example", o.lens_example,
               "render through the distorted, misaligned example rig of diffbot-render-chessboards");
  add_camera_options(app, o.camera);
  auto* o_from_can = app.add_flag("--render-from-can", o.render_from_can,
                                  "with --can: render each pair at the true pose the driver emulator sends "
                                  "(SimTruthPose), at --fps");
  app.add_option("--truth-max-age-ms", o.truth_max_age_ms,
                 "with --render-from-can: render nothing when the latest SimTruthPose is older than this")
      ->check(CLI::Range(1.0, 10000.0))
      ->capture_default_str();
  diffbot::tools::add_time_scale_option(app, o.time_scale, "with --can: ");
  app.add_option(
      "--lockstep-fifo", o.lockstep_fifo,
      "with --can: lock-step follower of diffbot-drive-emu --lockstep (docs/bench.md): frames counted "
      "in SimTruthPose steps, each step acknowledged on this FIFO");
  o_from_can->excludes(o_render);
}

/// The renderer's camera: the rig of the node's flags, the renderer's own settings, the example lens.
diffbot::sim::StereoCameraConfig camera_config(const Options& o) {
  diffbot::sim::StereoCameraConfig c = o.camera;
  const vn::RigOptions& rig = o.node.rig;
  c.width = rig.width;
  c.height = rig.height;
  c.baseline = rig.rig.baseline;
  c.focal_px = rig.rig.focal_px;
  c.cx = rig.rig.cx;
  c.cy = rig.rig.cy;
  c.mount_forward = rig.mount.forward;
  c.mount_left = rig.mount.left;
  if (o.lens_example) {
    const diffbot::sim::StereoCameraConfig example = diffbot::sim::example_lens_rig();
    c.lens = example.lens;
    c.baseline = example.baseline;
  }
  return c;
}

/// What CLI11 cannot express: a source of frames, a desired pair, a valid camera.
void validate(const Options& o) {
  if (o.render_from_can && o.node.bus.iface.empty())
    throw vn::UsageError("--render-from-can needs --can IFACE");
  if (o.renders.empty() && !o.render_from_can)
    throw vn::UsageError("give --render or --can IFACE --render-from-can");
  if (o.node.desired_left.empty() && o.desired_render.empty())
    throw vn::UsageError("give the desired pair: --desired-left/--desired-right or --desired-render");
  if (const std::string err = camera_config(o).validate(); !err.empty())
    throw vn::UsageError("camera: " + err);
}

/// The shipped node's pipeline on the rendered camera's rig and colour, with the node's options on top, and
/// the desired pair rendered or read.
diffbot::vision::StereoPipeline build_pipeline(const Options& o, diffbot::sim::StereoCamera& cam) {
  const diffbot::vision::PipelineConfig config =
      vn::with_pipeline_options(diffbot::vision::pipeline_config_for(cam.config()), o.node);
  Image dl, dr;
  if (!o.desired_render.empty()) {
    cam.render(parse_pose(o.desired_render, "--desired-render"), dl, dr);
  } else {
    dl = vn::load_image(o.node.desired_left);
    dr = vn::load_image(o.node.desired_right);
  }
  if (!o.save_dir.empty()) write_pair(o.save_dir, "desired_", ".png", dl, dr);
  return vn::make_pipeline(config, dl, dr);
}

/// The bus run in lock-step: one step per SimTruthPose of the driver emulator, each acknowledged.
int run_lockstep(const vn::CanRun& can, const Options& o, diffbot::hal::SocketCanBus& socket,
                 vn::FrameSource& frames, diffbot::vision::StereoPipeline pipeline) {
  diffbot::tools::LockstepAckWriter acks(o.lockstep_fifo);
  if (!acks.error().empty()) throw vn::UsageError(acks.error());
  // receive() hands out each step's SimTruthPose too, for the source's TruthPoseReceiver.
  diffbot::tools::LockstepFollowerBus bus(socket, can.bus.ids, 10000, true);
  (void)bus.set_filters(nullptr, 0);  // the true pose only
  return vn::can_loop(
      can, bus,
      [&](std::uint64_t& now) {
        if (!bus.wait_step(diffbot::hal::stop_requested())) return false;
        now = bus.now_us();
        return true;
      },
      [&] { acks.ack(bus.truth_counter()); }, frames, std::move(pipeline), o.node.planner);
}

int run(int argc, char** argv) {
  CLI::App app{"diffbot companion vision node on rendered pairs: the simulator's camera -> diffbot-vision"};
  Options o;
  define_cli(app, o);
  if (const std::optional<int> done = diffbot::tools::parse_or_exit(app, argc, argv)) return *done;
  validate(o);
  // An interface that cannot be opened is reported before any image work.
  std::optional<diffbot::hal::SocketCanBus> socket;
  if (!diffbot::tools::open_optional_bus(kProgram, o.node.bus.iface, socket))
    return diffbot::tools::kExitUsage;
  if (!o.save_dir.empty()) fs::create_directories(o.save_dir);
  diffbot::sim::StereoCamera cam(camera_config(o));
  diffbot::vision::StereoPipeline pipeline = build_pipeline(o, cam);
  std::vector<Eigen::Vector3d> poses;
  for (const std::string& r : o.renders) poses.push_back(parse_pose(r, "--render"));
  PoseFrames listed(cam, poses, o.save_dir);
  if (!socket) return vn::run_offline(listed, std::move(pipeline), o.node.planner, o.node.fps, o.node.json);

  TruthFrames truth(cam, o.node.bus.ids, o.truth_max_age_ms);
  vn::FrameSource& frames = o.render_from_can ? static_cast<vn::FrameSource&>(truth) : listed;
  const vn::CanRun can{kProgram, o.node.bus, o.node.fps, o.node.json, o.node.bridge};
  vn::start_can_run(
      can, frames,
      o.lockstep_fifo.empty() ? "time scale " + std::to_string(o.time_scale) : "lock-step on SimTruthPose");
  if (!o.lockstep_fifo.empty()) return run_lockstep(can, o, *socket, frames, std::move(pipeline));
  return vn::run_paced(can, *socket, diffbot::tools::ScaledTime(o.time_scale), frames, std::move(pipeline),
                       o.node.planner);
}

}  // namespace

int main(int argc, char** argv) { return vn::run_guarded(kProgram, run, argc, argv); }
