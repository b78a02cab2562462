// Instantiates the control task with the drive seam (native and VESC links), around IONC and around each
// baseline of Table 1, against a minimal bus with the firmware's warning set, so every host build proves the
// task compiles under the rules the MCU build enforces.

#include "diffbot/app/control_task.hpp"
#include "diffbot/app/drive_link.hpp"
#include "diffbot/core/baseline_defaults.hpp"

namespace diffbot::app {
namespace {

class NullBus final {
 public:
  hal::CanTxResult send(const hal::CanFrame&) { return hal::CanTxResult::kQueued; }
  bool receive(hal::CanRxFrame&) { return false; }
  bool set_filters(const hal::CanFilter*, std::size_t count) { return count <= hal::kMaxCanFilters; }
  [[nodiscard]] hal::CanBusState state() const { return hal::CanBusState::kErrorActive; }
  [[nodiscard]] hal::CanCounters counters() const { return {}; }
  void recover() {}
};
static_assert(hal::CanBus<NullBus>);

}  // namespace

using Drives = DriveLink<NullBus>;
static_assert(hal::CanMotorIo<NativeDrives<NullBus>>);
static_assert(hal::CanMotorIo<VescDrives<NullBus>>);
static_assert(hal::CanMotorIo<Drives>);

template class NativeDrives<NullBus>;
template class VescDrives<NullBus>;
template class DriveLink<NullBus>;
template class ControlTask<NullBus, Drives>;
template class ControlTask<NullBus, Drives, core::Nbc<float>>;
template class ControlTask<NullBus, Drives, core::Hosm<float>>;
template class ControlTask<NullBus, Drives, core::PiKanayama<float>>;

}  // namespace diffbot::app
