// The static preload a run on a floor starts from (model/floor_preload.hpp): it holds the
// floor's own face set, so that a body lying on part of its bottom starts in equilibrium.
#include <gtest/gtest.h>

#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/simulation.hpp"

using namespace elastoslide;

// A beam (0.08 × 0.01 × 0.01 m, 8×1×1, E = 1 MPa) whose head half lies on the floor (face set
// "head_half": the bottom faces of the elements beyond Z = l/2); its tail half overhangs. The
// initial acceleration a₀ (M a₀ = −G₀) of the preloaded state is zero up to Newton's tolerance
// on the preload: a preload that held the whole bottom would leave the tail, unsupported in
// the run, accelerating at about g.
TEST(FloorPreload, HoldsTheFloorsOwnFaceSet) {
  HexMesh mesh = make_beam_mesh(0.08, 0.01, 0.01, 8, 1, 1);
  std::vector<Face> head_half;
  for (const Face& f : mesh.face_set("bottom"))
    if (mesh.element_nodes(f.element).col(2).mean() > 0.04) head_half.push_back(f);
  ASSERT_EQ(head_half.size(), 4u);
  add_face_set(mesh, "head_half", head_half);
  DynamicLoads loads;
  loads.gravity = 9.81;
  Simulation sim(mesh, StVenantKirchhoff(ElasticConstants(1e6, 0.45, 1e3)), ElementTechnology::stabilized,
                       FloorSpec{RoughPlane(0.5, 1e-4, NormalPressure::weight), "head_half"}, loads, {});
  sim.initialize(nullptr, nullptr);
  const VecX& a = sim.state().a;
  ASSERT_GT(a.size(), 0);
  EXPECT_LT(a.cwiseAbs().maxCoeff(), 1e-3 * loads.gravity);
}
