#pragma once
/// @file box_obstacle.hpp
/// An axis-aligned box [lower, upper] (a wall of finite thickness, a step, a block):
/// the exact signed distance. Outside, d is the distance to the nearest point of the box
/// (to a face, an edge or a corner: ∇∇d = (I_q − ∇d ∇dᵀ)/d over the components q where the
/// point is beyond the box); inside, minus the distance to the nearest face (∇∇d = 0).

#include "elastoslide/contact/obstacle.hpp"

namespace elastoslide {

class BoxObstacle final : public Obstacle {
public:
  /// InputError for non-finite corners or lower ≥ upper in any component.
  BoxObstacle(const Vec3& lower, const Vec3& upper);
  Distance distance(const Vec3& x) const override;
  std::string describe() const override;
  const Vec3& lower() const { return lower_; }
  const Vec3& upper() const { return upper_; }

private:
  Vec3 lower_, upper_;
};

}  // namespace elastoslide
