#pragma once
/// The bench operator as a CAN node: enables the controller at a set time and repeats the enable every
/// 0.1 s until the heartbeat says running (a lost or refused frame would otherwise leave the robot idle),
/// sends clear-faults and e-stop at set times, and remembers the states the heartbeat reported.
/// Header-only, no allocation: the host simulator and the emulated MCU use it.

#include <cstdint>

#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::sim {

struct BenchSchedule {
  std::uint64_t enable_at_us = 50000;
  std::uint64_t clear_at_us = 0;  ///< 0: never
  std::uint64_t estop_at_us = 0;  ///< 0: never
  std::uint64_t enable_retry_us = 100000;
};

template <hal::CanBus Bus>
class BenchNode {
 public:
  BenchNode(const BenchSchedule& s, const protocol::NodeIds& ids) : schedule_(s), ids_(ids) {}

  /// Reads the heartbeats received by now, then sends what is due at now_us. Call once per loop step.
  void poll(Bus& bus, std::uint64_t now_us) {
    hal::CanRxFrame rx;
    while (bus.receive(rx)) {
      protocol::Heartbeat hb;
      std::uint8_t c = 0;
      if (protocol::decode(rx.frame, ids_, hb, c) != protocol::DecodeStatus::kOk) continue;
      if (hb.state == protocol::NodeState::kRunning) running_seen_ = true;
      last_state_ = hb.state;
    }
    if (!running_seen_ && now_us >= schedule_.enable_at_us && now_us >= next_enable_us_) {
      send(bus, protocol::CommandCode::kEnable);
      next_enable_us_ = now_us + schedule_.enable_retry_us;
    }
    if (schedule_.clear_at_us > 0 && now_us >= schedule_.clear_at_us && !clear_sent_) {
      send(bus, protocol::CommandCode::kClearFaults);
      clear_sent_ = true;
    }
    if (schedule_.estop_at_us > 0 && now_us >= schedule_.estop_at_us && !estop_sent_) {
      send(bus, protocol::CommandCode::kEstop);
      estop_sent_ = true;
    }
  }

  /// A heartbeat reported the running state at least once.
  [[nodiscard]] bool running_seen() const { return running_seen_; }
  [[nodiscard]] protocol::NodeState last_state() const { return last_state_; }
  [[nodiscard]] std::uint32_t sent() const { return sent_; }

 private:
  void send(Bus& bus, protocol::CommandCode code) {
    hal::CanFrame f;
    if (protocol::encode(protocol::Command{code}, counter_.next(), ids_, f) == protocol::EncodeStatus::kOk &&
        bus.send(f) == hal::CanTxResult::kQueued)
      ++sent_;
  }

  BenchSchedule schedule_;
  protocol::NodeIds ids_;
  protocol::AliveCounter counter_{};
  std::uint64_t next_enable_us_ = 0;
  bool running_seen_ = false;
  bool clear_sent_ = false, estop_sent_ = false;
  protocol::NodeState last_state_ = protocol::NodeState::kBoot;
  std::uint32_t sent_ = 0;
};

}  // namespace diffbot::sim
