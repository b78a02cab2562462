#pragma once
/// Block transform (25)-(32): desired pseudo-controls chi_2delta (wheel speeds) and chi_3delta (currents).
/// All functions: O(1), no allocation, pure.

#include "diffbot/core/math.hpp"
#include "diffbot/core/types.hpp"

namespace diffbot::core {

/// Gains of the block transform. |k| < 1 on every diagonal entry (paper, (26) and (28)).
template <typename S>
struct BlockGains {
  Vec3<S> k1 = Vec3<S>(S(0.9), S(0.9), S(0.9));  ///< K1: pose error contraction per tick
  Vec2<S> k2 = Vec2<S>(S(0.5), S(0.5));          ///< K2: wheel-speed error contraction per tick
  /// Lateral steering [1/m^2]: the heading target turns by -T k_lat v_r e_lat (e_lat: the robot's offset to
  /// the left of the reference, in the reference frame). The pseudo-inverse of w'_1 cannot act across the
  /// heading (the nonholonomic direction), so without this term nothing in block 1 corrects a lateral error.
  S k_lateral = S(0);
};

/// Moore-Penrose pseudo-inverse of the 3x2 kinematic gain.  (27)
/// Full column rank: (A^T A)^-1 A^T. The printed w'_1 has two equal columns (rank 1); then A^+ = A^T /
/// |A|_F^2, which needs no inverse of the singular A^T A.
template <typename S>
[[nodiscard]] Mat23<S> pseudo_inverse(const Mat32<S>& a) {
  const Mat2<S> ata = a.transpose() * a;
  const S trace = ata.trace();
  if (!(ata.determinant() > S(1e-4) * trace * trace)) {
    if (!(trace > S(0))) return Mat23<S>::Zero();
    return a.transpose() / trace;
  }
  return ata.inverse() * a.transpose();  // closed-form 2x2 inverse
}

/// Pose tracking error z_1 = chi_1 - chi_1delta with the heading difference wrapped.  (26)
template <typename S>
[[nodiscard]] Vec3<S> pose_error(const Vec3<S>& pose, const Vec3<S>& ref) {
  Vec3<S> z = pose - ref;
  z(2) = wrap_angle(z(2));
  return z;
}

/// Lateral component of a pose error, in the frame of the reference pose (positive: robot left of it).
template <typename S>
[[nodiscard]] S lateral_error(const Vec3<S>& z1, S ref_heading) {
  return -std::sin(ref_heading) * z1(0) + std::cos(ref_heading) * z1(1);
}

/// Desired wheel speeds chi_2delta,k from (27):
///   chi_2delta = (w'_1)^+ (chi_1delta,k+1 + K1 z_1,k - f_1(chi_k)),
/// where f_1 is the pose drift (known structure plus learned terms) and the heading target also carries
/// the lateral steering term of BlockGains::k_lateral.
template <typename S>
[[nodiscard]] Vec2<S> desired_wheel_speed(const Vec3<S>& f1, const Mat32<S>& w1, const Vec3<S>& pose,
                                          const Vec3<S>& ref_now, const Vec3<S>& ref_next, S v_ref, S T,
                                          const BlockGains<S>& k) {
  const Vec3<S> z1 = pose_error(pose, ref_now);
  Vec3<S> target = ref_next + k.k1.cwiseProduct(z1);
  target(2) -= T * k.k_lateral * v_ref * lateral_error(z1, ref_now(2));
  Vec3<S> delta = target - f1;
  delta(2) = wrap_angle(delta(2));
  return pseudo_inverse(w1) * delta;  // (27)
}

/// Desired currents chi_3delta,k from (29):
///   chi_3delta = (w'_2)^-1 (chi_2delta,k+1 + K2 z_2,k - f_2(chi_k)).
template <typename S>
[[nodiscard]] Vec2<S> desired_current(const Vec2<S>& f2, const Mat2<S>& w2_inverse, const Vec2<S>& wheel,
                                      const Vec2<S>& wheel_des_now, const Vec2<S>& wheel_des_next,
                                      const BlockGains<S>& k) {
  const Vec2<S> z2 = wheel - wheel_des_now;
  return w2_inverse * (wheel_des_next + k.k2.cwiseProduct(z2) - f2);  // (29)
}

}  // namespace diffbot::core
