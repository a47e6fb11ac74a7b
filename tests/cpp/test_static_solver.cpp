// Static equilibrium against references: the nonlinear patch test on a distorted mesh,
// and the roll-up of a cantilever under a follower end moment compared with the
// inextensible elastica (tip x = l(1 − cos θ)/θ, z = l sin θ/θ, θ = M l/(E I)).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/mesh/round_beam_mesh.hpp"
#include "elastoslide/model/static_solver.hpp"
#include "validation_record.hpp"

using namespace elastoslide;

namespace {

Material material(bool neo_hookean, Scalar young, Scalar poisson) {
  const ElasticConstants k(young, poisson, 1.7e3);
  if (neo_hookean) return NeoHookean(k);
  return StVenantKirchhoff(k);
}

// 3×3×3 mesh of the unit cube with every interior node moved off the grid.
HexMesh distorted_cube() {
  const HexMesh grid = make_beam_mesh(1.0, 1.0, 1.0, 3, 3, 3);
  NodeArray x = grid.nodes;
  for (Index n = 0; n < x.rows(); ++n) {
    const Vec3 p = x.row(n).transpose();
    const bool interior = std::abs(std::abs(p[0]) - 0.5) > 1e-9 && p[1] > 1e-9 && p[1] < 1 - 1e-9 && p[2] > 1e-9 &&
                          p[2] < 1 - 1e-9;
    if (interior) x.row(n) += 0.08 * Vec3(std::sin(3.0 * n), std::cos(5.0 * n), std::sin(7.0 * n + 1)).transpose();
  }
  return make_hex_mesh(x, grid.elements);
}

class PatchTest : public ::testing::TestWithParam<std::tuple<ElementTechnology, bool>> {};

TEST_P(PatchTest, HomogeneousFiniteStretchIsExact) {
  const auto [technology, neo_hookean] = GetParam();
  const HexMesh mesh = distorted_cube();
  // Boundary nodes: on any face of the cube.
  std::vector<NodeComponent> fixed;
  for (Index n = 0; n < mesh.num_nodes(); ++n) {
    const Vec3 p = mesh.nodes.row(n).transpose();
    if (std::abs(std::abs(p[0]) - 0.5) < 1e-9 || p[1] < 1e-9 || p[1] > 1 - 1e-9 || p[2] < 1e-9 || p[2] > 1 - 1e-9)
      for (int i = 0; i < 3; ++i) fixed.push_back({n, i});
  }
  Mat3 a;  // 20 % stretch, 10 % compression, shear
  a << 0.2, 0.05, 0.02, 0.0, -0.1, 0.04, 0.03, 0.0, 0.1;
  LoadState loads;
  loads.prescribed_displacement = mesh.nodes * a.transpose();
  const Model model(mesh, material(neo_hookean, 1e6, 0.3), technology, fixed, {});
  StaticOptions options;
  options.steps = 2;
  const StaticResult result = solve_static(model, loads, options);
  ASSERT_TRUE(result.completed) << result.failure;
  const NodeArray error = result.displacements.back() - loads.prescribed_displacement;
  EXPECT_LT(error.cwiseAbs().maxCoeff(), 1e-10 * loads.prescribed_displacement.cwiseAbs().maxCoeff());
}

std::string case_name(ElementTechnology technology, bool neo_hookean) {
  return std::string(technology == ElementTechnology::plain ? "Plain" : "Stabilized") +
         (neo_hookean ? "NeoHookean" : "StVenantKirchhoff");
}

INSTANTIATE_TEST_SUITE_P(ElementsAndMaterials, PatchTest,
                         ::testing::Combine(::testing::Values(ElementTechnology::plain, ElementTechnology::stabilized),
                                            ::testing::Bool()),
                         [](const auto& info) { return case_name(std::get<0>(info.param), std::get<1>(info.param)); });

// b⁴/12 of a square section of side b [m].
Scalar square_inertia(Scalar b) { return b * b * b * b / 12; }

struct RollUp {
  StaticResult result;
  Scalar length;
  std::vector<Index> head;
  // Distance of the head centroid from the elastica tip at kept step k, over l; the end angle
  // θ = 2π f · scale at load factor f (scale: the moment's fraction of 2π E I / l, times the
  // reference I over the section's).
  Scalar tip_error(std::size_t k, const HexMesh& mesh, Scalar scale = 1) const {
    Vec3 tip = Vec3::Zero();
    for (Index n : head) tip += (mesh.nodes.row(n) + result.displacements[k].row(n)).transpose() / head.size();
    const Scalar theta = 2 * M_PI * result.load_factors[k] * scale;
    const Scalar x = length * (1 - std::cos(theta)) / theta, z = length * std::sin(theta) / theta;
    return std::hypot(tip[0] - x, tip[2] - z) / length;
  }
};

// Clamped tail, follower moment M = fraction · 2π E I / l at the head in `steps` load steps;
// I [m⁴] the reference second moment about Y.
RollUp roll_up(const HexMesh& mesh, const Material& law, ElementTechnology technology, Scalar length, Scalar inertia,
               int steps, Scalar fraction = 1) {
  std::vector<NodeComponent> clamp;
  for (Index n : mesh.node_set("tail"))
    for (int i = 0; i < 3; ++i) clamp.push_back({n, i});
  const Model model(mesh, law, technology, clamp, {SectionCouple(mesh, mesh.face_set("head"))});
  LoadState loads;
  loads.couple_moments = {fraction * 2 * M_PI * constants_of(law).young * inertia / length};
  StaticOptions options;
  options.steps = steps;
  return {solve_static(model, loads, options), length, mesh.node_set("head")};
}

TEST(RollUp, SlenderBeamFollowsTheElastica) {
  // l = 0.1, b = h = 0.001, ν = 0, mesh 50×1×1, 20 steps: tip within 1 % of l at θ = π/2, π, 3π/2, 2π.
  const HexMesh mesh = make_beam_mesh(0.1, 0.001, 0.001, 50, 1, 1);
  const RollUp r = roll_up(mesh, material(false, 1.7e8, 0.0), ElementTechnology::stabilized, 0.1, square_inertia(0.001), 20);
  ASSERT_TRUE(r.result.completed) << r.result.failure;
  for (std::size_t k : {4u, 9u, 14u, 19u}) {
    const int quarter_turns = static_cast<int>(std::lround(4 * r.result.load_factors[k]));
    validation::below("roll_up.slender_tip_error_" + std::to_string(quarter_turns) + "_quarter_turns",
                      r.tip_error(k, mesh), 0.01);
    std::cout << "[roll-up 50x1x1 stabilized] theta/pi = " << 2 * r.result.load_factors[k]
              << "  tip error / l = " << r.tip_error(k, mesh) << "\n";
  }
  // The section angle is θ itself.
  EXPECT_NEAR(r.result.couple_angles.back()[0], 2 * M_PI, 0.01 * 2 * M_PI);
}

TEST(RollUp, RoundBeamBendsAtTheCurvatureOfTheDisk) {
  // l = 0.1, r = 0.5 mm (l/d = 100), ν = 0, mesh 50 along × 16 around × 2 across the ring;
  // follower head moment up to M = (π/2) E I_disk / l, I_disk = π r⁴/4, in 5 steps. Reference:
  // the elastica of curvature κ = M / (E I_disk). The mesh's section is the 16-gon with the
  // disk's I (test_round_beam_mesh), so what the 2 % bounds (end angle; head centroid from the
  // elastica's tip, over l) is the element's error in bending on the O-grid (measured 0.4 %;
  // 4 % with 1 element across the ring).
  const Scalar r = 0.0005, quarter = 0.25;
  const Scalar disk = M_PI * std::pow(r, 4) / 4;
  const HexMesh mesh = make_round_beam_mesh(0.1, std::vector<Scalar>(51, r), 16, 2);
  const RollUp ru = roll_up(mesh, material(false, 1.7e8, 0.0), ElementTechnology::stabilized, 0.1, disk, 5, quarter);
  ASSERT_TRUE(ru.result.completed) << ru.result.failure;
  for (std::size_t k : {2u, 4u}) {
    const Scalar f = ru.result.load_factors[k], theta = 2 * M_PI * f * quarter;  // θ = M l / (E I_disk)
    const Scalar angle = ru.result.couple_angles[k][0];
    std::cout << "[roll-up round 50 x 16 around x 2] theta/pi = " << theta / M_PI
              << "  end angle / (M l / E I_disk) - 1 = " << angle / theta - 1
              << "  tip error / l = " << ru.tip_error(k, mesh, quarter) << "\n";
    const std::string step = std::to_string(k + 1) + "_of_5";
    validation::near_relative("roll_up.round_end_angle_" + step, angle, theta, 0.02, "rad");
    validation::below("roll_up.round_tip_error_" + step, ru.tip_error(k, mesh, quarter), 0.02);
  }
}

TEST(RollUp, PlainElementLocksOnTheSlenderBeam) {
  // Same problem, full-integration element: parasitic shear makes it ~3× too stiff.
  const HexMesh mesh = make_beam_mesh(0.1, 0.001, 0.001, 50, 1, 1);
  const RollUp r = roll_up(mesh, material(false, 1.7e8, 0.0), ElementTechnology::plain, 0.1, square_inertia(0.001), 20);
  ASSERT_TRUE(r.result.completed) << r.result.failure;
  const Scalar error = r.tip_error(9, mesh);  // θ = π
  std::cout << "[roll-up 50x1x1 plain] theta/pi = 1  tip error / l = " << error
            << "  end angle / (2 pi) = " << r.result.couple_angles.back()[0] / (2 * M_PI) << "\n";
  validation::above("roll_up.plain_tip_error_half_turn", error, 0.3);
  // End rotation about a third of the elastica's.
  EXPECT_LT(r.result.couple_angles.back()[0], 0.5 * 2 * M_PI);
}

TEST(RollUp, DeadCoupleCannotCurlPastItsCosineLimit) {
  // A dead couple keeps its force direction, so its moment is M cos θ and a uniform
  // arc needs θ = (M l / E I) cos θ: θ ≈ 1.352 rad at M = 2π E I / l.
  const HexMesh mesh = make_beam_mesh(0.1, 0.001, 0.001, 50, 1, 1);
  std::vector<NodeComponent> clamp;
  for (Index n : mesh.node_set("tail"))
    for (int i = 0; i < 3; ++i) clamp.push_back({n, i});
  const Material law = material(false, 1.7e8, 0.0);
  const Model model(mesh, law, ElementTechnology::stabilized, clamp,
                    {SectionCouple(mesh, mesh.face_set("head"), /*follower=*/false)});
  const Scalar inertia = std::pow(0.001, 4) / 12, stiffness = 1.7e8 * inertia / 0.1;
  LoadState loads;
  loads.couple_moments = {2 * M_PI * stiffness};
  StaticOptions options;
  options.steps = 20;
  const StaticResult r = solve_static(model, loads, options);
  ASSERT_TRUE(r.completed) << r.failure;
  Scalar theta = 1.3;  // root of θ = 2π cos θ by Newton
  for (int k = 0; k < 50; ++k) theta -= (theta - 2 * M_PI * std::cos(theta)) / (1 + 2 * M_PI * std::sin(theta));
  validation::near_relative("dead_couple.end_angle", r.couple_angles.back()[0], theta, 0.01, "rad");
  std::cout << "[dead couple] end angle " << r.couple_angles.back()[0] << " rad, cosine limit " << theta << " rad\n";
}

// Paper beam l = 0.1, b = h = 0.005, ν = 0.48, mesh 40×2×2, M ramped to 2πEI/l in 40
// steps (outer-fibre strain 8 % at θ = π, 16 % at 2π). Records how far each
// material/element pair gets and its tip error at θ = π/2, π, 3π/2, 2π.
class PaperBeamRollUp : public ::testing::TestWithParam<std::tuple<bool, ElementTechnology>> {};

TEST_P(PaperBeamRollUp, ElasticaUpToTwoPi) {
  const auto [neo_hookean, technology] = GetParam();
  const HexMesh mesh = make_beam_mesh(0.1, 0.005, 0.005, 40, 2, 2);
  const RollUp r = roll_up(mesh, material(neo_hookean, 1.7e8, 0.48), technology, 0.1, square_inertia(0.005), 40);
  const std::size_t kept = r.result.load_factors.size();
  std::cout << "[roll-up 40x2x2 " << (technology == ElementTechnology::plain ? "plain " : "stabilized ")
            << (neo_hookean ? "NeoHookean" : "StVenantKirchhoff") << "] load reached M/M_2pi = "
            << (kept ? r.result.load_factors.back() : 0.0)
            << ", end angle/pi = " << (kept ? r.result.couple_angles.back()[0] / M_PI : 0.0)
            << (r.result.completed ? "" : " (stopped: " + r.result.failure + ")")
            << "; tip error / l at theta = pi/2, pi, 3pi/2, 2pi:";
  for (std::size_t k : {9u, 19u, 29u, 39u})
    if (k < kept) std::cout << " " << r.tip_error(k, mesh);
  std::cout << "\n";
  ASSERT_GE(kept, 20u) << r.result.failure;  // the load for θ = π was reached
  const std::string name = std::string("roll_up.paper_") + (neo_hookean ? "neo_hookean_" : "svk_") +
                           (technology == ElementTechnology::plain ? "plain" : "stabilized");
  if (technology == ElementTechnology::stabilized) {
    validation::below(name + "_tip_error_quarter_turn", r.tip_error(9, mesh), 0.02);  // θ = π/2
    validation::below(name + "_tip_error_half_turn", r.tip_error(19, mesh), 0.02);    // θ = π
    EXPECT_TRUE(r.result.completed);         // and on to 2π without hourglassing
  } else {
    // Locking: at the load for θ = π the plain element is far off the elastica.
    validation::above(name + "_tip_error_half_turn", r.tip_error(19, mesh), 0.1);
  }
}

INSTANTIATE_TEST_SUITE_P(MaterialsAndElements, PaperBeamRollUp,
                         ::testing::Combine(::testing::Bool(),
                                            ::testing::Values(ElementTechnology::stabilized, ElementTechnology::plain)),
                         [](const auto& info) { return case_name(std::get<1>(info.param), std::get<0>(info.param)); });

}  // namespace
