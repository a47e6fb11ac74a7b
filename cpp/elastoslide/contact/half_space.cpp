#include "elastoslide/contact/half_space.hpp"

#include "elastoslide/error.hpp"

namespace elastoslide {

HalfSpace::HalfSpace(const Vec3& point, const Vec3& normal) : point_(point) {
  require(point.allFinite(), "a half-space's point must be finite");
  const Scalar length = normal.norm();
  require(std::isfinite(length) && length > 0, "a half-space's normal must be finite and non-zero");
  normal_ = normal / length;
}

std::string HalfSpace::describe() const {
  return "the half-space through (" + six_digits(point_[0]) + ", " + six_digits(point_[1]) + ", " +
         six_digits(point_[2]) + ") m with normal (" + six_digits(normal_[0]) + ", " + six_digits(normal_[1]) + ", " +
         six_digits(normal_[2]) + ")";
}

}  // namespace elastoslide
