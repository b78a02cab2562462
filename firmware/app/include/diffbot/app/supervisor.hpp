#pragma once
/// The supervisor state machine of the control task as a pure transition function.
///
///   boot -> idle -> running <-> fault,  any -> estop
///
/// Faults latch until a clear-faults command, and a clear is refused while the condition persists. A
/// reference timeout alone keeps the controller driving the wheels to rest (active brake); every other fault
/// turns the motors off. Clearing a brake-only fault resumes running; clearing any other fault returns to
/// idle, so the next enable resets the controller. E-stop turns the motors off and is left only by a clear.
/// O(1), no allocation, pure.

#include <cstdint>

#include "diffbot/protocol/messages.hpp"

namespace diffbot::app {

/// The states are the heartbeat's.
using State = protocol::NodeState;

/// The fault bits the supervisor latches are the heartbeat's (protocol::FaultBit); the task adds the
/// informational ones (invalid frames, bus-off, saturation, ...) that do not change the state.
inline constexpr std::uint32_t kFaultNone = 0;
inline constexpr std::uint32_t kFaultReferenceTimeout = protocol::kFaultReferenceTimeout;  ///< active brake
inline constexpr std::uint32_t kFaultFeedbackTimeout = protocol::kFaultFeedbackTimeout;    ///< motors off
inline constexpr std::uint32_t kFaultControllerInvalid = protocol::kFaultNonFinite;        ///< motors off
inline constexpr std::uint32_t kFaultDriver = protocol::kFaultDriver;                      ///< motors off
inline constexpr std::uint32_t kFaultEstop = protocol::kFaultEstop;                        ///< motors off
inline constexpr std::uint32_t kFaultOverrun = protocol::kFaultTaskOverrun;                ///< motors off
inline constexpr std::uint32_t kFaultDivergence = protocol::kFaultDivergence;              ///< motors off

/// Faults that only brake; every other bit turns the motors off.
inline constexpr std::uint32_t kBrakeOnlyFaults = kFaultReferenceTimeout;

enum class Command : std::uint8_t { kNone = 0, kEnable = 1, kDisable = 2, kClearFaults = 3, kEstop = 4 };

/// What the motors do in a state.
enum class Actuation : std::uint8_t {
  kOff,    ///< 0 V, driver disabled
  kBrake,  ///< controller tracks a zero twist: the wheels are driven to rest
  kTrack,  ///< controller tracks the reference
};

struct SupervisorInputs {
  Command command = Command::kNone;  ///< at most one command per tick (the latest valid one)
  bool reference_fresh = false;      ///< a valid reference arrived within the reference timeout
  bool feedback_fresh = false;       ///< valid feedback of both wheels arrived within the feedback timeout
  bool driver_fault = false;         ///< the driver reports a fault in its feedback
  bool controller_valid = true;      ///< last controller step accepted its input
  bool overrun = false;
  bool diverged = false;  ///< the divergence monitor tripped this tick (DivergenceMonitor)
};

struct SupervisorState {
  State state = State::kBoot;
  std::uint32_t faults = kFaultNone;  ///< latched fault bits
};

struct SupervisorResult {
  SupervisorState next{};
  bool reset_controller = false;  ///< entering running from idle: the controller starts from its reset state
  bool command_refused = false;   ///< a command that the state did not allow (counted by the task)
};

/// Active fault conditions this tick, as fault bits.
[[nodiscard]] constexpr std::uint32_t active_conditions(const SupervisorInputs& in, bool tracking) {
  std::uint32_t f = kFaultNone;
  if (tracking && !in.reference_fresh) f |= kFaultReferenceTimeout;
  if (tracking && !in.feedback_fresh) f |= kFaultFeedbackTimeout;
  if (tracking && in.driver_fault) f |= kFaultDriver;
  if (tracking && !in.controller_valid) f |= kFaultControllerInvalid;
  if (tracking && in.overrun) f |= kFaultOverrun;
  if (tracking && in.diverged) f |= kFaultDivergence;
  return f;
}

[[nodiscard]] constexpr SupervisorResult supervise(const SupervisorState& s, const SupervisorInputs& in) {
  SupervisorResult r;
  r.next = s;
  if (in.command == Command::kEstop) {
    r.next.state = State::kEstop;
    r.next.faults |= kFaultEstop;
    return r;
  }
  switch (s.state) {
    case State::kBoot:
      r.next.state = State::kIdle;
      if (in.command != Command::kNone) r.command_refused = true;
      break;
    case State::kIdle:
      if (in.command == Command::kEnable) {
        if (in.feedback_fresh && !in.driver_fault) {
          r.next.state = State::kRunning;
          r.reset_controller = true;
        } else {
          r.command_refused = true;  // nothing to control yet
        }
      } else if (in.command == Command::kClearFaults) {
        r.next.faults = kFaultNone;
      } else if (in.command != Command::kNone && in.command != Command::kDisable) {
        r.command_refused = true;
      }
      break;
    case State::kRunning: {
      if (in.command == Command::kDisable) {
        r.next.state = State::kIdle;
        break;
      }
      if (in.command == Command::kEnable || in.command == Command::kClearFaults) {
        // already running; nothing to clear
      }
      const std::uint32_t active = active_conditions(in, true);
      if (active != kFaultNone) {
        r.next.state = State::kFault;
        r.next.faults |= active;
      }
      break;
    }
    case State::kFault: {
      // Conditions keep latching while the fault lasts (e.g. feedback lost during a brake).
      const std::uint32_t active = active_conditions(in, true);
      r.next.faults |= active & ~kFaultReferenceTimeout;
      if (in.command == Command::kDisable) {
        r.next.state = State::kIdle;
      } else if (in.command == Command::kClearFaults) {
        if (active != kFaultNone) {
          r.command_refused = true;  // the condition persists
        } else if ((r.next.faults & ~kBrakeOnlyFaults) == 0) {
          r.next = SupervisorState{State::kRunning, kFaultNone};
        } else {
          r.next = SupervisorState{State::kIdle, kFaultNone};
        }
      } else if (in.command == Command::kEnable) {
        r.command_refused = true;
      }
      break;
    }
    case State::kEstop:
      if (in.command == Command::kClearFaults) {
        r.next = SupervisorState{State::kIdle, kFaultNone};
      } else if (in.command != Command::kNone) {
        r.command_refused = true;
      }
      break;
  }
  return r;
}

[[nodiscard]] constexpr Actuation actuation(const SupervisorState& s) {
  switch (s.state) {
    case State::kRunning:
      return Actuation::kTrack;
    case State::kFault:
      return (s.faults & ~kBrakeOnlyFaults) == 0 ? Actuation::kBrake : Actuation::kOff;
    default:
      return Actuation::kOff;
  }
}

}  // namespace diffbot::app
