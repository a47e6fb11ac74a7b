#pragma once
/// @file box_mesh.hpp
/// The structured hex8 mesh of the beam X ∈ [-b/2, b/2] (lateral), Y ∈ [0, h]
/// (vertical), Z ∈ [0, l] (longitudinal), prismatic or with a profile b(Z), h(Z).

#include <vector>

#include "elastoslide/mesh/hex_mesh.hpp"

namespace elastoslide {

/// Structured mesh of the box [-width/2, width/2] × [0, height] × [0, length] [m]
/// with `nz` elements along Z, `nx` across X and `ny` along Y.
///
/// Element local axes are ξ→X, η→Y, ζ→Z, so every Jacobian is positive. Nodes are
/// numbered section by section along Z (X fastest, then Y, then Z:
/// node (i, j, k) = (k·(ny+1) + j)·(nx+1) + i), which keeps the stiffness bandwidth at
/// one cross-section for long beams; elements likewise ((k·ny + j)·nx + i).
///
/// Sets (node set and face set of the same name):
/// - "tail":   section Z = 0 (faces: local face 0, ζ = -1)
/// - "head":   section Z = l (local face 1, ζ = +1)
/// - "bottom": face Y = 0, the contact zone (local face 2, η = -1)
/// - "top":    face Y = h (local face 4, η = +1)
///
/// InputError naming the parameter for a non-finite or non-positive size, or a division < 1.
HexMesh make_beam_mesh(Scalar length, Scalar width, Scalar height, Index nz, Index nx, Index ny);

/// The same structured beam with a cross-section profile: section k (Z_k = l·k/nz,
/// k = 0..nz) spans X ∈ [-b_k/2, b_k/2], Y ∈ [0, h_k], so the bottom stays on Y = 0 and
/// the body is symmetric about X = 0 (a tapered tail, a wider head). Between sections the
/// trilinear elements make b and h piecewise linear in Z. Numbering and sets as
/// make_beam_mesh(), with nz = widths.size() − 1.
///
/// InputError naming the parameter and section for a non-finite or non-positive width or
/// height, fewer than 2 sections, or widths and heights of different lengths.
HexMesh make_profiled_beam_mesh(Scalar length, const std::vector<Scalar>& widths,
                                const std::vector<Scalar>& heights, Index nx, Index ny);

}  // namespace elastoslide
