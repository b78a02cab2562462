#pragma once
/// What the baseline controllers (nbc.hpp, hosm.hpp, pi_kanayama.hpp) share with each other and with IONC's
/// interface: input validation, the pose error in the reference frame, the wheel-frame view of it and the
/// saturation of the output. All functions: O(1), no allocation, pure.

#include <cmath>

#include "diffbot/core/block_control.hpp"
#include "diffbot/core/ionc.hpp"
#include "diffbot/core/math.hpp"
#include "diffbot/core/types.hpp"

namespace diffbot::core {

/// True when every state, reference pose and the reference twist are finite.
template <typename S>
[[nodiscard]] bool tracking_input_finite(const IoncInput<S>& in) {
  if (!in.chi.pose.allFinite() || !in.chi.wheel.allFinite() || !in.chi.current.allFinite()) return false;
  for (const auto& p : in.reference) {
    if (!p.allFinite()) return false;
  }
  return std::isfinite(in.reference_twist.v) && std::isfinite(in.reference_twist.omega);
}

/// Robot minus reference, expressed in the frame of the reference pose: along its heading, to its left and
/// the heading difference (wrapped).
template <typename S>
struct FrameError {
  S along = S(0);    ///< [m]
  S lateral = S(0);  ///< [m], positive: robot left of the reference
  S heading = S(0);  ///< [rad]
};

template <typename S>
[[nodiscard]] FrameError<S> reference_frame_error(const Vec3<S>& pose, const Vec3<S>& ref) {
  const S c = std::cos(ref(2));
  const S s = std::sin(ref(2));
  const S dx = pose(0) - ref(0);
  const S dy = pose(1) - ref(1);
  return {c * dx + s * dy, -s * dx + c * dy, wrap_angle(pose(2) - ref(2))};
}

/// Saturates the law's voltages into the output and marks it valid.
template <typename S>
void saturate_into(IoncOutput<S>& out, const Vec2<S>& u, S u_max) {
  out.u_unsaturated = u;
  for (int j = 0; j < 2; ++j) out.u(j) = clamp(u(j), -u_max, u_max);
  out.saturated = (out.u.array().abs() >= u_max).any();
  out.valid = true;
}

/// sign(v) with sign(0) = 0.
template <typename S>
[[nodiscard]] constexpr S sign_of(S v) {
  return v > S(0) ? S(1) : (v < S(0) ? S(-1) : S(0));
}

}  // namespace diffbot::core
