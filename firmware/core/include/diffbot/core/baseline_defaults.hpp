#pragma once
/// Tuned defaults of the baseline controllers the paper's Table 1 compares IONC with (NBC, HOSM) and of the
/// classical PI/Kanayama cascade. Each was tuned on the nominal plant only, by the same procedure and budget
/// (docs/controllers.md); none knows a perturbed parameter. The model-based ones (HOSM, PI) get the same
/// nominal parameters IONC's fixed weights come from.

#include "diffbot/core/controller.hpp"
#include "diffbot/core/hosm.hpp"
#include "diffbot/core/nbc.hpp"
#include "diffbot/core/pi_kanayama.hpp"

namespace diffbot::core {

template <typename S>
[[nodiscard]] NbcSettings<S> default_nbc_settings() {
  return NbcSettings<S>{};
}

template <typename S>
[[nodiscard]] HosmSettings<S> default_hosm_settings() {
  return HosmSettings<S>{};
}

template <typename S>
[[nodiscard]] PiKanayamaSettings<S> default_pi_settings() {
  return PiKanayamaSettings<S>{};
}

static_assert(TrackingController<Nbc<float>> && TrackingController<Nbc<double>>);
static_assert(TrackingController<Hosm<float>> && TrackingController<Hosm<double>>);
static_assert(TrackingController<PiKanayama<float>> && TrackingController<PiKanayama<double>>);

}  // namespace diffbot::core
