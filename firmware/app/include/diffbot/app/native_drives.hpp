#pragma once
/// The motor driver of the native protocol on the task's CAN bus, as the task's motor I/O: MotorCommand out
/// (both wheels in one frame), MotorFeedbackRight/Left in, each feedback stream E2E-checked
/// (receive_checked), and the Sync frame that asks the driver to sample: a driver in synchronous mode
/// answers it with feedback whose alive counter is the Sync's, the cycle each sample carries.
///
/// Contract: configure() at init; the task hands every frame it drains to on_frame() and takes the samples
/// with take(), as often as it likes (a new sample closes the E2E checker's tick of its wheel).
/// Every call O(1), allocation-free, non-blocking; the bus is the task's and is used from the task only.

#include <cstddef>
#include <cstdint>

#include "diffbot/hal/can.hpp"
#include "diffbot/hal/motor_io.hpp"
#include "diffbot/protocol/checked_receive.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::app {

template <hal::CanBus Bus>
class NativeDrives {
 public:
  /// Our drives answer the Sync: the task runs the synchronous cycle with them.
  static constexpr bool kSyncs = true;

  explicit NativeDrives(Bus& bus) : bus_(&bus) {}

  /// Returns false on invalid node ids or E2E settings (the drives then reject every frame).
  [[nodiscard]] bool configure(const protocol::NodeIds& ids, const protocol::E2eConfig& e2e) {
    ids_ = ids;
    bool ok = protocol::node_ids_valid(ids);
    for (auto& r : e2e_) ok = r.configure(e2e) && ok;
    for (auto& f : fresh_) f = false;
    configured_ = ok;
    return ok;
  }

  bool on_frame(const hal::CanRxFrame& rx) {
    const protocol::MessageKind kind = protocol::identify(rx.frame.id, ids_);
    if (kind != protocol::MessageKind::kMotorFeedbackRight &&
        kind != protocol::MessageKind::kMotorFeedbackLeft)
      return false;
    const unsigned w = kind == protocol::MessageKind::kMotorFeedbackRight ? 0u : 1u;
    protocol::MotorFeedback m;
    const protocol::Receipt r = protocol::receive_checked(rx.frame, ids_, e2e_[w], m);
    if (r.decode != protocol::DecodeStatus::kOk) {
      decode_.count(r.decode);
      ++counters_.rejected;
    } else if (!r.usable) {
      ++counters_.stale;
    }
    if (r.sequence_error()) ++counters_.sequence_errors;
    if (r.usable && configured_) {
      sample_[w] = hal::WheelSample{m.wheel_speed,
                                    m.current,
                                    m.encoder_count,
                                    m.enabled,
                                    m.fault,
                                    rx.timestamp_us,
                                    protocol::frame_counter(rx.frame)};
      fresh_[w] = true;
      ++counters_.samples;
    }
    return true;
  }

  bool take(unsigned wheel, hal::WheelSample& out) {
    if (wheel > 1 || !fresh_[wheel]) return false;
    (void)e2e_[wheel].on_tick();
    fresh_[wheel] = false;
    out = sample_[wheel];
    return true;
  }

  bool write(const hal::VoltageCommand& c) {
    hal::CanFrame f;
    if (protocol::encode(protocol::MotorCommand{c.u1, c.u2, c.enable}, counter_.next(), ids_, f) !=
            protocol::EncodeStatus::kOk ||
        bus_->send(f) != hal::CanTxResult::kQueued) {
      ++counters_.commands_dropped;
      return false;
    }
    return true;
  }

  bool sync(std::uint8_t cycle, std::uint64_t) {
    hal::CanFrame f;
    if (protocol::encode(protocol::Sync{}, static_cast<std::uint8_t>(cycle % hal::kCycleModulo), ids_, f) !=
            protocol::EncodeStatus::kOk ||
        bus_->send(f) != hal::CanTxResult::kQueued) {
      ++counters_.commands_dropped;
      return false;
    }
    return true;
  }

  std::size_t filters(hal::CanFilter* out) const {
    out[0] = {protocol::frame_id(protocol::MessageKind::kMotorFeedbackRight, ids_), hal::kCanStandardIdMask};
    out[1] = {protocol::frame_id(protocol::MessageKind::kMotorFeedbackLeft, ids_), hal::kCanStandardIdMask};
    return 2;
  }

  [[nodiscard]] hal::MotorIoCounters counters() const { return counters_; }
  /// Rejected feedback frames by decode status.
  [[nodiscard]] const protocol::DecodeCounters& decode_counters() const { return decode_; }

 private:
  Bus* bus_;
  protocol::NodeIds ids_{};
  bool configured_ = false;
  protocol::E2eReceiver e2e_[2]{};
  protocol::AliveCounter counter_{};
  hal::WheelSample sample_[2]{};
  bool fresh_[2] = {false, false};
  hal::MotorIoCounters counters_{};
  protocol::DecodeCounters decode_{};
};

}  // namespace diffbot::app
