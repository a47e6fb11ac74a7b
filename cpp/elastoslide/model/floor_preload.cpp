#include "elastoslide/model/floor_preload.hpp"

#include <algorithm>
#include <cmath>

#include "elastoslide/error.hpp"
#include "elastoslide/model/static_solver.hpp"
#include "elastoslide/solver/newton.hpp"

namespace elastoslide {

namespace {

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
  const UnilateralNormals& normals;
  std::vector<Index> equation, slot;  // Y equation of each point and its diagonal slot
  std::vector<char> closed;

  UnilateralStatics(const Model& m, const LoadState& l, const std::vector<Index>& nodes, const UnilateralNormals& n)
      : model(m), loads(l), normals(n), closed(nodes.size(), 1) {
    for (Index node : nodes) {
      equation.push_back(model.dofs().equation(node, 1));
      slot.push_back(equation.back() >= 0 ? model.assembler().find_slot(equation.back(), equation.back()) : -1);
    }
  }
  bool evaluate(const VecX& x, VecX& r, SparseMatrix* k) {
    const NodeArray u = model.displacement_from_free(x, loads);
    if (!model.evaluate(u, loads, r, k).admissible()) return false;
    for (std::size_t c = 0; c < closed.size(); ++c) {
      if (equation[c] < 0 || !closed[c]) continue;
      r[equation[c]] += normals.stiffness()[c] * normals.gap(u, c);
      if (k) k->valuePtr()[slot[c]] += normals.stiffness()[c];
    }
    return true;
  }
  /// Closes the points with g ≤ 0 and opens the others at x; true if the set changed.
  bool update(const VecX& x) {
    const NodeArray u = model.displacement_from_free(x, loads);
    bool changed = false;
    for (std::size_t c = 0; c < closed.size(); ++c) {
      const char now = normals.gap(u, c) <= 0;
      changed |= now != closed[c];
      closed[c] = now;
    }
    return changed;
  }
};

}  // namespace

std::vector<NodeComponent> held_on_floor(const HexMesh& mesh, const std::string& face_set,
                                         std::vector<NodeComponent> clamped) {
  for (Index n : nodes_of_faces(mesh, mesh.face_set(face_set))) clamped.push_back({n, 1});
  return clamped;
}

NodeArray floor_preload(const Model& model, const FloorContact& contact, const std::vector<NodeComponent>& clamped,
                        const LoadState& loads, LinearSolverKind solver) {
  // The preload holds the face on the plane; unilateral contact then settles on its penalty.
  std::vector<NodeComponent> pinned = held_on_floor(model.mesh(), contact.face_set(), clamped);
  const std::vector<NodeComponent> pins = preload_pins(model.mesh(), contact.zone().nodes());
  pinned.insert(pinned.end(), pins.begin(), pins.end());
  const Model preload(model.mesh(), model.material(), model.technology(), pinned, model.couples(), model.nodal_loads(),
                      model.active_moments());
  StaticOptions options;
  options.steps = 1;  // the weight alone strains little (ρgh/E = 8e-4 at E = 1e5 Pa): one load step, halved if it fails
  options.newton.reuse_factorization = true;  // nearly linear: one factorization serves every correction
  options.linear_solver = solver;
  const StaticResult r = solve_static(preload, loads, options);
  if (!r.completed) throw SolverError("the static preload under the weight failed: " + r.failure, 0.0);
  NodeArray u0 = r.displacements.back();
  if (!contact.unilateral()) return u0;

  std::vector<NodeComponent> in_plane = clamped;
  in_plane.insert(in_plane.end(), pins.begin(), pins.end());
  const Model statics(model.mesh(), model.material(), model.technology(), in_plane, model.couples(),
                      model.nodal_loads(), model.active_moments());
  UnilateralStatics system(statics, loads, contact.zone().nodes(), *contact.unilateral());
  VecX x = statics.free_from_displacement(u0);
  SparseMatrix tangent = statics.assembler().pattern();
  const auto linear = make_linear_solver(solver);
  linear->analyze(tangent);
  const Scalar reference = std::max(statics.external_forces(u0, loads).norm(), Scalar(1e-300));
  bool changed = true;
  for (int round = 0; round < 50 && changed; ++round) {
    const NewtonReport report = newton_solve(system, x, tangent, *linear, reference, NewtonOptions{});
    if (!report.converged) throw SolverError("the static preload on the unilateral contact failed: " + report.failure, 0.0);
    changed = system.update(x);
  }
  if (changed)
    throw SolverError("the static preload on the unilateral contact cycles: its contact set still changes after 50 "
                      "rounds", 0.0);
  return statics.displacement_from_free(x, loads);
}

}  // namespace elastoslide
