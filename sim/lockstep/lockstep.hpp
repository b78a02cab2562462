#pragma once
/// Lock-step mode of the robot's Linux processes: simulated time advances one control period at a time, only
/// when every process has done its share of the period, however slow the machine is (a run, its options and
/// its timeouts: docs/bench.md, "Lock-step and slow motion").
///
/// The driver emulator is the clock. Each step k it sends the wheel feedback and the SimTruthPose of the
/// plant at t = k T, integrates the plant to the controller's phase, waits for the controller's motor
/// command, applies it, waits for the vision node's acknowledgement of step k, and integrates the rest of the
/// period. The followers take the SimTruthPose stream as their clock (LockstepFollowerBus): the controller
/// ticks once per SimTruthPose (the frames that arrived before it are that period's input) and acknowledges
/// with the motor command it sends anyway; the vision node acknowledges by writing the frame's alive counter
/// into a FIFO (LockstepAckWriter, LockstepAckReader). No frame is added to the protocol. A follower that
/// stops acknowledging is waited for until it has been silent for the timeout, then counted absent until it
/// is heard from again. Host only (Linux).

#include <atomic>
#include <cstdint>
#include <deque>
#include <string>

#include <Eigen/Core>

#include "diffbot/hal/socketcan_bus.hpp"
#include "diffbot/protocol/e2e.hpp"
#include "diffbot/protocol/messages.hpp"

namespace diffbot::tools {

/// A follower's view of the bus: the CanBus the control task (or the vision node) uses, plus wait_step()
/// that reads up to the next SimTruthPose. Receive timestamps are the simulated time of the step in which
/// the frame arrived (first SimTruthPose seen = 0).
class LockstepFollowerBus {
 public:
  /// `step_us`: the SimTruthPose period (the emulator's feedback period, 10 ms). `deliver_truth`: receive()
  /// also returns the SimTruthPose frames (the vision node reads them; the control task has no use for them).
  LockstepFollowerBus(hal::SocketCanBus& bus, const protocol::NodeIds& ids, std::uint64_t step_us,
                      bool deliver_truth = false);

  /// Blocks until the next usable SimTruthPose (buffering every other frame for receive()); false once `stop`
  /// is set. Polls the stop flag every 100 ms.
  bool wait_step(const std::atomic<bool>& stop);
  [[nodiscard]] std::uint64_t now_us() const { return now_us_; }
  [[nodiscard]] const Eigen::Vector3d& truth_pose() const { return pose_; }
  /// Alive counter of the latest SimTruthPose (what the vision node acknowledges).
  [[nodiscard]] std::uint8_t truth_counter() const { return counter_; }
  [[nodiscard]] std::uint64_t steps() const { return steps_; }

  // CanBus
  hal::CanTxResult send(const hal::CanFrame& f) { return bus_.send(f); }
  bool receive(hal::CanRxFrame& rx);
  /// The caller's filters plus the SimTruthPose identifier, which wait_step() needs.
  bool set_filters(const hal::CanFilter* filters, std::size_t count);
  [[nodiscard]] hal::CanBusState state() const { return bus_.state(); }
  [[nodiscard]] hal::CanCounters counters() const { return bus_.counters(); }
  void recover() { bus_.recover(); }

 private:
  hal::SocketCanBus& bus_;
  protocol::NodeIds ids_;
  std::uint64_t step_us_;
  std::uint32_t truth_id_;
  bool deliver_truth_;
  protocol::E2eReceiver e2e_{};
  std::deque<hal::CanRxFrame> pending_;   ///< frames of the current step, handed out by receive()
  std::deque<hal::CanRxFrame> arriving_;  ///< frames read since the last SimTruthPose
  std::uint64_t now_us_ = 0;
  std::uint64_t steps_ = 0;
  Eigen::Vector3d pose_ = Eigen::Vector3d::Zero();
  std::uint8_t counter_ = 0;
};

static_assert(hal::CanBus<LockstepFollowerBus>);

/// The vision node's acknowledgement channel (a FIFO): the writer side.
class LockstepAckWriter {
 public:
  /// Opens an existing FIFO without blocking, whether or not the emulator has opened it yet; empty error on
  /// success.
  explicit LockstepAckWriter(const std::string& path);
  ~LockstepAckWriter();
  LockstepAckWriter(const LockstepAckWriter&) = delete;
  LockstepAckWriter& operator=(const LockstepAckWriter&) = delete;
  [[nodiscard]] const std::string& error() const { return error_; }
  /// Acknowledges the step whose SimTruthPose carried `counter`.
  void ack(std::uint8_t counter);

 private:
  int fd_ = -1;
  std::string error_;
};

/// The emulator's side of the FIFO (created if missing, opened read-write so writers may come and go).
class LockstepAckReader {
 public:
  explicit LockstepAckReader(const std::string& path);
  ~LockstepAckReader();
  LockstepAckReader(const LockstepAckReader&) = delete;
  LockstepAckReader& operator=(const LockstepAckReader&) = delete;
  [[nodiscard]] const std::string& error() const { return error_; }
  /// Waits for the acknowledgement of `counter`, skipping older ones, until the writer has been silent for
  /// `silence_ms`. `present` false: returns at once unless an acknowledgement is already there (a writer that
  /// is catching up makes itself present again with any acknowledgement). True when `counter` came.
  bool wait(std::uint8_t counter, int silence_ms, bool present);

 private:
  int fd_ = -1;
  std::string error_;
};

}  // namespace diffbot::tools
