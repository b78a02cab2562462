#pragma once
/// The vision node's ReferenceSink on a CAN bus: every reference the node produces goes out as one Reference
/// frame (v_r, omega_r) with its alive counter. A value the encoder refuses (outside +-5 m/s, +-10 rad/s, or
/// non-finite) is not sent and is counted; nothing is ever sent in place of a missing reference. Host only.
/// Part of the vision library because it is the node's output; the bench library stays free of vision.

#include <cstdint>

#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"
#include "diffbot/vision/reference_sink.hpp"

namespace diffbot::vision {

template <hal::CanBus Bus>
class CanReferenceSink final : public ReferenceSink {
 public:
  /// `bus` must outlive the sink.
  CanReferenceSink(Bus& bus, const protocol::NodeIds& ids) : bus_(bus), ids_(ids) {}

  void send(const ReferenceCommand& r) override {
    const protocol::Reference m{static_cast<float>(r.twist.v), static_cast<float>(r.twist.omega)};
    hal::CanFrame f;
    if (protocol::encode(m, counter_.next(), ids_, f) != protocol::EncodeStatus::kOk) {
      ++refused_;
      return;
    }
    if (bus_.send(f) == hal::CanTxResult::kQueued) {
      ++sent_;
    } else {
      ++dropped_;
    }
  }

  [[nodiscard]] std::uint32_t sent() const { return sent_; }
  [[nodiscard]] std::uint32_t refused() const { return refused_; }
  [[nodiscard]] std::uint32_t dropped() const { return dropped_; }

 private:
  Bus& bus_;
  protocol::NodeIds ids_;
  protocol::AliveCounter counter_{};
  std::uint32_t sent_ = 0;
  std::uint32_t refused_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace diffbot::vision
