// The contact zone (contact/rough_plane.hpp): lumped areas sum to the bottom face, and each
// point's axis stencil gives F e_Z there — e_Z in the reference, R e_Z (stretched) after a
// rigid turn and a stretch, the local chord direction of a bent mesh.
#include <gtest/gtest.h>

#include <cmath>

#include "elastoslide/contact/rough_plane.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/mesh/box_mesh.hpp"

using namespace elastoslide;

namespace {

Vec2 axis_at(const ContactZone& zone, const NodeArray& x, std::size_t c) {
  Vec2 g = Vec2::Zero();
  for (const ContactZone::AxisTerm& term : zone.axis_stencil(c)) g += term.weight * Vec2(x(term.node, 0), x(term.node, 2));
  return g;
}

}  // namespace

TEST(ContactZone, AxisStencilIsFeZ) {
  const HexMesh mesh = make_beam_mesh(0.1, 0.005, 0.005, 10, 2, 2);
  const ContactZone zone(mesh, mesh.face_set("bottom"));
  EXPECT_NEAR(zone.area(), 0.1 * 0.005, 1e-15);
  // A turn by θ about +Y (+Z toward +X) and a stretch λ along Z: F e_Z = λ (sin θ, cos θ).
  const Scalar theta = 0.7, stretch = 1.3;
  NodeArray turned = mesh.nodes;
  for (Index n = 0; n < mesh.num_nodes(); ++n) {
    const Scalar x = mesh.nodes(n, 0), z = stretch * mesh.nodes(n, 2);
    turned(n, 0) = std::cos(theta) * x + std::sin(theta) * z;
    turned(n, 2) = -std::sin(theta) * x + std::cos(theta) * z;
  }
  for (std::size_t c = 0; c < zone.nodes().size(); ++c) {
    EXPECT_LE((axis_at(zone, mesh.nodes, c) - Vec2(0, 1)).norm(), 1e-12);
    EXPECT_LE((axis_at(zone, turned, c) - stretch * Vec2(std::sin(theta), std::cos(theta))).norm(), 1e-12);
  }
}

TEST(ContactZone, AxisFollowsABentCentreline) {
  // The bottom face bent onto a circle of radius R (Z → arc length): the axis at a point
  // is the tangent of the arc there to second order in the element length.
  const HexMesh mesh = make_beam_mesh(0.1, 0.005, 0.005, 40, 2, 2);
  const ContactZone zone(mesh, mesh.face_set("bottom"));
  const Scalar radius = 0.05;
  NodeArray bent = mesh.nodes;
  for (Index n = 0; n < mesh.num_nodes(); ++n) {
    const Scalar phi = mesh.nodes(n, 2) / radius, r = radius - mesh.nodes(n, 0);
    bent(n, 0) = radius - r * std::cos(phi);
    bent(n, 2) = r * std::sin(phi);
  }
  for (std::size_t c = 0; c < zone.nodes().size(); ++c) {
    const Index n = zone.nodes()[c];
    const Scalar phi = mesh.nodes(n, 2) / radius;
    const Vec2 t = axis_at(zone, bent, c).normalized();
    // Interior points: a central difference (error (Δφ)²/6 ~ 1e-3); the end points one-sided.
    const Scalar tolerance = (mesh.nodes(n, 2) > 1e-9 && mesh.nodes(n, 2) < 0.1 - 1e-9) ? 1e-3 : 3e-2;
    EXPECT_LE((t - Vec2(std::sin(phi), std::cos(phi))).norm(), tolerance) << "node " << n;
  }
}

TEST(FrictionPatches, CoefficientsByPlaceAndNamedErrors) {
  RoughPlane plane(1.0, 1e-4, NormalPressure::weight);
  plane.add_patch({0.0, 0.1, 0.0, 0.05, {0.3, 0.3, 0.3}});
  plane.add_patch({0.1, 0.2, 0.0, 0.05, {1.0, 1.5, 2.0}});  // shares an edge: no overlap
  EXPECT_EQ(plane.coefficients_at(0.05, 0.01).lateral, 0.3);
  EXPECT_EQ(plane.coefficients_at(0.1, 0.01).lateral, 2.0);  // half-open: the second patch
  EXPECT_EQ(plane.coefficients_at(-0.01, 0.01).lateral, 1.0);
  EXPECT_TRUE(plane.body_frame());  // an anisotropic patch
  // Friction in a patch is the patch's.
  const ContactPointFriction f = friction_at(plane, 2.0, Vec2(0, 1), Vec2(0, 1), Vec2(0.05, 0.01));
  EXPECT_NEAR(f.force[1], -0.3 * 2.0, 1e-15);
  EXPECT_THROW(plane.add_patch({0.15, 0.3, 0.01, 0.02, {1, 1, 1}}), InputError);  // overlaps patch 1
  EXPECT_THROW(plane.add_patch({0.3, 0.3, 0.0, 0.1, {1, 1, 1}}), InputError);     // empty
  EXPECT_THROW(plane.add_patch({0.3, 0.4, 0.0, NAN, {1, 1, 1}}), InputError);
  try {
    plane.add_patch({0.3, 0.4, 0.0, 0.1, {1, -1, 1}});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("friction patch 2: the backward friction coefficient"), std::string::npos)
        << e.what();
  }
}
