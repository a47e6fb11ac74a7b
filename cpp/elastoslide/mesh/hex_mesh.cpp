#include "elastoslide/mesh/hex_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "elastoslide/element/hex8.hpp"
#include "elastoslide/element/quadrature.hpp"
#include "elastoslide/error.hpp"

namespace elastoslide {

namespace {

// Jacobians and volumes below this fraction of the element's own size scale count as
// zero: roundoff in a sliver must not pass as a valid element.
constexpr Scalar relative_tolerance = 1e-12;

template <class Sets>
std::string known_names(const Sets& sets) {
  if (sets.empty()) return "none";
  std::string names;
  for (const auto& entry : sets) names += (names.empty() ? "" : ", ") + entry.first;
  return names;
}

void check_element(const HexMesh& mesh, Index e) {
  const Mat83 x = mesh.element_nodes(e);
  const Scalar extent = (x.colwise().maxCoeff() - x.colwise().minCoeff()).maxCoeff();
  // det(dX/dξ) of a cube of side L is (L/2)^3; its volume is L^3.
  const Scalar volume_scale = extent * extent * extent;

  // Degenerate = flat everywhere (|det J| ≈ 0 at all corners and Gauss points); a bow-tie
  // with det J of both signs is reported below as inverted, its real cause.
  Scalar volume = 0, max_abs_det = 0;
  auto sample = [&](const Vec3& xi) { return (x.transpose() * hex8::shape_derivatives(xi)).determinant(); };
  for (const auto& c : hex8::corners) max_abs_det = std::max(max_abs_det, std::abs(sample(Vec3(c[0], c[1], c[2]))));
  for (const auto& q : gauss_2x2x2()) {
    const Scalar det = sample(q.xi);
    volume += q.weight * det;
    max_abs_det = std::max(max_abs_det, std::abs(det));
  }
  if (!(max_abs_det > relative_tolerance * volume_scale / 8)) {
    std::ostringstream msg;
    msg << "make_hex_mesh: element " << e << " is degenerate (zero volume: volume = " << volume
        << " m^3, extent = " << extent << " m); check for coincident or coplanar nodes";
    throw InputError(msg.str());
  }

  const Scalar min_det = hex8::min_jacobian(x);
  if (!(min_det > relative_tolerance * volume_scale / 8)) {
    std::ostringstream msg;
    msg << "make_hex_mesh: element " << e << " has a non-positive Jacobian (min det J = " << min_det
        << " m^3 at a corner or Gauss point, volume = " << volume
        << " m^3): inverted or badly ordered element; hex8 order is "
           "nodes 0-3 counter-clockwise seen from nodes 4-7, then 4-7 in the same order";
    throw InputError(msg.str());
  }
}

}  // namespace

const std::vector<Index>& HexMesh::node_set(const std::string& name) const {
  const auto it = node_sets.find(name);
  if (it == node_sets.end())
    throw InputError("unknown node set '" + name + "'; known node sets: " + known_names(node_sets));
  return it->second;
}

const std::vector<Face>& HexMesh::face_set(const std::string& name) const {
  const auto it = face_sets.find(name);
  if (it == face_sets.end())
    throw InputError("unknown face set '" + name + "'; known face sets: " + known_names(face_sets));
  return it->second;
}

Mat83 HexMesh::element_nodes(Index e) const {
  require(e >= 0 && e < num_elements(),
          "element_nodes: element " + std::to_string(e) + " out of range [0, " + std::to_string(num_elements()) + ")");
  Mat83 x;
  for (int a = 0; a < 8; ++a) x.row(a) = nodes.row(elements(e, a));
  return x;
}

HexMesh make_hex_mesh(NodeArray nodes, ElementArray elements) {
  require(nodes.rows() > 0, "make_hex_mesh: the node array is empty (expected N×3 coordinates, N >= 8)");
  require(elements.rows() > 0, "make_hex_mesh: the element array is empty (expected E×8 connectivity, E >= 1)");

  const Index n = static_cast<Index>(nodes.rows());
  for (Index i = 0; i < n; ++i) {
    if (!nodes.row(i).allFinite()) {
      std::ostringstream msg;
      msg << "make_hex_mesh: node " << i << " has non-finite coordinates (" << nodes(i, 0) << ", " << nodes(i, 1)
          << ", " << nodes(i, 2) << ")";
      throw InputError(msg.str());
    }
  }

  const Index num_elements = static_cast<Index>(elements.rows());
  for (Index e = 0; e < num_elements; ++e) {
    for (int a = 0; a < 8; ++a) {
      const Index v = elements(e, a);
      if (v < 0 || v >= n) {
        std::ostringstream msg;
        msg << "make_hex_mesh: element " << e << " local node " << a << " has node id " << v
            << ", out of range [0, " << n << ")";
        throw InputError(msg.str());
      }
      for (int b = 0; b < a; ++b) {
        if (elements(e, b) == v) {
          std::ostringstream msg;
          msg << "make_hex_mesh: element " << e << " repeats node " << v << " (local nodes " << b << " and " << a
              << "); collapsed hexahedra are not supported";
          throw InputError(msg.str());
        }
      }
    }
  }

  HexMesh mesh;
  mesh.nodes = std::move(nodes);
  mesh.elements = std::move(elements);
  for (Index e = 0; e < num_elements; ++e) check_element(mesh, e);
  return mesh;
}

void add_node_set(HexMesh& mesh, const std::string& name, std::vector<Index> nodes) {
  require(!name.empty(), "add_node_set: the set name is empty");
  // An empty set would clamp or load nothing without a word: refuse it where it is made.
  require(!nodes.empty(), "add_node_set '" + name + "': the node set is empty (give at least one node)");
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i] < 0 || nodes[i] >= mesh.num_nodes())
      throw InputError("add_node_set '" + name + "': entry " + std::to_string(i) + " is node " +
                       std::to_string(nodes[i]) + ", out of range [0, " + std::to_string(mesh.num_nodes()) + ")");
  }
  std::sort(nodes.begin(), nodes.end());
  nodes.erase(std::unique(nodes.begin(), nodes.end()), nodes.end());
  mesh.node_sets[name] = std::move(nodes);
}

namespace {

void check_faces(const HexMesh& mesh, const std::string& context, const std::vector<Face>& faces) {
  for (std::size_t i = 0; i < faces.size(); ++i) {
    const Face& f = faces[i];
    if (f.element < 0 || f.element >= mesh.num_elements())
      throw InputError(context + ": entry " + std::to_string(i) + " has element " + std::to_string(f.element) +
                       ", out of range [0, " + std::to_string(mesh.num_elements()) + ")");
    if (f.local_face < 0 || f.local_face >= static_cast<int>(hex8::faces.size()))
      throw InputError(context + ": entry " + std::to_string(i) + " has local face " + std::to_string(f.local_face) +
                       ", out of range [0, 6)");
  }
}

}  // namespace

void add_face_set(HexMesh& mesh, const std::string& name, std::vector<Face> faces) {
  require(!name.empty(), "add_face_set: the set name is empty");
  require(!faces.empty(), "add_face_set '" + name + "': the face set is empty (give at least one face)");
  check_faces(mesh, "add_face_set '" + name + "'", faces);
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  mesh.face_sets[name] = std::move(faces);
}

std::vector<Index> nodes_of_faces(const HexMesh& mesh, const std::vector<Face>& faces) {
  check_faces(mesh, "nodes_of_faces", faces);
  std::vector<Index> ids;
  ids.reserve(4 * faces.size());
  for (const Face& f : faces)
    for (int a : hex8::faces[f.local_face]) ids.push_back(mesh.elements(f.element, a));
  std::sort(ids.begin(), ids.end());
  ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
  return ids;
}

std::vector<Face> faces_of_quads(const HexMesh& mesh, const std::vector<std::array<Index, 4>>& quads) {
  require(!quads.empty(), "faces_of_quads: no quadrilaterals (an empty face set)");
  using Key = std::array<Index, 4>;
  auto sorted = [](Key k) {
    std::sort(k.begin(), k.end());
    return k;
  };
  // Every element face by its sorted node ids (a face inside the body is there twice).
  std::multimap<Key, Face> by_nodes;
  for (Index e = 0; e < mesh.num_elements(); ++e)
    for (int f = 0; f < 6; ++f) {
      Key k;
      for (int a = 0; a < 4; ++a) k[a] = mesh.elements(e, hex8::faces[f][a]);
      by_nodes.emplace(sorted(k), Face{e, f});
    }
  // Same orientation: the quad's node cycle is the face's, read forwards from some start.
  auto same_cycle = [&](const Face& face, const Key& quad) {
    for (int shift = 0; shift < 4; ++shift) {
      bool same = true;
      for (int a = 0; a < 4 && same; ++a)
        same = mesh.elements(face.element, hex8::faces[face.local_face][(a + shift) % 4]) == quad[a];
      if (same) return true;
    }
    return false;
  };
  std::vector<Face> faces;
  for (std::size_t q = 0; q < quads.size(); ++q) {
    const Key& quad = quads[q];
    const Key key = sorted(quad);
    const auto [first, last] = by_nodes.equal_range(key);
    if (std::adjacent_find(key.begin(), key.end()) != key.end() || first == last) {
      std::ostringstream msg;
      msg << "faces_of_quads: quad " << q << " (nodes " << quad[0] << " " << quad[1] << " " << quad[2] << " "
          << quad[3] << ") is not a face of any element";
      throw InputError(msg.str());
    }
    Face chosen = first->second;
    for (auto it = first; it != last; ++it)
      if (same_cycle(it->second, quad)) chosen = it->second;
    faces.push_back(chosen);
  }
  return faces;
}

std::vector<Face> section_faces(const HexMesh& mesh, Scalar z) {
  const Scalar size = (mesh.nodes.colwise().maxCoeff() - mesh.nodes.colwise().minCoeff()).norm();
  const Scalar tolerance = 1e-9 * size;
  std::vector<Face> faces;
  for (Index e = 0; e < mesh.num_elements(); ++e)
    for (int f = 0; f < 6; ++f) {
      const auto& local = hex8::faces[f];
      bool on = true;
      for (int k = 0; k < 4 && on; ++k) on = std::abs(mesh.nodes(mesh.elements(e, local[k]), 2) - z) <= tolerance;
      if (!on) continue;
      const Vec3 x0 = mesh.nodes.row(mesh.elements(e, local[0])).transpose();
      const Vec3 normal = (mesh.nodes.row(mesh.elements(e, local[1])).transpose() - x0)
                              .cross(mesh.nodes.row(mesh.elements(e, local[3])).transpose() - x0);
      if (normal[2] < 0) faces.push_back({e, f});
    }
  require(!faces.empty(), "no cross-section of the mesh at Z = " + std::to_string(z));
  return faces;
}

}  // namespace elastoslide
