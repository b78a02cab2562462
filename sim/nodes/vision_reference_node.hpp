#pragma once
/// The companion vision computer as a CAN node: the rendered camera in front of the shipped vision node
/// (VisionReferences: the stereo pipeline and the planner of diffbot-vision), whose CanReferenceSink sends a
/// Reference frame for every camera frame with a pose estimate (or bridged with the controller's odometry,
/// vision.bridge_*) and nothing for the others, and which reads the controller's TelemetryPose as
/// diffbot-vision does. Like the shipped node it never clears the board's faults: after a gap longer than
/// the reference timeout the firmware brakes and holds until an operator's clear-faults (the bench node,
/// bus.clear_at; docs/firmware.md, "Who clears a fault"). Host code.

#include <cstdint>
#include <optional>

#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"
#include "diffbot/vision/can_reference_sink.hpp"
#include "nodes/reference_source.hpp"
#include "nodes/vision_references.hpp"

namespace diffbot::sim {

template <hal::CanBus Bus>
class VisionReferenceNode {
 public:
  VisionReferenceNode(const Scenario& s, const protocol::NodeIds& ids) : references_(s), ids_(ids) {}

  /// A frame the node received: the controller's TelemetryPose is the odometry the bridge runs on.
  void observe(const hal::CanRxFrame& rx) { (void)references_.on_bus_frame(rx.frame, ids_); }

  /// Takes a camera frame when one is due and sends its reference, if it has one.
  ReferencePoll poll(Bus& bus, std::uint64_t now_us, const Eigen::Vector3d& true_pose) {
    if (!sink_) {  // the node's port is the same at every poll
      sink_.emplace(bus, ids_);
      references_.send_to(&*sink_);
    }
    const std::uint32_t handed_before = handed_to_bus();
    const auto frame = references_.poll(static_cast<double>(now_us) * 1e-6, true_pose);
    if (!frame) return {};
    return {true, frame->sent && handed_to_bus() != handed_before};  // false: none, or refused
  }

  /// References the sink encoded and gave the bus (queued or dropped by it).
  [[nodiscard]] std::uint32_t sent() const { return handed_to_bus(); }
  [[nodiscard]] const VisionReferences& references() const { return references_; }

 private:
  VisionReferences references_;
  protocol::NodeIds ids_;
  [[nodiscard]] std::uint32_t handed_to_bus() const { return sink_ ? sink_->sent() + sink_->dropped() : 0u; }

  std::optional<vision::CanReferenceSink<Bus>> sink_;
};

}  // namespace diffbot::sim
