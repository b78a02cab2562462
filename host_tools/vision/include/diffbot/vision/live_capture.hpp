#pragma once
/// Live stereo pairs from V4L2: two cameras paired by driver time stamp, or one side-by-side device split in
/// halves. Frames come out as RGB8 pairs for the same StereoPipeline / VisionNode as files and renders.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "diffbot/vision/frame_pairer.hpp"
#include "diffbot/vision/image.hpp"
#include "diffbot/vision/mjpeg.hpp"
#include "diffbot/vision/v4l2_capture.hpp"

namespace diffbot::vision {

struct LiveCaptureConfig {
  std::string left, right;   ///< two devices, or
  std::string stereo;        ///< one side-by-side device (2 x width wide)
  CaptureSettings settings;  ///< per eye: a side-by-side device is asked for 2 x settings.width
  double max_skew_ms = 10.0;
};

/// Per device: frames, sequence gaps and time stamp spacing.
struct StreamStats {
  std::string path;
  std::size_t frames = 0;
  std::size_t dropped = 0;      ///< frames the driver skipped (gaps in v4l2_buffer.sequence)
  std::size_t corrupt = 0;      ///< V4L2_BUF_FLAG_ERROR or undecodable
  std::size_t regressions = 0;  ///< time stamps not after the previous one
  std::uint64_t first_us = 0, last_us = 0;
  std::uint64_t min_interval_us = 0, max_interval_us = 0;
  std::uint32_t last_sequence = 0;
};

class LiveCapture {
 public:
  /// Opens and starts the devices. Throws CaptureError (one line naming the device) when one cannot serve.
  explicit LiveCapture(const LiveCaptureConfig& config);

  /// Waits for the next pair, at most timeout_ms; false on timeout or a signal. t_us is the left
  /// frame's driver time stamp. Frames that find no partner within max_skew are recycled and counted.
  [[nodiscard]] bool next(Image& left, Image& right, std::uint64_t& t_us, int timeout_ms);

  [[nodiscard]] std::size_t pairs() const { return pairs_; }
  [[nodiscard]] std::size_t unpaired() const { return pairer_.unpaired(); }
  [[nodiscard]] const std::vector<StreamStats>& streams() const { return stats_; }
  /// One line per device: negotiated format, frame rate, time stamps, card, controls.
  [[nodiscard]] std::vector<std::string> describe() const;
  /// "capture: pairs 20, unpaired 1, dropped 3, ..." and the same as one JSON object.
  [[nodiscard]] std::string summary_text() const;
  [[nodiscard]] std::string summary_json() const;

 private:
  bool take(std::size_t device, CapturedFrame& frame);
  bool convert(std::size_t device, const CapturedFrame& frame, Image& out);

  LiveCaptureConfig config_;
  std::vector<V4l2Capture> devices_;
  std::vector<StreamStats> stats_;
  std::vector<std::unique_ptr<MjpegDecoder>> decoders_;
  std::vector<std::vector<CapturedFrame>> pending_;  ///< per device, by buffer index: frames the pairer holds
  FramePairer pairer_;
  Image frame_;
  std::size_t pairs_ = 0;
};

}  // namespace diffbot::vision
