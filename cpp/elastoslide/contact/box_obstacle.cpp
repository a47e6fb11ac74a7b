#include "elastoslide/contact/box_obstacle.hpp"

#include <cmath>

#include "elastoslide/error.hpp"

namespace elastoslide {

BoxObstacle::BoxObstacle(const Vec3& lower, const Vec3& upper) : lower_(lower), upper_(upper) {
  require(lower.allFinite() && upper.allFinite(), "a box obstacle's corners must be finite");
  require((lower.array() < upper.array()).all(), "a box obstacle's lower corner must be below its upper one in X, Y and Z");
}

Distance BoxObstacle::distance(const Vec3& x) const {
  const Vec3 centre = 0.5 * (lower_ + upper_), half = 0.5 * (upper_ - lower_);
  const Vec3 offset = x - centre;
  const Vec3 q = offset.cwiseAbs() - half;  // > 0: beyond the box along that axis
  Vec3 sign;
  for (int i = 0; i < 3; ++i) sign[i] = offset[i] < 0 ? -1 : 1;
  if ((q.array() <= 0).all()) {  // inside: the nearest face
    Index i;
    const Scalar d = q.maxCoeff(&i);
    Vec3 g = Vec3::Zero();
    g[i] = sign[i];
    return {d, g, Mat3::Zero()};
  }
  const Vec3 beyond = q.cwiseMax(0);
  const Scalar d = beyond.norm();
  const Vec3 g = sign.cwiseProduct(beyond) / d;
  Mat3 active = Mat3::Zero();
  for (int i = 0; i < 3; ++i) active(i, i) = q[i] > 0 ? 1 : 0;
  return {d, g, (active - g * g.transpose()) / d};
}

std::string BoxObstacle::describe() const {
  return "the box from (" + six_digits(lower_[0]) + ", " + six_digits(lower_[1]) + ", " + six_digits(lower_[2]) +
         ") to (" + six_digits(upper_[0]) + ", " + six_digits(upper_[1]) + ", " + six_digits(upper_[2]) + ") m";
}

}  // namespace elastoslide
