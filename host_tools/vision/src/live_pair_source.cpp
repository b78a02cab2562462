#include "diffbot/vision/live_pair_source.hpp"

#include <stdexcept>

#include "diffbot/hal/stop_signal.hpp"

namespace diffbot::vision {

LivePairSource::LivePairSource(const LivePairSourceConfig& config)
    : config_(config), capture_(config.capture) {}

std::optional<FramePair> LivePairSource::next() {
  FramePair p;
  std::uint64_t t_us = 0;
  const auto interval_us = static_cast<std::uint64_t>(config_.interval_s * 1e6);
  while (!hal::stop_requested()) {
    if (!capture_.next(p.left, p.right, t_us, config_.timeout_ms)) {
      if (hal::stop_requested()) break;
      const std::string source = config_.capture.stereo.empty()
                                     ? config_.capture.left + "," + config_.capture.right
                                     : config_.capture.stereo;
      throw std::runtime_error("no frame pair within " + std::to_string(config_.timeout_ms) + " ms from " +
                               source);
    }
    if (last_us_ && t_us - *last_us_ < interval_us) continue;  // the board has not been moved yet
    last_us_ = t_us;
    p.name = "capture " + std::to_string(handed_out_++);
    return p;
  }
  return std::nullopt;
}

}  // namespace diffbot::vision
