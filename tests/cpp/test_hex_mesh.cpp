// Tests for mesh/hex_mesh: validation of nodes, connectivity and Jacobians; named sets.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "elastoslide/element/hex8.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/mesh/hex_mesh.hpp"

namespace es = elastoslide;

namespace {

// Two unit cubes stacked along Z: nodes 0-3 at Z=0, 4-7 at Z=1, 8-11 at Z=2.
es::NodeArray two_cube_nodes() {
  es::NodeArray x(12, 3);
  for (int layer = 0; layer < 3; ++layer) {
    x.row(4 * layer + 0) << 0, 0, layer;
    x.row(4 * layer + 1) << 1, 0, layer;
    x.row(4 * layer + 2) << 1, 1, layer;
    x.row(4 * layer + 3) << 0, 1, layer;
  }
  return x;
}

es::ElementArray two_cube_elements() {
  es::ElementArray c(2, 8);
  c.row(0) << 0, 1, 2, 3, 4, 5, 6, 7;
  c.row(1) << 4, 5, 6, 7, 8, 9, 10, 11;
  return c;
}

// Returns the InputError message thrown by make_hex_mesh, failing the test if none is thrown.
std::string mesh_error(const es::NodeArray& x, const es::ElementArray& c) {
  try {
    es::make_hex_mesh(x, c);
  } catch (const es::InputError& error) {
    return error.what();
  }
  ADD_FAILURE() << "make_hex_mesh did not throw";
  return {};
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

}  // namespace

TEST(HexMesh, ValidTwoCubeMesh) {
  const es::HexMesh mesh = es::make_hex_mesh(two_cube_nodes(), two_cube_elements());
  ASSERT_EQ(mesh.num_nodes(), 12);
  ASSERT_EQ(mesh.num_elements(), 2);
  const es::Mat83 x = mesh.element_nodes(1);
  EXPECT_EQ(x(0, 2), 1.0);
  EXPECT_EQ(x(6, 0), 1.0);
  EXPECT_EQ(x(6, 2), 2.0);
  EXPECT_NEAR(es::hex8::geometry(x).volume, 1.0, 1e-14);
}

TEST(HexMesh, ValidDistortedSingleElementPasses) {
  es::NodeArray x(8, 3);
  x << 0.0, 0.0, 0.0,  //
      1.3, 0.1, -0.1,  //
      1.1, 0.9, 0.2,   //
      -0.2, 1.2, 0.0,  //
      0.1, -0.1, 1.0,  //
      0.9, 0.2, 1.3,   //
      1.4, 1.1, 0.9,   //
      0.0, 0.8, 1.1;
  es::ElementArray c(1, 8);
  c << 0, 1, 2, 3, 4, 5, 6, 7;
  ASSERT_GT(es::hex8::min_jacobian(x), 0.0);
  const es::HexMesh mesh = es::make_hex_mesh(x, c);
  EXPECT_EQ(mesh.num_elements(), 1);
  EXPECT_GT(es::hex8::geometry(mesh.element_nodes(0)).volume, 0.5);
}

TEST(HexMesh, UnusedNodesAreAllowed) {
  es::NodeArray x(13, 3);
  x.topRows(12) = two_cube_nodes();
  x.row(12) << 5, 5, 5;
  EXPECT_EQ(es::make_hex_mesh(x, two_cube_elements()).num_nodes(), 13);
}

TEST(HexMesh, InvertedElementNamesElementIndex) {
  es::ElementArray c = two_cube_elements();
  std::swap(c(1, 0), c(1, 1));  // element 1: two nodes swapped
  const std::string message = mesh_error(two_cube_nodes(), c);
  EXPECT_TRUE(contains(message, "element 1")) << message;
  EXPECT_TRUE(contains(message, "non-positive Jacobian")) << message;
  EXPECT_TRUE(contains(message, "inverted or badly ordered element")) << message;
}

TEST(HexMesh, MirroredElementIsInverted) {
  es::ElementArray c = two_cube_elements();
  c.row(0) << 4, 5, 6, 7, 0, 1, 2, 3;  // layers swapped: det J = -1/8 everywhere
  const std::string message = mesh_error(two_cube_nodes(), c);
  EXPECT_TRUE(contains(message, "element 0")) << message;
  EXPECT_TRUE(contains(message, "min det J = -0.125")) << message;
}

TEST(HexMesh, ConnectivityOutOfRange) {
  es::ElementArray c = two_cube_elements();
  c(1, 5) = 12;
  std::string message = mesh_error(two_cube_nodes(), c);
  EXPECT_TRUE(contains(message, "element 1")) << message;
  EXPECT_TRUE(contains(message, "node id 12")) << message;
  EXPECT_TRUE(contains(message, "out of range")) << message;

  c(1, 5) = -1;
  message = mesh_error(two_cube_nodes(), c);
  EXPECT_TRUE(contains(message, "node id -1")) << message;
}

TEST(HexMesh, RepeatedNodeInElement) {
  es::ElementArray c = two_cube_elements();
  c(0, 7) = c(0, 4);
  const std::string message = mesh_error(two_cube_nodes(), c);
  EXPECT_TRUE(contains(message, "element 0")) << message;
  EXPECT_TRUE(contains(message, "repeats node 4")) << message;
}

TEST(HexMesh, NonFiniteCoordinate) {
  es::NodeArray x = two_cube_nodes();
  x(7, 1) = std::numeric_limits<double>::quiet_NaN();
  std::string message = mesh_error(x, two_cube_elements());
  EXPECT_TRUE(contains(message, "node 7")) << message;
  EXPECT_TRUE(contains(message, "non-finite")) << message;

  x(7, 1) = 1.0;
  x(3, 0) = std::numeric_limits<double>::infinity();
  message = mesh_error(x, two_cube_elements());
  EXPECT_TRUE(contains(message, "node 3")) << message;
}

TEST(HexMesh, EmptyArrays) {
  EXPECT_TRUE(contains(mesh_error(es::NodeArray(0, 3), two_cube_elements()), "node array is empty"));
  EXPECT_TRUE(contains(mesh_error(two_cube_nodes(), es::ElementArray(0, 8)), "element array is empty"));
}

TEST(HexMesh, FlatElementIsDegenerate) {
  es::NodeArray x = two_cube_nodes();
  for (int i = 8; i < 12; ++i) x(i, 2) = 1.0;  // top layer of element 1 collapsed onto its bottom
  const std::string message = mesh_error(x, two_cube_elements());
  EXPECT_TRUE(contains(message, "element 1")) << message;
  EXPECT_TRUE(contains(message, "degenerate")) << message;
}

TEST(HexMesh, WedgeCollapsedElementIsRejected) {
  es::NodeArray x = two_cube_nodes();
  x.row(9) = x.row(8);  // an edge collapsed: det J = 0 at two corners
  const std::string message = mesh_error(x, two_cube_elements());
  EXPECT_TRUE(contains(message, "element 1")) << message;
  EXPECT_TRUE(contains(message, "non-positive Jacobian")) << message;
}

TEST(HexMesh, NodeAndFaceSets) {
  es::HexMesh mesh = es::make_hex_mesh(two_cube_nodes(), two_cube_elements());
  es::add_node_set(mesh, "base", {3, 1, 0, 2, 1});
  ASSERT_EQ(mesh.node_set("base"), (std::vector<es::Index>{0, 1, 2, 3}));
  es::add_face_set(mesh, "ends", {{1, 1}, {0, 0}, {1, 1}});
  ASSERT_EQ(mesh.face_set("ends").size(), 2u);
  EXPECT_EQ(mesh.face_set("ends")[0].element, 0);
  EXPECT_EQ(mesh.face_set("ends")[1].local_face, 1);
  EXPECT_EQ(es::nodes_of_faces(mesh, mesh.face_set("ends")), (std::vector<es::Index>{0, 1, 2, 3, 8, 9, 10, 11}));
  // Face 2 (η = -1) of both elements: the Y = 0 side.
  EXPECT_EQ(es::nodes_of_faces(mesh, {{0, 2}, {1, 2}}), (std::vector<es::Index>{0, 1, 4, 5, 8, 9}));

  try {
    mesh.node_set("tail");
    FAIL() << "no throw";
  } catch (const es::InputError& error) {
    EXPECT_TRUE(contains(error.what(), "'tail'")) << error.what();
    EXPECT_TRUE(contains(error.what(), "base")) << error.what();
  }
  try {
    mesh.face_set("bottom");
    FAIL() << "no throw";
  } catch (const es::InputError& error) {
    EXPECT_TRUE(contains(error.what(), "ends")) << error.what();
  }
  EXPECT_THROW(es::add_node_set(mesh, "bad", {0, 12}), es::InputError);
  EXPECT_THROW(es::add_face_set(mesh, "bad", {{2, 0}}), es::InputError);
  EXPECT_THROW(es::add_face_set(mesh, "bad", {{0, 6}}), es::InputError);
  EXPECT_THROW(mesh.element_nodes(2), es::InputError);
}

TEST(HexMesh, FaceOrderingIsOutward) {
  // Face normals from the ccw node order point away from the element centre.
  const es::HexMesh mesh = es::make_hex_mesh(two_cube_nodes(), two_cube_elements());
  const es::Mat83 x = mesh.element_nodes(0);
  const es::Vec3 centre = x.colwise().mean().transpose();
  for (int f = 0; f < 6; ++f) {
    const auto& n = es::hex8::faces[f];
    const es::Vec3 a = x.row(n[0]).transpose(), b = x.row(n[1]).transpose(), d = x.row(n[3]).transpose();
    const es::Vec3 normal = (b - a).cross(d - a);
    const es::Vec3 face_centre = (x.row(n[0]) + x.row(n[1]) + x.row(n[2]) + x.row(n[3])).transpose() / 4;
    EXPECT_GT(normal.dot(face_centre - centre), 0.0) << "face " << f;
  }
}

TEST(HexMesh, EmptySetsAreRejectedByName) {
  es::HexMesh mesh = es::make_hex_mesh(two_cube_nodes(), two_cube_elements());
  try {
    es::add_face_set(mesh, "bottom", {});
    FAIL() << "no throw";
  } catch (const es::InputError& error) {
    EXPECT_TRUE(contains(error.what(), "'bottom'") && contains(error.what(), "empty")) << error.what();
  }
  try {
    es::add_node_set(mesh, "clamp", {});
    FAIL() << "no throw";
  } catch (const es::InputError& error) {
    EXPECT_TRUE(contains(error.what(), "'clamp'") && contains(error.what(), "empty")) << error.what();
  }
}

TEST(HexMesh, QuadsAreMatchedToElementFaces) {
  const es::HexMesh mesh = es::make_hex_mesh(two_cube_nodes(), two_cube_elements());
  // Boundary faces in either orientation: the Z = 0 end (element 0, face 0) and the X = 1 side
  // of element 1 (face 3: nodes 5, 6, 10, 9).
  EXPECT_EQ(es::faces_of_quads(mesh, {{0, 1, 2, 3}, {3, 2, 1, 0}, {5, 6, 10, 9}}),
            (std::vector<es::Face>{{0, 0}, {0, 0}, {1, 3}}));
  // The shared face Z = 1: from the element it faces out of, by the quad's orientation.
  EXPECT_EQ(es::faces_of_quads(mesh, {{4, 5, 6, 7}}), (std::vector<es::Face>{{0, 1}}));
  EXPECT_EQ(es::faces_of_quads(mesh, {{4, 7, 6, 5}}), (std::vector<es::Face>{{1, 0}}));
  for (const std::vector<std::array<es::Index, 4>>& bad :
       {std::vector<std::array<es::Index, 4>>{{0, 1, 2, 3}, {0, 1, 5, 6}}, {{0, 1, 1, 3}}}) {
    try {
      es::faces_of_quads(mesh, bad);
      FAIL() << "no throw";
    } catch (const es::InputError& error) {
      EXPECT_TRUE(contains(error.what(), "quad " + std::to_string(bad.size() - 1)) &&
                  contains(error.what(), "not a face"))
          << error.what();
    }
  }
  EXPECT_THROW(es::faces_of_quads(mesh, {}), es::InputError);
}
