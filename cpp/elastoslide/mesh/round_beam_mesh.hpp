#pragma once
/// @file round_beam_mesh.hpp
/// The structured hex8 mesh of a beam of round cross-section along Z: an O-grid of the
/// disk in every section (a centre square and four ring blocks), radius r(Z) per section.

#include <vector>

#include "elastoslide/mesh/hex_mesh.hpp"

namespace elastoslide {

/// Round beam of length `length` [m] with `radii.size() − 1` elements along Z: section k
/// (Z_k = l·k/nz) is the disk of radius r_k centred on (X, Y) = (0, r_k), so its lowest
/// line lies on the plane Y = 0 for any profile r(Z).
///
/// The O-grid of each section: a centre square with corners on the axes at a = r/2 from
/// the centre (m × m elements, m = n_around / 4) and four ring blocks (m × n_radial)
/// from its sides out to the circle, whose n_around boundary nodes lie on the circle at
/// equal angles (a node on each axis: the lowest at Y = 0). The section is thus the
/// inscribed regular n_around-gon: area (n/2) r² sin(2π/n) and second moment
/// (n/24) r⁴ sin(2π/n) (2 + cos(2π/n)), both below the disk's π r² and π r⁴/4
/// (by 2.6 % and 5.0 % for n = 16, 0.64 % and 1.3 % for n = 32).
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
