#pragma once
/// @file obstacle.hpp
/// A rigid obstacle of the world as contact sees it: a distance d(x) to its surface,
/// positive outside and negative inside, with its gradient and Hessian, so that the
/// penalty on a body point (obstacle_contact.hpp) has an exact tangent. For the shapes of
/// exact signed distance (half_space.hpp, peg.hpp, box_obstacle.hpp) the gradient is the
/// unit outward normal; the terrain's (height_field.hpp) is the vertical gap Y − f(X, Z),
/// whose gradient is not unit: its normal is the gradient's direction.

#include <string>

#include "elastoslide/types.hpp"

namespace elastoslide {

/// d [m], ∇d and ∇∇d [1/m] at a point.
struct Distance {
  Scalar value;
  Vec3 gradient;
  Mat3 hessian;
};

class Obstacle {
public:
  virtual ~Obstacle() = default;
  virtual Distance distance(const Vec3& x) const = 0;
  /// d alone: what a contact point off the obstacle needs, asked of every point every
  /// residual (cheaper than distance() where a shape says so).
  virtual Scalar value(const Vec3& x) const { return distance(x).value; }
  /// What it is and where, for messages ("the peg at X = 0.02 m, Z = 0.05 m of radius ...").
  virtual std::string describe() const = 0;
};

}  // namespace elastoslide
