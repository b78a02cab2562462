#pragma once
/// Stereo pairs from live V4L2 cameras for tools that take a sequence of pairs (diffbot-calibrate): one pair
/// every `interval` seconds of driver time, so that the chessboard can be moved between the pairs kept.

#include <cstdint>
#include <optional>
#include <string>

#include "diffbot/vision/frame_pair_source.hpp"
#include "diffbot/vision/live_capture.hpp"

namespace diffbot::vision {

struct LivePairSourceConfig {
  LiveCaptureConfig capture{};
  double interval_s = 2.0;  ///< driver time between two pairs handed out [s]
  int timeout_ms = 2000;    ///< no pair within this long ends the sequence (throws: the camera stalled)
};

class LivePairSource final : public FramePairSource {
 public:
  /// Opens and starts the devices. Throws CaptureError (one line naming the device) when one cannot serve.
  explicit LivePairSource(const LivePairSourceConfig& config);

  /// The next pair at least interval_s after the previous one (the pairs between are skipped). Returns
  /// nullopt once a stop signal (SIGINT/SIGTERM) is pending; throws std::runtime_error when no pair comes
  /// within timeout_ms.
  std::optional<FramePair> next() override;

  [[nodiscard]] const LiveCapture& capture() const { return capture_; }

 private:
  LivePairSourceConfig config_;
  LiveCapture capture_;
  std::optional<std::uint64_t> last_us_;
  std::uint64_t handed_out_ = 0;
};

}  // namespace diffbot::vision
