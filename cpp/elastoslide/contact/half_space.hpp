#pragma once
/// @file half_space.hpp
/// The half-space behind a plane through p with outward unit normal n: an incline
/// (n tilted from +Y), a wall (n horizontal). d(x) = n · (x − p), exact everywhere.

#include "elastoslide/contact/obstacle.hpp"

namespace elastoslide {

class HalfSpace final : public Obstacle {
public:
  /// InputError for a non-finite point or a zero or non-finite normal (normalized here).
  HalfSpace(const Vec3& point, const Vec3& normal);
  Distance distance(const Vec3& x) const override { return {value(x), normal_, Mat3::Zero()}; }
  Scalar value(const Vec3& x) const override { return normal_.dot(x - point_); }
  std::string describe() const override;
  const Vec3& point() const { return point_; }
  const Vec3& normal() const { return normal_; }

private:
  Vec3 point_, normal_;
};

}  // namespace elastoslide
