#pragma once
/// @file peg.hpp
/// A vertical peg: the cylinder of radius r about the line X = x_c, Z = z_c (parallel to
/// Y, unbounded above and below, standing through the floor). With ρ the distance from its
/// axis and e the unit radial direction in the X–Z plane, d = ρ − r, ∇d = e and
/// ∇∇d = (P − e eᵀ)/ρ, P the projection onto the X–Z plane: the curvature of the surface
/// seen from the point.

#include <cmath>

#include "elastoslide/contact/obstacle.hpp"

namespace elastoslide {

class Peg final : public Obstacle {
public:
  /// InputError for a non-finite centre or a radius not finite and > 0.
  Peg(Scalar x, Scalar z, Scalar radius);
  Distance distance(const Vec3& x) const override;
  Scalar value(const Vec3& x) const override {
    return std::sqrt((x[0] - x_) * (x[0] - x_) + (x[2] - z_) * (x[2] - z_)) - radius_;
  }
  std::string describe() const override;
  Scalar x() const { return x_; }
  Scalar z() const { return z_; }
  Scalar radius() const { return radius_; }

private:
  Scalar x_, z_, radius_;
};

}  // namespace elastoslide
