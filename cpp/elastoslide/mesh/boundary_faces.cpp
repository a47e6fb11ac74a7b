#include "elastoslide/mesh/boundary_faces.hpp"

#include <algorithm>
#include <array>
#include <sstream>
#include <utility>

#include "elastoslide/element/hex8.hpp"
#include "elastoslide/error.hpp"

namespace elastoslide {

std::vector<Face> boundary_faces(const HexMesh& mesh) {
  // Each element face keyed by its sorted node ids: equal keys are one face seen from its
  // two elements. Sorting the 6E keys finds them without a hash map.
  using Key = std::array<Index, 4>;
  std::vector<std::pair<Key, Face>> keyed;
  keyed.reserve(6 * static_cast<std::size_t>(mesh.num_elements()));
  for (Index e = 0; e < mesh.num_elements(); ++e)
    for (int f = 0; f < 6; ++f) {
      Key key;
      for (int k = 0; k < 4; ++k) key[k] = mesh.elements(e, hex8::faces[f][k]);
      std::sort(key.begin(), key.end());
      keyed.push_back({key, {e, f}});
    }
  std::sort(keyed.begin(), keyed.end(), [](const auto& a, const auto& b) {
    return a.first < b.first || (a.first == b.first && a.second < b.second);
  });
  std::vector<Face> boundary;
  for (std::size_t start = 0; start < keyed.size();) {
    std::size_t end = start + 1;
    while (end < keyed.size() && keyed[end].first == keyed[start].first) ++end;
    if (end - start == 1) {
      boundary.push_back(keyed[start].second);
    } else if (end - start > 2) {
      const Key& key = keyed[start].first;
      std::ostringstream msg;
      msg << "boundary_faces: the face of nodes " << key[0] << ", " << key[1] << ", " << key[2] << ", " << key[3]
          << " belongs to " << end - start << " elements (at most 2 share a face): overlapping elements";
      throw InputError(msg.str());
    }
    start = end;
  }
  std::sort(boundary.begin(), boundary.end());
  return boundary;
}

FaceNodeArray face_node_ids(const HexMesh& mesh, const std::vector<Face>& faces) {
  FaceNodeArray ids(static_cast<Index>(faces.size()), 4);
  for (Index i = 0; i < ids.rows(); ++i) {
    const Face& f = faces[i];
    require(f.element >= 0 && f.element < mesh.num_elements() && f.local_face >= 0 && f.local_face < 6,
            "face_node_ids: face " + std::to_string(i) + " (element " + std::to_string(f.element) + ", local face " +
                std::to_string(f.local_face) + ") is not a face of the mesh");
    for (int k = 0; k < 4; ++k) ids(i, k) = mesh.elements(f.element, hex8::faces[f.local_face][k]);
  }
  return ids;
}

}  // namespace elastoslide
