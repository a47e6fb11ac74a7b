#pragma once
/// @file hex_mesh.hpp
/// An unstructured mesh of 8-node hexahedra: reference node coordinates, connectivity
/// in hex8 node order, and named node and face sets (boundaries, contact zone).
/// A HexMesh built by make_hex_mesh() has been validated once: every element maps the
/// reference cube with a positive Jacobian, so kernels need not re-check the reference state.

#include <array>
#include <map>
#include <string>
#include <vector>

#include "elastoslide/types.hpp"

namespace elastoslide {

/// One face of one element: `local_face` indexes hex8::faces (0: ζ=-1, 1: ζ=+1,
/// 2: η=-1, 3: ξ=+1, 4: η=+1, 5: ξ=-1), whose node order is ccw seen from outside.
struct Face {
  Index element;
  int local_face;
};

inline bool operator==(const Face& a, const Face& b) {
  return a.element == b.element && a.local_face == b.local_face;
}
inline bool operator<(const Face& a, const Face& b) {
  return a.element < b.element || (a.element == b.element && a.local_face < b.local_face);
}

/// Nodes, hex8 elements and named sets. Build with make_hex_mesh() (validates) and
/// add sets with add_node_set() / add_face_set() (validate and normalize).
struct HexMesh {
  NodeArray nodes;        ///< N×3 reference coordinates X, Y, Z [m]
  ElementArray elements;  ///< E×8 node ids per element, hex8 node order
  std::map<std::string, std::vector<Index>> node_sets;  ///< name -> sorted unique node ids
  std::map<std::string, std::vector<Face>> face_sets;   ///< name -> sorted unique faces

  Index num_nodes() const { return static_cast<Index>(nodes.rows()); }
  Index num_elements() const { return static_cast<Index>(elements.rows()); }

  /// The node set `name`; InputError listing the known names if there is none.
  const std::vector<Index>& node_set(const std::string& name) const;
  /// The face set `name`; InputError listing the known names if there is none.
  const std::vector<Face>& face_set(const std::string& name) const;

  /// 8×3 reference coordinates of element `e` (row a = local node a) [m].
  Mat83 element_nodes(Index e) const;
};

/// Builds a mesh and validates it, throwing InputError that names the offending node or
/// element for: empty arrays, non-finite coordinates, node ids out of range, a node
/// repeated within an element, a degenerate (zero-volume) element, and a non-positive
/// Jacobian det(dX/dξ) at a corner or Gauss point (an inverted or badly ordered element).
/// Nodes used by no element are allowed (their DOFs must then be constrained by the user).
HexMesh make_hex_mesh(NodeArray nodes, ElementArray elements);

/// Adds (or replaces) node set `name`; ids are checked against the mesh, then sorted and
/// deduplicated. InputError naming the set if it is empty.
void add_node_set(HexMesh& mesh, const std::string& name, std::vector<Index> nodes);

/// Adds (or replaces) face set `name`; element ids and local faces (0..5) are checked,
/// then the faces are sorted by (element, local_face) and deduplicated. InputError naming
/// the set if it is empty.
void add_face_set(HexMesh& mesh, const std::string& name, std::vector<Face> faces);

/// The element faces forming the cross-section Z = z: every face whose 4 nodes lie at
/// Z = z (within 1e-9 of the mesh size) and whose outward normal is −Z (so each face
/// is taken once, from the element on its +Z side). InputError if there is none.
std::vector<Face> section_faces(const HexMesh& mesh, Scalar z);

/// The element faces that the quadrilaterals `quads` (4 node ids each, as a mesh file's
/// boundary or physical-group quads) are: each quad is matched by its node set to a face of
/// an element. A face shared by two elements is taken from the element whose face has the
/// quad's orientation (node order ccw seen from outside that element), a boundary face from
/// its only element whatever the quad's orientation. InputError naming the quad if it is no
/// element's face or repeats a node, or if `quads` is empty.
std::vector<Face> faces_of_quads(const HexMesh& mesh, const std::vector<std::array<Index, 4>>& quads);

/// Sorted unique ids of the nodes on `faces` (4 per face).
std::vector<Index> nodes_of_faces(const HexMesh& mesh, const std::vector<Face>& faces);

}  // namespace elastoslide
