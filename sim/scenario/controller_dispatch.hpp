#pragma once
/// From the scenario's controller.type to a controller class and its settings in the run's scalar, so every
/// run instantiates the control task (ControlTask<Bus, Motors, C>) around every controller from one place.
/// Every controller gets the scenario's T and supply limit, and the model-based ones the same nominal
/// parameters (controller.nominal.*).

#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "diffbot/core/baseline_defaults.hpp"
#include "diffbot/core/defaults.hpp"  // settings_cast.hpp needs the planner and reference types
#include "diffbot/core/settings_cast.hpp"
#include "scenario/scenario.hpp"

namespace diffbot::sim {

/// IONC's settings with the scenario's sampling time.
template <typename S>
[[nodiscard]] core::IoncSettings<S> ionc_settings(const Scenario& s) {
  core::IoncSettings<double> d = scenario_ionc(s);
  d.T = s.T;
  return core::cast_settings<S>(d);
}

template <typename S>
[[nodiscard]] core::NbcSettings<S> nbc_settings(const Scenario& s) {
  core::NbcSettings<double> d = s.nbc;
  d.T = s.T;
  d.u_max = s.ionc.u_max;
  return d.template cast<S>();
}

template <typename S>
[[nodiscard]] core::HosmSettings<S> hosm_settings(const Scenario& s) {
  core::HosmSettings<double> d = s.hosm;
  d.T = s.T;
  d.u_max = s.ionc.u_max;
  d.nominal = s.ionc.nominal;
  return d.template cast<S>();
}

template <typename S>
[[nodiscard]] core::PiKanayamaSettings<S> pi_settings(const Scenario& s) {
  core::PiKanayamaSettings<double> d = s.pi;
  d.T = s.T;
  d.u_max = s.ionc.u_max;
  d.nominal = s.ionc.nominal;
  return d.template cast<S>();
}

/// The scalar IONC's experiments (its run-time switches, docs/ionc_design.md "Experiment switches") run in:
/// every run is compiled once per controller class and scalar, so an experiment instantiation in float as
/// well would compile each run once more, for experiments nobody runs in float. A float scenario that asks
/// for one is refused (validate_scenario names the keys).
using IoncExperimentScalar = double;

/// The experiment switches' scenario keys, for the messages.
inline constexpr const char* kIoncExperimentKeys =
    "controller.feedforward, controller.look_ahead, controller.twist_ahead, controller.predict_to_actuation, "
    "controller.structure, controller.known_structure, controller.initial_weights, controller.input_gains = "
    "printed";

/// Calls f(std::type_identity<C>{}, settings) with the scenario's controller class C in scalar S and returns
/// what f returns.
template <typename S, typename F>
decltype(auto) dispatch_controller(const Scenario& s, F&& f) {
  switch (s.controller) {
    case ControllerType::kNbc:
      return f(std::type_identity<core::Nbc<S>>{}, nbc_settings<S>(s));
    case ControllerType::kHosm:
      return f(std::type_identity<core::Hosm<S>>{}, hosm_settings<S>(s));
    case ControllerType::kPi:
      return f(std::type_identity<core::PiKanayama<S>>{}, pi_settings<S>(s));
    case ControllerType::kIonc:
      break;
  }
  // The flashed instantiation unless the scenario asks for an experiment (controller.feedforward = false,
  // --ablation, ...): that runs the one that reads the switches at run time, in double only
  // (IoncExperimentScalar). In float the product's configure() refuses an experiment.
  const core::IoncSettings<S> is = ionc_settings<S>(s);
  if constexpr (std::is_same_v<S, IoncExperimentScalar>) {
    if (!core::ionc_product_switches(is))
      return f(std::type_identity<core::Ionc<S, core::IoncExperiment>>{}, is);
  }
  return f(std::type_identity<core::Ionc<S, core::IoncProduct>>{}, is);
}

/// EKF covariance resets of a controller that has neural units; 0 for the others.
template <typename C>
[[nodiscard]] unsigned controller_covariance_resets(const C& c) {
  if constexpr (requires { c.identifier().covariance_resets(); }) {
    return static_cast<unsigned>(c.identifier().covariance_resets());
  } else if constexpr (requires { c.covariance_resets(); }) {
    return static_cast<unsigned>(c.covariance_resets());
  } else {
    return 0u;
  }
}

/// The controller's kName ("ionc", "nbc", "hosm", "pi").
[[nodiscard]] const char* controller_name(ControllerType t);

/// The type named by kName; nullopt for an unknown name.
[[nodiscard]] std::optional<ControllerType> controller_from_name(const std::string& name);

/// Every controller, IONC first.
[[nodiscard]] std::vector<ControllerType> all_controllers();

}  // namespace diffbot::sim
