#include "diffbot/vision_node/live_run.hpp"

#include <chrono>
#include <iostream>
#include <string>

#include "diffbot/bench/node_cli.hpp"
#include "diffbot/hal/stop_signal.hpp"
#include "diffbot/vision/can_reference_sink.hpp"
#include "diffbot/vision/report_format.hpp"
#include "diffbot/vision/vision_node.hpp"

namespace diffbot::tools {

namespace {

constexpr const char* kProgram = "diffbot-vision";

int loop(const LiveRun& o, vision::LiveCapture& capture, vision::VisionNode& node,
         const std::string& source) {
  vision::Image l, r;
  std::uint64_t t_us = 0;
  std::optional<std::uint64_t> t0;
  int status = kExitOk;
  const auto start = std::chrono::steady_clock::now();
  const auto expired = [&] {
    return o.duration_s > 0.0 &&
           std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= o.duration_s;
  };
  while (!hal::stop_requested() && !expired() && (o.frames == 0 || capture.pairs() < o.frames)) {
    if (!capture.next(l, r, t_us, o.timeout_ms)) {
      if (hal::stop_requested()) break;
      log_line(kProgram, "no frame pair within " + std::to_string(o.timeout_ms) + " ms from " + source);
      status = kExitFailure;
      break;
    }
    if (!t0) t0 = t_us;
    // Report times run from the first pair, in the driver's clock.
    const auto report = node.process(l, r, static_cast<double>(t_us - *t0) * 1e-6);
    std::cout << (o.json ? vision::format_json(report, source) : vision::format_text(report)) << '\n';
  }
  std::cout << (o.json ? capture.summary_json() : capture.summary_text()) << '\n';
  std::cout.flush();
  return status;
}

}  // namespace

int run_live(const LiveRun& o, vision::StereoPipeline pipeline, const core::PlannerSettings<double>& planner,
             hal::SocketCanBus* bus, const protocol::NodeIds& ids) {
  std::optional<vision::LiveCapture> capture;
  try {
    capture.emplace(o.capture);
  } catch (const vision::CaptureError& e) {
    std::cerr << kProgram << ": " << e.what() << '\n';
    return kExitUsage;
  }
  if (!hal::install_stop_signal_handlers()) throw std::runtime_error("cannot install signal handlers");
  for (const std::string& line : capture->describe()) log_line(kProgram, line);
  const std::string source = o.capture.stereo.empty() ? "v4l2:" + o.capture.left + "," + o.capture.right
                                                      : "v4l2:" + o.capture.stereo;
  if (bus != nullptr) {
    vision::CanReferenceSink<hal::SocketCanBus> sink(*bus, ids);
    vision::VisionNode node(std::move(pipeline), planner, sink);
    const int status = loop(o, *capture, node, source);
    log_line(kProgram, "references sent " + std::to_string(sink.sent()) + " (refused " +
                           std::to_string(sink.refused()) + ", not queued " + std::to_string(sink.dropped()) +
                           ")");
    return status;
  }
  unsigned sent = 0;
  vision::CallbackSink sink([&sent](const vision::ReferenceCommand&) { ++sent; });
  vision::VisionNode node(std::move(pipeline), planner, sink);
  const int status = loop(o, *capture, node, source);
  if (!o.json) std::cout << "frames " << capture->pairs() << ", references sent " << sent << '\n';
  return status;
}

}  // namespace diffbot::tools
