// Explicit instantiations of the header-only controller core in float32: every member function is compiled
// for the Cortex-M4F with -Wconversion -Wdouble-promotion -Werror, whether or not an image calls it.
#include "diffbot/core/baseline_defaults.hpp"
#include "diffbot/core/defaults.hpp"
#include "diffbot/core/pose_planner.hpp"
#include "diffbot/core/profile_block.hpp"
#include "diffbot/core/profile_config.hpp"
#include "diffbot/core/settings_cast.hpp"

namespace diffbot::core {

template class EkfNeuron<float, kPoseRegressors>;
template class EkfNeuron<float, kDriveRegressors>;
template class Rhonn<float>;
template class Rhonn<float, false>;
template class Ionc<float, IoncProduct>;
template class Ionc<float, IoncExperiment>;
template class ReferenceGenerator<float>;
template class KinematicPlanner<float>;
template class PosePlanner<float>;
template class SelectedPlanner<float>;
// The baselines of Table 1 (nbc.hpp, hosm.hpp, pi_kanayama.hpp), so they too build for the board.
template class Nbc<float>;
template class Hosm<float>;
template class PiKanayama<float>;

template IoncSettings<float> default_ionc_settings<float>();
template IoncSettings<float> effective_ionc_settings<float>(const IoncSettings<float>&);
template PlannerSettings<float> default_planner_settings<float>();
template TwistLimits<float> default_twist_limits<float>();
template NbcSettings<float> default_nbc_settings<float>();
template HosmSettings<float> default_hosm_settings<float>();
template PiKanayamaSettings<float> default_pi_settings<float>();
template IoncSettings<float> cast_settings<float, double>(const IoncSettings<double>&);
template PlannerSettings<float> cast_settings<float, double>(const PlannerSettings<double>&);
template TwistLimits<float> cast_settings<float, double>(const TwistLimits<double>&);

// The robot profile's completion and configuration (the board's build-time profile runs them at compile
// time, the host's reader at run time) and its stored block.
template RobotProfile<float> complete_profile<float>(const GivenProfile&);
template ProfileField first_invalid_field<float>(const RobotProfile<float>&);
template void configure_controller<float>(IoncSettings<float>&, const RobotProfile<float>&);
template void configure_limits<float>(TwistLimits<float>&, const RobotProfile<float>&);

}  // namespace diffbot::core
