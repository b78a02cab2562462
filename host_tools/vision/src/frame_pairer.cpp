#include "diffbot/vision/frame_pairer.hpp"

namespace diffbot::vision {

PairerOutcome FramePairer::offer(Side side, StampedFrame frame) {
  PairerOutcome out;
  std::size_t n_released = 0;
  const auto mine = static_cast<std::size_t>(side);
  const std::size_t other = 1 - mine;
  const auto release = [&](std::size_t whose, const StampedFrame& f) {
    out.released[n_released++] = ReleasedFrame{static_cast<Side>(whose), f};
    ++unpaired_;
  };
  if (waiting_[mine]) {  // superseded: the newer frame is at least as close to anything still to come
    release(mine, *waiting_[mine]);
    waiting_[mine].reset();
  }
  if (!waiting_[other]) {
    waiting_[mine] = frame;
    return out;
  }
  const StampedFrame o = *waiting_[other];
  const std::uint64_t skew = frame.t_us > o.t_us ? frame.t_us - o.t_us : o.t_us - frame.t_us;
  if (skew <= max_skew_us_) {
    waiting_[other].reset();
    (side == Side::kLeft ? out.left : out.right) = frame;
    (side == Side::kLeft ? out.right : out.left) = o;
    ++pairs_;
  } else if (o.t_us < frame.t_us) {  // the waiting frame is too old for this side's frames from now on
    waiting_[other].reset();
    release(other, o);
    waiting_[mine] = frame;
  } else {  // this frame is too old for the waiting one
    release(mine, frame);
  }
  return out;
}

}  // namespace diffbot::vision
