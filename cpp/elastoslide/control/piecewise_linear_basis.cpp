#include "elastoslide/control/piecewise_linear_basis.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "elastoslide/error.hpp"

namespace elastoslide {

void require_increasing(const std::vector<Scalar>& knots, std::size_t minimum, const char* what) {
  require(knots.size() >= minimum, std::string(what) + " needs at least " + std::to_string(minimum) +
                                       " knots, got " + std::to_string(knots.size()));
  for (std::size_t i = 0; i < knots.size(); ++i) {
    require(std::isfinite(knots[i]), std::string(what) + ": knot " + std::to_string(i) + " is not finite");
    require(i == 0 || knots[i] > knots[i - 1], std::string(what) + ": the knots must increase strictly (knot " +
                                                   std::to_string(i) + " = " + std::to_string(knots[i]) + ")");
  }
}

PiecewiseLinearBasis::PiecewiseLinearBasis(std::vector<Scalar> knots) : knots_(std::move(knots)) {
  require_increasing(knots_, 2, "a piecewise-linear program");
}

Scalar PiecewiseLinearBasis::next_kink(Scalar t) const {
  const auto k = std::upper_bound(knots_.begin(), knots_.end(), t);
  return k == knots_.end() ? INFINITY : *k;
}

void PiecewiseLinearBasis::evaluate(Scalar t, VecX& out) const {
  out.setZero(size());
  if (t <= knots_.front()) {
    out[0] = 1;
    return;
  }
  if (t >= knots_.back()) {
    out[size() - 1] = 1;
    return;
  }
  const auto i = static_cast<Index>(std::upper_bound(knots_.begin(), knots_.end(), t) - knots_.begin()) - 1;
  const Scalar s = (t - knots_[i]) / (knots_[i + 1] - knots_[i]);
  out[i] = 1 - s;
  out[i + 1] = s;
}

}  // namespace elastoslide
