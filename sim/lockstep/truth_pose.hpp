#pragma once
/// The simulation-only SimTruthPose stream (docs/protocol.md): the driver emulator sends the plant's true
/// pose, the rendered camera of diffbot-vision receives it. Both ends run the same CRC and alive-counter
/// checks as every other stream. Host only; O(1) per frame, no allocation.

#include <cmath>
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "diffbot/core/math.hpp"
#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::tools {

/// Sends the true pose [x, y, theta] (theta wrapped to [-pi, pi]) with its own alive counter.
class TruthPoseSender {
 public:
  explicit TruthPoseSender(const protocol::NodeIds& ids) : ids_(ids) {}

  /// The alive counter the next send() will use (the lock-step acknowledgement names it).
  [[nodiscard]] std::uint8_t next_counter() const { return counter_.peek(); }

  /// False when the encoder refused the pose (outside +-32.767 m, non-finite) or the bus did not queue it.
  template <hal::CanBus Bus>
  bool send(Bus& bus, const Eigen::Vector3d& pose) {
    const protocol::SimTruthPose m{static_cast<float>(pose(0)), static_cast<float>(pose(1)),
                                   static_cast<float>(core::wrap_angle(pose(2)))};
    hal::CanFrame f;
    if (protocol::encode(m, counter_.next(), ids_, f) != protocol::EncodeStatus::kOk) return false;
    return bus.send(f) == hal::CanTxResult::kQueued;
  }

 private:
  protocol::NodeIds ids_;
  protocol::AliveCounter counter_{};
};

/// Keeps the latest usable SimTruthPose and its arrival time; every other frame is ignored (the caller
/// decides whether to look at it first).
class TruthPoseReceiver {
 public:
  explicit TruthPoseReceiver(const protocol::NodeIds& ids) : ids_(ids) {
    (void)e2e_.configure(protocol::E2eConfig{4});
  }

  /// Feeds one received frame; true when it was a usable SimTruthPose.
  bool on_frame(const hal::CanRxFrame& rx) {
    if (protocol::identify(rx.frame.id, ids_) != protocol::MessageKind::kSimTruthPose) return false;
    protocol::SimTruthPose m;
    std::uint8_t counter = 0;
    const protocol::DecodeStatus st = protocol::decode(rx.frame, ids_, m, counter);
    const protocol::E2eStatus e = e2e_.on_frame(counter, protocol::passed_crc(st));
    if (st != protocol::DecodeStatus::kOk || !protocol::e2e_usable(e)) {
      ++rejected_;
      return false;
    }
    pose_ = Eigen::Vector3d(m.x, m.y, m.theta);
    received_us_ = rx.timestamp_us;
    ++accepted_;
    return true;
  }

  /// The latest pose if it arrived within `max_age_us` of `now_us`.
  [[nodiscard]] std::optional<Eigen::Vector3d> fresh(std::uint64_t now_us, std::uint64_t max_age_us) const {
    if (!pose_ || (now_us > received_us_ && now_us - received_us_ > max_age_us)) return std::nullopt;
    return pose_;
  }

  [[nodiscard]] std::uint32_t accepted() const { return accepted_; }
  [[nodiscard]] std::uint32_t rejected() const { return rejected_; }

 private:
  protocol::NodeIds ids_;
  protocol::E2eReceiver e2e_{};
  std::optional<Eigen::Vector3d> pose_;
  std::uint64_t received_us_ = 0;
  std::uint32_t accepted_ = 0;
  std::uint32_t rejected_ = 0;
};

}  // namespace diffbot::tools
