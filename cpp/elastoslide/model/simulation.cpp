#include "elastoslide/model/simulation.hpp"

#include <algorithm>
#include <chrono>
#include <iomanip>
#include <sstream>
#include <cmath>

#include "elastoslide/contact/friction_iterate.hpp"
#include "elastoslide/contact/penalty_contact.hpp"
#include "elastoslide/contact/symmetric_damping.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/mesh/face_quadrature.hpp"
#include "elastoslide/model/static_solver.hpp"
#include "elastoslide/time/local_error.hpp"

namespace elastoslide {

namespace {

std::vector<NodeComponent> dynamic_constraints(const HexMesh& mesh, const std::optional<FloorSpec>& floor,
                                               const std::vector<NodeComponent>& clamped) {
  std::vector<NodeComponent> held = clamped;
  if (floor && floor->plane.contact == ContactKind::bilateral)
    for (Index n : nodes_of_faces(mesh, mesh.face_set(floor->face_set))) held.push_back({n, 1});
  return held;
}

// In-plane pins that remove the X, Z translations and the rotation about Y for the
// static preload (frictionless statics leave them free): the contact nodes nearest the
// X-centre at the smallest and largest Z. Under the weight alone they carry no load.
std::vector<NodeComponent> preload_pins(const HexMesh& mesh, const std::vector<Index>& contact) {
  Index first = contact.front(), last = contact.front();
  auto better = [&](Index a, Index b, Scalar sign) {
    const Scalar za = sign * mesh.nodes(a, 2), zb = sign * mesh.nodes(b, 2);
    if (std::abs(za - zb) > 1e-12 * (1 + std::abs(za))) return za < zb;
    return std::abs(mesh.nodes(a, 0)) < std::abs(mesh.nodes(b, 0));
  };
  for (Index n : contact) {
    if (better(n, first, 1)) first = n;
    if (better(n, last, -1)) last = n;
  }
  return {{first, 0}, {first, 2}, {last, 0}};
}

// Static equilibrium on unilateral contact, r = f_int − f_ext − N e_Y on the contact points,
// on a model whose constraints hold the in-plane rigid motion only. Solved by a primal-dual
// active set iteration: Newton with the closed set fixed (each closed point a spring
// k A (−g), whatever its sign), then the set updated to the points with g ≤ 0, until it
// stays (a semi-smooth Newton on the penalty itself wanders where points flip, as the
// penalty's forces dwarf the body's).
struct UnilateralStatics {
  const Model& model;
  const LoadState& loads;
  const std::vector<Index>& nodes;       // contact nodes
  const std::vector<Scalar>& stiffness;  // k A_a per contact point [N/m]
  std::vector<Index> equation, slot;     // Y equation of each point and its diagonal slot
  std::vector<char> closed;

  UnilateralStatics(const Model& m, const LoadState& l, const std::vector<Index>& n, const std::vector<Scalar>& k)
      : model(m), loads(l), nodes(n), stiffness(k), closed(n.size(), 1) {
    for (Index node : nodes) {
      equation.push_back(model.dofs().equation(node, 1));
      slot.push_back(equation.back() >= 0 ? model.assembler().find_slot(equation.back(), equation.back()) : -1);
    }
  }
  Scalar gap(const NodeArray& u, std::size_t c) const { return model.mesh().nodes(nodes[c], 1) + u(nodes[c], 1); }
  bool evaluate(const VecX& x, VecX& r, SparseMatrix* k) {
    const NodeArray u = model.displacement_from_free(x, loads);
    if (!model.evaluate(u, loads, r, k).admissible()) return false;
    for (std::size_t c = 0; c < nodes.size(); ++c) {
      if (equation[c] < 0 || !closed[c]) continue;
      r[equation[c]] += stiffness[c] * gap(u, c);
      if (k) k->valuePtr()[slot[c]] += stiffness[c];
    }
    return true;
  }
  /// Closes the points with g ≤ 0 and opens the others at x; true if the set changed.
  bool update(const VecX& x) {
    const NodeArray u = model.displacement_from_free(x, loads);
    bool changed = false;
    for (std::size_t c = 0; c < nodes.size(); ++c) {
      const char now = gap(u, c) <= 0;
      changed |= now != closed[c];
      closed[c] = now;
    }
    return changed;
  }
};

using Clock = std::chrono::steady_clock;

// A number for a message, to 6 significant digits.
std::string six_digits(Scalar x) {
  std::ostringstream out;
  out << std::setprecision(6) << x;
  return out.str();
}
std::string seconds(Scalar t) { return six_digits(t); }
double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

}  // namespace

Simulation::Simulation(HexMesh mesh, Material material, ElementTechnology technology, std::optional<FloorSpec> floor,
                       DynamicLoads loads, SimulationOptions options)
    : loads_(std::move(loads)), options_(options), controller_(options.steps) {
  require(loads_.couple_programs.size() == loads_.couples.size(), "each couple needs a time program");
  require(loads_.nodal_programs.size() == loads_.nodal_loads.size(), "each nodal load needs a time program");
  for (const Program& p : loads_.couple_programs) require(p != nullptr, "a couple's time program is missing");
  for (const Program& p : loads_.nodal_programs) require(p != nullptr, "a nodal load's time program is missing");
  require(std::isfinite(loads_.gravity) && loads_.gravity >= 0, "gravity must be finite and >= 0 [m/s^2]");
  for (int i = 0; i < 3; ++i) size_ = std::max(size_, mesh.nodes.col(i).maxCoeff() - mesh.nodes.col(i).minCoeff());

  const std::vector<NodeComponent> held = dynamic_constraints(mesh, floor, loads_.clamped);
  if (floor) {
    plane_ = floor->plane;
    contact_.emplace(mesh, mesh.face_set(floor->face_set));
  }
  model_ = std::make_unique<Model>(std::move(mesh), std::move(material), technology, held, loads_.couples,
                                   loads_.nodal_loads, loads_.active_moments);
  if (loads_.clamped.empty()) rotation_ = PlaneRotation(model_->mesh(), model_->dofs());
  mass_ = model_->assembler().pattern();
  model_->assemble_mass(mass_);
  mass_entries_ = mass_;
  mass_entries_.prune(Scalar(0));
  tangent_ = model_->assembler().pattern();
  // Body-frame friction (anisotropic_friction.hpp) has a non-symmetric consistent tangent;
  // Newton's matrix is then symmetric by the options' choice (symmetric_contact). Friction
  // on unilateral contact lags its normal force (evaluate()), so it keeps the symmetry.
  const char* unsymmetric = plane_ && plane_->body_frame() && !symmetric_contact_matrix()
                                ? "body-frame (anisotropic) friction has a non-symmetric tangent"
                                : nullptr;
  solver_ = make_linear_solver(unsymmetric ? unsymmetric_solver_kind(options_.linear_solver, unsymmetric)
                                           : options_.linear_solver);
  solver_->analyze(tangent_);

  if (contact_) {
    const DofMap& dofs = model_->dofs();
    for (std::size_t c = 0; c < contact_->nodes().size(); ++c) {
      const Index n = contact_->nodes()[c];
      const std::array<Index, 2> eq{dofs.equation(n, 0), dofs.equation(n, 2)};
      contact_equations_.push_back(eq);
      std::array<Index, 4> slots{};
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) slots[2 * i + j] = model_->assembler().find_slot(eq[i], eq[j]);
      contact_slots_.push_back(slots);
      // Slots coupling the point's friction to the nodes of its axis stencil.
      std::vector<std::array<Index, 4>>& axis = axis_slots_.emplace_back();
      for (const ContactZone::AxisTerm& term : contact_->axis_stencil(c)) {
        std::array<Index, 4> s{};
        for (int i = 0; i < 2; ++i)
          for (int j = 0; j < 2; ++j) {
            const Index col = dofs.equation(term.node, 2 * j);
            s[2 * i + j] = eq[i] >= 0 && col >= 0 ? model_->assembler().find_slot(eq[i], col) : -1;
          }
        axis.push_back(s);
      }
      weight_normal_.push_back(model_->total_mass() * loads_.gravity * contact_->areas()[c] / contact_->area());
    }
    reaction_normal_ = weight_normal_;
    if (plane_->contact == ContactKind::unilateral) set_up_unilateral_contact(floor->face_set);
    if (plane_->field) {
      field_coefficients_.resize(contact_->nodes().size());
      field_sample_.resize(contact_->nodes().size());
      field_places_.resize(contact_->nodes().size());
    }
  }
}

Simulation::~Simulation() = default;

bool Simulation::symmetric_contact_matrix() const {
  return options_.symmetric_contact && options_.integrator.scheme != TimeScheme::incremental && !consistent_tangent_;
}

void Simulation::set_up_unilateral_contact(const std::string& face_set) {
  // The default penalty: 100 E / h, h = √(area) of the smallest contact face (penalty_contact.hpp).
  Scalar smallest = INFINITY;
  for (const Face& f : model_->mesh().face_set(face_set)) {
    Scalar area = 0;
    integrate_face(model_->mesh(), f, [&](const auto&, const auto&, const Vec3&, Scalar da) { area += da; });
    smallest = std::min(smallest, area);
  }
  const Scalar k = plane_->contact_stiffness > 0 ? plane_->contact_stiffness
                                                  : 100 * constants_of(model_->material()).young / std::sqrt(smallest);
  const DofMap& dofs = model_->dofs();
  const std::size_t nc = contact_->nodes().size();
  for (std::size_t c = 0; c < nc; ++c) {
    const Index eq_y = dofs.equation(contact_->nodes()[c], 1);
    normal_equations_.push_back(eq_y);
    normal_slots_.push_back(eq_y >= 0 ? model_->assembler().find_slot(eq_y, eq_y) : -1);
    normal_stiffness_.push_back(k * contact_->areas()[c]);
  }
  unilateral_normal_.assign(nc, 0);
  accepted_normal_.assign(nc, 0);
  friction_normal_.assign(nc, 0);
}

bool Simulation::update_friction_normals() {
  if (friction_normal_.empty()) return false;
  // Stay: within 1e-3 of the mean weight share, the friction of each point within 1e-3 of
  // its Coulomb bound at rest.
  const Scalar share = model_->total_mass() * loads_.gravity / friction_normal_.size();
  Scalar change = 0;
  for (std::size_t c = 0; c < friction_normal_.size(); ++c)
    change = std::max(change, std::abs(unilateral_normal_[c] - friction_normal_[c]));
  if (change <= 1e-3 * share) return false;
  friction_normal_ = unilateral_normal_;  // Newton's last evaluation: at the solution
  return true;
}

void Simulation::set_accepted_normals(const VecX& u, const LoadState& loads) {
  if (accepted_normal_.empty()) return;
  model_->displacement_from_free(u, loads, u_full_);
  for (std::size_t c = 0; c < accepted_normal_.size(); ++c) accepted_normal_[c] = unilateral_normal(u_full_, c);
  friction_normal_ = accepted_normal_;
}

Scalar Simulation::unilateral_normal(const NodeArray& u, std::size_t c) const {
  const Index n = contact_->nodes()[c];
  return penalty_normal(model_->mesh().nodes(n, 1) + u(n, 1), normal_stiffness_[c]).force;
}

LoadState Simulation::loads_at(Scalar t) const {
  LoadState s;
  loads_at(t, s);
  return s;
}

void Simulation::loads_at(Scalar t, LoadState& s) const {
  s.couple_moments.resize(loads_.couple_programs.size());
  for (std::size_t k = 0; k < s.couple_moments.size(); ++k) s.couple_moments[k] = loads_.couple_programs[k]->value(t);
  s.nodal_load_factors.resize(loads_.nodal_programs.size());
  for (std::size_t k = 0; k < s.nodal_load_factors.size(); ++k)
    s.nodal_load_factors[k] = loads_.nodal_programs[k]->value(t);
  s.active_moments.resize(loads_.active_moments.size());
  for (std::size_t k = 0; k < s.active_moments.size(); ++k) {
    loads_.active_moments[k].sample(t, s.active_moments[k]);
    for (Scalar m : s.active_moments[k])
      if (!std::isfinite(m))
        throw InputError("active moment " + std::to_string(k) + " is not finite at t = " + std::to_string(t));
  }
  s.body_acceleration = Vec3(0, -loads_.gravity, 0);
}

Vec2 Simulation::contact_velocity(const VecX& v, std::size_t c) const {
  const auto& eq = contact_equations_[c];
  return Vec2(eq[0] >= 0 ? v[eq[0]] : 0.0, eq[1] >= 0 ? v[eq[1]] : 0.0);
}

Vec2 Simulation::contact_position(const NodeArray& u, std::size_t c) const {
  const Index n = contact_->nodes()[c];
  return Vec2(model_->mesh().nodes(n, 0) + u(n, 0), model_->mesh().nodes(n, 2) + u(n, 2));
}

Vec2 Simulation::contact_axis(const NodeArray& u, std::size_t c) const {
  Vec2 g = Vec2::Zero();
  for (const ContactZone::AxisTerm& term : contact_->axis_stencil(c))
    g += term.weight * Vec2(model_->mesh().nodes(term.node, 0) + u(term.node, 0),
                            model_->mesh().nodes(term.node, 2) + u(term.node, 2));
  return g;
}

// Force imbalance G = f_int − f_ext − f_C at (u, v) into `residual` and, if `tangent`,
// its derivative tangent_scale (K + velocity_scale C) into the tangent (the caller adds
// the mass part). `friction_force`, if given, receives f_C. Returns false if an element
// is inadmissible.
bool Simulation::evaluate(const VecX& u, const VecX& v, const LoadState& loads, VecX& residual,
                          SparseMatrix* tangent, Scalar tangent_scale, Scalar velocity_scale, VecX* friction_force) {
  const auto start = Clock::now();
  model_->displacement_from_free(u, loads, u_full_);
  const Evaluation ev = model_->evaluate(u_full_, loads, residual, tangent, &buffers_);
  timings_.assembly_seconds += seconds_since(start);
  ++(tangent ? timings_.tangent_evaluations : timings_.residual_evaluations);
  if (!ev.admissible()) {
    inverted_element_ = ev.inverted_element;
    return false;
  }
  strain_energy_ = ev.strain_energy;
  if (tangent && tangent_scale != 1) {
    Eigen::Map<VecX> values(tangent->valuePtr(), tangent->nonZeros());
    values *= tangent_scale;
  }
  if (friction_force) friction_force->setZero(u.size());
  if (!contact_) return true;

  // Unilateral: the penalty force of the iterate, with its stiffness in the tangent.
  const bool unilateral = plane_->contact == ContactKind::unilateral;
  if (unilateral)
    for (std::size_t c = 0; c < contact_->nodes().size(); ++c) {
      const Index n = contact_->nodes()[c];
      const NormalContact nc = penalty_normal(model_->mesh().nodes(n, 1) + u_full_(n, 1), normal_stiffness_[c]);
      unilateral_normal_[c] = nc.force;
      if (normal_equations_[c] < 0) continue;
      residual[normal_equations_[c]] -= nc.force;
      if (tangent) tangent->valuePtr()[normal_slots_[c]] += tangent_scale * nc.stiffness;
    }
  // "reaction": the constraint's reaction at the last accepted state (lagged one step, so
  // Newton's tangent stays consistent and the normal force cannot feed back within a step).
  // Unilateral: friction under lagged normal forces (those of the step's start, then of its
  // last solve: newmark_step(), as Incremental Potential Contact lags them: Li et al., ACM
  // TOG 39(4) 2020, §5.1), so that it does not couple to u_Y within a solve: its tangent
  // has no ∂N/∂u term, which made it non-symmetric and let Newton cycle where points open
  // and close.
  const std::vector<Scalar>& normal = unilateral ? friction_normal_
                                      : plane_->normal_pressure == NormalPressure::weight ? weight_normal_
                                                                                          : reaction_normal_;
  last_normal_ = normal;
  last_damping_.resize(contact_->nodes().size());
  const bool body_frame = plane_->body_frame();
  const bool symmetric = symmetric_contact_matrix();
  for (std::size_t c = 0; c < contact_->nodes().size(); ++c) {
    const Index node = contact_->nodes()[c];
    const Vec2 place = contact_position(u_full_, c);
    const Vec2 vc = contact_velocity(v, c);
    state_changes_.record(c, contact_state(*plane_, unilateral ? model_->mesh().nodes(node, 1) + u_full_(node, 1) : 0, vc));
    ContactPointFriction fr;
    if (iterating_) {
      const auto& eq = contact_equations_[c];
      if (tangent) {
        // r: the point's own stiffness in velocity units, from the mass and a tenth of the
        // tangent's diagonal (its neighbours give way: the point's stiffness is below the
        // diagonal); measured on W1 and W5, any r in [M/(βh²), K_aa + M/(βh²)] converges.
        Scalar k = 0;
        int n = 0;
        for (int i = 0; i < 2; ++i)
          if (eq[i] >= 0) k += tangent->valuePtr()[contact_slots_[c][3 * i]], ++n;
        contact_stiffness_[c] = n ? k / n : 0;  // includes tangent_scale
      }
      const Scalar r = (0.1 * contact_stiffness_[c] + drag_mass_scale_ * model_->nodal_masses()[node]) /
                       (tangent_scale * velocity_scale);
      const Scalar mu = point_coefficients(c, place).lateral;
      const FrictionIterate it =
          drags_.evaluate(c, mu * std::max(normal[c], Scalar(0)), plane_->epsilon, r, vc, iterate_fraction_);
      fr = {-it.drag, it.damping, Mat2::Zero()};
    } else {
      fr = friction_at(*plane_, point_coefficients(c, place), normal[c], vc,
                       body_frame ? contact_axis(u_full_, c) : Vec2(0, 1));
    }
    last_damping_[c] = fr.damping;
    // The isotropic law's damping is symmetric positive semi-definite already.
    const Mat2 damping = symmetric && tangent && body_frame ? positive_symmetric_part(fr.damping) : fr.damping;
    const auto& eq = contact_equations_[c];
    for (int i = 0; i < 2; ++i) {
      if (eq[i] < 0) continue;
      residual[eq[i]] -= fr.force[i];
      if (friction_force) (*friction_force)[eq[i]] = fr.force[i];
      if (!tangent) continue;
      for (int j = 0; j < 2; ++j)
        if (eq[j] >= 0) tangent->valuePtr()[contact_slots_[c][2 * i + j]] += tangent_scale * velocity_scale * damping(i, j);
    }
    if (!tangent || !body_frame || symmetric) continue;
    // The axis turns with the body: −∂f/∂x_b = (−∂f/∂g) weight_b on the (X, Z) DOFs of b.
    const auto& stencil = contact_->axis_stencil(c);
    for (std::size_t k = 0; k < stencil.size(); ++k)
      for (int ij = 0; ij < 4; ++ij)
        if (axis_slots_[c][k][ij] >= 0)
          tangent->valuePtr()[axis_slots_[c][k][ij]] += tangent_scale * stencil[k].weight * fr.axis_stiffness(ij / 2, ij % 2);
  }
  return true;
}

void Simulation::update_reaction_normal(const VecX& u, const VecX& a, const LoadState& loads) {
  // Reaction of the bilateral constraint: (f_int + M a − f_ext)_Y at each contact node.
  const LoadState none;
  const NodeArray reaction = model_->nodal_residual(model_->displacement_from_free(u, loads), loads) +
                             model_->mass_times(model_->displacement_from_free(a, none));
  reaction_normal_.resize(contact_->nodes().size());
  for (std::size_t c = 0; c < reaction_normal_.size(); ++c) reaction_normal_[c] = reaction(contact_->nodes()[c], 1);
}

void Simulation::sample_friction_field(const VecX& u, const LoadState& loads, Scalar t) {
  if (!plane_ || !plane_->field) return;
  model_->displacement_from_free(u, loads, u_full_);
  for (std::size_t c = 0; c < field_places_.size(); ++c) field_places_[c] = contact_position(u_full_, c);
  try {
    plane_->field->sample(field_places_, field_sample_);
  } catch (const InputError& e) {
    throw InputError(std::string(e.what()) + " (sampling the friction field at t = " + seconds(t) + " s)");
  }
  require(field_sample_.size() == field_places_.size(), "the friction field gave " +
                                                            std::to_string(field_sample_.size()) + " samples for " +
                                                            std::to_string(field_places_.size()) + " contact points");
  for (std::size_t c = 0; c < field_sample_.size(); ++c) {
    const FrictionCoefficients& mu = field_sample_[c];
    const auto where = [&] {
      return "the friction field at contact point " + std::to_string(c) + " (X = " + six_digits(field_places_[c][0]) +
             " m, Z = " + six_digits(field_places_[c][1]) + " m) at t = " + seconds(t) + " s: ";
    };
    try {
      mu.validate();
    } catch (const InputError& e) {
      throw InputError(where() + e.what());
    }
    // friction_at() reads only the lateral coefficient off the body frame.
    if (!plane_->field->anisotropic() && !mu.isotropic())
      throw InputError(where() + "an isotropic field must give equal forward, backward and lateral coefficients");
  }
  std::swap(field_coefficients_, field_sample_);  // a bad sample leaves the step's coefficients
}

void Simulation::law_friction(const VecX& v, VecX& friction, VecX& forces) {
  const bool body_frame = plane_->body_frame();
  for (std::size_t c = 0; c < contact_equations_.size(); ++c) {
    const ContactPointFriction fr =
        friction_at(*plane_, point_coefficients(c, contact_position(u_full_, c)), last_normal_[c],
                    contact_velocity(v, c), body_frame ? contact_axis(u_full_, c) : Vec2(0, 1));
    const auto& eq = contact_equations_[c];
    for (int i = 0; i < 2; ++i) {
      if (eq[i] < 0) continue;
      forces[eq[i]] += friction[eq[i]] - fr.force[i];
      friction[eq[i]] = fr.force[i];
    }
  }
}

void Simulation::add_mass(SparseMatrix& tangent, Scalar scale) const {
  Eigen::Map<VecX>(tangent.valuePtr(), tangent.nonZeros()) += scale * Eigen::Map<const VecX>(mass_.valuePtr(), mass_.nonZeros());
}

void Simulation::factor_mass_and_set_acceleration() {
  // M a₀ = −G₀ (the bilateral constraint's rows are not part of the free system). The
  // mass has the tangent's pattern, so the step solver's symbolic analysis serves it too
  // (at 160×8×8 the analysis costs as much as a factorization); the caller marks the held
  // factor as no step's (factored_.step_size = 0).
  solver_->factorize(mass_);
  a_.resize(u_.size());
  solver_->solve(-forces_, a_);
}

void Simulation::initialize(const NodeArray* displacement, const NodeArray* velocity) {
  const Index n = model_->mesh().num_nodes();
  NodeArray u0 = NodeArray::Zero(n, 3);
  if (displacement) {
    require(displacement->rows() == n, "the initial displacement must have one row per node");
    u0 = *displacement;
  } else if (contact_ && loads_.gravity > 0) {
    // The preload holds the face on the plane; unilateral contact then settles on its penalty.
    FloorSpec held{*plane_};
    held.plane.contact = ContactKind::bilateral;
    std::vector<NodeComponent> pinned = dynamic_constraints(model_->mesh(), held, loads_.clamped);
    const auto pins = preload_pins(model_->mesh(), contact_->nodes());
    pinned.insert(pinned.end(), pins.begin(), pins.end());
    const Model preload(model_->mesh(), model_->material(), model_->technology(), pinned, model_->couples(),
                        model_->nodal_loads(), model_->active_moments());
    StaticOptions statics;
    statics.steps = 1;  // the weight alone strains little (ρgh/E = 8e-4 at E = 1e5 Pa): one load step, halved if it fails
    statics.newton.reuse_factorization = true;  // nearly linear: one factorization serves every correction
    statics.linear_solver = options_.linear_solver;
    const StaticResult r = solve_static(preload, loads_at(0), statics);
    if (!r.completed) throw SolverError("the static preload under the weight failed: " + r.failure, 0.0);
    u0 = r.displacements.back();
    if (plane_->contact == ContactKind::unilateral) {
      std::vector<NodeComponent> in_plane = loads_.clamped;
      in_plane.insert(in_plane.end(), pins.begin(), pins.end());
      const Model statics(model_->mesh(), model_->material(), model_->technology(), in_plane, model_->couples(),
                          model_->nodal_loads(), model_->active_moments());
      const LoadState loads = loads_at(0);
      UnilateralStatics system(statics, loads, contact_->nodes(), normal_stiffness_);
      VecX x = statics.free_from_displacement(u0);
      SparseMatrix tangent = statics.assembler().pattern();
      const auto solver = make_linear_solver(options_.linear_solver);
      solver->analyze(tangent);
      const Scalar reference = std::max(statics.external_forces(u0, loads).norm(), Scalar(1e-300));
      bool changed = true;
      for (int round = 0; round < 50 && changed; ++round) {
        const NewtonReport report = newton_solve(system, x, tangent, *solver, reference, NewtonOptions{});
        if (!report.converged)
          throw SolverError("the static preload on the unilateral contact failed: " + report.failure, 0.0);
        changed = system.update(x);
      }
      if (changed) throw SolverError("the static preload on the unilateral contact cycles: its contact set still "
                                     "changes after 50 rounds", 0.0);
      u0 = statics.displacement_from_free(x, loads);
    }
  }
  const NodeArray v0 = velocity ? *velocity : NodeArray::Zero(n, 3);
  require(v0.rows() == n, "the initial velocity must have one row per node");
  require(u0.allFinite() && v0.allFinite(), "the initial displacement and velocity must be finite");

  time_ = 0;
  rotation_angle_ = 0;
  factored_.step_size = 0;
  reaction_normal_ = weight_normal_;
  steps_.clear();
  u_ = model_->free_from_displacement(u0);
  v_ = model_->free_from_displacement(v0);
  const LoadState loads = loads_at(0);
  sample_friction_field(u_, loads, 0);
  set_accepted_normals(u_, loads);
  if (!evaluate(u_, v_, loads, forces_, nullptr, 1, 0, &friction_))
    throw InputError("the initial displacement inverts an element (det F <= 0)");
  factor_mass_and_set_acceleration();
  if (contact_ && plane_->normal_pressure == NormalPressure::reaction) {
    // Start from the weight shares (the reaction at rest), then settle the reaction of
    // the initial state, on which friction at v₀ and hence a₀ depend.
    for (int k = 0; k < 3; ++k) {
      update_reaction_normal(u_, a_, loads);
      evaluate(u_, v_, loads, forces_, nullptr, 1, 0, &friction_);
      factor_mass_and_set_acceleration();
    }
  }
  f_ext_ = model_->external_forces(model_->displacement_from_free(u_, loads), loads);
  f_active_ = model_->active_forces(model_->displacement_from_free(u_, loads), loads);
  drift_ = VecX::Zero(u_.size());
  energy_ = Energies{};
  energy_.kinetic = 0.5 * v_.dot(mass_ * v_);
  energy_.strain = strain_energy_;
  initial_ = energy_;
  timings_ = RunTimings{};  // the account starts with the run
  controller_ = StepController(options_.steps);
  if (options_.steps.adaptive && options_.steps.first_step == 0) controller_.set_next(first_step());
}

Scalar Simulation::first_step() const {
  // e = c h² Δa with Δa ~ a₀ (its RMS over the mass, as the estimate's):
  // h = sqrt(tolerance · size / (c |a₀|)), at most 1e-3 s (the controller grows it within a
  // few steps). A start at rest takes 1e-5 s.
  VecX work;
  const Scalar a0 = a_.size() ? mass_rms(mass_entries_, model_->total_mass(), a_, work) : 0;
  const Scalar c = std::max(std::abs(local_error_coefficient(options_.integrator)), Scalar(1e-3));
  return a0 > 0 ? std::min(std::sqrt(options_.steps.tolerance * size_ / (c * a0)), Scalar(1e-3)) : 1e-5;
}

// Newton's system of a step of the α-family from the state (u_, v_, a_, forces_) over h:
// r(x) = (1 − α_m) M a(x) + α_m M a_n + (1 − α_f) G(x) + α_f G_n, with the Newmark a(x),
// v(x). It keeps G, f_C (in g_, fric_) and the strain energy of its last evaluation,
// which is the candidate state when Newton converges.
struct Simulation::NewmarkSystem {
  Simulation& sim;
  Scalar h, cm, cv, w;
  const TangentPoint* frame = &sim.factored_;  // where the held factor's tangent was evaluated
  Scalar theta = 0;                            // rotation of the iterate from there [rad]

  void kinematics(const VecX& x) {
    const IntegratorParameters& p = sim.options_.integrator;
    sim.acc_ = cm * (x - sim.u_ - h * sim.v_) - (0.5 / p.beta - 1) * sim.a_;
    sim.vel_ = sim.v_ + h * ((1 - p.gamma) * sim.a_ + p.gamma * sim.acc_);
  }
  bool evaluate(const VecX& x, VecX& r, SparseMatrix* k) {
    kinematics(x);
    const IntegratorParameters& p = sim.options_.integrator;
    Scalar mass_scale = (1 - p.alpha_m) * cm;
    if (p.scheme == TimeScheme::midpoint) {
      // M (a_n + a_{n+1}) / 2 + G(u_{n+½}, v_{n+½}) = 0, i.e. M Δv / h = −G at the midpoint.
      sim.mid_u_ = 0.5 * (sim.u_ + x);
      sim.mid_v_ = 0.5 * (sim.v_ + sim.vel_);
      if (!sim.evaluate(sim.mid_u_, sim.mid_v_, sim.mid_loads_, r, k, 0.5, cv, &sim.fric_)) return false;
      sim.work_ = sim.a_ + sim.acc_;
      r.noalias() += 0.5 * (sim.mass_entries_ * sim.work_);
      mass_scale = 0.5 * cm;
      if (k) record(sim.mid_u_, sim.mid_v_, sim.time_ + 0.5 * h, 0.5, mass_scale);
    } else {
      if (!sim.evaluate(x, sim.vel_, sim.step_loads_, r, k, w, cv, &sim.fric_)) return false;
      sim.g_ = r;
      sim.work_ = (1 - p.alpha_m) * sim.acc_ + p.alpha_m * sim.a_;
      r.noalias() = sim.mass_entries_ * sim.work_;
      r += w * sim.g_ + p.alpha_f * sim.forces_;
      if (k) record(x, sim.vel_, sim.time_ + h, w, mass_scale);
    }
    if (k) sim.add_mass(*k, mass_scale);
    return true;
  }
  // Newton factors every tangent it assembles but one that is not needed (the first
  // iterate converged): the point of the last one is that of the factorization held.
  // Newton's factor frame (newton.hpp): the body's rotation since the held factor's state
  // (the midpoint rule's tangents are evaluated at the midpoint, which its last
  // evaluation left in mid_u_).
  bool factor_frame(const VecX& x) {
    if (sim.rotation_.empty() || frame->step_size == 0) return false;
    const bool midpoint = sim.options_.integrator.scheme == TimeScheme::midpoint;
    theta = sim.rotation_.angle(frame->u, midpoint ? sim.mid_u_ : x);
    return std::abs(theta) > 1e-12;
  }
  // The friction forces as Newton's own iterates (friction_iterate.hpp).
  void step_fraction(Scalar alpha) { sim.iterate_fraction_ = alpha; }
  void accept_iterate() {
    if (sim.iterating_) sim.drags_.accept();
  }
  void save_iterate() {
    if (sim.iterating_) sim.drags_.save();
  }
  void restore_iterate() {
    if (sim.iterating_) sim.drags_.restore();
  }
  void to_factor_frame(VecX& r) const { sim.rotation_.rotate(r, -theta); }
  void from_factor_frame(VecX& dx) const { sim.rotation_.rotate(dx, theta); }
  void record(const VecX& u, const VecX& v, Scalar load_time, Scalar tangent_scale, Scalar mass_scale) {
    frame = &sim.evaluated_;
    TangentPoint& p = sim.evaluated_;
    p.step_size = h;
    p.load_time = load_time;
    p.tangent_scale = tangent_scale;
    p.velocity_scale = cv;
    p.mass_scale = mass_scale;
    p.u = u;
    p.v = v;
    p.reaction_normal = sim.friction_normal_.empty() ? sim.reaction_normal_ : sim.friction_normal_;
    if (sim.iterating_) sim.drags_.accepted_drags(p.drag);
    else p.drag.clear();
    p.field_coefficients = sim.field_coefficients_;
  }
};

void Simulation::start_friction_iterates(const VecX& friction, Scalar mass_scale) {
  // The isotropic paper law on bilateral contact: body-frame friction depends on the axis
  // and unilateral contact's on the normal force too, which the iterates do not carry.
  iterating_ = options_.friction_iterates && contact_ && plane_->law == FrictionLaw::paper && !plane_->body_frame() &&
               plane_->contact == ContactKind::bilateral;
  iterate_fraction_ = 0;
  if (!iterating_) return;
  drag_mass_scale_ = mass_scale;
  start_drags_.resize(contact_equations_.size());
  for (std::size_t c = 0; c < start_drags_.size(); ++c) start_drags_[c] = -contact_velocity(friction, c);  // λ = −f_C
  drags_.start(start_drags_);
  contact_stiffness_.resize(start_drags_.size(), 0);
}

bool Simulation::newmark_step(Scalar h, NewtonReport& report) {
  const IntegratorParameters& p = options_.integrator;
  NewmarkSystem system{*this, h, 1 / (p.beta * h * h), p.gamma / (p.beta * h), 1 - p.alpha_f};
  loads_at(time_ + h, step_loads_);
  const bool midpoint = p.scheme == TimeScheme::midpoint;
  if (midpoint) loads_at(time_ + 0.5 * h, mid_loads_);
  // Constant-acceleration predictor: it carries the centripetal acceleration of a spinning
  // body (the constant-velocity one leaves a strain of order (ωh)²/2, 700 N of residual
  // on the W2 spin at 1 ms).
  x_ = u_ + h * v_ + (0.5 * h * h) * a_;
  Scalar f_ext_squared = 0;
  for (Index dof : model_->dofs().free_to_global()) f_ext_squared += f_ext_.data()[dof] * f_ext_.data()[dof];
  const Scalar f_ext_norm = std::sqrt(f_ext_squared);
  work_.noalias() = mass_entries_ * a_;
  const Scalar reference = std::max({work_.norm(), f_ext_norm, (forces_ + friction_).norm() + f_ext_norm, 1e-300});
  // The last step's factorization is reused only if the step size alone leaves its mass
  // term M/(βh²) within the reuse contraction: soft, mass-dominated modes would otherwise
  // converge no faster than that change.
  const Scalar held = factored_.step_size;
  const bool reusable = held > 0 && std::abs(held * held / (h * h) - 1) <= options_.newton.reuse_contraction;
  inverted_element_ = -1;
  start_friction_iterates(friction_, midpoint ? 0.5 * system.cm : (1 - p.alpha_m) * system.cm);
  if (contact_) state_changes_.start(contact_->nodes().size());
  friction_normal_ = accepted_normal_;  // a rejected attempt may have updated them
  newton_solve(system, x_, tangent_, *solver_, reference, options_.newton, reusable, report, newton_work_);
  // Unilateral contact: solve again under the normal forces of the solution until they stay
  // (IPC's lagged updates), so that the step's friction is the implicit one's and its
  // error is the step control's. Each update continues from the last solution with the
  // factor it holds.
  for (int update = 0; report.converged && update < 4 && update_friction_normals(); ++update) {
    const int iterations = report.iterations, factorizations = report.factorizations;
    const double factoring = report.factorization_seconds, solving = report.solve_seconds;
    earlier_norms_ = report.residual_norms;
    newton_solve(system, x_, tangent_, *solver_, reference, options_.newton, true, report, newton_work_);
    report.iterations += iterations;
    report.factorizations += factorizations;
    report.factorization_seconds += factoring;
    report.solve_seconds += solving;
    report.residual_norms.insert(report.residual_norms.begin(), earlier_norms_.begin(), earlier_norms_.end());
  }
  const bool iterated = iterating_;
  iterating_ = false;
  if (report.factorizations > 0) std::swap(factored_, evaluated_);
  if (!report.converged) return false;
  system.kinematics(x_);
  if (iterated && !midpoint) {
    // The step-end state carries the law's own friction at its velocity (within Newton's
    // tolerance of the iterates'), as a state restored from a checkpoint does.
    law_friction(vel_, fric_, g_);  // u_full_: Newton's last evaluation, at x_
  }
  // The midpoint rule's Newton saw the midpoint: evaluate the step-end state once.
  if (midpoint && !evaluate(x_, vel_, step_loads_, g_, nullptr, 1, 0, &fric_)) {
    report.failure = "the step-end state inverts an element";
    report.inadmissible = true;
    return false;
  }
  return true;
}

bool Simulation::incremental_step(Scalar h, NewtonReport& report) {
  // The paper's (3.12): M Δa + K_T Δv + K Δu = ΔF with the tangents at the step start
  // and the forces carried as accumulated increments Ĝ = G + drift; no equilibrium
  // iterations, so the drift (Ĝ − G) grows and is reported, not corrected.
  const IntegratorParameters& p = options_.integrator;
  const Scalar cm = 1 / (p.beta * h * h), cv = p.gamma / (p.beta * h);
  const VecX un = u_, vn = v_, an = a_;
  loads_at(time_ + h, step_loads_);
  VecX g;
  inverted_element_ = -1;
  report.reset();
  if (!evaluate(un, vn, step_loads_, g, &tangent_, 1, cv, nullptr)) {
    report.failure = "the step-start state inverts an element";
    report.inadmissible = true;
    return false;
  }
  const VecX ghat = g + drift_;
  const SparseMatrix stiffness = tangent_;  // K + cv C, without the mass
  add_mass(tangent_, cm);
  // At u = u_n the Newmark velocity differs from v_n by dv0; friction's increment C dv0.
  const VecX acc0 = -cm * h * vn - (0.5 / p.beta - 1) * an;
  const VecX dv0 = h * ((1 - p.gamma) * an + p.gamma * acc0);
  VecX c_dv0 = VecX::Zero(un.size());
  for (std::size_t c = 0; c < last_damping_.size(); ++c) {
    const auto& eq = contact_equations_[c];
    const Vec2 d(eq[0] >= 0 ? dv0[eq[0]] : 0.0, eq[1] >= 0 ? dv0[eq[1]] : 0.0);
    const Vec2 f = last_damping_[c] * d;
    for (int i = 0; i < 2; ++i)
      if (eq[i] >= 0) c_dv0[eq[i]] = f[i];
  }
  const VecX residual = mass_ * acc0 + ghat + c_dv0;
  VecX du(un.size());
  const auto start = Clock::now();
  solver_->factorize(tangent_);
  report.factorization_seconds = seconds_since(start);
  const auto factored = Clock::now();
  solver_->solve(-residual, du);
  report.solve_seconds = seconds_since(factored);
  report.factorizations = 1;
  report.iterations = 1;
  report.residual_norms = {residual.norm()};
  x_ = un + du;
  acc_ = cm * du + acc0;
  vel_ = vn + h * ((1 - p.gamma) * an + p.gamma * acc_);
  if (!evaluate(x_, vel_, step_loads_, g_, nullptr, 1, 0, &fric_)) {
    report.failure = "the increment inverts an element";
    report.inadmissible = true;
    return false;
  }
  report.converged = true;
  drift_step_ = ghat + stiffness * du + c_dv0 - g_;
  return true;
}

void Simulation::accept(const LoadState& loads) {
  previous_.time = time_;
  previous_.u = u_;
  previous_.v = v_;
  previous_.friction = friction_;
  state_normals(previous_.normal);
  previous_.energy = energy_;
  previous_.rotation = rotation_angle_;
  const VecX &u = x_, &friction = fric_;
  if (options_.integrator.scheme == TimeScheme::incremental) std::swap(drift_, drift_step_);
  model_->displacement_from_free(u, loads, u_full_);
  model_->external_forces(u_full_, loads, buffers_);
  const NodeArray& f_ext = buffers_.external_forces;
  model_->active_forces(u_full_, loads, f_active_step_);  // zero without active moments
  // Trapezoidal work of the external, active and friction forces over the step (du is
  // zero on the constrained DOFs).
  const std::vector<Index>& global = model_->dofs().free_to_global();
  Scalar external = 0, active = 0, friction_work = 0;
  for (Index k = 0; k < u.size(); ++k) {
    const Scalar du = u[k] - u_[k];
    external += (f_ext_.data()[global[k]] + f_ext.data()[global[k]]) * du;
    friction_work += (friction_[k] + friction[k]) * du;
    active -= (f_active_.data()[global[k]] + f_active_step_.data()[global[k]]) * du;
  }
  if (!normal_equations_.empty()) {
    // Unilateral contact: the floor's normal force is an external force of the body.
    for (std::size_t c = 0; c < normal_equations_.size(); ++c) {
      const Index eq = normal_equations_[c];
      const Scalar end = unilateral_normal(u_full_, c);
      if (eq >= 0) external += (accepted_normal_[c] + end) * (u[eq] - u_[eq]);
      accepted_normal_[c] = end;
    }
    friction_normal_ = accepted_normal_;
  }
  energy_.external_work += 0.5 * external;
  energy_.active_work += 0.5 * active;
  energy_.friction_dissipation -= 0.5 * friction_work;
  std::swap(f_active_, f_active_step_);
  rotation_angle_ += rotation_.angle(u_, u);
  std::swap(u_, x_);
  std::swap(v_, vel_);
  std::swap(a_, acc_);
  std::swap(forces_, g_);
  std::swap(friction_, fric_);
  // The state's friction under the coefficients of the step from it (advance() sampled
  // them), as a state restored from a checkpoint has it.
  if (plane_ && plane_->field) law_friction(v_, friction_, forces_);
  f_ext_ = f_ext;
  if (contact_ && plane_->normal_pressure == NormalPressure::reaction) update_reaction_normal(u_, a_, loads);
  work_.noalias() = mass_entries_ * v_;
  energy_.kinetic = 0.5 * v_.dot(work_);
  energy_.strain = strain_energy_;
  energy_.numerical = energy_.external_work + energy_.active_work - energy_.friction_dissipation -
                      (energy_.kinetic + energy_.strain - initial_.kinetic - initial_.strain);
}

void Simulation::advance(Scalar t_end) { step_until(t_end, false, t_end); }

void Simulation::advance_over(Scalar t, Scalar end) { step_until(std::min(t, end), true, end); }

Snapshot Simulation::advance_to_output(Scalar t, Scalar interval, Scalar end) {
  require(std::isfinite(interval) && interval > 0, "the output interval must be a positive time [s]");
  if (time_ < t && controller_.next() <= interval) {
    advance(std::min(t, end));
    return snapshot();
  }
  advance_over(t, end);
  return snapshot_at(std::min(t, end));
}

void Simulation::step_until(Scalar t_end, bool over, Scalar end) {
  require(std::isfinite(t_end), "the end time must be finite");
  if (u_.size() == 0 && model_->dofs().num_free() > 0) initialize(nullptr, nullptr);
  const auto start = Clock::now();
  const Scalar allowed = options_.steps.tolerance * size_;  // [m]
  int rejections = 0;
  Scalar first_try = 0;  // the first attempt of the current step [s]
  while (time_ < t_end - 1e-12 * std::max(Scalar(1), std::abs(t_end))) {
    const Scalar planned = controller_.next();
    // Adaptive steps land on the loads' kinks too (TimeProgram::next_kink); fixed ones
    // are the user's.
    const Scalar target = options_.steps.adaptive ? std::min(end, next_load_kink(time_ + 1e-9 * planned)) : end;
    const Scalar remaining = target - time_;
    Scalar h = std::min(planned, remaining);
    // Land on the target: take a remainder within round-off of one step whole, and split
    // one that would leave a sliver in two.
    if (remaining - h <= 1e-9 * h) h = remaining;
    else if (remaining - h < 0.1 * h) h = 0.5 * remaining;
    if (rejections == 0) first_try = h;
    // A step that fails leaves the state as it was: nothing to save and restore.
    NewtonReport& report = report_;
    bool solved = false;
    try {
      solved = options_.integrator.scheme == TimeScheme::incremental ? incremental_step(h, report)
                                                                       : newmark_step(h, report);
    } catch (const SolverError& e) {
      report.failure = e.what();
      factored_.step_size = 0;  // a factorization may have failed half-way
    }
    timings_.factorization_seconds += report.factorization_seconds;
    timings_.solve_seconds += report.solve_seconds;
    timings_.factorizations += report.factorizations;
    timings_.solves += report.iterations;
    if (solved) {
      const Scalar ratio = local_displacement_error(options_.integrator, h, acc_, a_, mass_entries_,
                                                    model_->total_mass(), acceleration_change_, work_) / allowed;
      if (controller_.converged(h, ratio, planned)) {
        sample_friction_field(x_, step_loads_, time_ + h);  // for the next step; throws before the state moves
        accept(step_loads_);
        time_ += h;
        steps_.push_back({time_, h, report.iterations, report.factorizations, ratio, rejections});
        rejections = 0;
        if (step_callback_) step_callback_();
        continue;
      }
      ++rejections;
      continue;
    }
    ++rejections;
    if (!controller_.failed(h)) {
      timings_.total_seconds += seconds_since(start);
      std::string cause = report.failure;
      if (report.inadmissible && inverted_element_ >= 0)
        cause = "element " + std::to_string(inverted_element_) + " inverts (det F <= 0): " + cause;
      const std::string cycling = contact_ ? state_changes_.summary(contact_->nodes()) : "";
      if (!cycling.empty()) cause += "; " + cycling;
      throw SolverError("no step from t = " + seconds(time_) + " s converged: the step was cut " +
                            std::to_string(rejections) + " times from " + seconds(first_try) +
                            " s to below dt_min = " + seconds(options_.steps.dt_min) + " s; last cause: " + cause,
                        time_, report.residual_norms);
    }
  }
  if (!over || t_end == end) time_ = std::max(time_, t_end);
  timings_.total_seconds += seconds_since(start);
}

Scalar Simulation::next_load_kink(Scalar t) const {
  Scalar next = INFINITY;
  for (const Program& p : loads_.couple_programs) next = std::min(next, p->next_kink(t));
  for (const Program& p : loads_.nodal_programs) next = std::min(next, p->next_kink(t));
  for (const ActiveMoment& m : loads_.active_moments) next = std::min(next, m.next_kink(t));
  return next;
}

void Simulation::step_jacobian(SparseMatrix& jacobian, std::vector<Mat2>& damping) {
  const IntegratorParameters& p = options_.integrator;
  require(p.scheme == TimeScheme::newmark, "step sensitivities need an integrator of the alpha family "
                                           "('bossak', 'hht' or 'trapezoidal')");
  require(!contact_ || plane_->normal_pressure == NormalPressure::weight,
          "step sensitivities need normal_pressure = 'weight' (the 'reaction' normal force lags a step)");
  // Their step matrix would need the friction's axis and normal-force terms (not done).
  require(!contact_ || (!plane_->body_frame() && plane_->contact == ContactKind::bilateral),
          "step sensitivities need the isotropic plane on bilateral contact (body-frame friction and "
          "unilateral contact are not differentiated yet)");
  require(!contact_ || !plane_->field, "step sensitivities need a plane without a friction field (its coefficients' "
                                       "dependence on the place is not differentiated)");
  require(!steps_.empty(), "step_jacobian() needs an accepted step");
  const Scalar h = steps_.back().dt, w = 1 - p.alpha_f;
  if (jacobian.nonZeros() != model_->assembler().pattern().nonZeros()) jacobian = model_->assembler().pattern();
  VecX residual(u_.size());
  consistent_tangent_ = true;
  const bool admissible = evaluate(u_, v_, step_loads_, residual, &jacobian, w, p.gamma / (p.beta * h), nullptr);
  consistent_tangent_ = false;
  require(admissible, "the accepted state inverts an element");
  add_mass(jacobian, (1 - p.alpha_m) / (p.beta * h * h));
  damping = last_damping_;
}

SimulationState Simulation::state() const {
  return {time_, controller_.next(), rotation_angle_, u_, v_, a_, drift_, energy_, initial_, last_normal_,
          forces_, friction_, factored_, previous_};
}

void Simulation::restore(const SimulationState& s) {
  const Index n = model_->dofs().num_free();
  require(s.u.size() == n && s.v.size() == n && s.a.size() == n && s.drift.size() == n,
          "the checkpoint is for a model with " + std::to_string(s.u.size()) + " free DOFs, this one has " +
              std::to_string(n));
  require(std::isfinite(s.time) && s.step_size > 0, "the checkpoint has an invalid time or step size");
  const TangentPoint& p = s.factored;
  if (p.step_size > 0) {
    require(p.u.size() == n && p.v.size() == n && std::isfinite(p.load_time) &&
                (!contact_ || p.reaction_normal.size() == contact_->nodes().size()),
            "the checkpoint's factored tangent point is malformed");
    // Factor the tangent the run held, with the normal forces of its time ("reaction"
    // mode; set from the state below).
    reaction_normal_ = p.reaction_normal;
    if (!friction_normal_.empty()) friction_normal_ = p.reaction_normal;  // unilateral: the step's lagged N_a
    VecX residual;
    if (!p.drag.empty()) {
      require(contact_ && p.drag.size() == contact_->nodes().size(), "the checkpoint's friction iterates are malformed");
      iterating_ = true;  // the damping the factor was made with: that of these drags
      iterate_fraction_ = 0;
      drag_mass_scale_ = p.mass_scale;
      drags_.start(p.drag);
      contact_stiffness_.resize(p.drag.size(), 0);
    }
    if (contact_ && plane_->field) {
      require(p.field_coefficients.size() == contact_->nodes().size(),
              "the checkpoint's friction field samples are malformed");
      field_coefficients_ = p.field_coefficients;  // those the factored tangent was made with
    }
    const bool admissible = evaluate(p.u, p.v, loads_at(p.load_time), residual, &tangent_, p.tangent_scale,
                                     p.velocity_scale, nullptr);
    iterating_ = false;
    require(admissible, "the checkpoint's factored tangent point inverts an element");
    add_mass(tangent_, p.mass_scale);
    solver_->factorize(tangent_);
  }
  factored_ = p;
  time_ = s.time;
  controller_.set_next(s.step_size);
  rotation_angle_ = s.rotation;
  u_ = s.u;
  v_ = s.v;
  a_ = s.a;
  drift_ = s.drift;
  steps_.clear();
  const LoadState loads = loads_at(time_);
  const bool reaction = contact_ && plane_->normal_pressure == NormalPressure::reaction;
  if (reaction) {
    if (s.force_normal.empty()) {
      update_reaction_normal(u_, a_, loads);  // without them: the state's own reactions
    } else {
      require(s.force_normal.size() == contact_->nodes().size(), "the checkpoint's normal forces are malformed");
      reaction_normal_ = s.force_normal;
    }
  }
  sample_friction_field(u_, loads, time_);  // the state's samples: a function of it
  set_accepted_normals(u_, loads);             // likewise
  if (!evaluate(u_, v_, loads, forces_, nullptr, 1, 0, &friction_))
    throw InputError("the checkpoint's displacement inverts an element");
  // The evaluation above is still needed (admissibility, N_a, the contact damping); the
  // run's own F_n and f_C, where held, replace its forces so that HHT continues exactly.
  if (s.forces.size() > 0 || s.friction.size() > 0) {
    require(s.forces.size() == n && s.friction.size() == n && s.forces.allFinite() && s.friction.allFinite(),
            "the checkpoint's forces are malformed");
    forces_ = s.forces;
    friction_ = s.friction;
  }
  if (reaction) update_reaction_normal(u_, a_, loads);  // for the next step, as accept() does
  f_ext_ = model_->external_forces(model_->displacement_from_free(u_, loads), loads);
  f_active_ = model_->active_forces(model_->displacement_from_free(u_, loads), loads);
  energy_ = s.energy;
  initial_ = s.initial;
  const StepStart& q = s.previous;
  if (q.u.size() > 0) {
    require(q.u.size() == n && q.v.size() == n && q.friction.size() == n &&
                q.normal.size() == (contact_ ? contact_->nodes().size() : 0) && std::isfinite(q.time) &&
                q.time < s.time && q.u.allFinite() && q.v.allFinite() && q.friction.allFinite(),
            "the checkpoint's step start is malformed");
  }
  previous_ = q;
  timings_ = RunTimings{};
}

void Simulation::state_normals(std::vector<Scalar>& out) const {
  const std::size_t nc = contact_ ? contact_->nodes().size() : 0;
  const std::vector<Scalar>& from = !accepted_normal_.empty() ? accepted_normal_ : last_normal_;
  out.assign(nc, 0.0);
  if (from.size() == nc) std::copy(from.begin(), from.end(), out.begin());
}

Snapshot Simulation::snapshot() const {
  std::vector<Scalar> normal;
  state_normals(normal);
  return snapshot_of(time_, u_, v_, friction_, normal, energy_, rotation_angle_);
}

Snapshot Simulation::snapshot_at(Scalar t) const {
  const Scalar slack = 1e-12 * std::max(Scalar(1), std::abs(time_));
  if (std::abs(t - time_) <= slack) {
    Snapshot s = snapshot();
    s.time = t;
    return s;
  }
  const StepStart& p = previous_;
  require(std::isfinite(t) && p.u.size() > 0 && t >= p.time - slack && t <= time_,
          "snapshot_at(" + seconds(t) + " s): outside the last step" +
              (p.u.size() > 0 ? ", [" + seconds(p.time) + ", " + seconds(time_) + "] s" : " (none taken since the start or restore)"));
  // Cubic Hermite on [t0, t1] in θ = (t − t0)/h: u(θ) = h00 u0 + h10 h v0 + h01 u1 + h11 h v1.
  const Scalar h = time_ - p.time, th = std::clamp((t - p.time) / h, Scalar(0), Scalar(1));
  const Scalar t2 = th * th, t3 = t2 * th;
  const Scalar h00 = 2 * t3 - 3 * t2 + 1, h10 = t3 - 2 * t2 + th, h01 = 3 * t2 - 2 * t3, h11 = t3 - t2;
  const Scalar d00 = 6 * (t2 - th), d10 = 3 * t2 - 4 * th + 1, d11 = 3 * t2 - 2 * th;  // d/dθ; d01 = −d00
  const VecX u = h00 * p.u + (h10 * h) * p.v + h01 * u_ + (h11 * h) * v_;
  const VecX v = (d00 / h) * (p.u - u_) + d10 * p.v + d11 * v_;
  const VecX friction = (1 - th) * p.friction + th * friction_;
  std::vector<Scalar> normal;
  state_normals(normal);
  for (std::size_t c = 0; c < normal.size(); ++c) normal[c] = (1 - th) * p.normal[c] + th * normal[c];
  const auto blend = [th](Scalar a, Scalar b) { return (1 - th) * a + th * b; };
  const Energies& e0 = p.energy;
  const Energies energy{blend(e0.kinetic, energy_.kinetic), blend(e0.strain, energy_.strain),
                        blend(e0.external_work, energy_.external_work),
                        blend(e0.friction_dissipation, energy_.friction_dissipation),
                        blend(e0.numerical, energy_.numerical), blend(e0.active_work, energy_.active_work)};
  return snapshot_of(t, u, v, friction, normal, energy, blend(p.rotation, rotation_angle_));
}

Snapshot Simulation::snapshot_of(Scalar time, const VecX& u, const VecX& v, const VecX& friction,
                                 const std::vector<Scalar>& normal, const Energies& energy, Scalar rotation) const {
  Snapshot s;
  const LoadState none;
  s.time = time;
  s.displacement = model_->displacement_from_free(u, none);
  s.velocity = model_->displacement_from_free(v, none);
  const VecX& m = model_->nodal_masses();
  const Scalar total = model_->total_mass();
  const NodeArray x = model_->mesh().nodes + s.displacement;
  s.com = (x.transpose() * m) / total;
  s.com_velocity = (s.velocity.transpose() * m) / total;
  const NodeArray p = model_->mass_times(s.velocity);
  s.angular_momentum.setZero();
  for (Index a = 0; a < x.rows(); ++a) s.angular_momentum += (x.row(a).transpose() - s.com).cross(p.row(a).transpose());
  s.energy = energy;
  s.rotation = rotation;
  if (contact_) {
    const std::size_t nc = contact_->nodes().size();
    s.sliding_velocity.resize(nc, 2);
    s.friction_traction.resize(nc, 2);
    s.normal_force.resize(nc);
    s.normal_pressure.resize(nc);
    s.gap.resize(nc);
    s.contact_state.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      const Vec2 vc = contact_velocity(v, c);
      const Index n = contact_->nodes()[c];
      s.gap[c] = model_->mesh().nodes(n, 1) + s.displacement(n, 1);
      s.contact_state[c] = static_cast<int>(contact_state(*plane_, s.gap[c], vc));
      s.sliding_velocity.row(c) = vc.transpose();
      const auto& eq = contact_equations_[c];
      for (int i = 0; i < 2; ++i) s.friction_traction(c, i) = eq[i] >= 0 ? friction[eq[i]] / contact_->areas()[c] : 0.0;
      s.normal_force[c] = normal[c];
      s.normal_pressure[c] = s.normal_force[c] / contact_->areas()[c];
    }
  }
  return s;
}

}  // namespace elastoslide
