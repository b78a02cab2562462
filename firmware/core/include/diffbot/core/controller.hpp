#pragma once
/// What every tracking controller of the core offers, so the control task, the simulator and the
/// comparison tools take any of them: IONC (ionc.hpp) and the baselines the paper compares it with.
///
/// A controller reads the measured state, the reference window and the reference twist (IoncInput) and
/// returns the voltages with its diagnostics (IoncOutput; fields a controller does not compute stay zero).
/// Its Settings carry at least the sampling time T and the supply limit u_max.

#include <concepts>

#include "diffbot/core/ionc.hpp"

namespace diffbot::core {

template <class C>
concept TrackingController = requires(C& c, const typename C::Settings& s,
                                      const IoncInput<typename C::Scalar>& in) {
  typename C::Scalar;
  typename C::Settings;
  { c.configure(s) } -> std::same_as<bool>;
  { c.reset() } -> std::same_as<void>;
  { c.step(in) } -> std::same_as<IoncOutput<typename C::Scalar>>;
  { s.T } -> std::convertible_to<typename C::Scalar>;
  { s.u_max } -> std::convertible_to<typename C::Scalar>;
  { C::kName } -> std::convertible_to<const char*>;
};

static_assert(TrackingController<Ionc<float>>);
static_assert(TrackingController<Ionc<double>>);

}  // namespace diffbot::core
