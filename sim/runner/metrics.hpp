#pragma once
/// Figures of merit of a run: Table-1 statistics of the tracking error, smoothness, identification, CLF.
/// Accumulated tick by tick (SummaryBuilder), so a run of any length keeps constant memory.

#include <array>

#include <Eigen/Core>

#include "runner/run_stats.hpp"
#include "runner/tick_record.hpp"

namespace diffbot::sim {

struct RunSummary {
  std::array<AxisStats, 3> tracking{};  ///< x, y, theta: plant minus reference, every tick
  /// The tracking error as the controller saw it: its measured pose (odometry) minus the reference. The
  /// tracking figures are the true pose minus the reference; the two differ by the odometry's drift.
  std::array<AxisStats, 3> seen{};
  double saturation_fraction = 0.0;  ///< ticks with a wheel at the supply limit, after t = 0.5 s
  double mean_abs_du = 0.0;          ///< mean |u_k - u_k-1| over both wheels [V]
  std::array<double, 7> identification_rms{};
  unsigned clf_violations = 0;  ///< ticks with V_bar > 0
  Eigen::Vector3d final_pose = Eigen::Vector3d::Zero();
  double goal_error = 0.0;  ///< |final position - goal position| [m]
  unsigned ticks = 0;
  unsigned invalid_ticks = 0;  ///< ticks on which the controller rejected its input
  /// How old the wheel samples were when the task computed [us]: minimum, median (to 100 us, rounded down),
  /// maximum.
  double feedback_age_min_us = 0.0, feedback_age_median_us = 0.0, feedback_age_max_us = 0.0;
  unsigned late_ticks = 0;        ///< synchronous cycle: ticks released by the deadline
  unsigned unmeasured_ticks = 0;  ///< ticks without both wheels' new samples
  unsigned covariance_resets = 0;
};

class SummaryBuilder {
 public:
  void add(const TickRecord& r);
  [[nodiscard]] RunSummary finish(const Eigen::Vector3d& goal, unsigned covariance_resets) const;

 private:
  RunAccumulator acc_{};
  std::array<RunningStats, 3> seen_{};
  Eigen::Vector3d last_pose_ = Eigen::Vector3d::Zero();
  unsigned invalid_ticks_ = 0;
  unsigned late_ticks_ = 0;
  unsigned unmeasured_ticks_ = 0;
  static constexpr unsigned kAgeBins = 200;  // 100 us bins up to 20 ms
  std::array<unsigned, kAgeBins> age_bins_{};
  double age_min_ = 0.0, age_max_ = 0.0;
};

}  // namespace diffbot::sim
