// The body's rotation about Y (model/plane_rotation.hpp): the 2D Kabsch fit recovers a
// rigid rotation exactly, and rotate() applies it.
#include <gtest/gtest.h>

#include <cmath>

#include "elastoslide/assembly/dof_map.hpp"
#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/plane_rotation.hpp"

using namespace elastoslide;

TEST(PlaneRotation, RecoversARigidRotationAndTranslation) {
  const HexMesh mesh = make_beam_mesh(0.1, 0.005, 0.005, 6, 2, 1);
  const DofMap dofs(mesh.num_nodes(), {});
  const PlaneRotation rotation(mesh, dofs);
  for (Scalar theta : {0.3, -1.2, 3.0}) {
    // x = R(θ)(X − c) + c + t: θ > 0 turns +Z toward +X.
    const Scalar c = std::cos(theta), s = std::sin(theta);
    VecX u = VecX::Zero(dofs.num_free());
    for (Index n = 0; n < mesh.num_nodes(); ++n) {
      const Scalar X = mesh.nodes(n, 0), Z = mesh.nodes(n, 2) - 0.05;
      u[dofs.equation(n, 0)] = c * X + s * Z - X + 0.01;
      u[dofs.equation(n, 2)] = -s * X + c * Z - Z - 0.02;
      u[dofs.equation(n, 1)] = 1e-3;  // out of the plane: ignored
    }
    EXPECT_NEAR(rotation.angle(VecX::Zero(dofs.num_free()), u), theta, 1e-13);
    EXPECT_NEAR(rotation.angle(u, VecX::Zero(dofs.num_free())), -theta, 1e-13);
  }
  // rotate(): the head's axis +Z turned by π/2 points along +X.
  VecX v = VecX::Zero(dofs.num_free());
  v[dofs.equation(0, 2)] = 1;
  v[dofs.equation(0, 1)] = 0.5;
  rotation.rotate(v, M_PI / 2);
  EXPECT_NEAR(v[dofs.equation(0, 0)], 1, 1e-15);
  EXPECT_NEAR(v[dofs.equation(0, 2)], 0, 1e-15);
  EXPECT_EQ(v[dofs.equation(0, 1)], 0.5);
}

TEST(PlaneRotation, ClampedNodesTakeNoPart) {
  const HexMesh mesh = make_beam_mesh(0.1, 0.005, 0.005, 2, 1, 1);
  std::vector<NodeComponent> all;
  for (Index n = 0; n < mesh.num_nodes(); ++n) all.push_back({n, 0});
  const DofMap dofs(mesh.num_nodes(), all);
  EXPECT_TRUE(PlaneRotation(mesh, dofs).empty());
  EXPECT_EQ(PlaneRotation(mesh, dofs).angle(VecX::Zero(dofs.num_free()), VecX::Ones(dofs.num_free())), 0.0);
}

TEST(PlaneRotation, AngleGradientMatchesCentralDifferences) {
  const HexMesh mesh = make_beam_mesh(0.1, 0.005, 0.005, 4, 2, 1);
  const DofMap dofs(mesh.num_nodes(), {});
  const PlaneRotation rotation(mesh, dofs);
  const Index n = dofs.num_free();
  const VecX from = 1e-3 * VecX::Random(n);
  VecX to = 1e-2 * VecX::Random(n);
  VecX analytic;
  rotation.angle_gradient(from, to, analytic);
  VecX fd(n);
  for (Index k = 0; k < n; ++k) {
    VecX p = to, m = to;
    p[k] += 1e-7;
    m[k] -= 1e-7;
    fd[k] = (rotation.angle(from, p) - rotation.angle(from, m)) / 2e-7;
  }
  EXPECT_LT((analytic - fd).norm(), 1e-7 * fd.norm());
}
