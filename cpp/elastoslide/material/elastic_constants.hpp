#pragma once
/// @file elastic_constants.hpp
/// Isotropic elastic constants: validation and conversion (E, ν) -> Lamé (λ, μ).

#include <cmath>
#include <string>

#include "elastoslide/error.hpp"
#include "elastoslide/types.hpp"

namespace elastoslide {

/// Young's modulus E [Pa], Poisson's ratio ν [-] and mass density ρ [kg/m³] of an
/// isotropic solid, validated on construction (E > 0, -1 < ν < 0.5, ρ > 0, all finite).
struct ElasticConstants {
  Scalar young;
  Scalar poisson;
  Scalar density;

  ElasticConstants(Scalar young_, Scalar poisson_, Scalar density_)
      : young(young_), poisson(poisson_), density(density_) {
    // Messages are built only on failure: the kernels construct constants at every
    // assembly (the stabilization law), which must not allocate.
    if (!(std::isfinite(young) && young > 0))
      throw InputError("Young's modulus must be a finite positive number, got " + std::to_string(young));
    if (!(std::isfinite(poisson) && poisson > -1 && poisson < 0.5))
      throw InputError("Poisson's ratio must lie in (-1, 0.5), got " + std::to_string(poisson));
    if (!(std::isfinite(density) && density > 0))
      throw InputError("density must be a finite positive number, got " + std::to_string(density));
  }
  /// First Lamé parameter λ = Eν / ((1+ν)(1-2ν)) [Pa].
  Scalar lambda() const { return young * poisson / ((1 + poisson) * (1 - 2 * poisson)); }
  /// Shear modulus μ = E / (2(1+ν)) [Pa].
  Scalar mu() const { return young / (2 * (1 + poisson)); }
};

/// Voigt index pairs, order xx yy zz xy yz zx.
inline constexpr int voigt_i[6] = {0, 1, 2, 0, 1, 2};
inline constexpr int voigt_j[6] = {0, 1, 2, 1, 2, 0};

/// Symmetric 3×3 tensor -> Voigt vector (tensor components, no factor 2).
inline Vec6 to_voigt(const Mat3& s) {
  Vec6 v;
  for (int k = 0; k < 6; ++k) v[k] = s(voigt_i[k], voigt_j[k]);
  return v;
}

}  // namespace elastoslide
