#include "elastoslide/control/fourier_basis.hpp"

#include <cmath>
#include <string>

#include "elastoslide/error.hpp"

namespace elastoslide {

FourierBasis::FourierBasis(Scalar period, Index harmonics) : period_(period), harmonics_(harmonics) {
  require(std::isfinite(period) && period > 0,
          "a Fourier program's period must be finite and > 0 [s], got " + std::to_string(period));
  require(harmonics >= 1, "a Fourier program needs at least 1 harmonic, got " + std::to_string(harmonics));
}

void FourierBasis::evaluate(Scalar t, VecX& out) const {
  out.resize(size());
  out[0] = 1;
  const Scalar w = 2 * M_PI * t / period_;
  for (Index k = 1; k <= harmonics_; ++k) {
    out[2 * k - 1] = std::cos(k * w);
    out[2 * k] = std::sin(k * w);
  }
}

}  // namespace elastoslide
