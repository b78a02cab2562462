#pragma once
/// Pairs the frames of two free-running cameras by their driver time stamps. Pure logic: no clock, no
/// device; the capture loop feeds it each dequeued frame and acts on what it returns.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>

namespace diffbot::vision {

enum class Side { kLeft = 0, kRight = 1 };

/// A frame as the pairer sees it: its time stamp and the caller's handle (the V4L2 buffer index).
struct StampedFrame {
  std::uint64_t t_us = 0;
  int handle = -1;
};

/// A frame given back without a partner, and whose it is.
struct ReleasedFrame {
  Side side = Side::kLeft;
  StampedFrame frame;
};

/// What one offer produced: at most one pair and at most two frames given back unpaired.
struct PairerOutcome {
  std::optional<StampedFrame> left, right;                 ///< both set: a pair
  std::array<std::optional<ReleasedFrame>, 2> released{};  ///< unpaired frames the caller may recycle

  [[nodiscard]] bool paired() const { return left.has_value() && right.has_value(); }
};

/// Holds at most one waiting frame per side. A frame pairs with the other side's waiting frame when their
/// time stamps are within max_skew; otherwise the older of the two can never pair (each side's stamps only
/// grow) and is released. A newer frame on the same side replaces the waiting one. O(1), no allocation.
class FramePairer {
 public:
  explicit FramePairer(std::uint64_t max_skew_us) : max_skew_us_(max_skew_us) {}

  [[nodiscard]] PairerOutcome offer(Side side, StampedFrame frame);

  /// Frames released without a partner so far.
  [[nodiscard]] std::size_t unpaired() const { return unpaired_; }
  [[nodiscard]] std::size_t pairs() const { return pairs_; }
  /// The waiting frame of a side, if any (the caller recycles them at the end).
  [[nodiscard]] std::optional<StampedFrame> waiting(Side side) const {
    return waiting_[static_cast<std::size_t>(side)];
  }

 private:
  std::uint64_t max_skew_us_;
  std::array<std::optional<StampedFrame>, 2> waiting_{};
  std::size_t unpaired_ = 0, pairs_ = 0;
};

}  // namespace diffbot::vision
