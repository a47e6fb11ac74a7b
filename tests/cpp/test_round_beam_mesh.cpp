// Tests for mesh/round_beam_mesh: the O-grid's section against the disk's second moment
// π r⁴/4 and the closed-form area of its regular polygon, its sets, a tapered radius, bad
// parameters.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "elastoslide/element/hex8.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/loads/section_couple.hpp"
#include "elastoslide/mesh/round_beam_mesh.hpp"
#include "input_error_message.hpp"

namespace es = elastoslide;
using elastoslide::testing::input_error_message;

namespace {

constexpr double l = 0.1, r = 0.0025;
constexpr int nz = 5, n_around = 16, n_radial = 2, m = n_around / 4;

const es::HexMesh& rod() {
  static const es::HexMesh mesh = es::make_round_beam_mesh(l, std::vector<double>(nz + 1, r), n_around, n_radial);
  return mesh;
}

// The regular n-gon with circumradius R: area and centroidal second moment (n/24) R⁴ sin(2π/n)
// (2 + cos(2π/n)); and the circumradius that gives it the disk's π r⁴/4.
double polygon_area(int n, double radius) { return 0.5 * n * radius * radius * std::sin(2 * M_PI / n); }
double polygon_second_moment(int n, double radius) {
  const double a = 2 * M_PI / n;
  return n / 24.0 * std::pow(radius, 4) * std::sin(a) * (2 + std::cos(a));
}
double circumradius(int n, double disk_radius) {
  return disk_radius * std::pow(M_PI / 4 / polygon_second_moment(n, 1.0), 0.25);
}

double mesh_volume(const es::HexMesh& mesh) {
  double volume = 0;
  for (es::Index e = 0; e < mesh.num_elements(); ++e) {
    EXPECT_GT(es::hex8::min_jacobian(mesh.element_nodes(e)), 0.0) << "element " << e;
    volume += es::hex8::geometry(mesh.element_nodes(e)).volume;
  }
  return volume;
}

}  // namespace

TEST(RoundBeamMesh, Counts) {
  const int section_nodes = (m + 1) * (m + 1) + n_around * n_radial, section_elements = m * m + n_around * n_radial;
  EXPECT_EQ(rod().num_nodes(), (nz + 1) * section_nodes);  // 6 × 57
  EXPECT_EQ(rod().num_elements(), nz * section_elements);  // 5 × 48
}

TEST(RoundBeamMesh, SectionHasTheDisksSecondMoment) {
  // Second moment about the section's centroid: the head couple's I = ∫ (X − X_c)² dA.
  const es::SectionCouple head(rod(), rod().face_set("head"));
  const double disk = M_PI * std::pow(r, 4) / 4;
  EXPECT_NEAR(head.second_moment(), disk, 1e-12 * disk);
  // The O-grid tiles the polygon through its n_around boundary nodes exactly; its area is
  // then 6.7e-5 short of the disk's at 16 around.
  const double area = polygon_area(n_around, circumradius(n_around, r));
  EXPECT_NEAR(mesh_volume(rod()), area * l, 1e-12 * area * l);
  EXPECT_NEAR(area / (M_PI * r * r) - 1, -6.7e-5, 1e-6);
}

TEST(RoundBeamMesh, SurfaceNodesLieOnTheCircleAndTheLowestOnThePlane) {
  const es::NodeArray& x = rod().nodes;
  const double rho = circumradius(n_around, r);
  for (es::Index n : rod().node_set("surface"))
    EXPECT_NEAR(std::hypot(x(n, 0), x(n, 1) - rho), rho, 1e-15) << "node " << n;
  EXPECT_EQ(x.col(1).minCoeff(), 0.0);  // exactly: the lowest node is on the floor
  EXPECT_NEAR(x.col(1).maxCoeff(), 2 * rho, 1e-18);
  EXPECT_NEAR(x.col(0).maxCoeff(), rho, 1e-18);
  EXPECT_NEAR(x.col(0).minCoeff(), -rho, 1e-18);
  EXPECT_EQ(x.col(2).maxCoeff(), l);
}

TEST(RoundBeamMesh, SetsAndOutwardFaces) {
  const es::HexMesh& mesh = rod();
  EXPECT_EQ(mesh.face_set("tail").size(), std::size_t(m * m + n_around * n_radial));
  EXPECT_EQ(mesh.face_set("head").size(), mesh.face_set("tail").size());
  EXPECT_EQ(mesh.face_set("surface").size(), std::size_t(nz * n_around));
  EXPECT_EQ(mesh.face_set("bottom").size(), std::size_t(nz * n_around / 2));
  EXPECT_EQ(mesh.node_set("surface").size(), std::size_t((nz + 1) * n_around));
  EXPECT_EQ(mesh.node_set("bottom").size(), std::size_t((nz + 1) * (n_around / 2 + 1)));  // both ends of the arc
  const double rho = circumradius(n_around, r);
  for (es::Index n : mesh.node_set("bottom")) EXPECT_LE(mesh.nodes(n, 1), rho + 1e-18);
  // Outward normals (right-hand rule over the face's nodes): radial on the surface, ∓Z at the ends.
  auto normal_and_centre = [&](const es::Face& f) {
    const auto& local = es::hex8::faces[f.local_face];
    const es::Mat83 x = mesh.element_nodes(f.element);
    const es::Vec3 a = x.row(local[0]).transpose(), b = x.row(local[1]).transpose(), d = x.row(local[3]).transpose();
    const es::Vec3 centre = 0.25 * (x.row(local[0]) + x.row(local[1]) + x.row(local[2]) + x.row(local[3])).transpose();
    return std::pair{es::Vec3((b - a).cross(d - a)), centre};
  };
  for (const es::Face& f : mesh.face_set("surface")) {
    const auto [n, c] = normal_and_centre(f);
    EXPECT_GT(n.dot(es::Vec3(c[0], c[1] - rho, 0)), 0.0) << "element " << f.element;
  }
  for (const es::Face& f : mesh.face_set("bottom")) EXPECT_LT(normal_and_centre(f).second[1], rho);
  for (const es::Face& f : mesh.face_set("tail")) EXPECT_LT(normal_and_centre(f).first[2], 0.0);
  for (const es::Face& f : mesh.face_set("head")) EXPECT_GT(normal_and_centre(f).first[2], 0.0);
}

TEST(RoundBeamMesh, TaperedRadiusKeepsTheBottomOnThePlane) {
  // r linear from 3 mm at the tail to 1 mm at the head: each section is the polygon scaled by
  // r(Z), so V = A_n(c_n) ∫ r² dZ = A_n(c_n) l (r0² + r0 r1 + r1²) / 3 exactly.
  const double r0 = 0.003, r1 = 0.001;
  std::vector<double> radii;
  for (int k = 0; k <= nz; ++k) radii.push_back(r0 + (r1 - r0) * k / nz);
  const es::HexMesh mesh = es::make_round_beam_mesh(l, radii, n_around, n_radial);
  const double volume = polygon_area(n_around, circumradius(n_around, 1.0)) * l * (r0 * r0 + r0 * r1 + r1 * r1) / 3;
  EXPECT_NEAR(mesh_volume(mesh), volume, 1e-12 * volume);
  for (es::Index n : mesh.node_set("bottom")) EXPECT_GE(mesh.nodes(n, 1), 0.0);
  EXPECT_EQ(mesh.nodes.col(1).minCoeff(), 0.0);
}

TEST(RoundBeamMesh, FewestElements) {
  // n_around = 4: the section is a square, one centre element; its side s has the disk's
  // second moment, s⁴/12 = π r⁴/4.
  const es::HexMesh mesh = es::make_round_beam_mesh(1.0, {0.5, 0.5}, 4, 1);
  EXPECT_EQ(mesh.num_elements(), 5);
  EXPECT_NEAR(mesh_volume(mesh), std::sqrt(3 * M_PI) * 0.25, 1e-15);  // s² = √(3π) r²
}

TEST(RoundBeamMesh, RejectsBadParameters) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<double> radii(3, r);
  EXPECT_NE(input_error_message([&] { es::make_round_beam_mesh(0.0, radii, 16, 2); }).find("length"),
            std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_round_beam_mesh(l, {r}, 16, 2); }).find("radii"), std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_round_beam_mesh(l, {r, r, nan}, 16, 2); }).find("radius at section 2"),
            std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_round_beam_mesh(l, {r, -r, r}, 16, 2); }).find("radius at section 1"),
            std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_round_beam_mesh(l, radii, 6, 2); }).find("n_around"), std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_round_beam_mesh(l, radii, 0, 2); }).find("n_around"), std::string::npos);
  EXPECT_NE(input_error_message([&] { es::make_round_beam_mesh(l, radii, 16, 0); }).find("n_radial"),
            std::string::npos);
}
