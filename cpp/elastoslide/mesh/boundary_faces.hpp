#pragma once
/// @file boundary_faces.hpp
/// The boundary surface of a hex8 mesh: the element faces no other element shares, for
/// drawing the body (and anything else that needs its skin).

#include <vector>

#include "elastoslide/mesh/hex_mesh.hpp"

namespace elastoslide {

/// F×4 node ids, one row a face.
using FaceNodeArray = Eigen::Matrix<Index, Eigen::Dynamic, 4, Eigen::RowMajor>;

/// The faces on the mesh's boundary: every element face whose 4 nodes no other element's
/// face has, sorted by (element, local face). Two elements share a face when they share
/// its 4 nodes (a conforming mesh); InputError naming the nodes if three or more do
/// (overlapping elements).
std::vector<Face> boundary_faces(const HexMesh& mesh);

/// Node ids of `faces`, one row a face, counter-clockwise seen from outside the element
/// (hex8::faces' order), so the right-hand normal points out of the body.
FaceNodeArray face_node_ids(const HexMesh& mesh, const std::vector<Face>& faces);

}  // namespace elastoslide
