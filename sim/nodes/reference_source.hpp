#pragma once
/// The companion computer's reference stream as a CAN node: the planner planner.type names (the paper's
/// (47)-(52) or the pose planner, pose_planner.hpp) fed by a
/// relative pose (the true pose in the simulator; the vision pipeline later), sent as Reference frames at a
/// fixed rate. It can be told to stop sending (a dead sender) or to send nothing while it has no estimate.
/// Host code.

#include <cstdint>
#include <optional>

#include "diffbot/core/pose_planner.hpp"
#include "diffbot/core/types.hpp"
#include "diffbot/hal/can.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::sim {

struct ReferenceSourceConfig {
  protocol::NodeIds ids{};
  std::uint32_t period_us = 10000;  ///< every control period
  core::PlannerSettings<double> planner{};
};

template <hal::CanBus Bus>
class ReferenceSource {
 public:
  explicit ReferenceSource(const ReferenceSourceConfig& c) : config_(c) {}

  /// Sends one reference if due. `estimate` empty: no estimate this frame, so nothing is sent.
  void poll(Bus& bus, std::uint64_t now_us, const std::optional<core::RelativePose<double>>& estimate) {
    if (now_us < next_us_) return;
    next_us_ += config_.period_us;
    if (!estimate) {
      ++skipped_;
      return;
    }
    last_ = planner_.update(*estimate, config_.planner);
    const protocol::Reference m{static_cast<float>(last_.twist.v), static_cast<float>(last_.twist.omega)};
    hal::CanFrame f;
    if (protocol::encode(m, counter_.next(), config_.ids, f) == protocol::EncodeStatus::kOk &&
        bus.send(f) == hal::CanTxResult::kQueued) {
      ++sent_;
    }
  }

  [[nodiscard]] const core::PlannerOutput<double>& last() const { return last_; }
  [[nodiscard]] std::uint32_t sent() const { return sent_; }
  [[nodiscard]] std::uint32_t skipped() const { return skipped_; }

 private:
  ReferenceSourceConfig config_;
  core::SelectedPlanner<double> planner_{};
  core::PlannerOutput<double> last_{};
  protocol::AliveCounter counter_{};
  std::uint64_t next_us_ = 0;
  std::uint32_t sent_ = 0;
  std::uint32_t skipped_ = 0;
};

/// What a reference node did since the previous call.
struct ReferencePoll {
  bool frame = false;     ///< a camera frame was processed
  bool estimate = false;  ///< ... and gave a pose estimate (a reference went out)
};

/// The companion computer fed by the true pose: the planner on the goal-relative pose, sent as Reference
/// frames at a fixed rate (ReferenceSource).
template <hal::CanBus Bus>
class TruthReferences {
 public:
  TruthReferences(const ReferenceSourceConfig& c, const core::Vec3<double>& goal) : source_(c), goal_(goal) {}
  ReferencePoll poll(Bus& bus, std::uint64_t now_us, const core::Vec3<double>& true_pose) {
    source_.poll(bus, now_us, core::relative_pose<double>(goal_, true_pose));
    return {};
  }
  [[nodiscard]] const ReferenceSource<Bus>& source() const { return source_; }

 private:
  ReferenceSource<Bus> source_;
  core::Vec3<double> goal_;
};

}  // namespace diffbot::sim
