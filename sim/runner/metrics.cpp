#include "runner/metrics.hpp"

#include <algorithm>

#include "diffbot/core/math.hpp"

namespace diffbot::sim {

void SummaryBuilder::add(const TickRecord& r) {
  acc_.add(r.t, r.plant.segment<3>(0), r.reference, r.u, r.saturated, r.identification_error, r.clf_valid,
           r.clf_margin);
  for (int a = 0; a < 3; ++a) {
    const double e = r.measured_pose(a) - r.reference(a);
    seen_[static_cast<unsigned>(a)].add(a == 2 ? core::wrap_angle(e) : e);
  }
  if (!r.valid) ++invalid_ticks_;
  if (r.late) ++late_ticks_;
  if (!r.measured) ++unmeasured_ticks_;
  const double age = r.feedback_age_us;
  if (acc_.ticks() == 1 || age < age_min_) age_min_ = age;
  if (age > age_max_) age_max_ = age;
  const auto bin = static_cast<unsigned>(age / 100.0);
  ++age_bins_[bin < kAgeBins ? bin : kAgeBins - 1];
  last_pose_ = r.plant.segment<3>(0);
}

RunSummary SummaryBuilder::finish(const Eigen::Vector3d& goal, unsigned covariance_resets) const {
  RunSummary s;
  for (int a = 0; a < 3; ++a) {
    s.tracking[static_cast<unsigned>(a)] = acc_.axis(a);
    s.seen[static_cast<unsigned>(a)] = seen_[static_cast<unsigned>(a)].stats();
  }
  s.saturation_fraction = acc_.saturation_fraction();
  s.mean_abs_du = acc_.mean_abs_du();
  for (unsigned i = 0; i < 7; ++i) s.identification_rms[i] = acc_.identification_rms(i);
  s.clf_violations = acc_.clf_violations();
  s.ticks = acc_.ticks();
  s.invalid_ticks = invalid_ticks_;
  s.late_ticks = late_ticks_;
  s.unmeasured_ticks = unmeasured_ticks_;
  s.feedback_age_min_us = age_min_;
  s.feedback_age_max_us = age_max_;
  unsigned seen = 0;
  for (unsigned b = 0; b < kAgeBins; ++b) {
    seen += age_bins_[b];
    if (s.ticks > 0 && 2 * seen >= s.ticks) {
      s.feedback_age_median_us = std::clamp(100.0 * b, age_min_, age_max_);  // the bin's lower edge
      break;
    }
  }
  s.covariance_resets = covariance_resets;
  if (s.ticks > 0) {
    s.final_pose = last_pose_;
    s.goal_error = (s.final_pose.head<2>() - goal.head<2>()).norm();
  }
  return s;
}

}  // namespace diffbot::sim
