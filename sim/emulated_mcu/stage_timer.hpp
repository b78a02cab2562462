#pragma once
/// Instruction counts of the stages of one step of the robot loop (runner/robot_loop.hpp), read from the
/// SysTick instruction counter by a probe the loop and the control task call, so the figures are those of
/// the very code under test: the controller step (Controller::step), the whole task tick (read -> update ->
/// write, the controller included) and the whole loop step (with the truth-fed reference node, the bench
/// node and the double-precision plant). O(1), no allocation.

#include <cstdint>

#include "diffbot/app/control_task.hpp"
#include "diffbot/board/instruction_counter.hpp"
#include "runner/robot_loop.hpp"

namespace diffbot::board::emulated {

/// SysTick counts spent in each stage of one loop step.
struct StageCounts {
  std::uint32_t controller = 0;  ///< Controller::step: identifier, EKF, block control, law (33)
  std::uint32_t task_tick = 0;   ///< ControlTask::tick: what the board runs per period
  std::uint32_t loop_step = 0;   ///< everything, the plant included
};

/// Called at the controller step's start (0) and end (1): the profiling image snapshots its call counters.
using StageHook = void (*)(int boundary);

class StageTimer {
 public:
  StageTimer(const InstructionCounter& counter, StageCounts& counts, StageHook hook = nullptr)
      : counter_(counter), counts_(counts), hook_(hook) {}

  void operator()(sim::LoopStage stage) {
    switch (stage) {
      case sim::LoopStage::kStepStart:
        counts_ = StageCounts{};
        step_start_ = counter_.now();
        break;
      case sim::LoopStage::kTickStart:
        tick_start_ = counter_.now();
        break;
      case sim::LoopStage::kTickEnd:
        counts_.task_tick = InstructionCounter::elapsed(tick_start_, counter_.now());
        break;
      case sim::LoopStage::kStepEnd:
        counts_.loop_step = InstructionCounter::elapsed(step_start_, counter_.now());
        break;
    }
  }

  void operator()(app::TaskStage stage) {
    if (stage == app::TaskStage::kControllerStart) {
      if (hook_ != nullptr) hook_(0);
      controller_start_ = counter_.now();
    } else {
      counts_.controller = InstructionCounter::elapsed(controller_start_, counter_.now());
      if (hook_ != nullptr) hook_(1);
    }
  }

 private:
  const InstructionCounter& counter_;
  StageCounts& counts_;
  StageHook hook_;
  std::uint32_t step_start_ = 0, tick_start_ = 0, controller_start_ = 0;
};

}  // namespace diffbot::board::emulated
