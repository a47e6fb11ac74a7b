#pragma once
/// @file nodal_axis.hpp
/// The body's long axis at a node, F e_Z = ∂x/∂Z, as a fixed linear combination of node
/// positions: the mean over the elements at the node of ∂x/∂Z at that corner. It is the
/// axis body-frame friction turns with where the contact faces need not lie in a plane
/// (obstacles; the floor's ContactZone averages over its planar faces instead).

#include <vector>

#include "elastoslide/mesh/hex_mesh.hpp"

namespace elastoslide {

/// g = Σ_k weight_k x_{node_k} is F e_Z at the node (e_Z in the reference) [weights 1/m].
struct AxisStencil {
  std::vector<Index> nodes;
  std::vector<Scalar> weights;
  /// g at node positions X + u.
  Vec3 axis(const NodeArray& reference, const NodeArray& u) const;
};

/// The stencil of each of `nodes` (each a node of some element of `mesh`).
std::vector<AxisStencil> nodal_axis_stencils(const HexMesh& mesh, const std::vector<Index>& nodes);

}  // namespace elastoslide
