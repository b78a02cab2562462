// Explicit instantiations of the baseline controllers in float32 (the board) and double, compiled with the
// firmware warning set: every member function must build under -Wconversion -Wdouble-promotion -Werror
// without exceptions or RTTI. The control task around each: firmware/app/src/control_task_instance.cpp.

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
