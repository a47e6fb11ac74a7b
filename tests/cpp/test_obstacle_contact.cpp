// The obstacles' contact terms: their tangent against central differences of their
// residual, in the displacement (the penalty on a curved surface, with its curvature)
// and in the velocity (the lagged friction's damping, above and below the regularization
// speed); the reference-state overlap and empty face sets as named errors.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "elastoslide/contact/box_obstacle.hpp"
#include "elastoslide/contact/obstacle_contact.hpp"
#include "elastoslide/contact/peg.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/simulation.hpp"
#include "fd_check.hpp"

using namespace elastoslide;
using elastoslide::testing::fd_jacobian;
using elastoslide::testing::relative_error;

namespace {

// A beam 40 × 5 × 5 mm along Z, its side X = +2.5 mm the face set "side", beside a peg
// of radius 4 mm at X = 6.5 mm, Z = 20 mm (1 mm of clearance at Z = 20 mm).
struct PegCase {
  HexMesh mesh = [] {
    HexMesh m = make_beam_mesh(0.04, 0.005, 0.005, 8, 1, 1);
    std::vector<Face> side;
    for (Index e = 0; e < m.num_elements(); ++e) side.push_back({e, 3});  // ξ = +1: X = +b/2
    add_face_set(m, "side", side);
    return m;
  }();
  Model model{mesh, StVenantKirchhoff(ElasticConstants(1e6, 0.3, 1e3)), ElementTechnology::stabilized, {}, {}};
  ObstacleSpec spec(Scalar mu) const {
    ObstacleSpec s;
    s.obstacle = std::make_shared<Peg>(0.0065, 0.02, 0.004);
    s.mu = mu;
    s.epsilon = 1e-3;
    s.face_set = "side";
    return s;
  }
  // Pushed 2 mm towards the peg, bent so that the side is curved: 1 mm in at Z = 20 mm.
  VecX pushed() const {
    NodeArray u = NodeArray::Zero(mesh.num_nodes(), 3);
    for (Index n = 0; n < mesh.num_nodes(); ++n) {
      const Scalar z = mesh.nodes(n, 2);
      u(n, 0) = 0.002 * std::exp(-std::pow((z - 0.02) / 0.01, 2)) + 1e-4 * std::sin(100 * z);
      u(n, 1) = 2e-4 * std::cos(80 * z);
    }
    return model.free_from_displacement(u);
  }
  // −(obstacle forces) at free displacement u and velocity v, and the tangent added.
  VecX residual(ObstacleContact& c, const VecX& u, const VecX& v, SparseMatrix* tangent, Scalar velocity_scale) const {
    VecX r = VecX::Zero(u.size());
    NodeArray full;
    model.displacement_from_free(u, LoadState{}, full);
    c.add_forces(full, v, r, tangent, 1, velocity_scale, true, nullptr);
    return r;
  }
};

}  // namespace

TEST(ObstacleContact, PenaltyTangentIsTheResidualsDerivative) {
  const PegCase p;
  ObstacleContact contact(p.model, p.spec(0), 0);
  const VecX u = p.pushed(), v = VecX::Zero(u.size());
  SparseMatrix tangent = p.model.assembler().pattern();
  tangent.coeffs().setZero();
  const VecX r = p.residual(contact, u, v, &tangent, 0);
  ASSERT_GT(r.norm(), 0) << "no point presses on the peg";
  // Central differences with h = 1e-9 m on 1e-3 m penetrations; only the penetrating
  // points' rows enter, none of them crossing the surface within ±h: 1e-6 relative.
  const Eigen::MatrixXd fd = fd_jacobian([&](const Eigen::VectorXd& x) { return p.residual(contact, x, v, nullptr, 0); }, u, 1e-9);
  EXPECT_LT(relative_error(Eigen::MatrixXd(tangent), fd), 1e-6);
}

TEST(ObstacleContact, FrictionDampingIsTheResidualsVelocityDerivative) {
  const PegCase p;
  ObstacleContact contact(p.model, p.spec(0.4), 0);
  const VecX u = p.pushed();
  contact.set_state(u, LoadState{}, 0);  // N̄, n̄ of the pushed state
  contact.start_step(VecX::Zero(u.size()), 0, false);
  // Above the regularization speed (~1e-2 m/s against ε = 1e-3) and below it.
  for (const Scalar speed : {1e-2, 3e-4}) {
    VecX v(u.size());
    for (Index k = 0; k < v.size(); ++k) v[k] = speed * std::sin(1.7 * k + 0.3);
    SparseMatrix stiffness = p.model.assembler().pattern(), both = stiffness;
    stiffness.coeffs().setZero();
    both.coeffs().setZero();
    p.residual(contact, u, v, &stiffness, 0);
    p.residual(contact, u, v, &both, 1);
    const Eigen::MatrixXd damping = Eigen::MatrixXd(both) - Eigen::MatrixXd(stiffness);
    ASSERT_GT(damping.norm(), 0);
    const Eigen::MatrixXd fd =
        fd_jacobian([&](const Eigen::VectorXd& w) { return p.residual(contact, u, w, nullptr, 0); }, v, 1e-3 * speed);
    EXPECT_LT(relative_error(damping, fd), 1e-6) << "at speeds ~" << speed << " m/s";
    EXPECT_LT((damping - damping.transpose()).norm(), 1e-12 * damping.norm()) << "the lagged friction's damping is symmetric";
  }
}

// Friction on the pushed peg case at a velocity with parts along and across the beam: the
// residual's friction part (the total minus the frictionless one) of `spec`.
VecX friction_residual(const PegCase& p, const ObstacleSpec& spec, const VecX& v, SparseMatrix* damping,
                       const VecX& u) {
  ObstacleSpec frictionless = spec;
  frictionless.mu = 0;
  frictionless.body_frame.reset();
  ObstacleContact with(p.model, spec, 0), without(p.model, frictionless, 0);
  for (ObstacleContact* c : {&with, &without}) {
    c->set_state(u, LoadState{}, 0);
    c->start_step(VecX::Zero(u.size()), 0, false);
  }
  SparseMatrix stiffness = p.model.assembler().pattern();
  stiffness.coeffs().setZero();
  if (damping) {
    *damping = stiffness;
    p.residual(with, u, v, damping, 1);
    p.residual(with, u, v, &stiffness, 0);
    *damping -= stiffness;
  }
  return p.residual(with, u, v, nullptr, 0) - p.residual(without, u, v, nullptr, 0);
}

TEST(ObstacleContact, BodyFrameFrictionWithEqualCoefficientsIsTheIsotropicLaw) {
  // The direction form with forward = backward = lateral = μ is −μ N Φ_ε(v) (to rounding).
  const PegCase p;
  ObstacleSpec body_frame = p.spec(0);
  body_frame.body_frame = FrictionCoefficients{0.4, 0.4, 0.4};
  VecX v(p.model.dofs().num_free());
  for (Index k = 0; k < v.size(); ++k) v[k] = 1e-2 * std::sin(1.7 * k + 0.3);
  const VecX isotropic = friction_residual(p, p.spec(0.4), v, nullptr, p.pushed());
  ASSERT_GT(isotropic.norm(), 0);
  EXPECT_LT((friction_residual(p, body_frame, v, nullptr, p.pushed()) - isotropic).norm(), 1e-14 * isotropic.norm());
}

TEST(ObstacleContact, BodyFrameFrictionResistsSlidingAlongAndAcrossTheAxisByItsCoefficients) {
  // The straight beam moved 2 mm into the peg (its axis e_Z everywhere), every node sliding
  // at 10 ε along +Z (head-ward: forward), −Z (backward) or +Y (across the beam, along the
  // peg: lateral). Projected on a point's tangent plane, the slide and the axis are then
  // parallel, resp. normal: the friction is −μ_dir N Φ_ε exactly. Its damping in Newton's
  // matrix is symmetric and positive semi-definite.
  const PegCase p;
  ObstacleSpec spec = p.spec(0);
  spec.body_frame = FrictionCoefficients{0.1, 0.3, 0.7};
  const ObstacleSpec unit = p.spec(1.0);
  NodeArray moved = NodeArray::Zero(p.mesh.num_nodes(), 3);
  moved.col(0).setConstant(0.002);
  const VecX u = p.model.free_from_displacement(moved);
  const std::array<std::pair<int, Scalar>, 3> slides{{{2, 1e-2}, {2, -1e-2}, {1, 1e-2}}};
  const std::array<Scalar, 3> expected{0.1, 0.3, 0.7};
  for (int k = 0; k < 3; ++k) {
    NodeArray velocity = NodeArray::Zero(p.mesh.num_nodes(), 3);
    velocity.col(slides[k].first).setConstant(slides[k].second);
    const VecX v = p.model.free_from_displacement(velocity);
    SparseMatrix damping;
    const VecX f = friction_residual(p, spec, v, &damping, u);
    const VecX coulomb = friction_residual(p, unit, v, nullptr, u);  // the isotropic law with μ = 1
    ASSERT_GT(coulomb.norm(), 0);
    EXPECT_LT((f - expected[k] * coulomb).norm(), 1e-12 * f.norm()) << "slide " << k;
    const Eigen::MatrixXd d(damping);
    EXPECT_LT((d - d.transpose()).norm(), 1e-12 * d.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(d).eigenvalues().minCoeff(), -1e-12 * d.norm());
  }
}

TEST(ObstacleContact, NamedErrorsBeforeTheRun) {
  PegCase p;
  ObstacleSpec inside = p.spec(0);
  inside.obstacle = std::make_shared<BoxObstacle>(Vec3(0.002, -1, 0.009), Vec3(0.01, 1, 0.012));  // into the beam
  try {
    ObstacleContact c(p.model, inside, 0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("overlaps the body at t = 0"), std::string::npos) << e.what();
  }
  p.mesh.face_sets["none"] = {};  // add_face_set refuses an empty set; a mesh filled by hand may hold one
  const Model model(p.mesh, StVenantKirchhoff(ElasticConstants(1e6, 0.3, 1e3)), ElementTechnology::stabilized, {}, {});
  ObstacleSpec empty = p.spec(0);
  empty.face_set = "none";
  EXPECT_THROW(ObstacleContact(model, empty, 0), InputError);
  ObstacleSpec bad = p.spec(-1);
  EXPECT_THROW(ObstacleContact(p.model, bad, 0), InputError);
}

TEST(ObstacleContact, StepSensitivitiesAreRefusedByName) {
  PegCase p;
  SimulationOptions options;
  Simulation sim(p.mesh, StVenantKirchhoff(ElasticConstants(1e6, 0.3, 1e3)), ElementTechnology::stabilized,
                 std::nullopt, DynamicLoads{}, options, {p.spec(0.3)});
  sim.initialize(nullptr, nullptr);
  sim.advance(1e-4);
  SparseMatrix jacobian;
  std::vector<Mat2> damping;
  try {
    sim.step_jacobian(jacobian, damping);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle contact"), std::string::npos) << e.what();
  }
}
