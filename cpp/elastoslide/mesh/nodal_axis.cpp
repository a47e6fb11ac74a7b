#include "elastoslide/mesh/nodal_axis.hpp"

#include <map>
#include <unordered_map>

#include "elastoslide/element/hex8.hpp"

namespace elastoslide {

Vec3 AxisStencil::axis(const NodeArray& reference, const NodeArray& u) const {
  Vec3 g = Vec3::Zero();
  for (std::size_t k = 0; k < nodes.size(); ++k)
    g += weights[k] * (reference.row(nodes[k]) + u.row(nodes[k])).transpose();
  return g;
}

std::vector<AxisStencil> nodal_axis_stencils(const HexMesh& mesh, const std::vector<Index>& nodes) {
  std::unordered_map<Index, std::size_t> index;
  for (std::size_t c = 0; c < nodes.size(); ++c) index[nodes[c]] = c;
  std::vector<std::map<Index, Scalar>> sums(nodes.size());
  std::vector<int> count(nodes.size(), 0);
  for (Index e = 0; e < mesh.num_elements(); ++e) {
    const Mat83 x = mesh.element_nodes(e);
    for (int a = 0; a < 8; ++a) {
      const auto found = index.find(mesh.elements(e, a));
      if (found == index.end()) continue;
      const auto& corner = hex8::corners[a];
      const Mat83 dn = hex8::shape_derivatives(Vec3(corner[0], corner[1], corner[2]));
      const Mat3 jacobian = x.transpose() * dn;                        // ∂X/∂ξ at the corner
      const Eigen::Matrix<Scalar, 8, 1> dz = dn * jacobian.inverse().col(2);  // ∂N_m/∂Z
      for (int m = 0; m < 8; ++m) sums[found->second][mesh.elements(e, m)] += dz[m];
      ++count[found->second];
    }
  }
  std::vector<AxisStencil> out(nodes.size());
  for (std::size_t c = 0; c < nodes.size(); ++c)
    for (const auto& [node, w] : sums[c])
      if (w != 0) {
        out[c].nodes.push_back(node);
        out[c].weights.push_back(w / count[c]);
      }
  return out;
}

}  // namespace elastoslide
