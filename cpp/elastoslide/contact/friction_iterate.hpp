#pragma once
/// @file friction_iterate.hpp
/// The paper's regularized law (3.5) as a projection, for Newton with the friction forces
/// as iterates of their own (the augmented-Lagrangian form of Alart & Curnier, CMAME 92
/// (1991) 353, with the regularization as a compliance).
///
/// With the drag λ = μN Φ_ε(v) (the force opposing the sliding, f = −λ) and c = ε/(μN),
/// the law is λ = P(λ + r (v − c λ)) for any r > 0, P the projection onto the disk
/// |λ| ≤ μN: inside it (stick) v = c λ; on its rim (slip) λ = μN v/|v| with |v| ≥ ε.
/// Newton on (u, λ) decides stick or slip from z = λ + r (v − c λ), not from v alone. A
/// slipping point that the linear model overshoots through rest (v reversed: the slip
/// tangent has no stiffness along v) keeps |z| < μN when r is about the point's own
/// stiffness in velocity terms, and sticks; Newton on v alone flips its force and cycles,
/// and a line search then creeps (the W5 soft gait: 14 iterations a step, 8 with this).
/// r = 1/c gives z = v/c: Newton on v alone.
///
/// Eliminating dλ = A⁻¹ (D dv − C) per point (C = λ − P(z), A = ∂C/∂λ, D = −∂C/∂v) leaves
/// Newton in u alone: the point adds the drag λ − A⁻¹C to the residual and A⁻¹D to the
/// damping, and its next λ follows from its velocity change.

#include <algorithm>
#include <cmath>
#include <vector>

#include "elastoslide/contact/regularized_coulomb.hpp"

namespace elastoslide {

/// One contact point's condensed linearization at (λ, v).
struct FrictionIterate {
  Vec2 drag;     ///< λ − A⁻¹C: enters the residual as the force −drag [N]
  Mat2 damping;  ///< A⁻¹D = ∂drag/∂v [N·s/m]
  Vec2 defect;   ///< A⁻¹C: λ's correction besides the velocity change [N]
};

/// `bound` = μN [N], `epsilon` [m/s], `r` [N·s/m] (at most 1/c), drag λ [N], velocity v [m/s].
inline FrictionIterate friction_iterate(Scalar bound, Scalar epsilon, Scalar r, const Vec2& lambda, const Vec2& v) {
  if (bound <= 0) return {Vec2::Zero(), Mat2::Zero(), lambda};
  const Scalar c = epsilon / bound;
  r = std::min(r, 1 / c);
  const Vec2 z = lambda + r * (v - c * lambda);
  const Scalar size = z.norm();
  if (size <= bound) return {v / c, Mat2::Identity() / c, lambda - v / c};  // stick: v = c λ
  // slip: P(z) = μN e, ∂P/∂z = s (I − e⊗e), s = μN/|z|; A = e⊗e + den (I − e⊗e)
  const Vec2 e = z / size;
  const Mat2 across = Mat2::Identity() - e * e.transpose();
  const Scalar s = bound / size, den = 1 - (1 - r * c) * s;  // den ∈ [rc, 1]
  const Vec2 q = across * lambda;
  return {bound * e + (1 - 1 / den) * q, (r * s / den) * across, (e.dot(lambda) - bound) * e + q / den};
}

/// The drags of all contact points as Newton iterates: the accepted iterate's (λ, v,
/// ∂λ/∂v, defect) per point, the trial of the last evaluation, and a saved copy (for a
/// Newton that returns to an earlier iterate). A trial at the fraction α of a correction
/// takes λ = λ_k + (∂λ/∂v)_k (v − v_k) − α defect_k, λ_k's own linearized update.
class FrictionIterates {
public:
  /// Starts a solve from the drags λ (2 per point: X, Z) with nothing to update.
  void start(const std::vector<Vec2>& drags) {
    accepted_.assign(drags.size(), Point{});
    for (std::size_t c = 0; c < drags.size(); ++c) accepted_[c].drag = drags[c];
    trial_ = accepted_;
  }
  /// The point's drag at velocity v for the fraction α of the correction being tried,
  /// linearized as friction_iterate() with augmentation r; recorded as the trial.
  FrictionIterate evaluate(std::size_t c, Scalar bound, Scalar epsilon, Scalar r, const Vec2& v, Scalar fraction) {
    const Point& k = accepted_[c];
    const Vec2 lambda = k.drag + k.slope * (v - k.velocity) - fraction * k.defect;
    const FrictionIterate it = friction_iterate(bound, epsilon, r, lambda, v);
    trial_[c] = {lambda, v, it.damping, it.defect};
    return it;
  }
  /// The last evaluation's trial becomes the iterate.
  void accept() { accepted_ = trial_; }
  void save() { saved_ = accepted_; }
  /// The iterate's drags into `out` (its storage reused).
  void accepted_drags(std::vector<Vec2>& out) const {
    out.resize(accepted_.size());
    for (std::size_t c = 0; c < out.size(); ++c) out[c] = accepted_[c].drag;
  }
  void restore() { accepted_ = saved_; }

private:
  struct Point {
    Vec2 drag = Vec2::Zero(), velocity = Vec2::Zero();
    Mat2 slope = Mat2::Zero();
    Vec2 defect = Vec2::Zero();
  };
  std::vector<Point> accepted_, trial_, saved_;
};

}  // namespace elastoslide
