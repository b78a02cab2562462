#include "diffbot/vision_node/node_run.hpp"

#include <stdexcept>

#include "diffbot/hal/stop_signal.hpp"

namespace diffbot::vision_node {

int run_offline(FrameSource& frames, vision::StereoPipeline pipeline,
                const core::PlannerSettings<double>& planner, double fps, bool json) {
  unsigned sent = 0;
  vision::CallbackSink sink([&sent](const vision::ReferenceCommand&) { ++sent; });
  vision::VisionNode node(std::move(pipeline), planner, sink);
  vision::Image l, r;
  std::size_t k = 0;
  std::string label;
  for (;; ++k) {
    const FrameSource::Next got = frames.next(k, 0, l, r, label);
    if (got == FrameSource::Next::kEnd) break;
    if (got == FrameSource::Next::kNone) continue;
    const auto report = node.process(l, r, static_cast<double>(k) / fps);
    std::cout << (json ? vision::format_json(report, label) : vision::format_text(report)) << '\n';
  }
  if (!json) std::cout << "frames " << k << ", references sent " << sent << '\n';
  return tools::kExitOk;
}

std::string frame_condition(const vision::FrameReport& report) {
  if (report.estimate.ok) return "estimates ok, references sent";
  return std::string("no estimate (") + vision::to_string(report.estimate.reason) +
         (report.bridged ? "): bridged with odometry, reference sent" : "): no reference sent");
}

void log_can_summary(const CanRun& o, std::size_t processed, std::size_t no_estimate, unsigned sent,
                     unsigned refused, unsigned dropped, const FrameSource& frames,
                     const tools::ReleaseStats& stats) {
  char summary[300];
  std::snprintf(summary, sizeof summary,
                "stopping: frames %zu, references sent %u (refused %u, not queued %u), frames without "
                "estimate %zu",
                processed, sent, refused, dropped, no_estimate);
  tools::log_line(o.program, summary + frames.summary());
  tools::log_line(o.program, "frame processing (wall clock): " + stats.summary());
}

void start_can_run(const CanRun& o, const FrameSource& frames, const std::string& pacing) {
  if (!hal::install_stop_signal_handlers()) throw std::runtime_error("cannot install signal handlers");
  if (const std::string err = tools::apply_realtime(o.bus.rt_priority); !err.empty())
    tools::log_line(o.program, "warning: " + err + "; running with normal scheduling");
  char start[240];
  std::snprintf(start, sizeof start, "vision node %u on %s (controller %u, driver %u), %s, %g frames/s, %s",
                o.bus.ids.vision, o.bus.iface.c_str(), o.bus.ids.controller, o.bus.ids.driver,
                frames.describe().c_str(), o.fps, pacing.c_str());
  tools::log_line(o.program, start);
}

int run_paced(const CanRun& o, hal::SocketCanBus& socket, const tools::ScaledTime& time, FrameSource& frames,
              vision::StereoPipeline pipeline, const core::PlannerSettings<double>& planner) {
  tools::ScaledTimeBus<hal::SocketCanBus> bus(socket, time);
  std::vector<hal::CanFilter> filters;
  for (const std::uint32_t id : frames.bus_ids()) filters.push_back({id, hal::kCanStandardIdMask});
  if (o.bridge.enabled())
    filters.push_back(
        {protocol::frame_id(protocol::MessageKind::kTelemetryPose, o.bus.ids), hal::kCanStandardIdMask});
  // The source's frames, and the controller's odometry when the bridge is on; nothing else is read.
  (void)bus.set_filters(filters.data(), filters.size());
  std::string error;
  auto loop = tools::PeriodicLoop::create(static_cast<std::uint64_t>(std::llround(1e6 / o.fps)), 0, time,
                                          hal::stop_requested(), error);
  if (!loop) throw std::runtime_error("timer: " + error);
  const int status = can_loop(
      o, bus,
      [&](std::uint64_t& now) {
        if (!loop->wait()) return false;
        now = loop->release_us();
        return true;
      },
      [&] { loop->body_done(); }, frames, std::move(pipeline), planner);
  tools::log_line(o.program, "timing: " + loop->stats().summary());
  return status;
}

}  // namespace diffbot::vision_node
