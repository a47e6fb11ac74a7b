#include "elastoslide/contact/obstacle_contact.hpp"

#include <algorithm>
#include <cmath>

#include "elastoslide/contact/penalty_stiffness.hpp"
#include "elastoslide/contact/symmetric_damping.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/mesh/boundary_faces.hpp"
#include "elastoslide/mesh/face_quadrature.hpp"

namespace elastoslide {

void ObstacleSpec::validate() const {
  require(obstacle != nullptr, "an obstacle is missing");
  require(std::isfinite(mu) && mu >= 0, "an obstacle's mu must be finite and >= 0");
  require(std::isfinite(epsilon) && epsilon > 0, "an obstacle's epsilon must be finite and > 0 [m/s]");
  require(std::isfinite(contact_stiffness) && contact_stiffness >= 0,
          "an obstacle's contact_stiffness must be finite and >= 0 [Pa/m] (0: the default)");
  require(!face_set.empty(), "an obstacle needs the face set of the body that may touch it");
  if (body_frame) {
    body_frame->validate();
    require(mu == 0, "an obstacle takes mu or body-frame coefficients (forward, backward, lateral), not both");
  }
}

std::vector<Face> contact_faces(const HexMesh& mesh, const std::string& face_set) {
  if (face_set == "boundary" && !mesh.face_sets.count(face_set)) return boundary_faces(mesh);
  return mesh.face_set(face_set);
}

void require_obstacle_fits(const HexMesh& mesh, const ObstacleSpec& spec) {
  spec.validate();
  require(!contact_faces(mesh, spec.face_set).empty(),
          "the face set '" + spec.face_set + "' touching " + spec.obstacle->describe() + " is empty");
  Scalar size = 0;
  for (int i = 0; i < 3; ++i) size = std::max(size, mesh.nodes.col(i).maxCoeff() - mesh.nodes.col(i).minCoeff());
  for (Index n = 0; n < mesh.num_nodes(); ++n) {
    const Scalar d = spec.obstacle->distance(mesh.nodes.row(n).transpose()).value;
    if (d < -1e-9 * size)
      throw InputError(spec.obstacle->describe() + " overlaps the body at t = 0: node " + std::to_string(n) + " is " +
                       six_digits(-d) + " m inside it");
  }
}

ObstacleContact::ObstacleContact(const Model& model, ObstacleSpec spec, Scalar weight)
    : model_(model), spec_(std::move(spec)) {
  require_obstacle_fits(model.mesh(), spec_);
  const HexMesh& mesh = model.mesh();
  const std::vector<Face> faces = contact_faces(mesh, spec_.face_set);
  const Scalar k = penalty_stiffness(model, faces, spec_.contact_stiffness);
  const DofMap& dofs = model.dofs();
  for (const auto& [node, area] : lumped_areas(mesh, faces)) {
    nodes_.push_back(node);
    stiffness_.push_back(k * area);
    std::array<Index, 3> eq{};
    for (int i = 0; i < 3; ++i) eq[i] = dofs.equation(node, i);
    equations_.push_back(eq);
    std::array<Index, 9> slots{};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        slots[3 * i + j] = eq[i] >= 0 && eq[j] >= 0 ? model.assembler().find_slot(eq[i], eq[j]) : -1;
    slots_.push_back(slots);
  }
  if (spec_.body_frame) axes_ = nodal_axis_stencils(mesh, nodes_);
  const std::size_t nc = nodes_.size();
  share_ = weight / nc;
  lagged_normal_.assign(nc, 0);
  evaluated_normal_.assign(nc, 0);
  accepted_normal_.assign(nc, 0);
  lagged_direction_.assign(nc, Vec3::UnitY());
  evaluated_direction_ = accepted_direction_ = lagged_direction_;
  accepted_force_.assign(nc, Vec3::Zero());
  damping_.assign(nc, Mat3::Zero());
}

bool ObstacleContact::clear_of(const NodeArray& u, std::size_t c) const {
  const Index n = nodes_[c];
  return spec_.obstacle->value(model_.mesh().nodes.row(n).transpose() + u.row(n).transpose()) > 0;
}

ObstacleContact::Normal ObstacleContact::normal(const NodeArray& u, std::size_t c) const {
  const Index n = nodes_[c];
  const Vec3 x = model_.mesh().nodes.row(n).transpose() + u.row(n).transpose();
  const Distance d = spec_.obstacle->distance(x);
  const Scalar length = d.gradient.norm();
  const Vec3 direction = d.gradient / length;
  // A point on the surface counts as closed (its force zero, its stiffness k A), as on the floor.
  if (d.value > 0) return {Vec3::Zero(), 0, direction, d.value, Mat3::Zero()};
  const Scalar k = stiffness_[c];
  return {-k * d.value * d.gradient, -k * d.value * length, direction, d.value,
          k * (d.gradient * d.gradient.transpose() + d.value * d.hessian)};
}

ObstacleContact::Friction ObstacleContact::friction(Scalar normal_force, const Vec3& direction, const Vec3& v,
                                                    const NodeArray& u, std::size_t c) const {
  if (normal_force <= 0 || (!spec_.body_frame && spec_.mu == 0)) return {Vec3::Zero(), Mat3::Zero()};
  // A basis of the tangent plane: any, the laws being invariant under its rotation.
  const Vec3 helper = std::abs(direction[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitZ();
  Eigen::Matrix<Scalar, 3, 2> t;
  t.col(0) = direction.cross(helper).normalized();
  t.col(1) = direction.cross(t.col(0));
  const Vec2 slip = t.transpose() * v;
  if (spec_.body_frame) {
    const Vec3 axis = axes_[c].axis(model_.mesh().nodes, u);
    const Vec2 along = t.transpose() * axis;
    // An axis normal to the surface (a section pressed flat on it) slides across the body
    // whichever way it slides: the lateral coefficient, isotropic.
    if (along.norm() > 1e-6 * axis.norm()) {
      const BodyFrameFriction f =
          body_frame_friction(spec_.law, spec_.form, *spec_.body_frame, normal_force, spec_.epsilon, slip, along);
      return {t * f.force, t * positive_symmetric_part(f.damping) * t.transpose()};
    }
  }
  const RegularizedDirection phi = regularized_direction(spec_.law, slip, spec_.epsilon);
  const Scalar scale = (spec_.body_frame ? spec_.body_frame->lateral : spec_.mu) * normal_force;
  return {-scale * t * phi.value, scale * t * phi.derivative * t.transpose()};
}

Vec3 ObstacleContact::velocity(const VecX& v, std::size_t c) const {
  Vec3 out;
  for (int i = 0; i < 3; ++i) out[i] = equations_[c][i] >= 0 ? v[equations_[c][i]] : 0.0;
  return out;
}

ContactState ObstacleContact::state(Scalar gap, const Vec3& v, const Vec3& direction) const {
  if (gap > 0) return ContactState::open;
  const Scalar knee = spec_.law == FrictionLaw::paper ? spec_.epsilon : 2 * spec_.epsilon;
  return (v - direction.dot(v) * direction).norm() < knee ? ContactState::stick : ContactState::slip;
}

void ObstacleContact::add_forces(const NodeArray& u, const VecX& v, VecX& residual, SparseMatrix* tangent,
                                 Scalar tangent_scale, Scalar velocity_scale, bool, VecX* friction_out) {
  for (std::size_t c = 0; c < nodes_.size(); ++c) {
    if (lagged_normal_[c] == 0 && clear_of(u, c)) {
      // Off the obstacle with no lagged friction, as most of a face set mostly is: no force.
      evaluated_normal_[c] = 0;
      damping_[c].setZero();
      state_changes_.record(c, ContactState::open);
      continue;
    }
    const Normal n = normal(u, c);
    evaluated_normal_[c] = n.magnitude;
    evaluated_direction_[c] = n.direction;
    const Vec3 vc = velocity(v, c);
    state_changes_.record(c, state(n.gap, vc, lagged_direction_[c]));
    const Friction f = friction(lagged_normal_[c], lagged_direction_[c], vc, u, c);
    damping_[c] = f.damping;
    const Mat3 block = n.stiffness + velocity_scale * f.damping;
    const auto& eq = equations_[c];
    for (int i = 0; i < 3; ++i) {
      if (eq[i] < 0) continue;
      residual[eq[i]] -= n.force[i] + f.force[i];
      if (friction_out) (*friction_out)[eq[i]] += f.force[i];
      if (!tangent) continue;
      for (int j = 0; j < 3; ++j)
        if (slots_[c][3 * i + j] >= 0) tangent->valuePtr()[slots_[c][3 * i + j]] += tangent_scale * block(i, j);
    }
  }
}

void ObstacleContact::add_damping_times(const VecX& dv, VecX& out) const {
  for (std::size_t c = 0; c < nodes_.size(); ++c) {
    const Vec3 f = damping_[c] * velocity(dv, c);
    for (int i = 0; i < 3; ++i)
      if (equations_[c][i] >= 0) out[equations_[c][i]] += f[i];
  }
}

void ObstacleContact::require_differentiable() const {
  throw InputError("step sensitivities do not differentiate obstacle contact (" + spec_.obstacle->describe() +
                   "): its penalty and lagged friction are not part of the step Jacobian yet");
}

void ObstacleContact::start_step(const VecX&, Scalar, bool) {
  lag_accepted();
  state_changes_.start(nodes_.size());
}

void ObstacleContact::lag_accepted() {
  lagged_normal_ = accepted_normal_;
  lagged_direction_ = accepted_direction_;
}

bool ObstacleContact::update_lagged() {
  // Only friction takes N̄ and n̄: without it a solve has nothing lagged to redo.
  if (!spec_.body_frame && spec_.mu == 0) return false;
  // Stay: N̄ within 1e-3 of the larger of the mean weight share and the largest normal
  // force, n̄ within 1e-3 rad where the point presses.
  const Scalar largest = *std::max_element(evaluated_normal_.begin(), evaluated_normal_.end());
  const Scalar tolerance = 1e-3 * std::max(share_, largest);
  bool moved = false;
  for (std::size_t c = 0; c < nodes_.size() && !moved; ++c)
    moved = std::abs(evaluated_normal_[c] - lagged_normal_[c]) > tolerance ||
            (evaluated_normal_[c] > 0 && (evaluated_direction_[c] - lagged_direction_[c]).norm() > 1e-3);
  if (!moved) return false;
  lagged_normal_ = evaluated_normal_;
  lagged_direction_ = evaluated_direction_;
  return true;
}

std::string ObstacleContact::cycling() const {
  const std::string s = state_changes_.summary(nodes_);
  return s.empty() ? s : "on " + spec_.obstacle->describe() + ": " + s;
}

void ObstacleContact::set_state(const VecX& u, const LoadState& loads, Scalar) {
  model_.displacement_from_free(u, loads, u_full_);
  for (std::size_t c = 0; c < nodes_.size(); ++c) {
    const Normal n = normal(u_full_, c);
    accepted_normal_[c] = n.magnitude;
    accepted_direction_[c] = n.direction;
    accepted_force_[c] = n.force;
  }
  lag_accepted();
}

Scalar ObstacleContact::accept(const VecX& u_start, const VecX& u_end, const NodeArray& u, const VecX&, const VecX&,
                               const LoadState&, VecX&, VecX&) {
  // The normal forces' trapezoidal work over the step: an external force of the body.
  Scalar work = 0;
  for (std::size_t c = 0; c < nodes_.size(); ++c) {
    const Normal n = normal(u, c);
    for (int i = 0; i < 3; ++i) {
      const Index eq = equations_[c][i];
      if (eq >= 0) work += (accepted_force_[c][i] + n.force[i]) * (u_end[eq] - u_start[eq]);
    }
    accepted_normal_[c] = n.magnitude;
    accepted_direction_[c] = n.direction;
    accepted_force_[c] = n.force;
  }
  lag_accepted();
  return 0.5 * work;
}

void ObstacleContact::tangent_point(ContactTangentPoint& point) const {
  point.normal = lagged_normal_;
  point.direction = lagged_direction_;
  point.drag.clear();
  point.field_coefficients.clear();
}

void ObstacleContact::restore_tangent_point(const ContactTangentPoint& point, Scalar) {
  if (point.normal.empty()) return;  // none held: the accepted state's (set_state)
  require(point.normal.size() == nodes_.size() && point.direction.size() == nodes_.size(),
          "the checkpoint's factored tangent point of " + spec_.obstacle->describe() + " is malformed");
  lagged_normal_ = point.normal;
  lagged_direction_ = point.direction;
}

void ObstacleContact::outputs(const NodeArray& u, const VecX& v, ObstacleSnapshot& out) const {
  const std::size_t nc = nodes_.size();
  out.nodes = nodes_;
  out.gap.resize(nc);
  out.normal_force.resize(nc);
  out.force.resize(nc, 3);
  out.contact_state.resize(nc);
  for (std::size_t c = 0; c < nc; ++c) {
    const Normal n = normal(u, c);
    const Vec3 vc = velocity(v, c);
    out.gap[c] = n.gap;
    out.normal_force[c] = n.magnitude;
    out.force.row(c) = (n.force + friction(n.magnitude, n.direction, vc, u, c).force).transpose();
    out.contact_state[c] = static_cast<int>(state(n.gap, vc, n.direction));
  }
}

}  // namespace elastoslide
