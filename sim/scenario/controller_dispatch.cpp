#include "scenario/controller_dispatch.hpp"

namespace diffbot::sim {

const char* controller_name(ControllerType t) {
  Scenario s;
  s.controller = t;
  return dispatch_controller<double>(
      s, []<class C>(std::type_identity<C>, const typename C::Settings&) { return C::kName; });
}

std::optional<ControllerType> controller_from_name(const std::string& name) {
  for (ControllerType t : all_controllers()) {
    if (name == controller_name(t)) return t;
  }
  return std::nullopt;
}

std::vector<ControllerType> all_controllers() {
  return {ControllerType::kIonc, ControllerType::kNbc, ControllerType::kHosm, ControllerType::kPi};
}

}  // namespace diffbot::sim
