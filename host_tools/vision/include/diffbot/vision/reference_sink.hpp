#pragma once
/// Where the vision node's references go. The CAN sender (CanReferenceSink: one Reference frame per
/// reference, docs/protocol.md) implements ReferenceSink; the node calls send() once per frame that produced
/// a pose estimate, and never for a bad frame (apart from the bounded search turn before the target is first
/// seen, vision_node.hpp): a missing reference is how the firmware learns that vision has no estimate (it
/// brakes once no usable reference has arrived for its reference timeout, 250 ms by default), so the node
/// must not fill the gap with an old or a made-up value.

#include <cstdint>
#include <functional>
#include <utility>

#include "diffbot/core/planner.hpp"
#include "diffbot/core/types.hpp"

namespace diffbot::vision {

struct ReferenceCommand {
  std::uint64_t frame = 0;            ///< index of the image pair
  double t = 0.0;                     ///< [s] time stamp of the image pair
  core::Twist<double> twist{};        ///< (v_r, omega_r) from the planner
  core::RelativePose<double> pose{};  ///< the estimate the twist came from (the frame may carry it)
  core::PlannerPhase phase = core::PlannerPhase::kCruise;
};

class ReferenceSink {
 public:
  virtual ~ReferenceSink() = default;
  /// Called from the node's thread, once per good frame, in frame order.
  virtual void send(const ReferenceCommand& reference) = 0;

 protected:
  ReferenceSink() = default;
  ReferenceSink(const ReferenceSink&) = delete;
  ReferenceSink& operator=(const ReferenceSink&) = delete;
};

/// Forwards to a callable (tests, the simulator, a logger).
class CallbackSink final : public ReferenceSink {
 public:
  explicit CallbackSink(std::function<void(const ReferenceCommand&)> fn) : fn_(std::move(fn)) {}
  void send(const ReferenceCommand& reference) override {
    if (fn_) fn_(reference);
  }

 private:
  std::function<void(const ReferenceCommand&)> fn_;
};

/// Drops everything (no bus attached yet).
class NullSink final : public ReferenceSink {
 public:
  void send(const ReferenceCommand&) override {}
};

}  // namespace diffbot::vision
