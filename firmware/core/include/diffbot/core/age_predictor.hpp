#pragma once
/// Moves a measured state forward by its sample age: from the moment the drives sampled to the moment the
/// voltage computed from it takes effect, under the voltage still applied in between. The drive part is the
/// exact zero-order-hold step of the nominal linearised model (1) over the age, from a table of steps made at
/// configuration (16 per period, interpolated); the pose follows the kinematics with the mean of the wheel
/// speeds at both ends. Why not the identifier: docs/ionc_design.md, "Sample age".
///
/// Contract: advance() is O(1), allocation-free and pure; configure() runs once, off the tick.

#include <array>

#include <Eigen/Core>

#include "diffbot/core/discretize.hpp"
#include "diffbot/core/rhonn.hpp"

namespace diffbot::core {

template <typename S>
class AgePredictor {
 public:
  static constexpr int kSteps = 16;  ///< table entries per period

  /// Tabulates the drive's steps over 0, T/16, .., T. Returns false on invalid parameters.
  [[nodiscard]] bool configure(const RobotParams<S>& p, S T) {
    if (!(T > S(0)) || !(p.La > S(0)) || !(p.R > S(0))) return false;
    const Eigen::Matrix<S, 6, 6> z = drive_system_matrix(p);
    for (int j = 0; j <= kSteps; ++j) {
      const Eigen::Matrix<S, 6, 6> e = matrix_exponential<S, 6>(z * (T * S(j) / S(kSteps)));
      if (!e.allFinite()) return false;
      step_[static_cast<unsigned>(j)] = e.template topRows<4>();
    }
    kinematics_ = nominal_input_gains(p, T, InputGainModel::kEuler);
    return true;
  }

  /// The state `fraction` (0..1) of a period after chi, with the voltage u applied throughout.
  [[nodiscard]] BlockState<S> advance(const BlockState<S>& chi, const Vec2<S>& u, S fraction) const {
    return advance(chi, heading_of(chi.pose(2)), u, fraction);
  }

  /// The same with the sine and cosine of chi's heading already at hand.
  [[nodiscard]] BlockState<S> advance(const BlockState<S>& chi, const Heading<S>& heading, const Vec2<S>& u,
                                      S fraction) const {
    const S f = clamp(fraction, S(0), S(1)) * S(kSteps);
    const int j = f >= S(kSteps) ? kSteps - 1 : static_cast<int>(f);
    const S t = f - S(j);
    Eigen::Matrix<S, 6, 1> x;
    x << chi.wheel, chi.current, u;
    const Eigen::Matrix<S, 4, 1> a = step_[static_cast<unsigned>(j)] * x;
    const Eigen::Matrix<S, 4, 1> b = step_[static_cast<unsigned>(j + 1)] * x;
    const Eigen::Matrix<S, 4, 1> drive = a + t * (b - a);
    BlockState<S> out;
    out.wheel = drive.template head<2>();
    out.current = drive.template tail<2>();
    const Vec2<S> mean_wheel = S(0.5) * (chi.wheel + out.wheel);
    out.pose = chi.pose + (f / S(kSteps)) * (kinematic_gain(kinematics_, heading) * mean_wheel);
    return out;
  }

 private:
  std::array<Eigen::Matrix<S, 4, 6>, kSteps + 1> step_{};
  InputGains<S> kinematics_{};
};

}  // namespace diffbot::core
