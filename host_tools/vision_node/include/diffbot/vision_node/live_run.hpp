#pragma once
/// diffbot-vision on live V4L2 pairs (--left/--right /dev/videoN or --stereo): the capture loop, kept apart
/// from the runs on files (node_run.hpp).

#include <cstddef>
#include <optional>

#include "diffbot/core/planner.hpp"
#include "diffbot/hal/socketcan_bus.hpp"
#include "diffbot/protocol/messages.hpp"
#include "diffbot/vision/live_capture.hpp"
#include "diffbot/vision/stereo_pipeline.hpp"

namespace diffbot::tools {

struct LiveRun {
  vision::LiveCaptureConfig capture;
  std::size_t frames = 0;  ///< stop after this many pairs; 0 runs until SIGINT/SIGTERM
  bool json = false;
  double duration_s = 0.0;  ///< --duration: stop after this long; 0 = no limit
  int timeout_ms = 5000;    ///< no pair this long: a failed run
};

/// Opens the devices (a device that cannot serve: one line naming it, exit 2), then every pair through the
/// VisionNode, one report per pair, references to the bus when `bus` is given; at the end the capture
/// summary (pairs, unpaired, dropped, formats, time stamps). Returns the exit status.
int run_live(const LiveRun& run, vision::StereoPipeline pipeline,
             const core::PlannerSettings<double>& planner, hal::SocketCanBus* bus,
             const protocol::NodeIds& ids);

}  // namespace diffbot::tools
