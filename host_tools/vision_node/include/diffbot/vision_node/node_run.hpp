#pragma once
/// The node's runs over a FrameSource: offline (every pair at --fps time stamps, one report each) and on a
/// CAN bus (one pair per camera period, each good frame's reference sent as a Reference frame). The bus run
/// is a template on the bus and its step waiter, so the shipped program paces it by a timer and the
/// simulation by its own clock. Host only.

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <utility>

#include "diffbot/bench/node_cli.hpp"
#include "diffbot/bench/release_stats.hpp"
#include "diffbot/bench/sim_time.hpp"
#include "diffbot/core/planner.hpp"
#include "diffbot/hal/linux_clock.hpp"
#include "diffbot/hal/socketcan_bus.hpp"
#include "diffbot/protocol/messages.hpp"
#include "diffbot/vision/can_reference_sink.hpp"
#include "diffbot/vision/report_format.hpp"
#include "diffbot/vision/vision_node.hpp"
#include "diffbot/vision_node/frame_source.hpp"

namespace diffbot::vision_node {

/// The bus run's settings.
struct CanRun {
  const char* program = "diffbot-vision";  ///< log lines' prefix
  tools::BusOptions bus{};
  double fps = 30.0;
  bool json = false;
  vision::OdometryBridge bridge{};  ///< fed by the controller's TelemetryPose
};

/// Without a bus: every pair through the node at `fps` time stamps, one report each, then (text) a summary
/// line. Returns the exit status.
int run_offline(FrameSource& frames, vision::StereoPipeline pipeline,
                const core::PlannerSettings<double>& planner, double fps, bool json);

/// The words of the log for what a processed frame gave.
[[nodiscard]] std::string frame_condition(const vision::FrameReport& report);

/// The stop line: frames and references, the source's own counts, and the processing's wall-clock times.
void log_can_summary(const CanRun& o, std::size_t processed, std::size_t no_estimate, unsigned sent,
                     unsigned refused, unsigned dropped, const FrameSource& frames,
                     const tools::ReleaseStats& stats);

/// The node on `bus`: `wait_step(now)` blocks until the next step (false: stop) and sets its time,
/// `step_done()` follows each step. A camera frame is due every 1/fps; between frames a step only takes the
/// bus's frames (the controller's odometry for the bridge, and the source's own).
template <class Bus, class WaitStep, class StepDone>
int can_loop(const CanRun& o, Bus& bus, WaitStep wait_step, StepDone step_done, FrameSource& frames,
             vision::StereoPipeline pipeline, const core::PlannerSettings<double>& planner) {
  vision::CanReferenceSink<Bus> sink(bus, o.bus.ids);
  vision::VisionNode node(std::move(pipeline), planner, sink, {}, o.bridge);
  const auto camera_period_us = static_cast<std::uint64_t>(std::llround(1e6 / o.fps));
  const auto end_us = static_cast<std::uint64_t>(o.bus.duration_s * 1e6);
  std::size_t k = 0, processed = 0, no_estimate = 0;
  std::optional<std::uint64_t> start_us, next_frame_us;
  std::string last_condition = "start";
  vision::Image l, r;
  tools::ReleaseStats stats;
  std::uint64_t now = 0;
  while (wait_step(now)) {
    if (!start_us) start_us = now;
    const std::uint64_t wall_start = hal::LinuxMonotonicClock{}.now_us();
    hal::CanRxFrame rx;
    while (bus.receive(rx)) {
      frames.on_frame(rx);
      node.on_bus_frame(rx.frame, o.bus.ids);
    }
    if (next_frame_us && now < *next_frame_us) {  // no camera frame due in this step
      step_done();
      continue;
    }
    next_frame_us = (next_frame_us ? *next_frame_us : now) + camera_period_us;
    std::string condition;
    const FrameSource::Next got = frames.next(k++, now, l, r, condition);
    if (got == FrameSource::Next::kEnd) break;
    if (got == FrameSource::Next::kFrame) {
      const auto report = node.process(l, r, static_cast<double>(now) * 1e-6);
      ++processed;
      std::cout << (o.json ? vision::format_json(report, "can") : vision::format_text(report)) << '\n';
      condition = frame_condition(report);
      if (!report.estimate.ok) ++no_estimate;
    }
    if (condition != last_condition)
      tools::log_line(o.program, "t=" + std::to_string(static_cast<double>(now) * 1e-6) + " " + condition);
    last_condition = condition;
    stats.record(0, hal::LinuxMonotonicClock{}.now_us() - wall_start, 0);
    step_done();
    if (end_us != 0 && now - *start_us >= end_us) break;
  }
  std::cout.flush();
  log_can_summary(o, processed, no_estimate, sink.sent(), sink.refused(), sink.dropped(), frames, stats);
  return tools::kExitOk;
}

/// Signal handlers and the optional real-time priority of a bus run, then its start line ("vision node N on
/// IFACE (...), <frames>, F frames/s, <pacing>").
void start_can_run(const CanRun& o, const FrameSource& frames, const std::string& pacing);

/// The bus run released by a timer every camera period on CLOCK_MONOTONIC scaled by `time`: the node reads
/// the controller's TelemetryPose (when the bridge is on) and the source's ids, nothing else.
int run_paced(const CanRun& o, hal::SocketCanBus& socket, const tools::ScaledTime& time, FrameSource& frames,
              vision::StereoPipeline pipeline, const core::PlannerSettings<double>& planner);

}  // namespace diffbot::vision_node
