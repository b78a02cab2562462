// diffbot-vision: the companion vision node on image files or on rendered pairs, optionally on a CAN bus.
//
//   diffbot-vision --desired-render 3.8,-0.8,0 --render 0,0,0
//   diffbot-vision --desired-left d_l.png --desired-right d_r.png --dir frames/ --json
//   diffbot-vision --can vcan0 --desired-render 3.8,-0.8,0 --render-from-can
//   diffbot-vision --desired-render 3.8,-0.8,0 --left /dev/video0 --right /dev/video2 --frames 100
//
// Per frame it prints the estimated relative pose and the planner's (v_r, omega_r), or "no-estimate" with the
// reason. With --can IFACE every reference goes out as a Reference frame (docs/protocol.md), paced at --fps;
// with --render-from-can the node renders the pair, at the camera rate, from the robot's true pose that the
// driver emulator sends (SimTruthPose), so the whole robot runs as processes on one bus (docs/bench.md).
// Frames without an estimate send nothing. Logs to stderr; SIGINT/SIGTERM or --duration stop a CAN run.
// Exit status: 0 done, 2 bad usage or input (including an interface that cannot be opened), 1 other errors.

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "camera/camera_bridge.hpp"
#include "camera/chessboard.hpp"
#include "diffbot/bench/lockstep.hpp"
#include "diffbot/bench/node_cli.hpp"
#include "diffbot/bench/sim_time.hpp"
#include "diffbot/bench/truth_pose.hpp"
#include "diffbot/hal/stop_signal.hpp"
#include "diffbot/vision/can_reference_sink.hpp"
#include "diffbot/vision/frame_pair_source.hpp"
#include "diffbot/vision/png_io.hpp"
#include "diffbot/vision/report_format.hpp"
#include "diffbot/vision/stereo_rectifier.hpp"
#include "diffbot/vision/vision_node.hpp"
#include "live_run.hpp"

namespace {

namespace fs = std::filesystem;
using diffbot::vision::Image;
constexpr const char* kProgram = "diffbot-vision";
using CanBus = diffbot::tools::ScaledTimeBus<diffbot::hal::SocketCanBus>;

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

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
      throw UsageError(std::string(option) + ": not a number: '" + item + "' in '" + text + "'");
    }
  }
  if (v.size() != 3)
    throw UsageError(std::string(option) + ": expected x,y,theta (m, m, rad), got '" + text + "'");
  return {v[0], v[1], v[2]};
}

Image load(const std::string& path) {
  try {
    return diffbot::vision::read_png(path);
  } catch (const std::exception& e) {
    throw UsageError(e.what());
  }
}

struct FramePair {
  std::string left, right;  // file names, empty when rendered
  std::optional<Eigen::Vector3d> pose;
};

// left_<n>.png / right_<n>.png in numeric order; every left needs its right and vice versa.
std::vector<FramePair> list_dir(const std::string& dir) {
  try {
    const auto files = diffbot::vision::FilePairSource::from_dir(dir);
    std::vector<FramePair> out;
    for (std::size_t k = 0; k < files.size(); ++k)
      out.push_back({files.left_files()[k], files.right_files()[k], std::nullopt});
    return out;
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--dir: ") + e.what());
  }
}

/// The node on a CAN bus: references go out as Reference frames, one per good frame. Frames come from the
/// true pose on the bus (render_from_can) or from the list, one per camera period of simulated time: released
/// by a timer, or in lock-step counted in SimTruthPose steps and acknowledged step by step.
struct CanRun {
  diffbot::tools::BusOptions bus;
  bool render_from_can = false;
  double truth_max_age_ms = 100.0;
  double time_scale = 1.0;
  double fps = 30.0;
  bool json = false;
  std::string lockstep_fifo;                 ///< non-empty: lock-step follower
  diffbot::vision::OdometryBridge bridge{};  ///< fed by the controller's TelemetryPose
};

/// What arrived on the bus: the true pose (simulation), and the controller's odometry for the node.
template <class Bus, class Node>
void take_bus_frames(Bus& bus, const diffbot::protocol::NodeIds& ids,
                     diffbot::tools::TruthPoseReceiver& truth, Node& node) {
  diffbot::hal::CanRxFrame rx;
  while (bus.receive(rx)) {
    (void)truth.on_frame(rx);
    diffbot::protocol::TelemetryPose odometry;
    std::uint8_t counter = 0;
    if (diffbot::protocol::decode(rx.frame, ids, odometry, counter) == diffbot::protocol::DecodeStatus::kOk)
      node.odometry(odometry.x, odometry.y, odometry.theta);
  }
}

/// The log's words for what a processed frame gave.
template <class Report>
std::string frame_condition(const Report& report) {
  if (report.estimate.ok) return "estimates ok, references sent";
  return std::string("no estimate (") + diffbot::vision::to_string(report.estimate.reason) +
         (report.bridged ? "): bridged with odometry, reference sent" : "): no reference sent");
}

/// The stop line: frames, references and true poses, and the frame processing's wall-clock times.
template <class Sink>
void log_summary(std::size_t processed, std::size_t no_estimate, std::size_t no_truth, const Sink& sink,
                 const diffbot::tools::TruthPoseReceiver& truth, const diffbot::tools::ReleaseStats& stats) {
  char summary[300];
  std::snprintf(
      summary, sizeof summary,
      "stopping: frames %zu, references sent %u (refused %u, not queued %u), frames without estimate "
      "%zu, frames without a true pose %zu, SimTruthPose accepted %u rejected %u",
      processed, sink.sent(), sink.refused(), sink.dropped(), no_estimate, no_truth, truth.accepted(),
      truth.rejected());
  diffbot::tools::log_line(kProgram, summary);
  diffbot::tools::log_line(kProgram, "frame processing (wall clock): " + stats.summary());
}

template <class Bus, class WaitStep, class StepDone>
int can_loop(const CanRun& o, Bus& bus, WaitStep wait_step, StepDone step_done,
             diffbot::sim::StereoCamera& cam, diffbot::vision::StereoPipeline pipeline,
             const diffbot::core::PlannerSettings<double>& planner, const std::vector<FramePair>& frames) {
  namespace tools = diffbot::tools;
  diffbot::vision::CanReferenceSink<Bus> sink(bus, o.bus.ids);
  diffbot::vision::VisionNode node(std::move(pipeline), planner, sink, {}, o.bridge);
  tools::TruthPoseReceiver truth(o.bus.ids);
  const auto camera_period_us = static_cast<std::uint64_t>(std::llround(1e6 / o.fps));
  const auto end_us = static_cast<std::uint64_t>(o.bus.duration_s * 1e6);
  const auto max_age_us = static_cast<std::uint64_t>(o.truth_max_age_ms * 1000.0);
  std::size_t next = 0, processed = 0, no_truth = 0, no_estimate = 0;
  std::optional<std::uint64_t> start_us, next_frame_us;
  std::string last_condition = "start";
  Image l, r;
  // The two eyes render on two threads (the render dominates a frame's cost); the right eye has its own
  // camera, seeded apart so that the two images keep independent noise.
  diffbot::sim::StereoCameraConfig right_config = cam.config();
  right_config.seed = cam.config().seed + 1;
  diffbot::sim::StereoCamera right_cam(right_config);
  const auto render_pair = [&](const Eigen::Vector3d& pose, Image& left_image, Image& right_image) {
    std::thread right([&] { right_cam.render_eye(pose, diffbot::sim::Eye::kRight, right_image); });
    cam.render_eye(pose, diffbot::sim::Eye::kLeft, left_image);
    right.join();
  };
  tools::ReleaseStats stats;
  std::uint64_t now = 0;
  while (wait_step(now)) {
    if (!start_us) start_us = now;
    const std::uint64_t wall_start = diffbot::hal::LinuxMonotonicClock{}.now_us();
    take_bus_frames(bus, o.bus.ids, truth, node);
    if (next_frame_us && now < *next_frame_us) {  // no camera frame due in this step
      step_done();
      continue;
    }
    next_frame_us = (next_frame_us ? *next_frame_us : now) + camera_period_us;
    std::string condition;
    if (o.render_from_can) {
      const auto pose = truth.fresh(now, max_age_us);
      if (pose) {
        render_pair(*pose, l, r);
      } else {
        condition = "no SimTruthPose within " + std::to_string(max_age_us / 1000) + " ms: no frame";
        ++no_truth;
      }
    } else {
      if (next >= frames.size()) break;
      const FramePair& f = frames[next++];
      if (f.pose) {
        cam.render(*f.pose, l, r);
      } else {
        l = load(f.left);
        r = load(f.right);
      }
    }
    if (condition.empty()) {
      const auto report = node.process(l, r, static_cast<double>(now) * 1e-6);
      ++processed;
      std::cout << (o.json ? diffbot::vision::format_json(report, "can")
                           : diffbot::vision::format_text(report))
                << '\n';
      condition = frame_condition(report);
      if (!report.estimate.ok) ++no_estimate;
    }
    if (condition != last_condition)
      tools::log_line(kProgram, "t=" + std::to_string(static_cast<double>(now) * 1e-6) + " " + condition);
    last_condition = condition;
    stats.record(0, diffbot::hal::LinuxMonotonicClock{}.now_us() - wall_start, 0);
    step_done();
    if (end_us != 0 && now - *start_us >= end_us) break;
  }
  std::cout.flush();
  log_summary(processed, no_estimate, no_truth, sink, truth, stats);
  return tools::kExitOk;
}

int run_on_can(const CanRun& o, diffbot::hal::SocketCanBus& socket, diffbot::sim::StereoCamera& cam,
               diffbot::vision::StereoPipeline pipeline,
               const diffbot::core::PlannerSettings<double>& planner, const std::vector<FramePair>& frames) {
  namespace tools = diffbot::tools;
  if (!diffbot::hal::install_stop_signal_handlers())
    throw std::runtime_error("cannot install signal handlers");
  if (const std::string err = tools::apply_realtime(o.bus.rt_priority); !err.empty())
    tools::log_line(kProgram, "warning: " + err + "; running with normal scheduling");
  char start[240];
  std::snprintf(start, sizeof start, "vision node %u on %s (controller %u, driver %u), %s, %g frames/s, %s",
                o.bus.ids.vision, o.bus.iface.c_str(), o.bus.ids.controller, o.bus.ids.driver,
                o.render_from_can ? "rendering from SimTruthPose" : "frames from the list", o.fps,
                o.lockstep_fifo.empty() ? ("time scale " + std::to_string(o.time_scale)).c_str()
                                        : "lock-step on SimTruthPose");
  tools::log_line(kProgram, start);

  if (!o.lockstep_fifo.empty()) {
    tools::LockstepAckWriter acks(o.lockstep_fifo);
    if (!acks.error().empty()) throw UsageError(acks.error());
    // receive() hands out each step's SimTruthPose too, for the node's TruthPoseReceiver.
    tools::LockstepFollowerBus bus(socket, o.bus.ids, 10000, true);
    (void)bus.set_filters(nullptr, 0);  // the true pose only
    return can_loop(
        o, bus,
        [&](std::uint64_t& now) {
          if (!bus.wait_step(diffbot::hal::stop_requested())) return false;
          now = bus.now_us();
          return true;
        },
        [&] { acks.ack(bus.truth_counter()); }, cam, std::move(pipeline), planner, frames);
  }
  const tools::ScaledTime time(o.time_scale);
  CanBus bus(socket, time);
  const diffbot::hal::CanFilter filters[] = {
      {diffbot::protocol::frame_id(diffbot::protocol::MessageKind::kSimTruthPose, o.bus.ids),
       diffbot::hal::kCanStandardIdMask},
      {diffbot::protocol::frame_id(diffbot::protocol::MessageKind::kTelemetryPose, o.bus.ids),
       diffbot::hal::kCanStandardIdMask}};
  // The true pose, and the controller's odometry when the bridge is on; nothing else is read.
  (void)bus.set_filters(filters, o.bridge.enabled() ? 2 : 1);
  std::string error;
  auto loop = tools::PeriodicLoop::create(static_cast<std::uint64_t>(std::llround(1e6 / o.fps)), 0, time,
                                          diffbot::hal::stop_requested(), error);
  if (!loop) throw std::runtime_error("timer: " + error);
  const int status = can_loop(
      o, bus,
      [&](std::uint64_t& now) {
        if (!loop->wait()) return false;
        now = loop->release_us();
        return true;
      },
      [&] { loop->body_done(); }, cam, std::move(pipeline), planner, frames);
  tools::log_line(kProgram, "timing: " + loop->stats().summary());
  return status;
}

/// Every option of the command line, with its default.
struct Options {
  std::string left, right, dir, desired_left, desired_right, desired_render, colour_patch, save_dir;
  std::vector<std::string> renders;
  bool json = false;
  double fps = 30.0;
  diffbot::sim::StereoCameraConfig camera;
  diffbot::core::PlannerSettings<double> planner;
  diffbot::tools::BusOptions bus;
  bool render_from_can = false;
  double truth_max_age_ms = 100.0, time_scale = 1.0;
  std::string lockstep_fifo;
  diffbot::vision::OdometryBridge bridge{};
  diffbot::tools::LiveRun live;  ///< --left/--right naming /dev/ devices, or --stereo
  std::string capture_format = "yuyv";
  std::string calibration;  ///< stereo calibration (diffbot-calibrate): rectify every pair
  std::string rectify = "points";
  bool lens_example = false;
};

/// --left/--right name V4L2 devices rather than PNG files when they are under /dev/.
bool is_device(const std::string& path) { return path.rfind("/dev/", 0) == 0; }

/// Live capture flags: --stereo, --format, --max-skew, --frames, --exposure (--width, --height, --fps are
/// shared with the rendered camera, whose geometry the pipeline assumes).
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

/// The rendered camera's flags.
void add_camera_options(CLI::App& app, diffbot::sim::StereoCameraConfig& camera) {
  app.add_option("--width", camera.width, "rendered image width [px]")->check(CLI::PositiveNumber);
  app.add_option("--height", camera.height, "rendered image height [px]")->check(CLI::PositiveNumber);
  app.add_option("--supersampling", camera.supersampling, "rendered samples per axis on circle edges")
      ->check(CLI::PositiveNumber);
  app.add_option("--baseline", camera.baseline, "stereo baseline b [m]")->check(CLI::PositiveNumber);
  app.add_option("--focal", camera.focal_px, "focal length f [px]")->check(CLI::PositiveNumber);
  app.add_option("--cx", camera.cx, "principal point x [px]");
  app.add_option("--cy", camera.cy, "principal point y [px]");
  app.add_option("--mount-forward", camera.mount_forward, "rig centre ahead of the axle [m]");
  app.add_option("--mount-left", camera.mount_left, "rig centre left of the axle [m]");
  app.add_option("--noise", camera.noise_std, "rendered image noise, std [grey levels]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--gain", camera.gain, "rendered brightness gain")->check(CLI::PositiveNumber);
  app.add_option("--seed", camera.seed, "rendered noise seed");
}

/// The planner's flags: the gains of (47)-(52) and the planner type.
void add_planner_options(CLI::App& app, diffbot::core::PlannerSettings<double>& planner) {
  app.add_option("--kd", planner.k_d, "planner K_d (49)");
  app.add_option("--ko", planner.k_o, "planner K_o (50)");
  app.add_option("--v-nominal", planner.v_nominal, "planner v_r far from the goal [m/s]");
  app.add_option("--kappa-v", planner.kappa_v, "planner kappa_v (52)");
  app.add_option("--omega-max", planner.omega_max, "|omega_r| bound [rad/s]");
  app.add_option("--goal-tolerance", planner.goal_tolerance, "arrival radius [m]");
  app.add_option_function<std::string>(
         "--planner",
         [&planner](const std::string& v) {
           planner.type =
               v == "pose" ? diffbot::core::PlannerType::kPose : diffbot::core::PlannerType::kPaper;
         },
         "paper (default): the line follower (47)-(52), which stops at the goal's normal line; pose: the "
         "polar pose controller of Aicardi et al. 1995 (docs/planner.md), which reaches any pose")
      ->check(CLI::IsMember({"paper", "pose"}));
}

/// The flags, in the order --help lists them, and the combinations CLI11 rejects by itself.
void define_cli(CLI::App& app, Options& o) {
  auto* o_left =
      app.add_option("--left", o.left, "left image of one pair (PNG), or a V4L2 camera under /dev/");
  auto* o_right =
      app.add_option("--right", o.right, "right image of one pair (PNG), or a V4L2 camera under /dev/");
  auto* o_dir = app.add_option("--dir", o.dir, "directory of numbered pairs left_<n>.png, right_<n>.png");
  auto* o_render =
      app.add_option("--render", o.renders, "render the pair at world pose x,y,theta (repeatable)");
  auto* o_dl = app.add_option("--desired-left", o.desired_left, "left image taken at the desired pose");
  auto* o_dr = app.add_option("--desired-right", o.desired_right, "right image taken at the desired pose");
  auto* o_drender =
      app.add_option("--desired-render", o.desired_render, "render the desired pair at x,y,theta");
  app.add_flag("--json", o.json, "one JSON object per frame instead of text");
  app.add_option("--fps", o.fps, "frame rate for time stamps; the rate asked of a V4L2 device [Hz]")
      ->check(CLI::PositiveNumber);
  app.add_option("--colour-patch", o.colour_patch,
                 "PNG patch of the target colour to learn the HSV mask from");
  app.add_option("--save-dir", o.save_dir, "write rendered pairs there as left_<n>.png / right_<n>.png");
  app.add_option("--calibration", o.calibration,
                 "stereo calibration (OpenCV YAML from diffbot-calibrate): rectify every pair, use its rig");
  app.add_option("--rectify", o.rectify,
                 "with --calibration: rectify the detected centres (points, exact) or the images (images)")
      ->check(CLI::IsMember({"points", "images"}));
  app.add_flag("--render-lens-example", o.lens_example,
               "render through the distorted, misaligned example rig of diffbot-calibrate --render-dir");
  add_camera_options(app, o.camera);
  add_planner_options(app, o.planner);
  diffbot::tools::add_bus_options(app, o.bus, diffbot::protocol::NodeRole::kVision, false);
  auto* o_from_can = app.add_flag("--render-from-can", o.render_from_can,
                                  "with --can: render each pair at the true pose the driver emulator sends "
                                  "(SimTruthPose), at --fps");
  app.add_option("--truth-max-age-ms", o.truth_max_age_ms,
                 "with --render-from-can: render nothing when the latest SimTruthPose is older than this")
      ->check(CLI::Range(1.0, 10000.0))
      ->capture_default_str();
  app.add_option(
         "--bridge-distance", o.bridge.max_distance,
         "with --can: after the first sighting, bridge frames without an estimate with the controller's "
         "odometry (TelemetryPose) for at most this path length [m]; 0: off (docs/planner.md)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--bridge-time", o.bridge.max_time,
                 "with --can: ... and at most this long after the last fix [s]; 0: off")
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--time-scale", o.time_scale,
                 "with --can: slow motion, simulated time = S x CLOCK_MONOTONIC (0 < S <= 1; the same S on "
                 "every process of the bus)")
      ->check(CLI::Range(0.01, 1.0))
      ->capture_default_str();
  app.add_option(
      "--lockstep-fifo", o.lockstep_fifo,
      "with --can: lock-step follower of diffbot-drive-emu --lockstep (docs/bench.md): frames counted "
      "in SimTruthPose steps, each step acknowledged on this FIFO");
  o_from_can->excludes(o_left)->excludes(o_dir)->excludes(o_render);
  o_left->needs(o_right);
  o_right->needs(o_left);
  o_dl->needs(o_dr);
  o_dr->needs(o_dl);
  o_dir->excludes(o_left)->excludes(o_render);
  o_render->excludes(o_left);
  o_drender->excludes(o_dl);
  define_capture_cli(app, o)->excludes(o_left)->excludes(o_dir)->excludes(o_render)->excludes(o_from_can);
}

/// What CLI11 cannot express: a source of frames, a desired pair, a valid camera.
void validate(const Options& o) {
  if (o.render_from_can && o.bus.iface.empty()) throw UsageError("--render-from-can needs --can IFACE");
  if (o.left.empty() && o.dir.empty() && o.renders.empty() && !o.render_from_can &&
      o.live.capture.stereo.empty()) {
    throw UsageError("give --left/--right, --dir, --render, --stereo or --can IFACE --render-from-can");
  }
  if (!o.left.empty() && is_device(o.left) != is_device(o.right))
    throw UsageError("--left and --right: two /dev/ devices or two PNG files");
  if (o.desired_left.empty() && o.desired_render.empty()) {
    throw UsageError("give the desired pair: --desired-left/--desired-right or --desired-render");
  }
  if (const std::string err = o.camera.validate(); !err.empty()) throw UsageError("camera: " + err);
}

/// The pipeline: rig, mount and colour range of the camera (or of --colour-patch), and the desired pair,
/// rendered or read. A desired pair the pipeline cannot use is bad input.
diffbot::vision::StereoPipeline build_pipeline(const Options& o, diffbot::sim::StereoCamera& cam) {
  diffbot::vision::PipelineConfig config = diffbot::vision::pipeline_config_for(o.camera);
  if (!o.calibration.empty()) {
    try {
      diffbot::vision::use_rectifier(
          config,
          std::make_shared<const diffbot::vision::StereoRectifier>(
              diffbot::vision::read_calibration(o.calibration)),
          o.rectify == "images" ? diffbot::vision::Rectify::kImages : diffbot::vision::Rectify::kPoints);
    } catch (const std::exception& e) {
      throw UsageError(std::string("--calibration: ") + e.what());
    }
  }
  if (!o.colour_patch.empty()) {
    const auto range = diffbot::vision::learn_colour_range(load(o.colour_patch));
    if (!range) throw UsageError("--colour-patch: no chromatic pixels in " + o.colour_patch);
    config.detector.colour = *range;
  }

  Image dl, dr;
  if (!o.desired_render.empty()) {
    cam.render(parse_pose(o.desired_render, "--desired-render"), dl, dr);
  } else {
    dl = load(o.desired_left);
    dr = load(o.desired_right);
  }
  try {
    return diffbot::vision::StereoPipeline(config, dl, dr);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

/// The frames to process: one pair of files, a directory of pairs, or rendered poses.
std::vector<FramePair> frame_list(const Options& o) {
  std::vector<FramePair> frames;
  if (!o.left.empty()) frames.push_back({o.left, o.right, std::nullopt});
  if (!o.dir.empty()) frames = list_dir(o.dir);
  for (const std::string& r : o.renders) frames.push_back({{}, {}, parse_pose(r, "--render")});
  return frames;
}

/// File mode: the pair read from its files; returns the report's source.
std::string read_pair(const FramePair& f, Image& l, Image& r) {
  l = load(f.left);
  r = load(f.right);
  return f.left + "," + f.right;
}

/// Render mode: the pair rendered at the frame's pose, kept in --save-dir when given; returns the report's
/// source.
std::string render_pair(const FramePair& f, std::size_t k, diffbot::sim::StereoCamera& cam,
                        const std::string& save_dir, Image& l, Image& r) {
  cam.render(*f.pose, l, r);
  char buf[96];
  std::snprintf(buf, sizeof buf, "render:%g,%g,%g", f.pose->x(), f.pose->y(), f.pose->z());
  if (!save_dir.empty()) {
    char name[32];
    std::snprintf(name, sizeof name, "_%06zu.png", k);
    diffbot::vision::write_png((fs::path(save_dir) / ("left" + std::string(name))).string(), l);
    diffbot::vision::write_png((fs::path(save_dir) / ("right" + std::string(name))).string(), r);
  }
  return buf;
}

/// Without a bus: every frame through the node at --fps time stamps, one report each, then a summary line.
int run_offline(const Options& o, diffbot::sim::StereoCamera& cam, diffbot::vision::StereoPipeline pipeline,
                const std::vector<FramePair>& frames) {
  unsigned sent = 0;
  diffbot::vision::CallbackSink sink([&sent](const diffbot::vision::ReferenceCommand&) { ++sent; });
  diffbot::vision::VisionNode node(std::move(pipeline), o.planner, sink);
  Image l, r;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const FramePair& f = frames[k];
    const std::string source = f.pose ? render_pair(f, k, cam, o.save_dir, l, r) : read_pair(f, l, r);
    const auto report = node.process(l, r, static_cast<double>(k) / o.fps);
    std::cout << (o.json ? diffbot::vision::format_json(report, source)
                         : diffbot::vision::format_text(report))
              << '\n';
  }
  if (!o.json) std::cout << "frames " << frames.size() << ", references sent " << sent << '\n';
  return 0;
}

/// CAN mode: the options of the bus run, then the node on the opened interface.
int run_can(const Options& o, diffbot::hal::SocketCanBus& socket, diffbot::sim::StereoCamera& cam,
            diffbot::vision::StereoPipeline pipeline, const std::vector<FramePair>& frames) {
  CanRun can;
  can.bus = o.bus;
  can.render_from_can = o.render_from_can;
  can.truth_max_age_ms = o.truth_max_age_ms;
  can.time_scale = o.time_scale;
  can.fps = o.fps;
  can.json = o.json;
  can.lockstep_fifo = o.lockstep_fifo;
  can.bridge = o.bridge;
  return run_on_can(can, socket, cam, std::move(pipeline), o.planner, frames);
}

int run(int argc, char** argv) {
  CLI::App app{"diffbot companion vision node: stereo pairs -> relative pose -> planner references"};
  Options o;
  define_cli(app, o);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (o.lens_example) {
    const diffbot::sim::StereoCameraConfig example = diffbot::sim::example_lens_rig();
    o.camera.lens = example.lens;
    o.camera.baseline = example.baseline;
  }
  validate(o);

  // An interface that cannot be opened is reported before any image work.
  std::optional<diffbot::hal::SocketCanBus> socket;
  if (!o.bus.iface.empty()) {
    socket = diffbot::tools::open_bus_or_report(kProgram, o.bus.iface);
    if (!socket) return diffbot::tools::kExitUsage;
  }

  diffbot::sim::StereoCamera cam(o.camera);
  diffbot::vision::StereoPipeline pipeline = build_pipeline(o, cam);
  if (!o.live.capture.stereo.empty() || is_device(o.left)) {
    diffbot::tools::LiveRun live = o.live;
    if (is_device(o.left)) {
      live.capture.left = o.left;
      live.capture.right = o.right;
    }
    live.capture.settings.width = o.camera.width;
    live.capture.settings.height = o.camera.height;
    live.capture.settings.fps = o.fps;
    live.capture.settings.format = o.capture_format == "mjpeg" ? diffbot::vision::PixelFormat::kMjpeg
                                                               : diffbot::vision::PixelFormat::kYuyv;
    live.json = o.json;
    live.duration_s = o.bus.duration_s;
    return diffbot::tools::run_live(live, std::move(pipeline), o.planner, socket ? &*socket : nullptr,
                                    o.bus.ids);
  }
  const std::vector<FramePair> frames = frame_list(o);
  if (!o.save_dir.empty()) fs::create_directories(o.save_dir);

  if (!o.bus.iface.empty()) return run_can(o, *socket, cam, std::move(pipeline), frames);
  return run_offline(o, cam, std::move(pipeline), frames);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::cerr << "diffbot-vision: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "diffbot-vision: " << e.what() << '\n';
    return 1;
  }
}
