#pragma once
/// @file plane_rotation.hpp
/// The rotation of the body about the plane's normal Y between two configurations: the
/// angle θ of the rigid rotation that best maps one set of in-plane node positions onto the
/// other after removing the mean (the 2D Kabsch / Procrustes fit):
///   θ = atan2(Σ p_z q_x − p_x q_z, Σ p_x q_x + p_z q_z),  p, q the centred (X, Z) positions,
/// with R(θ) (x, z) = (x cos θ + z sin θ, −x sin θ + z cos θ), so that θ > 0 turns +Z
/// toward +X (the torque convention). On free-DOF vectors of a DofMap; only nodes with
/// both in-plane components free take part.

#include <vector>

#include "elastoslide/assembly/dof_map.hpp"
#include "elastoslide/mesh/hex_mesh.hpp"

namespace elastoslide {

class PlaneRotation {
public:
  PlaneRotation() = default;  ///< no nodes: angle() is 0
  PlaneRotation(const HexMesh& mesh, const DofMap& dofs);

  /// False if no node has both in-plane components free.
  bool empty() const { return nodes_.empty(); }
  /// θ [rad] ∈ (−π, π] of the fit from the configuration with free displacements `from`
  /// to the one with `to`.
  Scalar angle(const VecX& from, const VecX& to) const;
  /// ∂θ/∂to of angle(from, to) into `gradient` (size of `to`; zero off the fitted nodes'
  /// in-plane components) [rad/m].
  void angle_gradient(const VecX& from, const VecX& to, VecX& gradient) const;
  /// v ← R(θ) v on each node's in-plane pair (Y components unchanged).
  void rotate(VecX& v, Scalar theta) const;

private:
  struct Node {
    Index x, z;       // free equations of the X and Z components
    Scalar X, Z;      // reference position [m]
  };
  struct Fit {
    Scalar px = 0, pz = 0, qx = 0, qz = 0, sine = 0, cosine = 0;
  };
  Fit fit(const VecX& from, const VecX& to) const;
  std::vector<Node> nodes_;
};

}  // namespace elastoslide
