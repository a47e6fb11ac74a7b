#pragma once
/// @file piecewise_linear_basis.hpp
/// Hat functions on fixed knots t_0 < … < t_{n−1}: θ_i is the program's value at t_i,
/// linear in between and constant beyond the ends (as PiecewiseLinear).

#include <vector>

#include "elastoslide/control/program_basis.hpp"

namespace elastoslide {

class PiecewiseLinearBasis final : public ProgramBasis {
public:
  /// InputError unless there are ≥ 2 finite, strictly increasing knots [s].
  explicit PiecewiseLinearBasis(std::vector<Scalar> knots);
  Index size() const override { return static_cast<Index>(knots_.size()); }
  void evaluate(Scalar t, VecX& out) const override;
  Scalar next_kink(Scalar t) const override;  ///< the knots
  const std::vector<Scalar>& knots() const { return knots_; }

private:
  std::vector<Scalar> knots_;
};

/// InputError unless `knots` has ≥ `minimum` finite, strictly increasing entries; `what`
/// names them in the message.
void require_increasing(const std::vector<Scalar>& knots, std::size_t minimum, const char* what);

}  // namespace elastoslide
