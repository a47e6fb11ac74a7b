#pragma once
/// @file floor_preload.hpp
/// A body at rest on its floor: the constraints of a run on it (the clamps, and u_Y = 0 on
/// the contact face for bilateral contact) and the static equilibrium under the loads at
/// t = 0 (its weight) that a run starts from.

#include <vector>

#include "elastoslide/contact/floor_contact.hpp"
#include "elastoslide/model/model.hpp"
#include "elastoslide/solver/linear_solver.hpp"

namespace elastoslide {

/// `clamped` with u_Y = 0 on the nodes of `face_set`.
std::vector<NodeComponent> held_on_floor(const HexMesh& mesh, const std::string& face_set,
                                         std::vector<NodeComponent> clamped);

/// The displacement of static equilibrium of model's body (its constraints `clamped`) on the
/// floor of `contact` under `loads`: the face held on the plane, then on unilateral contact
/// settled on the penalty. SolverError (at t = 0) if either fails.
NodeArray floor_preload(const Model& model, const FloorContact& contact, const std::vector<NodeComponent>& clamped,
                        const LoadState& loads, LinearSolverKind solver);

}  // namespace elastoslide
