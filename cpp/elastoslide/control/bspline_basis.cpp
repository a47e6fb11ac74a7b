#include "elastoslide/control/bspline_basis.hpp"

#include <algorithm>

#include "elastoslide/control/piecewise_linear_basis.hpp"

namespace elastoslide {

BSplineBasis::BSplineBasis(std::vector<Scalar> breakpoints) : breakpoints_(std::move(breakpoints)) {
  require_increasing(breakpoints_, 2, "a B-spline program");
  knots_.assign(3, breakpoints_.front());
  knots_.insert(knots_.end(), breakpoints_.begin(), breakpoints_.end());
  knots_.insert(knots_.end(), 3, breakpoints_.back());
}

Scalar BSplineBasis::next_kink(Scalar t) const {
  if (t < breakpoints_.front()) return breakpoints_.front();
  return t < breakpoints_.back() ? breakpoints_.back() : INFINITY;
}

void BSplineBasis::evaluate(Scalar t, VecX& out) const {
  constexpr int p = 3;
  out.setZero(size());
  t = std::clamp(t, breakpoints_.front(), breakpoints_.back());
  // The knot span [k_s, k_{s+1}) holding t (the last non-empty span at the right end).
  const Index last = static_cast<Index>(knots_.size()) - p - 2;
  Index s = static_cast<Index>(std::upper_bound(knots_.begin(), knots_.end(), t) - knots_.begin()) - 1;
  s = std::clamp(s, Index(p), last);
  // Cox–de Boor (The NURBS Book, A2.2): the p + 1 non-zero functions N_{s−p..s}.
  Scalar n[p + 1], left[p + 1], right[p + 1];
  n[0] = 1;
  for (int j = 1; j <= p; ++j) {
    left[j] = t - knots_[s + 1 - j];
    right[j] = knots_[s + j] - t;
    Scalar saved = 0;
    for (int r = 0; r < j; ++r) {
      const Scalar temp = n[r] / (right[r + 1] + left[j - r]);
      n[r] = saved + right[r + 1] * temp;
      saved = left[j - r] * temp;
    }
    n[j] = saved;
  }
  for (int j = 0; j <= p; ++j) out[s - p + j] = n[j];
}

}  // namespace elastoslide
