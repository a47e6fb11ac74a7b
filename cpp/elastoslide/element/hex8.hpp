#pragma once
/// @file hex8.hpp
/// The trilinear 8-node hexahedron: node numbering, shape functions, their
/// reference derivatives, faces, and the reference geometry at quadrature points.
///
/// Local node a sits at reference corner (ξ_a, η_a, ζ_a) ∈ {±1}³:
///   0(-,-,-) 1(+,-,-) 2(+,+,-) 3(-,+,-) 4(-,-,+) 5(+,-,+) 6(+,+,+) 7(-,+,+).
/// A valid element maps this cube with a positive Jacobian.

#include <algorithm>
#include <array>

#include "elastoslide/element/quadrature.hpp"
#include "elastoslide/types.hpp"

namespace elastoslide::hex8 {

/// Reference corner coordinates of the 8 nodes.
inline constexpr std::array<std::array<int, 3>, 8> corners{
    {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1}, {-1, -1, 1}, {1, -1, 1}, {1, 1, 1}, {-1, 1, 1}}};

/// The 6 faces, each as 4 local nodes ordered counter-clockwise seen from outside
/// (so the face normal from the right-hand rule points outward):
/// 0: ζ=-1, 1: ζ=+1, 2: η=-1, 3: ξ=+1, 4: η=+1, 5: ξ=-1.
inline constexpr std::array<std::array<int, 4>, 6> faces{
    {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {0, 4, 7, 3}}};

/// Shape function values N_a(ξ), a = 0..7.
inline Eigen::Matrix<Scalar, 8, 1> shape(const Vec3& xi) {
  Eigen::Matrix<Scalar, 8, 1> n;
  for (int a = 0; a < 8; ++a)
    n[a] = 0.125 * (1 + corners[a][0] * xi[0]) * (1 + corners[a][1] * xi[1]) * (1 + corners[a][2] * xi[2]);
  return n;
}

/// Reference derivatives dN_a/dξ_J as an 8×3 matrix (row a, column J).
inline Mat83 shape_derivatives(const Vec3& xi) {
  Mat83 d;
  for (int a = 0; a < 8; ++a) {
    const Scalar s = corners[a][0], t = corners[a][1], u = corners[a][2];
    d(a, 0) = 0.125 * s * (1 + t * xi[1]) * (1 + u * xi[2]);
    d(a, 1) = 0.125 * t * (1 + s * xi[0]) * (1 + u * xi[2]);
    d(a, 2) = 0.125 * u * (1 + s * xi[0]) * (1 + t * xi[1]);
  }
  return d;
}

/// Reference geometry of one element at its 2×2×2 Gauss points: material
/// gradients dN_a/dX (8×3 each) and weights w_q det(dX/dξ). Computed once per mesh.
struct Geometry {
  /// The gradients dN/dX side by side, 8×27: columns 0–2 the volume average (the
  /// mean-strain gradient), columns 3(q+1) … 3(q+1)+2 those at Gauss point q. One product
  /// uᵀ G gives an element's nine displacement gradients (hex8_kernel.hpp).
  Eigen::Matrix<Scalar, 8, 27> gradients;
  std::array<Scalar, 8> dvol; ///< Gauss weight times Jacobian determinant [m³]
  Scalar volume = 0;          ///< element reference volume [m³]
  Mat3 edges;                 ///< columns: the element's edge vectors 2 dX/dξ_J at the centre [m]

  /// dN/dX at Gauss point q (8×3).
  auto grad(int q) const { return gradients.middleCols<3>(3 * (q + 1)); }
  /// The volume average of dN/dX (8×3).
  auto mean_grad() const { return gradients.leftCols<3>(); }
};

/// Minimum of det(dX/dξ) over the 8 corners and the 8 Gauss points of an element
/// with node coordinates `x` (rows). Positive for a valid element.
inline Scalar min_jacobian(const Mat83& x) {
  Scalar m = 1e300;
  auto check = [&](const Vec3& xi) { m = std::min(m, (x.transpose() * shape_derivatives(xi)).determinant()); };
  for (const auto& c : corners) check(Vec3(c[0], c[1], c[2]));
  for (const auto& q : gauss_2x2x2()) check(q.xi);
  return m;
}

/// Reference geometry of an element with node coordinates `x`; requires min_jacobian(x) > 0.
inline Geometry geometry(const Mat83& x) {
  Geometry g;
  g.gradients.setZero();
  auto mean = g.gradients.leftCols<3>();
  const auto& rule = gauss_2x2x2();
  for (int q = 0; q < 8; ++q) {
    const Mat83 dn = shape_derivatives(rule[q].xi);
    const Mat3 jac = x.transpose() * dn;  // dX_I/dξ_J
    g.gradients.middleCols<3>(3 * (q + 1)) = dn * jac.inverse();
    g.dvol[q] = rule[q].weight * jac.determinant();
    g.volume += g.dvol[q];
    mean += g.dvol[q] * g.grad(q);
  }
  mean /= g.volume;
  const Mat3 jac0 = x.transpose() * shape_derivatives(Vec3::Zero());
  g.edges = 2.0 * jac0;
  return g;
}

}  // namespace elastoslide::hex8
