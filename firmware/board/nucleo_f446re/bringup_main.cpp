// The bring-up image: the board support with a stand-in task (bringup_task.hpp) instead of firmware/app.
// For checking a new board: clock, CAN wiring and bit rate, watchdog, LED, and the controller's cycle count
// on real silicon.
#include "board.hpp"
#include "bringup_task.hpp"

namespace {

diffbot::board::nucleo::BringupTask<diffbot::board::nucleo::CanBus> g_task(
    diffbot::board::nucleo::board().can);

}  // namespace

int main() {
  diffbot::board::nucleo::start_board();
  if (!g_task.configure()) diffbot::board::panic("controller configuration refused");
  diffbot::board::nucleo::run_control_loop(g_task);
}
