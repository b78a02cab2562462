#pragma once
/// Inverse optimal law (33) for the current block and the CLF condition of Definition 1.
/// O(1), no allocation, pure.

#include "diffbot/core/types.hpp"

namespace diffbot::core {

/// Weights of the quadratic CLF V = 1/2 z^T P z (7) and of the input penalty u^T R u of (3).
template <typename S>
struct InverseOptimalWeights {
  Mat2<S> P = Mat2<S>::Identity();            ///< P = P^T > 0
  Mat2<S> R = Mat2<S>::Identity() * S(1e-3);  ///< R = R^T > 0
};

/// u = -1/2 (R + 1/2 g^T P g)^-1 g^T P f: the minimiser of V(z_k+1) + u^T R u for z_k+1 = f + g u, i.e. the
/// root of the gradient 2 R u + g^T P (f + g u) (docs/ionc_design.md, "Inverse optimal law").  (33)
template <typename S>
[[nodiscard]] Vec2<S> inverse_optimal_law(const Vec2<S>& f, const Mat2<S>& g,
                                          const InverseOptimalWeights<S>& w) {
  const Mat2<S> gtp = g.transpose() * w.P;
  const Mat2<S> a = w.R + S(0.5) * gtp * g;
  return S(-0.5) * (a.inverse() * (gtp * f));  // closed-form 2x2 inverse
}

/// V(z) = 1/2 z^T P z.  (7)
template <typename S>
[[nodiscard]] S clf_value(const Vec2<S>& z, const Mat2<S>& P) {
  return S(0.5) * z.dot(P * z);
}

/// V_bar = V(z_k+1) - V(z_k) + u^T R u; the law is inverse optimal where V_bar <= 0.  (Definition 1)
template <typename S>
[[nodiscard]] S clf_margin(const Vec2<S>& z_next, const Vec2<S>& z, const Vec2<S>& u,
                           const InverseOptimalWeights<S>& w) {
  return clf_value(z_next, w.P) - clf_value(z, w.P) + u.dot(w.R * u);
}

}  // namespace diffbot::core
