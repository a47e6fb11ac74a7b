// Tests for mesh/boundary_faces: the skin of a hex8 mesh, counted, oriented and closed.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>

#include "elastoslide/error.hpp"
#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/mesh/boundary_faces.hpp"

namespace es = elastoslide;

namespace {

constexpr double length = 0.1, width = 0.02, height = 0.01;

es::Vec3 node(const es::HexMesh& mesh, es::Index id) { return mesh.nodes.row(id).transpose(); }

// Area vector of a quad with corners 0..3 in order: half the cross product of its diagonals
// (exact for a planar quad; its direction is the right-hand normal).
es::Vec3 area_vector(const es::HexMesh& mesh, const es::FaceNodeArray& ids, es::Index f) {
  return 0.5 * (node(mesh, ids(f, 2)) - node(mesh, ids(f, 0))).cross(node(mesh, ids(f, 3)) - node(mesh, ids(f, 1)));
}

es::Vec3 centroid(const es::HexMesh& mesh, const es::FaceNodeArray& ids, es::Index f) {
  es::Vec3 c = es::Vec3::Zero();
  for (int k = 0; k < 4; ++k) c += node(mesh, ids(f, k)) / 4;
  return c;
}

}  // namespace

// A box of nx × ny × nz elements has 2(nx ny + ny nz + nz nx) faces on its surface.
TEST(BoundaryFaces, BoxCountIsTheSurfaceFaceCount) {
  for (const auto& [nz, nx, ny] : {std::array<int, 3>{1, 1, 1}, {4, 2, 3}, {7, 1, 2}, {3, 3, 3}}) {
    const es::HexMesh mesh = es::make_beam_mesh(length, width, height, nz, nx, ny);
    EXPECT_EQ(static_cast<int>(es::boundary_faces(mesh).size()), 2 * (nx * ny + ny * nz + nz * nx))
        << nz << " x " << nx << " x " << ny;
  }
}

// Every boundary face lies on one of the box's six planes, and its right-hand normal is
// that plane's outward normal.
TEST(BoundaryFaces, EachFaceLiesOnTheBoxSurfaceFacingOut) {
  const es::HexMesh mesh = es::make_beam_mesh(length, width, height, 5, 2, 3);
  const es::FaceNodeArray ids = es::face_node_ids(mesh, es::boundary_faces(mesh));
  const es::Vec3 low(-width / 2, 0, 0), high(width / 2, height, length);
  const double tolerance = 1e-12 * length;
  for (es::Index f = 0; f < ids.rows(); ++f) {
    const es::Vec3 c = centroid(mesh, ids, f);
    const es::Vec3 n = area_vector(mesh, ids, f).normalized();
    int planes = 0;
    for (int axis = 0; axis < 3; ++axis) {
      if (std::abs(c[axis] - low[axis]) <= tolerance) {
        ++planes;
        EXPECT_NEAR(n[axis], -1.0, 1e-12) << "face " << f << " on the low plane of axis " << axis;
      }
      if (std::abs(c[axis] - high[axis]) <= tolerance) {
        ++planes;
        EXPECT_NEAR(n[axis], 1.0, 1e-12) << "face " << f << " on the high plane of axis " << axis;
      }
    }
    EXPECT_EQ(planes, 1) << "face " << f << " at (" << c.transpose() << ") is not on the box surface";
  }
}

// The faces close the body: their area vectors sum to zero and, by the divergence
// theorem, (1/3) Σ c·A is the enclosed volume — also on a mesh of skewed elements.
TEST(BoundaryFaces, SurfaceIsClosedAndEnclosesTheVolume) {
  es::HexMesh box = es::make_beam_mesh(length, width, height, 4, 2, 2);
  // Shear every section in X by 0.2 Z: the elements become parallelepipeds of the same volume.
  es::NodeArray sheared = box.nodes;
  sheared.col(0) += 0.2 * sheared.col(2);
  const es::HexMesh mesh = es::make_hex_mesh(sheared, box.elements);
  const es::FaceNodeArray ids = es::face_node_ids(mesh, es::boundary_faces(mesh));
  es::Vec3 total = es::Vec3::Zero();
  double volume = 0;
  for (es::Index f = 0; f < ids.rows(); ++f) {
    total += area_vector(mesh, ids, f);
    volume += centroid(mesh, ids, f).dot(area_vector(mesh, ids, f)) / 3;
  }
  EXPECT_LT(total.norm(), 1e-14 * length * length);
  EXPECT_NEAR(volume, length * width * height, 1e-12 * length * width * height);
}

// Two cubes stacked along Z share one face: 10 of their 12 faces are boundary, the
// shared one (nodes 4-7) is not.
TEST(BoundaryFaces, SharedFaceIsInterior) {
  const es::HexMesh mesh = es::make_beam_mesh(2.0, 1.0, 1.0, 2, 1, 1);
  const std::vector<es::Face> faces = es::boundary_faces(mesh);
  ASSERT_EQ(faces.size(), 10u);
  for (const es::Face& f : faces)
    EXPECT_FALSE((f.element == 0 && f.local_face == 1) || (f.element == 1 && f.local_face == 0))
        << "the shared face (element " << f.element << ", local face " << f.local_face << ") is listed";
}

TEST(BoundaryFaces, FaceSharedByThreeElementsIsAnInputError) {
  const es::HexMesh cube = es::make_beam_mesh(1.0, 1.0, 1.0, 1, 1, 1);
  es::ElementArray three(3, 8);
  for (int k = 0; k < 3; ++k) three.row(k) = cube.elements.row(0);
  const es::HexMesh mesh = es::make_hex_mesh(cube.nodes, three);
  try {
    es::boundary_faces(mesh);
    FAIL() << "no InputError for three elements on one face";
  } catch (const es::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("belongs to 3 elements"), std::string::npos) << error.what();
  }
}

TEST(BoundaryFaces, FaceNodeIdsRejectsAFaceOutsideTheMesh) {
  const es::HexMesh mesh = es::make_beam_mesh(1.0, 1.0, 1.0, 1, 1, 1);
  EXPECT_THROW(es::face_node_ids(mesh, {{0, 6}}), es::InputError);
  EXPECT_THROW(es::face_node_ids(mesh, {{1, 0}}), es::InputError);
}
