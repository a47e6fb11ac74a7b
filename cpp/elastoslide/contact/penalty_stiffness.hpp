#pragma once
/// @file penalty_stiffness.hpp
/// The penalty stiffness of a contact zone (penalty_contact.hpp): the given k, or by
/// default 100 E / h, E the body's Young's modulus and h = √A of the smallest face of the
/// zone, so that the penetration under a pressure is a hundredth of the compression of one
/// element layer under it.

#include <vector>

#include "elastoslide/mesh/hex_mesh.hpp"
#include "elastoslide/model/model.hpp"

namespace elastoslide {

/// k [Pa/m]: `given` if > 0, else the default on `faces` of the model's mesh.
Scalar penalty_stiffness(const Model& model, const std::vector<Face>& faces, Scalar given);

}  // namespace elastoslide
