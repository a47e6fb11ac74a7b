#pragma once
/// @file round_beam_mesh.hpp
/// The structured hex8 mesh of a beam of round cross-section along Z: an O-grid of the
/// disk in every section (a centre square and four ring blocks), radius r(Z) per section.

#include <vector>

#include "elastoslide/mesh/hex_mesh.hpp"

namespace elastoslide {

/// Round beam of length `length` [m] with `radii.size() − 1` elements along Z: section k
/// (Z_k = l·k/nz) stands for the disk of radius r_k. Its elements have straight edges, so
/// the section is a regular n_around-gon: the one with the disk's second moment π r⁴/4,
/// its vertices on the circle of radius ρ_k = c_n r_k, c_n = (π/4 / ((n/24) sin(2π/n)
/// (2 + cos(2π/n))))^¼ (1.0130 at n = 16, 1.0533 at 8), centred on (X, Y) = (0, ρ_k), so its
/// lowest node lies on the plane Y = 0 for any profile r(Z). Its area (n/2) ρ² sin(2π/n)
/// is then within 0.007 % (n = 16) and 0.11 % (n = 8) of π r²: bending stiffness EI and,
/// nearly, mass ρA are the disk's, and so the bending frequencies √(EI/ρA).
///
/// The O-grid of each section: a centre square with corners on the axes at a = ρ/2 from
/// the centre (m × m elements, m = n_around / 4) and four ring blocks (m × n_radial)
/// from its sides out to the circle of radius ρ, whose n_around boundary nodes lie on it at
/// equal angles (a node on each axis: the lowest at Y = 0).
///
/// Nodes and elements are numbered section by section along Z, as make_beam_mesh().
/// Sets (node set and face set of the same name):
/// - "tail":    section Z = 0 (local face 0, ζ = -1)
/// - "head":    section Z = l (local face 1, ζ = +1)
/// - "surface": the whole lateral surface (outer ring faces, local face 3, ξ = +1)
/// - "bottom":  the lateral faces of the lower half (Y below the axis): the ones that can
///   touch the floor, the contact zone
///
/// InputError naming the parameter (and section) for a non-finite or non-positive length
/// or radius, fewer than 2 sections, n_around not a multiple of 4 (>= 4), n_radial < 1.
HexMesh make_round_beam_mesh(Scalar length, const std::vector<Scalar>& radii, Index n_around, Index n_radial);

}  // namespace elastoslide
