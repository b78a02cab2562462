// Explicit instantiations of the baseline controllers and of the control task around each, in float32 (the
// board) and double, compiled with the firmware warning set: every member function must build under
// -Wconversion -Wdouble-promotion -Werror without exceptions or RTTI.

#include "diffbot/app/control_task.hpp"
#include "diffbot/core/baseline_defaults.hpp"

namespace diffbot::core {

template class HighOrderUnit<float, kNbcPoseTerms>;
template class HighOrderUnit<float, kNbcWheelTerms>;
template class HighOrderUnit<float, kNbcCurrentTerms>;
template class SuperTwisting<float>;
template class Nbc<float>;
template class Hosm<float>;
template class PiKanayama<float>;
template class Nbc<double>;
template class Hosm<double>;
template class PiKanayama<double>;

template NbcSettings<float> default_nbc_settings<float>();
template HosmSettings<float> default_hosm_settings<float>();
template PiKanayamaSettings<float> default_pi_settings<float>();
template NbcSettings<float> NbcSettings<double>::cast<float>() const;
template HosmSettings<float> HosmSettings<double>::cast<float>() const;
template PiKanayamaSettings<float> PiKanayamaSettings<double>::cast<float>() const;

}  // namespace diffbot::core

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

template class ControlTask<NullBus, core::Nbc<float>>;
template class ControlTask<NullBus, core::Hosm<float>>;
template class ControlTask<NullBus, core::PiKanayama<float>>;

}  // namespace diffbot::app
