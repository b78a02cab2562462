// The board image: the real control task (firmware/app) on NUCLEO-F446RE's bxCAN, with the two wheel drives
// on the same bus behind the drive seam (app/drive_link.hpp), released at 100 Hz. The build option
// DIFFBOT_NUCLEO_DRIVE (native | vesc) picks the one link the image holds and the task is instantiated with
// (docs/drives.md): no protocol switch in the tick. Native drives run the synchronous cycle: the Sync at each
// release, the computation once both wheels answered it or at the deadline. VESCs send on their own timers:
// the task ticks at the release. The robot is the build's profile (DIFFBOT_ROBOT, docs/firmware.md),
// completed and range-checked at compile time by the firmware's own functions (the host's rules) and turned
// into the task's and the drives' configuration by app::board_config (task_profile.hpp).
#include "board.hpp"
#include "diffbot/app/control_task.hpp"
#include "diffbot/app/drive_link.hpp"
#include "diffbot/app/task_profile.hpp"
#include "diffbot/robot/build_profile.hpp"

#include <type_traits>

#ifndef DIFFBOT_NUCLEO_DRIVE_VESC
#define DIFFBOT_NUCLEO_DRIVE_VESC 0
#endif

namespace {

namespace nucleo = diffbot::board::nucleo;
namespace app = diffbot::app;
constexpr bool kVesc = DIFFBOT_NUCLEO_DRIVE_VESC != 0;
constexpr app::DriveProtocol kProtocol = kVesc ? app::DriveProtocol::kVesc : app::DriveProtocol::kNative;
using Drives = std::conditional_t<kVesc, app::VescDrives<nucleo::CanBus>, app::NativeDrives<nucleo::CanBus>>;
using Task = app::ControlTask<nucleo::CanBus, Drives>;

// The drives only keep the bus's address here, so the order of static construction does not matter.
Drives g_drives(nucleo::board().can);
Task g_task;
diffbot::board::BoundTask<Task, nucleo::CanBus, Drives> g_bound(g_task, nucleo::board().can, g_drives);

}  // namespace

int main() {
  nucleo::start_board();
  static_assert(Drives::kSyncs == app::drive_protocol_syncs(kProtocol));
  const app::BoardConfig<float> config = app::board_config(diffbot::robot::kRobot<float>, kProtocol);
  if (!app::configure_drive_link(g_drives, config.link) || !g_task.configure(config.task))
    diffbot::board::panic("task configuration refused");
  nucleo::run_control_loop(g_bound);
}
