#pragma once
/// @file height_field.hpp
/// Terrain Y = f(X, Z) from heights on a rectangular grid, interpolated bicubically with
/// Catmull–Rom slopes (C¹: the normal does not jump between cells, which a bilinear
/// surface's does, so Newton sees no kinks); outside the grid the edge values continue.
/// The distance is the vertical gap d = Y − f(X, Z), with ∇d = (−f_X, 1, −f_Z) and
/// ∇∇d = −[f_XX 0 f_XZ; 0 0 0; f_XZ 0 f_ZZ]: on slopes of angle θ it overstates the normal
/// gap by 1/cos θ, so the penalty acts as if k cos²θ (obstacle_contact.hpp), exact on a
/// flat terrain.

#include <vector>

#include "elastoslide/contact/obstacle.hpp"

namespace elastoslide {

class HeightField final : public Obstacle {
public:
  /// Heights [m] at X = xs[i], Z = zs[j], row-major with X fastest: heights[j·nx + i].
  /// InputError for fewer than 2 values along an axis, coordinates that are not finite
  /// and strictly increasing, or heights that are not finite.
  HeightField(std::vector<Scalar> xs, std::vector<Scalar> zs, std::vector<Scalar> heights);
  Distance distance(const Vec3& x) const override;
  std::string describe() const override;
  /// f, f_X, f_Z, f_XX, f_XZ, f_ZZ at (X, Z).
  struct Height {
    Scalar value, dx, dz, dxx, dxz, dzz;
  };
  Height height(Scalar x, Scalar z) const;
  const std::vector<Scalar>& xs() const { return xs_; }
  const std::vector<Scalar>& zs() const { return zs_; }
  const std::vector<Scalar>& heights() const { return heights_; }

private:
  Scalar at(Index i, Index j) const;  // the height at grid node (i, j), clamped to the grid
  std::vector<Scalar> xs_, zs_, heights_;
};

}  // namespace elastoslide
