#include "elastoslide/contact/peg.hpp"

#include <cmath>

#include "elastoslide/error.hpp"

namespace elastoslide {

Peg::Peg(Scalar x, Scalar z, Scalar radius) : x_(x), z_(z), radius_(radius) {
  require(std::isfinite(x) && std::isfinite(z), "a peg's centre (x, z) must be finite");
  require(std::isfinite(radius) && radius > 0, "a peg's radius must be finite and > 0 [m]");
}

Distance Peg::distance(const Vec3& p) const {
  const Scalar dx = p[0] - x_, dz = p[2] - z_, rho = std::hypot(dx, dz);
  // On the axis the direction is undefined; any radial one serves (the point is r deep).
  if (rho == 0) return {-radius_, Vec3(1, 0, 0), Mat3::Zero()};
  const Vec3 e(dx / rho, 0, dz / rho);
  Mat3 plane = Mat3::Zero();
  plane(0, 0) = plane(2, 2) = 1;
  return {rho - radius_, e, (plane - e * e.transpose()) / rho};
}

std::string Peg::describe() const {
  return "the peg at X = " + six_digits(x_) + " m, Z = " + six_digits(z_) + " m of radius " + six_digits(radius_) + " m";
}

}  // namespace elastoslide
