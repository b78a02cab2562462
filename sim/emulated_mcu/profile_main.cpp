// Profiling image (not a test): what the controller step spends its instructions on. Counts the libm calls
// per controller step through --wrap'ed expf/sinf/cosf/sincosf/remainderf/sqrtf, and measures the cost of
// one call of each on the emulated Cortex-M4F. Built with -fmath-errno so the compiler keeps the calls in
// program order around the stage hooks (with -fno-math-errno they are const and may move). Run under
// -icount shift=0:
//   DIFFBOT libm <function> calls_per_step <n> instructions_per_call <n>
#include <array>
#include <cmath>
#include <cstdint>

#include "diffbot/board/instruction_counter.hpp"
#include "diffbot/board/text_format.hpp"
#include "libm_counters.hpp"
#include "paper_rig.hpp"
#include "semihosting.hpp"
#include "stage_timer.hpp"

namespace {

namespace board = diffbot::board;

enum Function : unsigned { kExp, kSin, kCos, kSincos, kRemainder, kSqrt, kFunctions };
static_assert(kFunctions == kLibmFunctions);
constexpr std::array<const char*, kFunctions> kNames = {"expf",    "sinf",       "cosf",
                                                        "sincosf", "remainderf", "sqrtf"};

std::array<std::uint32_t, kFunctions> g_at_start{};
std::array<std::uint64_t, kFunctions> g_in_controller{};

void stage_hook(int boundary) {
  if (boundary == 0) {
    for (unsigned i = 0; i < kFunctions; ++i) g_at_start[i] = diffbot_libm_calls[i];
  } else {
    for (unsigned i = 0; i < kFunctions; ++i) g_in_controller[i] += diffbot_libm_calls[i] - g_at_start[i];
  }
}

diffbot::sim::emulated::PaperRig g_rig;

}  // namespace

extern "C" {
float __real_expf(float);
float __real_sinf(float);
float __real_cosf(float);
void __real_sincosf(float, float*, float*);
float __real_remainderf(float, float);
float __real_sqrtf(float);
}

namespace {

/// Instructions per call of each counted libm function, averaged over 1000 arguments spread like the
/// controller's.
std::array<std::uint64_t, kFunctions> libm_costs(board::InstructionCounter& counter,
                                                 std::uint32_t per_count) {
  std::array<std::uint64_t, kFunctions> per_call{};
  constexpr unsigned kCalls = 1000;
  volatile float sink = 0.0f;
  for (unsigned f = 0; f < kFunctions; ++f) {
    const std::uint32_t a = counter.now();
    for (unsigned i = 0; i < kCalls; ++i) {
      const float x = -3.0f + 6.0f * static_cast<float>(i) / static_cast<float>(kCalls);
      float s = 0.0f;
      float c = 0.0f;
      switch (f) {
        case kExp:
          sink = __real_expf(x);
          break;
        case kSin:
          sink = __real_sinf(x);
          break;
        case kCos:
          sink = __real_cosf(x);
          break;
        case kSincos:
          __real_sincosf(x, &s, &c);
          sink = s + c;
          break;
        case kRemainder:
          sink = __real_remainderf(x, 6.28318531f);
          break;
        default:
          sink = __real_sqrtf(x + 3.0f);
          break;
      }
    }
    per_call[f] =
        static_cast<std::uint64_t>(board::InstructionCounter::elapsed(a, counter.now())) * per_count / kCalls;
  }
  (void)sink;
  return per_call;
}

}  // namespace

int main() {
  board::InstructionCounter counter;
  counter.start();
  const std::uint32_t per_count = counter.calibrate();
  if (per_count == 0) return 6;

  const std::array<std::uint64_t, kFunctions> per_call = libm_costs(counter, per_count);

  if (!g_rig.configure()) return 2;
  constexpr unsigned kTicks = diffbot::sim::emulated::kTicks;
  std::uint64_t controller_counts = 0;
  board::emulated::StageCounts counts;
  struct Probe {
    board::emulated::StageTimer timer;
    board::emulated::StageCounts& counts;
    std::uint64_t& total;
    void operator()(diffbot::sim::LoopStage s) {
      timer(s);
      if (s == diffbot::sim::LoopStage::kStepEnd) total += counts.controller;
    }
    void operator()(diffbot::app::TaskStage s) { timer(s); }
  } probe{board::emulated::StageTimer(counter, counts, stage_hook), counts, controller_counts};
  diffbot_libm_counting = true;
  diffbot::sim::run_robot(
      g_rig.world, g_rig.task, g_rig.references, g_rig.bench, g_rig.schedule,
      diffbot::sim::emulated::NoDisturbance{},
      [](const diffbot::sim::TickRecord&, const diffbot::sim::emulated::Task&) {}, probe);
  diffbot_libm_counting = false;

  board::TextBuffer<160> line;
  line.put("DIFFBOT profile controller_step mean_instructions ")
      .put_u64(controller_counts * per_count / kTicks)
      .put('\n');
  board::semihosting::write(line.c_str());
  std::uint64_t libm_total = 0;
  for (unsigned f = 0; f < kFunctions; ++f) {
    const std::uint64_t calls_x100 = g_in_controller[f] * 100u / kTicks;
    libm_total += g_in_controller[f] * per_call[f];
    line.clear();
    line.put("DIFFBOT libm ").put(kNames[f]).put(" calls_per_step_x100 ").put_u64(calls_x100);
    line.put(" instructions_per_call ").put_u64(per_call[f]).put('\n');
    board::semihosting::write(line.c_str());
  }
  line.clear();
  line.put("DIFFBOT profile libm_instructions_per_step ").put_u64(libm_total / kTicks).put('\n');
  board::semihosting::write(line.c_str());
  return 0;
}
