#pragma once
/// @file fourier_basis.hpp
/// A truncated Fourier series of period T for periodic gaits:
///   f(t) = a_0 + Σ_{k=1..K} a_k cos(2πkt/T) + b_k sin(2πkt/T),   θ = (a_0, a_1, b_1, …, a_K, b_K).
/// Cosine and sine coefficients rather than amplitudes and phases: f is linear in them,
/// and the amplitude √(a_k² + b_k²) and phase of each harmonic follow from them.

#include "elastoslide/control/program_basis.hpp"

namespace elastoslide {

class FourierBasis final : public ProgramBasis {
public:
  /// InputError unless T > 0 is finite and K ≥ 1.
  FourierBasis(Scalar period, Index harmonics);
  Index size() const override { return 2 * harmonics_ + 1; }
  void evaluate(Scalar t, VecX& out) const override;
  Scalar period() const { return period_; }
  Index harmonics() const { return harmonics_; }

private:
  Scalar period_;
  Index harmonics_;
};

}  // namespace elastoslide
