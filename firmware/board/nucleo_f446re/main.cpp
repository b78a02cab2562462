// The board image: the real control task (firmware/app) on NUCLEO-F446RE's bxCAN, with the motor driver of
// the native protocol on the same bus, released at 100 Hz. The default configuration runs the synchronous
// cycle: the Sync at each release, the computation once both wheels answered it or at the deadline.
#include "board.hpp"
#include "diffbot/app/control_task.hpp"
#include "diffbot/app/native_drives.hpp"

namespace {

namespace nucleo = diffbot::board::nucleo;
using Drives = diffbot::app::NativeDrives<nucleo::CanBus>;
using Task = diffbot::app::ControlTask<nucleo::CanBus, Drives>;

// The drives only keep the bus's address here, so the order of static construction does not matter.
Drives g_drives(nucleo::board().can);
Task g_task;
diffbot::board::BoundTask<Task, nucleo::CanBus, Drives> g_bound(g_task, nucleo::board().can, g_drives);

}  // namespace

int main() {
  nucleo::start_board();
  const diffbot::app::TaskConfig<> config{};
  if (!g_drives.configure(config.ids, config.e2e) || !g_task.configure(config))
    diffbot::board::panic("task configuration refused");
  nucleo::run_control_loop(g_bound);
}
