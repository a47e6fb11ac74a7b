#pragma once
/// @file program_basis.hpp
/// Parameterized time programs that are linear in their parameters θ:
///   f(t; θ) = Σ_i θ_i φ_i(t),   ∂f/∂θ_i = φ_i(t),
/// with a fixed basis φ (piecewise-linear hats, cubic B-splines, a Fourier series). The
/// basis is shared and immutable; a BasisProgram binds it to one θ for a run.

#include <memory>

#include "elastoslide/loads/time_program.hpp"
#include "elastoslide/types.hpp"

namespace elastoslide {

class ProgramBasis {
public:
  virtual ~ProgramBasis() = default;
  /// Number of basis functions (parameters) [-].
  virtual Index size() const = 0;
  /// φ_i(t) for every i into `out` (resized to size()).
  virtual void evaluate(Scalar t, VecX& out) const = 0;
  /// The first time after t at which some combination of the basis has a kink (the same
  /// for every θ, so that the step sequence does not move with θ), or +∞.
  virtual Scalar next_kink(Scalar) const { return INFINITY; }
};

using Basis = std::shared_ptr<const ProgramBasis>;

/// f(t) = Σ_i θ_i φ_i(t) for one coefficient vector θ (units of the load it scales).
class BasisProgram final : public TimeProgram {
public:
  /// InputError unless θ has one finite entry per basis function.
  BasisProgram(Basis basis, VecX coefficients);
  Scalar value(Scalar t) const override;
  Scalar next_kink(Scalar t) const override { return basis_->next_kink(t); }

private:
  Basis basis_;
  VecX coefficients_;
  mutable VecX work_;  // φ(t); a program is evaluated by one run at a time
};

}  // namespace elastoslide
