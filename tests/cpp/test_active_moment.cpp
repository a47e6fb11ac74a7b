// Active (muscle) moment: its nodal forces are those of the end couples −M (tail),
// +M (head) on the undeformed beam (1e-12), sum to zero and have zero moment on any
// deformed shape (1e-12), the element kernels take it as a stress with the same forces
// and their derivative (central differences) as load stiffness; a
// uniform M_a rolls a clamped beam into the elastica arc of curvature M/EI, and a tapered one
// deflects by ∫ M/(E I(Z)) (l − Z) dZ with its sections' own I (1 %); and a
// floating, frictionless body driven by a travelling wave keeps its centre of mass and
// its zero angular momentum.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <iostream>

#include "elastoslide/error.hpp"
#include "elastoslide/loads/active_moment.hpp"
#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/simulation.hpp"
#include "elastoslide/model/static_solver.hpp"
#include "validation_record.hpp"
#include "fd_check.hpp"

using namespace elastoslide;

namespace {

constexpr Scalar l = 0.1, b = 0.005, h = 0.005;
const ElasticConstants paper(1.7e8, 0.48, 1.7e3);

Field uniform(Scalar m) { return std::make_shared<UniformField>(std::make_shared<ConstantProgram>(m)); }

// The active moment's nodal forces f_a (internal side) at displacement u.
NodeArray active_forces(const HexMesh& mesh, const ActiveMoment& active, const NodeArray& u, Scalar t) {
  std::vector<Scalar> moments;
  active.sample(t, moments);
  NodeArray f = NodeArray::Zero(mesh.num_nodes(), 3);
  for (Index e = 0; e < mesh.num_elements(); ++e) {
    Mat83 ue;
    for (int a = 0; a < 8; ++a) ue.row(a) = u.row(mesh.elements(e, a));
    Vec24 fe = Vec24::Zero();
    active.add_element(e, hex8::geometry(mesh.element_nodes(e)), ue, moments, fe);
    for (int a = 0; a < 8; ++a) f.row(mesh.elements(e, a)) += fe.segment<3>(3 * a).transpose();
  }
  return f;
}

// Every DOF of the tail section held.
std::vector<NodeComponent> clamped_tail(const HexMesh& mesh) {
  std::vector<NodeComponent> clamp;
  for (Index n : mesh.node_set("tail"))
    for (int i = 0; i < 3; ++i) clamp.push_back({n, i});
  return clamp;
}

// A large deformation: bending into an arc in the XZ plane, a stretch, a shear, then a
// rigid rotation about an oblique axis.
NodeArray deformed(const HexMesh& mesh) {
  const Mat3 r = Eigen::AngleAxisd(0.7, Vec3(0.3, 1.0, 0.2).normalized()).toRotationMatrix();
  NodeArray u(mesh.num_nodes(), 3);
  for (Index n = 0; n < mesh.num_nodes(); ++n) {
    const Vec3 x0 = mesh.nodes.row(n).transpose();
    const Scalar phi = 2.0 * x0[2] / l, radius = l / 2.0;
    Vec3 x((radius + x0[0]) * (1 - std::cos(phi)) + 0.1 * x0[1], 1.1 * x0[1], (radius + x0[0]) * std::sin(phi));
    u.row(n) = (r * x - x0).transpose();
  }
  return u;
}

TEST(ActiveMoment, SectionPropertiesAreTheBeams) {
  const HexMesh mesh = make_beam_mesh(l, b, h, 10, 2, 2);
  const ActiveMoment active(mesh, uniform(1.0));
  EXPECT_EQ(active.stations().size(), 20u);  // two Gauss layers per element along Z
  for (std::size_t s = 0; s < 20; ++s) {
    EXPECT_NEAR(active.centroids()[s], 0.0, 1e-15);
    EXPECT_NEAR(active.second_moments()[s], b * b * b * h / 12, 1e-12 * b * b * b * h / 12);
  }
}

TEST(ActiveMoment, UniformFieldEqualsOppositeEndCouples) {
  // Interior contributions cancel: what remains are the end sections' couple forces,
  // f_a = −(f_head(+M) + f_tail(−M)), the couples on the external side.
  const HexMesh mesh = make_beam_mesh(l, b, h, 10, 2, 3);
  const Scalar m = 2e-3;
  const ActiveMoment active(mesh, uniform(m));
  const NodeArray fa = active_forces(mesh, active, NodeArray::Zero(mesh.num_nodes(), 3), 0.0);
  NodeArray couples = NodeArray::Zero(mesh.num_nodes(), 3);
  SectionCouple(mesh, mesh.face_set("head"), false).add_forces(mesh.nodes, m, couples);
  SectionCouple(mesh, mesh.face_set("tail"), false).add_forces(mesh.nodes, -m, couples);
  EXPECT_LT((fa + couples).norm(), 1e-12 * couples.norm());
}

TEST(ActiveMoment, ForcesAreSelfEquilibratedOnAnyShape) {
  const HexMesh mesh = make_beam_mesh(l, b, h, 12, 2, 2);
  const auto wave = std::make_shared<TravellingWave>(3e-3, 0.5, 0.07, 0.4, std::make_shared<ConstantProgram>(1.0));
  const ActiveMoment active(mesh, wave);
  const NodeArray u = deformed(mesh);
  const NodeArray x = mesh.nodes + u;
  const NodeArray f = active_forces(mesh, active, u, 0.13);
  Vec3 force = Vec3::Zero(), moment = Vec3::Zero();
  Scalar scale = 0;
  for (Index n = 0; n < mesh.num_nodes(); ++n) {
    force += f.row(n).transpose();
    moment += x.row(n).transpose().cross(f.row(n).transpose());
    scale += f.row(n).norm();
  }
  ASSERT_GT(scale, 0);
  EXPECT_LT(force.norm(), 1e-12 * scale);
  EXPECT_LT(moment.norm(), 1e-12 * scale * l);
}

TEST(ActiveMoment, TheKernelsFibreStressGivesItsForceAndLoadStiffness) {
  // The element kernels take σ_a as a stress (add_fibre_stress): with it, an element's
  // force gains add_element's forces (1e-12) and its tangent gains their derivative by
  // central differences (1e-7), for both element technologies.
  const HexMesh mesh = make_beam_mesh(l, b, h, 2, 1, 1);
  const auto wave = std::make_shared<TravellingWave>(3e-3, 0.5, 0.07, 0.4, std::make_shared<ConstantProgram>(1.0));
  const ActiveMoment active(mesh, wave);
  std::vector<Scalar> moments;
  active.sample(0.2, moments);
  const NodeArray u = 0.2 * deformed(mesh);  // a fifth of it: the whole one inverts the material
  const hex8::Geometry g = hex8::geometry(mesh.element_nodes(1));
  Mat83 ue;
  for (int a = 0; a < 8; ++a) ue.row(a) = u.row(mesh.elements(1, a));
  FibreStress sigma{};
  active.add_fibre_stress(1, moments, sigma);
  auto active_force = [&](const Eigen::VectorXd& q) {
    Mat83 uq;
    for (int a = 0; a < 8; ++a) uq.row(a) = q.segment<3>(3 * a).transpose();
    Vec24 fq = Vec24::Zero();
    active.add_element(1, g, uq, moments, fq);
    return Eigen::VectorXd(fq);
  };
  Eigen::VectorXd q(24);
  for (int a = 0; a < 8; ++a) q.segment<3>(3 * a) = ue.row(a).transpose();
  const Eigen::MatrixXd stiffness = elastoslide::testing::fd_jacobian(active_force, q, 1e-7);
  // A soft material (elastic forces 5× the active ones), so that neither masks the other.
  const ElasticConstants soft(1e3, 0.48, 1.7e3);
  const NeoHookean law(soft);
  const NeoHookean stab = law.with_constants(stabilization_constants(soft));
  for (const bool plain : {true, false}) {
    ElementResult with, without;
    auto element = [&](ElementResult& r, const FibreStress* fibre) {
      const ElementOutput out(r, true);
      return plain ? plain_element(law, g, ue, out, fibre)
                   : stabilized_element(law, stab, stabilization_parameter(g, soft.poisson), g, ue, out, fibre);
    };
    ASSERT_TRUE(element(with, &sigma));
    ASSERT_TRUE(element(without, nullptr));
    const Eigen::VectorXd added = active_force(q);
    EXPECT_LT((with.force - without.force - added).norm(), 1e-12 * added.norm()) << (plain ? "plain" : "stabilized");
    EXPECT_LT(elastoslide::testing::relative_error(Eigen::MatrixXd(with.tangent - without.tangent), stiffness), 1e-7)
        << (plain ? "plain" : "stabilized");
    EXPECT_EQ(with.energy, without.energy);  // a load, not an energy of the material
  }
}

TEST(ActiveMoment, UniformMomentRollsAClampedBeamIntoTheElastica) {
  // Clamped tail, M_a = 2π E I / l: the free part bends at κ = M/EI; the head centroid
  // lies on the circle of the elastica, as under a follower head couple (the paper beam,
  // 40×2×2, ν = 0.48: 0.24 % of l at π/2 and 1.34 % at π for the couple).
  const HexMesh mesh = make_beam_mesh(l, b, h, 40, 2, 2);
  const std::vector<NodeComponent> clamp = clamped_tail(mesh);
  const Scalar inertia = b * b * b * h / 12, m = 2 * M_PI * paper.young * inertia / l;
  ActiveMoment active(mesh, uniform(m));
  LoadState loads;
  loads.active_moments.emplace_back();
  active.sample(0, loads.active_moments[0]);
  const Model model(mesh, StVenantKirchhoff(paper), ElementTechnology::stabilized, clamp, {}, {}, {active});
  StaticOptions options;
  options.steps = 20;
  const StaticResult r = solve_static(model, loads, options);
  ASSERT_TRUE(r.completed) << r.failure;
  const std::vector<Index> head = mesh.node_set("head");
  for (std::size_t k : {4u, 9u}) {
    Vec3 tip = Vec3::Zero();
    for (Index n : head) tip += (mesh.nodes.row(n) + r.displacements[k].row(n)).transpose() / head.size();
    const Scalar theta = 2 * M_PI * r.load_factors[k];
    const Scalar error = std::hypot(tip[0] - l * (1 - std::cos(theta)) / theta, tip[2] - l * std::sin(theta) / theta) / l;
    std::cout << "[active roll-up 40x2x2] theta/pi = " << theta / M_PI << "  tip error / l = " << error << "\n";
    validation::below(k == 4 ? "active_roll_up.tip_error_quarter_turn" : "active_roll_up.tip_error_half_turn", error,
                      k == 4 ? 0.005 : 0.02);
  }
}

TEST(ActiveMoment, TaperedSectionsTakeTheirOwnSecondMoment) {
  // b linear from 6 mm (tail) to 3 mm (head), h = 4 mm: at every station I(Z) = h b(Z)³ / 12
  // and X̄ = 0, to round-off (the trilinear elements hold the linear b exactly).
  const Scalar b0 = 0.006, b1 = 0.003, height = 0.004;
  const int nz = 40;
  std::vector<Scalar> widths;
  for (int k = 0; k <= nz; ++k) widths.push_back(b0 + (b1 - b0) * k / nz);
  // 4 elements across the width: with 2 the stabilized element is 2.4 % soft in this bending,
  // prismatic or not (4e-5 with 4).
  const HexMesh mesh = make_profiled_beam_mesh(l, widths, std::vector<Scalar>(nz + 1, height), 4, 2);
  auto width = [&](Scalar z) { return b0 + (b1 - b0) * z / l; };
  ActiveMoment active(mesh, uniform(1.0));
  ASSERT_EQ(active.stations().size(), std::size_t(2 * nz));
  for (std::size_t s = 0; s < active.stations().size(); ++s) {
    const Scalar expected = height * std::pow(width(active.stations()[s]), 3) / 12;
    EXPECT_NEAR(active.second_moments()[s], expected, 1e-12 * expected) << "station " << s;
    EXPECT_NEAR(active.centroids()[s], 0.0, 1e-15) << "station " << s;
  }

  // Clamped tail, uniform M_a small enough for linear bending (tip deflection 0.8 % of l): the
  // head's lateral deflection is Euler–Bernoulli's ∫ κ(Z) (l − Z) dZ with κ = M / (E I(Z)),
  // ν = 0 (no anticlastic coupling), integrated by Simpson's rule on 2000 panels (1e-12).
  // The mean section's I (the prismatic reading) gives 6.7 % more.
  const ElasticConstants soft(1.7e8, 0.0, 1.7e3);
  const Scalar m = 1e-3;
  LoadState loads;
  loads.active_moments.emplace_back();
  ActiveMoment driven(mesh, uniform(m));
  driven.sample(0, loads.active_moments[0]);
  const Model model(mesh, StVenantKirchhoff(soft), ElementTechnology::stabilized, clamped_tail(mesh), {}, {}, {driven});
  StaticOptions options;
  options.steps = 1;
  const StaticResult r = solve_static(model, loads, options);
  ASSERT_TRUE(r.completed) << r.failure;
  const std::vector<Index> head = mesh.node_set("head");
  Scalar deflection = 0;
  for (Index n : head) deflection += r.displacements.back()(n, 0) / head.size();
  const int panels = 2000;
  Scalar reference = 0;
  for (int i = 0; i <= panels; ++i) {
    const Scalar z = l * i / panels, weight = (i == 0 || i == panels) ? 1 : (i % 2 ? 4 : 2);
    reference += weight * m / (soft.young * height * std::pow(width(z), 3) / 12) * (l - z);
  }
  reference *= l / panels / 3;
  std::cout << "[active moment tapered 40x4x2] tip deflection " << deflection * 1e3 << " mm, Euler-Bernoulli "
            << reference * 1e3 << " mm (" << 100 * (deflection / reference - 1) << " %)\n";
  validation::near_relative("active_moment.tapered_tip_deflection", deflection, reference, 0.01, "m");
}

TEST(ActiveMoment, AboutXItsLeverIsTheHeight) {
  // Out-of-plane bending: Ȳ = h/2, I_X = b h³/12 (here h ≠ b to tell them apart).
  const HexMesh mesh = make_beam_mesh(l, b, 2 * h, 10, 2, 3);
  const ActiveMoment active(mesh, uniform(1.0), BendingAxis::X);
  for (std::size_t s = 0; s < active.stations().size(); ++s) {
    EXPECT_NEAR(active.centroids()[s], h, 1e-15);
    EXPECT_NEAR(active.second_moments()[s], b * std::pow(2 * h, 3) / 12, 1e-12 * b * std::pow(2 * h, 3) / 12);
  }
  EXPECT_EQ(parse_bending_axis("X"), BendingAxis::X);
  EXPECT_THROW(parse_bending_axis("Z"), InputError);
}

TEST(ActiveMoment, UniformMomentAboutXRollsTheBeamUp) {
  // Clamped tail, M_a = 2π E I_X / l about X (tensioning the top): the head centroid lies on
  // the elastica circle in the YZ plane, curving up toward +Y (no gravity); the in-plane
  // axis Y and this one together make the same arc in the plane of their resultant.
  const HexMesh mesh = make_beam_mesh(l, b, h, 40, 2, 2);
  const std::vector<NodeComponent> clamp = clamped_tail(mesh);
  const Scalar inertia = b * h * h * h / 12, m = 2 * M_PI * paper.young * inertia / l;
  const std::vector<Index> head = mesh.node_set("head");
  for (bool both : {false, true}) {
    std::vector<ActiveMoment> active{ActiveMoment(mesh, uniform(both ? m / std::sqrt(2.0) : m), BendingAxis::X)};
    if (both) active.emplace_back(mesh, uniform(m / std::sqrt(2.0)), BendingAxis::Y);
    LoadState loads;
    for (const ActiveMoment& a : active) a.sample(0, loads.active_moments.emplace_back());
    const Model model(mesh, StVenantKirchhoff(paper), ElementTechnology::stabilized, clamp, {}, {}, active);
    StaticOptions options;
    options.steps = 20;
    const StaticResult r = solve_static(model, loads, options);
    ASSERT_TRUE(r.completed) << r.failure;
    const std::size_t k = 4;  // a quarter of the load: θ = π/2
    Vec3 tip = Vec3::Zero();
    for (Index n : head) tip += (mesh.nodes.row(n) + r.displacements[k].row(n)).transpose() / head.size();
    const Scalar theta = 2 * M_PI * r.load_factors[k], rise = l * (1 - std::cos(theta)) / theta;
    // Alone: +rise in Y. Together (b = h, equal parts): rise/√2 toward +X and +Y.
    const Vec3 expected = both ? Vec3(rise / std::sqrt(2.0), h / 2 + rise / std::sqrt(2.0), l * std::sin(theta) / theta)
                               : Vec3(0, h / 2 + rise, l * std::sin(theta) / theta);
    const Scalar error = (tip - expected).norm() / l;
    std::cout << "[active about X" << (both ? " and Y" : "") << "] theta/pi = " << theta / M_PI
              << "  tip error / l = " << error << "\n";
    EXPECT_LT(error, 0.005);
  }
}

struct FloatingRun {
  Scalar com_drift, angular_momentum, bend;  // max |c − c₀|, max |L| / Σ m_a |x_a − c| |v_a|, max |u_x|
};

// No floor, no gravity: a serpenoid wave (A = 3e-2 N·m, one wavelength over the body,
// ramped in over 0.05 s) bends the paper beam 20×2×2 for 0.15 s; only internal forces act.
FloatingRun floating_run(IntegratorParameters integrator) {
  const HexMesh mesh = make_beam_mesh(l, b, h, 20, 2, 2);
  const Program ramp = std::make_shared<PiecewiseLinear>(std::vector<Scalar>{0, 0.05}, std::vector<Scalar>{0, 1});
  DynamicLoads loads;
  loads.active_moments.emplace_back(mesh, std::make_shared<TravellingWave>(3e-2, 0.1, l, 0.0, ramp));
  SimulationOptions options;
  options.steps.dt_max = 1e-3;
  options.integrator = integrator;
  // Momentum is conserved by the converged step: solve it tightly (the default 1e-9
  // relative residual leaves |L| at ~5e-8 of its scale).
  options.newton.residual_tolerance = 1e-12;
  Simulation sim(mesh, StVenantKirchhoff(paper), ElementTechnology::stabilized, std::nullopt, loads, options);
  const NodeArray zero = NodeArray::Zero(mesh.num_nodes(), 3);
  sim.initialize(&zero, &zero);
  const Vec3 com0 = sim.snapshot().com;
  FloatingRun r{0, 0, 0};
  for (int k = 1; k <= 150; ++k) {
    sim.advance(k * 1e-3);
    const Snapshot s = sim.snapshot();
    const NodeArray x = mesh.nodes + s.displacement;
    Scalar scale = 0;
    for (Index n = 0; n < mesh.num_nodes(); ++n)
      scale += sim.model().nodal_masses()[n] * (x.row(n).transpose() - s.com).norm() * s.velocity.row(n).norm();
    r.com_drift = std::max(r.com_drift, (s.com - com0).norm());
    if (scale > 0) r.angular_momentum = std::max(r.angular_momentum, s.angular_momentum.norm() / scale);
    r.bend = std::max(r.bend, s.displacement.col(0).cwiseAbs().maxCoeff());
  }
  return r;
}

TEST(ActiveMoment, FloatingBodyKeepsItsCentreOfMassAndZeroAngularMomentum) {
  // The midpoint rule conserves both momenta exactly; the trapezoidal rule conserves the
  // linear momentum exactly and the angular momentum to O(Δt²) only.
  const FloatingRun mid = floating_run(midpoint()), trap = floating_run(trapezoidal());
  std::cout << "[active, floating] midpoint: max |com - com0| / l = " << mid.com_drift / l
            << "  max |L| / sum m|r||v| = " << mid.angular_momentum << "  max |u_x| / l = " << mid.bend / l
            << "\n[active, floating] trapezoidal: max |com - com0| / l = " << trap.com_drift / l
            << "  max |L| / sum m|r||v| = " << trap.angular_momentum << "\n";
  EXPECT_GT(mid.bend, 0.01 * l);  // the body does move
  validation::below("muscles_floating.midpoint_com_drift", mid.com_drift / l, 1e-9);
  validation::below("muscles_floating.midpoint_angular_momentum", mid.angular_momentum, 1e-9);
  validation::below("muscles_floating.trapezoidal_com_drift", trap.com_drift / l, 1e-9);
}

TEST(ActiveMoment, BadFieldsAreRejected) {
  const Program one = std::make_shared<ConstantProgram>(1.0);
  EXPECT_THROW(TravellingWave(1.0, 0.0, 0.1, 0.0, one), InputError);
  EXPECT_THROW(TravellingWave(1.0, 0.5, 0.0, 0.0, one), InputError);
  EXPECT_THROW(TravellingWave(NAN, 0.5, 0.1, 0.0, one), InputError);
  EXPECT_THROW(TravellingWave(1.0, 0.5, 0.1, 0.0, nullptr), InputError);
  const HexMesh mesh = make_beam_mesh(l, b, h, 2, 1, 1);
  EXPECT_THROW(ActiveMoment(mesh, nullptr), InputError);
}

}  // namespace
