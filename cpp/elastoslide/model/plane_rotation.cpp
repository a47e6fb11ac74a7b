#include "elastoslide/model/plane_rotation.hpp"

#include <cmath>

namespace elastoslide {

PlaneRotation::PlaneRotation(const HexMesh& mesh, const DofMap& dofs) {
  for (Index n = 0; n < mesh.num_nodes(); ++n) {
    const Index x = dofs.equation(n, 0), z = dofs.equation(n, 2);
    if (x >= 0 && z >= 0) nodes_.push_back({x, z, mesh.nodes(n, 0), mesh.nodes(n, 2)});
  }
}

// The fit's sums: the centres p, q and Σ a × b, Σ a · b of the centred positions.
PlaneRotation::Fit PlaneRotation::fit(const VecX& from, const VecX& to) const {
  Fit f;
  for (const Node& n : nodes_) {
    f.px += n.X + from[n.x], f.pz += n.Z + from[n.z];
    f.qx += n.X + to[n.x], f.qz += n.Z + to[n.z];
  }
  const Scalar count = static_cast<Scalar>(nodes_.size());
  f.px /= count, f.pz /= count, f.qx /= count, f.qz /= count;
  for (const Node& n : nodes_) {
    const Scalar ax = n.X + from[n.x] - f.px, az = n.Z + from[n.z] - f.pz;
    const Scalar bx = n.X + to[n.x] - f.qx, bz = n.Z + to[n.z] - f.qz;
    f.sine += az * bx - ax * bz;
    f.cosine += ax * bx + az * bz;
  }
  return f;
}

Scalar PlaneRotation::angle(const VecX& from, const VecX& to) const {
  if (nodes_.empty()) return 0;
  const Fit f = fit(from, to);
  return std::atan2(f.sine, f.cosine);
}

void PlaneRotation::angle_gradient(const VecX& from, const VecX& to, VecX& gradient) const {
  gradient.setZero(to.size());
  if (nodes_.empty()) return;
  const Fit f = fit(from, to);
  // The centred a sum to zero, so q's centring drops out of ∂(Σ a × b)/∂to and ∂(Σ a · b)/∂to.
  const Scalar r2 = f.sine * f.sine + f.cosine * f.cosine;
  for (const Node& n : nodes_) {
    const Scalar ax = n.X + from[n.x] - f.px, az = n.Z + from[n.z] - f.pz;
    gradient[n.x] = (f.cosine * az - f.sine * ax) / r2;
    gradient[n.z] = (-f.cosine * ax - f.sine * az) / r2;
  }
}

void PlaneRotation::rotate(VecX& v, Scalar theta) const {
  const Scalar c = std::cos(theta), s = std::sin(theta);
  for (const Node& n : nodes_) {
    const Scalar x = v[n.x], z = v[n.z];
    v[n.x] = c * x + s * z;
    v[n.z] = -s * x + c * z;
  }
}

}  // namespace elastoslide
