#pragma once
/// @file bspline_basis.hpp
/// The clamped cubic B-spline basis on breakpoints b_0 < … < b_m: knots b_0 (four times),
/// b_1, …, b_{m−1}, b_m (four times), m + 3 functions, C² in time. θ are the control
/// points: f(b_0) = θ_0 and f(b_m) = θ_last; constant beyond the ends.

#include <vector>

#include "elastoslide/control/program_basis.hpp"

namespace elastoslide {

class BSplineBasis final : public ProgramBasis {
public:
  /// InputError unless there are ≥ 2 finite, strictly increasing breakpoints [s].
  explicit BSplineBasis(std::vector<Scalar> breakpoints);
  Index size() const override { return static_cast<Index>(breakpoints_.size()) + 2; }
  void evaluate(Scalar t, VecX& out) const override;
  Scalar next_kink(Scalar t) const override;  ///< the two ends (C² in between)
  const std::vector<Scalar>& breakpoints() const { return breakpoints_; }

private:
  std::vector<Scalar> breakpoints_, knots_;
};

}  // namespace elastoslide
