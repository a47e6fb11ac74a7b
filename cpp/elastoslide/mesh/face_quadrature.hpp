#pragma once
/// @file face_quadrature.hpp
/// 2×2 Gauss quadrature over one face of a hex8 element in the reference configuration:
/// the bilinear face map from its 4 corners (ordered ccw seen from outside).

#include <array>
#include <map>
#include <vector>

#include "elastoslide/element/hex8.hpp"
#include "elastoslide/mesh/hex_mesh.hpp"

namespace elastoslide {

/// Calls visit(local, n, x, da) at each Gauss point of `face`: `local` the face's 4
/// local node ids (hex8::faces), `n` their 4 shape values, `x` the point's reference
/// position and `da` its area weight [m²].
template <class Visit>
void integrate_face(const HexMesh& mesh, const Face& face, Visit&& visit) {
  const Mat83 x = mesh.element_nodes(face.element);
  const auto& local = hex8::faces[face.local_face];
  for (const auto& q : gauss_2x2()) {
    const Scalar s = q[0], t = q[1];
    const Eigen::Matrix<Scalar, 4, 1> n{0.25 * (1 - s) * (1 - t), 0.25 * (1 + s) * (1 - t), 0.25 * (1 + s) * (1 + t),
                                        0.25 * (1 - s) * (1 + t)};
    const Eigen::Matrix<Scalar, 4, 1> ds{-0.25 * (1 - t), 0.25 * (1 - t), 0.25 * (1 + t), -0.25 * (1 + t)};
    const Eigen::Matrix<Scalar, 4, 1> dt{-0.25 * (1 - s), -0.25 * (1 + s), 0.25 * (1 + s), 0.25 * (1 - s)};
    Vec3 xq = Vec3::Zero(), xs = Vec3::Zero(), xt = Vec3::Zero();
    for (int k = 0; k < 4; ++k) {
      const Vec3 corner = x.row(local[k]).transpose();
      xq += n[k] * corner;
      xs += ds[k] * corner;
      xt += dt[k] * corner;
    }
    visit(local, n, xq, xs.cross(xt).norm() * q[2]);
  }
}

/// Each node's lumped (nodal quadrature) area over `faces`, A_a = ∫ N_a dΓ [m²], by node id.
inline std::map<Index, Scalar> lumped_areas(const HexMesh& mesh, const std::vector<Face>& faces) {
  std::map<Index, Scalar> area;
  for (const Face& f : faces)
    integrate_face(mesh, f, [&](const auto& local, const auto& n, const Vec3&, Scalar da) {
      for (int k = 0; k < 4; ++k) area[mesh.elements(f.element, local[k])] += n[k] * da;
    });
  return area;
}

}  // namespace elastoslide
