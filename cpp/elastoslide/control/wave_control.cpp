#include "elastoslide/control/wave_control.hpp"

#include <cmath>

#include "elastoslide/error.hpp"

namespace elastoslide {

TravellingWaveControl::TravellingWaveControl(Program envelope) : envelope_(std::move(envelope)) {
  require(envelope_ != nullptr, "a travelling-wave control needs an envelope program");
}

Field TravellingWaveControl::field(const VecX& theta) const {
  require(theta.size() == size, "a travelling wave has 4 parameters (amplitude, period, wavelength, phase)");
  return std::make_shared<TravellingWave>(theta[0], theta[1], theta[2], theta[3], envelope_);
}

void TravellingWaveControl::gradient(const VecX& theta, Scalar t, const std::vector<Scalar>& z,
                                     Eigen::Ref<Eigen::MatrixXd> out) const {
  const Scalar a = theta[0], period = theta[1], wavelength = theta[2], phase = theta[3];
  const Scalar e = envelope_->value(t);
  for (std::size_t k = 0; k < z.size(); ++k) {
    const Scalar psi = 2 * M_PI * (t / period - z[k] / wavelength) + phase;
    const Scalar c = e * a * std::cos(psi);
    const auto col = static_cast<Eigen::Index>(k);
    out(0, col) = e * std::sin(psi);
    out(1, col) = -c * 2 * M_PI * t / (period * period);
    out(2, col) = c * 2 * M_PI * z[k] / (wavelength * wavelength);
    out(3, col) = c;
  }
}

}  // namespace elastoslide
