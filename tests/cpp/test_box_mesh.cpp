// Tests for mesh/box_mesh: the structured beam mesh, its sets, numbering and validation.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "elastoslide/element/hex8.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/mesh/box_mesh.hpp"
#include "input_error_message.hpp"

namespace es = elastoslide;
using elastoslide::testing::input_error_message;

namespace {

constexpr double l = 0.1, b = 0.005, h = 0.004;
constexpr int nz = 4, nx = 2, ny = 3;

const es::HexMesh& beam() {
  static const es::HexMesh mesh = es::make_beam_mesh(l, b, h, nz, nx, ny);
  return mesh;
}

}  // namespace

TEST(BoxMesh, Counts) {
  EXPECT_EQ(beam().num_nodes(), (nz + 1) * (nx + 1) * (ny + 1));  // 60
  EXPECT_EQ(beam().num_elements(), nz * nx * ny);                 // 24
}

TEST(BoxMesh, VolumeAndJacobians) {
  double volume = 0;
  for (es::Index e = 0; e < beam().num_elements(); ++e) {
    const es::Mat83 x = beam().element_nodes(e);
    EXPECT_GT(es::hex8::min_jacobian(x), 0.0) << "element " << e;
    volume += es::hex8::geometry(x).volume;
  }
  EXPECT_NEAR(volume, l * b * h, 1e-14 * l * b * h);
}

TEST(BoxMesh, Extents) {
  const es::NodeArray& x = beam().nodes;
  EXPECT_EQ(x.col(0).minCoeff(), -b / 2);
  EXPECT_EQ(x.col(0).maxCoeff(), b / 2);
  EXPECT_EQ(x.col(1).minCoeff(), 0.0);
  EXPECT_EQ(x.col(1).maxCoeff(), h);
  EXPECT_EQ(x.col(2).minCoeff(), 0.0);
  EXPECT_EQ(x.col(2).maxCoeff(), l);
}

TEST(BoxMesh, NodeSets) {
  const es::HexMesh& mesh = beam();
  struct Expect {
    const char* name;
    std::size_t size;
    int axis;
    double value;
  };
  const Expect sets[] = {{"tail", (nx + 1) * (ny + 1), 2, 0.0},
                         {"head", (nx + 1) * (ny + 1), 2, l},
                         {"bottom", (nx + 1) * (nz + 1), 1, 0.0},
                         {"top", (nx + 1) * (nz + 1), 1, h}};
  for (const Expect& s : sets) {
    const std::vector<es::Index>& ids = mesh.node_set(s.name);
    ASSERT_EQ(ids.size(), s.size) << s.name;
    for (es::Index i : ids) EXPECT_EQ(mesh.nodes(i, s.axis), s.value) << s.name << " node " << i;
    // The set holds every node on that plane.
    std::size_t on_plane = 0;
    for (es::Index i = 0; i < mesh.num_nodes(); ++i) on_plane += mesh.nodes(i, s.axis) == s.value;
    EXPECT_EQ(on_plane, s.size) << s.name;
  }
}

TEST(BoxMesh, FaceSets) {
  const es::HexMesh& mesh = beam();
  struct Expect {
    const char* name;
    std::size_t size;
    int axis;
    double value;
    double outward;  // sign of the outward normal along `axis`
  };
  const Expect sets[] = {{"tail", nx * ny, 2, 0.0, -1},
                         {"head", nx * ny, 2, l, +1},
                         {"bottom", nx * nz, 1, 0.0, -1},
                         {"top", nx * nz, 1, h, +1}};
  for (const Expect& s : sets) {
    const std::vector<es::Face>& faces = mesh.face_set(s.name);
    ASSERT_EQ(faces.size(), s.size) << s.name;
    double area = 0;
    for (const es::Face& f : faces) {
      const es::Mat83 x = mesh.element_nodes(f.element);
      const auto& n = es::hex8::faces[f.local_face];
      for (int a : n) EXPECT_EQ(x(a, s.axis), s.value) << s.name;
      // Planar rectangle: area normal from the ccw node order.
      const es::Vec3 normal =
          0.5 * (x.row(n[2]) - x.row(n[0])).transpose().cross((x.row(n[3]) - x.row(n[1])).transpose());
      EXPECT_GT(s.outward * normal[s.axis], 0.0) << s.name;
      area += normal.norm();
    }
    const double expected_area = s.axis == 2 ? b * h : b * l;
    EXPECT_NEAR(area, expected_area, 1e-14 * expected_area) << s.name;
    EXPECT_EQ(es::nodes_of_faces(mesh, faces), mesh.node_set(s.name)) << s.name;
  }
}

TEST(BoxMesh, SectionBySectionNumbering) {
  // Z is the slowest index: nodes of section k are k·(nx+1)(ny+1) .. (k+1)·(nx+1)(ny+1) - 1,
  // so an element spans at most two consecutive sections (small bandwidth).
  const es::HexMesh& mesh = beam();
  const int per_section = (nx + 1) * (ny + 1);
  for (es::Index i = 0; i < mesh.num_nodes(); ++i)
    EXPECT_NEAR(mesh.nodes(i, 2), l * (i / per_section) / nz, 1e-15) << "node " << i;
  int max_span = 0;
  for (es::Index e = 0; e < mesh.num_elements(); ++e)
    max_span = std::max(max_span, mesh.elements.row(e).maxCoeff() - mesh.elements.row(e).minCoeff());
  EXPECT_LE(max_span, 2 * per_section - 1);
  EXPECT_EQ(mesh.node_set("tail").back(), per_section - 1);
  EXPECT_EQ(mesh.node_set("head").front(), nz * per_section);
}

TEST(BoxMesh, LocalAxesFollowXYZ) {
  // Element 0 spans one cell from the corner (-b/2, 0, 0); ξ→X, η→Y, ζ→Z.
  const es::Mat83 x = beam().element_nodes(0);
  EXPECT_EQ(x(0, 0), -b / 2);
  EXPECT_NEAR(x(1, 0) - x(0, 0), b / nx, 1e-18);
  EXPECT_NEAR(x(3, 1) - x(0, 1), h / ny, 1e-18);
  EXPECT_NEAR(x(4, 2) - x(0, 2), l / nz, 1e-18);
}

TEST(BoxMesh, RejectsBadParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(input_error_message([&] { es::make_beam_mesh(0.0, b, h, 1, 1, 1); }).find("length"), std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_beam_mesh(l, -b, h, 1, 1, 1); }).find("width"), std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_beam_mesh(l, b, nan, 1, 1, 1); }).find("height"), std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_beam_mesh(std::numeric_limits<double>::infinity(), b, h, 1, 1, 1); })
                .find("length"),
            std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_beam_mesh(l, b, h, 0, 1, 1); }).find("nz"), std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_beam_mesh(l, b, h, 1, 0, 1); }).find("nx"), std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_beam_mesh(l, b, h, 1, 1, -2); }).find("ny"), std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_beam_mesh(l, b, h, 100000, 10000, 10000); }).find("too many"),
            std::string::npos);
}

TEST(BoxMesh, SingleElement) {
  const es::HexMesh mesh = es::make_beam_mesh(2.0, 1.0, 0.5, 1, 1, 1);
  EXPECT_EQ(mesh.num_nodes(), 8);
  EXPECT_EQ(mesh.num_elements(), 1);
  EXPECT_NEAR(es::hex8::geometry(mesh.element_nodes(0)).volume, 1.0, 1e-15);
  EXPECT_EQ(mesh.node_set("bottom"), (std::vector<es::Index>{0, 1, 4, 5}));
}

TEST(ProfiledBeamMesh, LinearTaperIsExactAndKeepsTheBottomOnThePlane) {
  // b and h linear in Z: the trilinear elements hold the profile exactly, so the volume is
  // ∫ b h dZ = l (b0 h0 + (b0 h1 + b1 h0) / 2 + b1 h1) / 3 to round-off.
  const double b0 = 0.006, b1 = 0.002, h0 = 0.005, h1 = 0.003;
  std::vector<double> widths, heights;
  for (int k = 0; k <= nz; ++k) {
    widths.push_back(b0 + (b1 - b0) * k / nz);
    heights.push_back(h0 + (h1 - h0) * k / nz);
  }
  const es::HexMesh mesh = es::make_profiled_beam_mesh(l, widths, heights, nx, ny);
  double volume = 0;
  for (es::Index e = 0; e < mesh.num_elements(); ++e) volume += es::hex8::geometry(mesh.element_nodes(e)).volume;
  const double expected = l * (b0 * h0 + 0.5 * (b0 * h1 + b1 * h0) + b1 * h1) / 3;
  EXPECT_NEAR(volume, expected, 1e-12 * expected);
  for (es::Index n : mesh.node_set("bottom")) EXPECT_EQ(mesh.nodes(n, 1), 0.0);
  for (es::Index n : mesh.node_set("head")) {
    EXPECT_LE(std::abs(mesh.nodes(n, 0)), b1 / 2 * (1 + 1e-15));
    EXPECT_LE(mesh.nodes(n, 1), h1 * (1 + 1e-15));
  }
  // Same numbering and sets as the prismatic beam.
  const es::HexMesh prismatic = es::make_beam_mesh(l, b, h, nz, nx, ny);
  EXPECT_EQ(mesh.elements, prismatic.elements);
  for (const char* name : {"tail", "head", "bottom", "top"}) {
    EXPECT_EQ(mesh.node_set(name), prismatic.node_set(name)) << name;
    EXPECT_EQ(mesh.face_set(name), prismatic.face_set(name)) << name;
  }
}

TEST(ProfiledBeamMesh, ConstantProfileIsTheBeam) {
  const es::HexMesh mesh = es::make_profiled_beam_mesh(l, std::vector<double>(nz + 1, b),
                                                       std::vector<double>(nz + 1, h), nx, ny);
  EXPECT_EQ(mesh.nodes, beam().nodes);  // bit for bit
}

TEST(ProfiledBeamMesh, RejectsBadProfilesBySection) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> good(3, b);
  EXPECT_NE(input_error_message([&] { es::make_profiled_beam_mesh(l, {b, nan, b}, good, 1, 1); })
                .find("width at section 1"),
            std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_profiled_beam_mesh(l, good, {h, h, 0.0}, 1, 1); })
                .find("height at section 2"),
            std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_profiled_beam_mesh(l, good, {h, h}, 1, 1); }).find("heights"),
            std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_profiled_beam_mesh(l, {b}, {h}, 1, 1); }).find("widths"),
            std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_profiled_beam_mesh(-l, good, good, 1, 1); }).find("length"),
            std::string::npos);
}
