#pragma once
/// @file distorted_element.hpp
/// The reference element of the kernel tests and the kernel benchmark: a distorted
/// (non-parallelepiped) hex8 of ~1 cm and a finite deformation of it.

#include "elastoslide/element/hex8.hpp"

namespace elastoslide::testing {

/// Node coordinates (8×3) of a distorted element of ~1 cm size.
inline Mat83 distorted_element() {
  Mat83 x;
  for (int a = 0; a < 8; ++a)
    for (int j = 0; j < 3; ++j) x(a, j) = 0.005 * (1 + hex8::corners[a][j]);
  x.row(6) += Vec3(0.002, 0.001, -0.0015).transpose();
  x.row(1) += Vec3(0.001, -0.0005, 0.0005).transpose();
  x.row(4) += Vec3(-0.0007, 0.0004, 0.001).transpose();
  return x;
}

/// Nodal displacements of a finite deformation of `x`: ~20 % stretch and shear plus a
/// rotation, and a non-affine part.
inline Mat83 finite_displacement(const Mat83& x) {
  Mat3 a;
  a << 0.15, 0.10, -0.05, -0.08, -0.10, 0.07, 0.04, 0.06, 0.20;
  Mat83 u = x * a.transpose();
  for (int k = 0; k < 8; ++k) u(k, k % 3) += 0.0004 * ((k * 7) % 5 - 2);
  return u;
}

}  // namespace elastoslide::testing
