#pragma once
/// Where the node's stereo pairs come from, one per camera period: files (FileFrames, the shipped program),
/// or what a simulation renders. Host only.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "diffbot/hal/can.hpp"
#include "diffbot/vision/image.hpp"

namespace diffbot::vision_node {

class FrameSource {
 public:
  enum class Next : std::uint8_t {
    kFrame,  ///< `left` and `right` hold the pair, `label` names it (the report's source)
    kNone,   ///< no pair this period; `label` says why
    kEnd,    ///< no more pairs: the run ends
  };
  virtual ~FrameSource() = default;
  /// The pair of frame `k` of the run, due at `now_us`.
  virtual Next next(std::size_t k, std::uint64_t now_us, vision::Image& left, vision::Image& right,
                    std::string& label) = 0;
  /// Every frame the node receives from the bus, before the node looks at it.
  virtual void on_frame(const hal::CanRxFrame& /*rx*/) {}
  /// Standard ids the source needs from the bus besides the node's own.
  [[nodiscard]] virtual std::vector<std::uint32_t> bus_ids() const { return {}; }
  /// What the start line says of the frames, and what the stop line adds (", ..."; empty for nothing).
  [[nodiscard]] virtual std::string describe() const = 0;
  [[nodiscard]] virtual std::string summary() const { return {}; }
};

/// Pairs of PNG files, in order: one pair (--left/--right) or a directory of left_<n>.png, right_<n>.png.
class FileFrames final : public FrameSource {
 public:
  FileFrames() = default;
  /// One pair.
  FileFrames(std::string left, std::string right);
  /// Every pair of `dir`; UsageError naming the directory when a file lacks its partner.
  [[nodiscard]] static FileFrames from_dir(const std::string& dir);

  Next next(std::size_t k, std::uint64_t now_us, vision::Image& left, vision::Image& right,
            std::string& label) override;
  [[nodiscard]] std::string describe() const override { return "frames from the list"; }

 private:
  std::vector<std::string> left_, right_;
};

}  // namespace diffbot::vision_node
