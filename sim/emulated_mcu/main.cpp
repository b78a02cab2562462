// The paper scenario closed-loop on the emulated Cortex-M4F (paper_rig.hpp): the firmware's control task in
// float32 with the software plant in double, 3000 ticks, with the Table-1 statistics printed on the
// semihosting console, one figure per line:
//
//   DIFFBOT figure <name> <value, 9 significant digits> <IEEE-754 bits of the double>
//
// With "bench" on the command line (QEMU -append bench, run under -icount shift=0) a probe reads the
// instruction counter inside the loop and the task, and the image prints instruction counts per stage:
//
//   DIFFBOT cost <stage> median <n> p99 <n> max <n> min <n> mean <n>      (instructions)
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>

#include "diffbot/board/instruction_counter.hpp"
#include "diffbot/board/text_format.hpp"
#include "exit_codes.hpp"
#include "paper_rig.hpp"
#include "semihosting.hpp"
#include "stage_timer.hpp"

namespace {

namespace board = diffbot::board;
namespace sim = diffbot::sim;
using sim::emulated::kTicks;

using Line = board::TextBuffer<160>;

void print_figure(const char* name, double value) {
  Line line;
  line.put("DIFFBOT figure ").put(name).put(' ').put_scientific(value, 9).put(' ').put_bits(value).put('\n');
  board::semihosting::write(line.c_str());
}

void print_count(const char* name, std::uint64_t value) {
  Line line;
  line.put("DIFFBOT count ").put(name).put(' ').put_u64(value).put('\n');
  board::semihosting::write(line.c_str());
}

using Samples = std::array<std::uint32_t, kTicks>;

// Per-tick samples of each stage, in SysTick counts. Static: 36 KiB is too much for the stack.
struct CostSamples {
  Samples controller{};
  Samples task_tick{};
  Samples loop_step{};
};

/// Statistics over the ticks that ran the stage (a tick with the motors off runs no controller step).
void print_cost(const char* stage, Samples& counts, std::uint32_t per_count, std::uint32_t overhead) {
  std::size_t n = 0;
  for (const auto c : counts) {
    if (c > overhead) counts[n++] = c - overhead;
  }
  if (n == 0) return;
  std::uint64_t sum = 0;
  for (std::size_t i = 0; i < n; ++i) sum += counts[i];
  std::sort(counts.begin(), counts.begin() + static_cast<std::ptrdiff_t>(n));
  const auto at = [&](std::size_t i) { return static_cast<std::uint64_t>(counts[i]) * per_count; };
  Line line;
  line.put("DIFFBOT cost ").put(stage);
  line.put(" median ").put_u64(at(n / 2)).put(" p99 ").put_u64(at(n * 99 / 100));
  line.put(" max ").put_u64(at(n - 1)).put(" min ").put_u64(at(0));
  line.put(" mean ").put_u64(sum * per_count / n).put('\n');
  board::semihosting::write(line.c_str());
}

// The semihosting command line is "<image path> <-append text>"; the path alone can be long.
std::array<char, 1024> g_cmdline{};

bool bench_requested() {
  if (!board::semihosting::command_line(g_cmdline.data(), g_cmdline.size())) return false;
  const char* args = std::strchr(g_cmdline.data(), ' ');
  return args != nullptr && std::strstr(args, "bench") != nullptr;
}

sim::emulated::PaperRig g_rig;
CostSamples g_costs;

/// The loop's and the task's stage probe: the stages of step k are complete when step k + 1 starts, and
/// at the very end.
struct CostProbe {
  board::emulated::StageTimer timer;
  board::emulated::StageCounts& counts;
  unsigned k = 0;
  void operator()(sim::LoopStage s) {
    timer(s);
    if (s != sim::LoopStage::kStepEnd) return;
    if (k < kTicks) {
      g_costs.controller[k] = counts.controller;
      g_costs.task_tick[k] = counts.task_tick;
      g_costs.loop_step[k] = counts.loop_step;
    }
    ++k;
  }
  void operator()(diffbot::app::TaskStage s) { timer(s); }
};

/// The run's figures, one DIFFBOT line each, as the host summary names them.
void print_figures(const sim::emulated::RigStatistics& stats) {
  const char* const axis_names[3][3] = {{"x_mean", "x_std", "x_rmse"},
                                        {"y_mean", "y_std", "y_rmse"},
                                        {"theta_mean", "theta_std", "theta_rmse"}};
  for (int a = 0; a < 3; ++a) {
    const sim::AxisStats s = stats.acc.axis(a);
    print_figure(axis_names[a][0], s.mean);
    print_figure(axis_names[a][1], s.std);
    print_figure(axis_names[a][2], s.rmse);
  }
  print_figure("saturation_fraction", stats.acc.saturation_fraction());
  print_figure("mean_abs_du", stats.acc.mean_abs_du());
  // As the host summary: the final pose is the state sampled on the last tick.
  print_figure("goal_error", (stats.last_pose.head<2>() - g_rig.goal.head<2>()).norm());
  print_figure("final_x", stats.last_pose(0));
  print_figure("final_y", stats.last_pose(1));
  print_figure("final_theta", stats.last_pose(2));
  const char* const id_names[7] = {"id_rms_1", "id_rms_2", "id_rms_3", "id_rms_4",
                                   "id_rms_5", "id_rms_6", "id_rms_7"};
  for (unsigned i = 0; i < 7; ++i) print_figure(id_names[i], stats.acc.identification_rms(i));
  print_count("ticks", stats.acc.ticks());
  print_count("clf_violations", stats.acc.clf_violations());
  print_count("invalid_ticks", stats.invalid_ticks);
  print_count("covariance_resets", g_rig.task.controller().identifier().covariance_resets());
  print_count("running", g_rig.task.status().supervisor.state == diffbot::protocol::NodeState::kRunning);
}

}  // namespace

int main() {
  const bool bench = bench_requested();
  board::InstructionCounter counter;
  counter.start();
  std::uint32_t per_count = 0;
  std::uint32_t overhead = 0;
  if (bench) {
    per_count = counter.calibrate();
    if (per_count == 0) return static_cast<int>(board::emulated::kExitNoCounter);
    const std::uint32_t a = counter.now();
    const std::uint32_t b = counter.now();
    overhead = board::InstructionCounter::elapsed(a, b);
  }
  if (!g_rig.configure()) return static_cast<int>(board::emulated::kExitBadConfig);

  board::semihosting::write("DIFFBOT begin paper-scenario scalar float32 plant double ticks 3000\n");
  sim::emulated::RigStatistics stats;
  board::emulated::StageCounts counts;
  const auto sink = [&](const sim::TickRecord& r, const sim::emulated::Task& task) { stats(r, task); };
  if (bench) {
    CostProbe probe{board::emulated::StageTimer(counter, counts), counts};
    sim::run_robot(g_rig.world, g_rig.task, g_rig.references, g_rig.bench, g_rig.schedule,
                   sim::emulated::NoDisturbance{}, sink, probe);
  } else {
    sim::run_robot(g_rig.world, g_rig.task, g_rig.references, g_rig.bench, g_rig.schedule,
                   sim::emulated::NoDisturbance{}, sink);
  }
  print_figures(stats);

  if (bench) {
    print_count("instructions_per_count", per_count);
    print_cost("controller_step", g_costs.controller, per_count, overhead);
    print_cost("task_tick", g_costs.task_tick, per_count, overhead);
    print_cost("loop_step_with_plant", g_costs.loop_step, per_count, overhead);
  }
  board::semihosting::write("DIFFBOT end ok\n");
  return static_cast<int>(board::emulated::kExitOk);
}
