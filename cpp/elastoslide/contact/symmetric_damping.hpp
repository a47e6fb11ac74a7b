#pragma once
/// @file symmetric_damping.hpp
/// The symmetric positive semi-definite part of a contact point's friction damping
/// −∂f/∂v, for a Newton matrix that Cholesky can factor (CONTACT.md: a symmetric step
/// matrix keeps the band Cholesky and the factor reuse).
///
/// Body-frame friction's damping is non-symmetric where a point slips (the direction
/// form's (μ_long − μ_lat)(t⊗t) ∂Φ/∂v), and its symmetric part is then indefinite: the
/// slip tangent has no stiffness along the velocity, so any coupling across makes one
/// eigenvalue negative. Projecting that part onto the positive semi-definite cone (its
/// negative eigenvalue set to zero, as IPC projects its local Hessians: Li et al., ACM TOG
/// 39(4), 2020, §4.2) keeps the step matrix M/(βh²) + K + c C positive definite. Newton
/// then iterates with this matrix on the exact residual: the converged step is the
/// law's own, only the rate of convergence depends on what the projection left out.

#include <algorithm>
#include <cmath>

#include "elastoslide/contact/regularized_coulomb.hpp"

namespace elastoslide {

/// sym(D) = (D + Dᵀ)/2 with its negative eigenvalue (if any) set to zero.
inline Mat2 positive_symmetric_part(const Mat2& damping) {
  const Scalar a = damping(0, 0), c = damping(1, 1), b = 0.5 * (damping(0, 1) + damping(1, 0));
  const Scalar mean = 0.5 * (a + c), radius = std::hypot(0.5 * (a - c), b);
  const Scalar high = mean + radius, low = mean - radius;
  Mat2 s;
  s << a, b, b, c;
  if (low >= 0) return s;
  if (high <= 0) return Mat2::Zero();
  // high · e e^T, e the eigenvector of `high`: (S − low I) / (high − low) projects onto it.
  s.diagonal().array() -= low;
  return (high / (high - low)) * s;
}

}  // namespace elastoslide
