#pragma once
/// Tuned defaults of the baseline controllers the paper's Table 1 compares IONC with (NBC, HOSM) and of the
/// classical PI/Kanayama cascade. Each was tuned on the nominal plant only, by the same procedure and budget
/// (docs/controller_comparison.md); none knows a perturbed parameter. The model-based ones (HOSM, PI) get the
/// same nominal parameters IONC's fixed weights come from.

#include "diffbot/core/controller.hpp"
#include "diffbot/core/hosm.hpp"
#include "diffbot/core/nbc.hpp"
#include "diffbot/core/pi_kanayama.hpp"

namespace diffbot::core {

template <typename S>
[[nodiscard]] NbcSettings<S> default_nbc_settings() {
  NbcSettings<S> s;
  s.k1 = Vec3<S>::Constant(S(0.2828));
  s.ekf_pose.p0 = S(14.14);
  s.ekf_wheel.p0 = S(0.07071);
  s.ekf_current.p0 = S(0.007071);
  return s;
}

template <typename S>
[[nodiscard]] HosmSettings<S> default_hosm_settings() {
  HosmSettings<S> s;
  s.lambda = S(56.57);
  s.k_lateral = S(707.1);
  s.wheel_bound = S(14.14);
  s.current_bound = S(100);
  return s;
}

template <typename S>
[[nodiscard]] PiKanayamaSettings<S> default_pi_settings() {
  PiKanayamaSettings<S> s;
  s.lambda = S(0.03);
  s.k_x = S(10);
  s.k_theta = S(56.57);
  s.k_y = S(800);
  return s;
}

static_assert(TrackingController<Nbc<float>> && TrackingController<Nbc<double>>);
static_assert(TrackingController<Hosm<float>> && TrackingController<Hosm<double>>);
static_assert(TrackingController<PiKanayama<float>> && TrackingController<PiKanayama<double>>);

}  // namespace diffbot::core
