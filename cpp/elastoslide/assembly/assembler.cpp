#include "elastoslide/assembly/assembler.hpp"

#include <cstdint>
#include <limits>
#include <string>

namespace elastoslide {

namespace {

/// Compressed lists: the items of list i are items[offsets[i] .. offsets[i+1]).
struct Lists {
  std::vector<Index> offsets;
  std::vector<Index> items;
};

// For each node, the elements that use it (increasing).
Lists elements_of_nodes(const HexMesh& mesh) {
  const Index n = mesh.num_nodes(), num_elements = mesh.num_elements();
  Lists lists;
  lists.offsets.assign(std::size_t(n) + 1, 0);
  for (Index e = 0; e < num_elements; ++e)
    for (int a = 0; a < 8; ++a) ++lists.offsets[mesh.elements(e, a) + 1];
  for (Index i = 0; i < n; ++i) lists.offsets[i + 1] += lists.offsets[i];
  lists.items.resize(std::size_t(lists.offsets[n]));
  std::vector<Index> next(lists.offsets.begin(), lists.offsets.end() - 1);
  for (Index e = 0; e < num_elements; ++e)
    for (int a = 0; a < 8; ++a) lists.items[next[mesh.elements(e, a)]++] = e;
  return lists;
}

// For each node, the nodes sharing an element or a coupled group with it, itself
// included (increasing).
Lists neighbours_of_nodes(const HexMesh& mesh, const Lists& node_elements,
                          const std::vector<std::vector<Index>>& groups) {
  const Index n = mesh.num_nodes();
  std::vector<std::vector<Index>> groups_of_node(static_cast<std::size_t>(n));
  for (std::size_t g = 0; g < groups.size(); ++g)
    for (Index v : groups[g]) {
      require(v >= 0 && v < n, "Assembler: coupled node " + std::to_string(v) + " is not in the mesh");
      groups_of_node[v].push_back(static_cast<Index>(g));
    }
  Lists lists;
  lists.offsets.assign(std::size_t(n) + 1, 0);
  lists.items.reserve(std::size_t(n) * 27);  // interior node of a structured hex mesh
  std::vector<Index> stamp(std::size_t(n), -1);
  for (Index m = 0; m < n; ++m) {
    const std::size_t first = lists.items.size();
    stamp[m] = m;
    lists.items.push_back(m);
    for (Index i = node_elements.offsets[m]; i < node_elements.offsets[m + 1]; ++i) {
      const Index e = node_elements.items[i];
      for (int a = 0; a < 8; ++a) {
        const Index v = mesh.elements(e, a);
        if (stamp[v] != m) {
          stamp[v] = m;
          lists.items.push_back(v);
        }
      }
    }
    for (Index g : groups_of_node[m])
      for (Index v : groups[g])
        if (stamp[v] != m) {
          stamp[v] = m;
          lists.items.push_back(v);
        }
    std::sort(lists.items.begin() + first, lists.items.end());
    lists.offsets[m + 1] = static_cast<Index>(lists.items.size());
  }
  return lists;
}

}  // namespace

Assembler::Assembler(const HexMesh& mesh, const DofMap& dofs, const std::vector<std::vector<Index>>& coupled_groups)
    : num_elements_(mesh.num_elements()), num_free_(dofs.num_free()) {
  require(dofs.num_nodes() == mesh.num_nodes(), "Assembler: the DofMap is for " + std::to_string(dofs.num_nodes()) +
                                                    " nodes but the mesh has " + std::to_string(mesh.num_nodes()));
  constexpr int per_node = DofMap::dofs_per_node;
  const Index n = mesh.num_nodes();

  equations_.resize(std::size_t(num_elements_) * element_dofs);
  for (Index e = 0; e < num_elements_; ++e)
    for (int a = 0; a < 8; ++a)
      for (int c = 0; c < per_node; ++c)
        equations_[std::size_t(e) * element_dofs + per_node * a + c] = dofs.equation(mesh.elements(e, a), c);

  const Lists node_elements = elements_of_nodes(mesh);
  const Lists neighbours = neighbours_of_nodes(mesh, node_elements, coupled_groups);

  // Pattern: the column of a free DOF of node m holds the free DOFs of m's neighbours.
  // Neighbours are sorted and free equations increase with the global dof, so rows come sorted.
  std::vector<Index> free_per_node(std::size_t(n), 0);
  for (Index m = 0; m < n; ++m)
    for (int c = 0; c < per_node; ++c) free_per_node[m] += dofs.equation(m, c) >= 0;

  std::vector<Index> column_start(std::size_t(num_free_) + 1, 0);
  std::int64_t nnz = 0;
  for (Index col = 0; col < num_free_; ++col) {
    const Index m = dofs.free_to_global()[col] / per_node;
    for (Index i = neighbours.offsets[m]; i < neighbours.offsets[m + 1]; ++i) nnz += free_per_node[neighbours.items[i]];
    require(nnz <= std::numeric_limits<Index>::max(),
            "Assembler: the matrix pattern has more nonzeros than int indices can address");
    column_start[col + 1] = static_cast<Index>(nnz);
  }

  pattern_.resize(num_free_, num_free_);  // compressed, empty
  pattern_.resizeNonZeros(static_cast<Index>(nnz));
  std::copy(column_start.begin(), column_start.end(), pattern_.outerIndexPtr());
  Index* rows = pattern_.innerIndexPtr();
  for (Index col = 0; col < num_free_; ++col) {
    const Index m = dofs.free_to_global()[col] / per_node;
    Index k = column_start[col];
    for (Index i = neighbours.offsets[m]; i < neighbours.offsets[m + 1]; ++i)
      for (int c = 0; c < per_node; ++c) {
        const Index eq = dofs.equation(neighbours.items[i], c);
        if (eq >= 0) rows[k++] = eq;
      }
  }
  std::fill(pattern_.valuePtr(), pattern_.valuePtr() + nnz, Scalar(0));

  slots_.resize(std::size_t(num_elements_) * element_dofs * element_dofs);
  for (Index e = 0; e < num_elements_; ++e) {
    const Index* eq = element_equations(e);
    Index* slot = slots_.data() + std::size_t(e) * element_dofs * element_dofs;
    for (int b = 0; b < element_dofs; ++b)
      for (int a = 0; a < element_dofs; ++a)
        slot[b * element_dofs + a] = (eq[a] >= 0 && eq[b] >= 0) ? find_slot(eq[a], eq[b]) : -1;
  }

  // Greedy colouring in element order: the smallest colour unused by any element that
  // shares a node. Structured hex meshes get 8 colours.
  colour_of_.assign(std::size_t(num_elements_), -1);
  std::vector<Index> taken_by;  // taken_by[c] == e: colour c is forbidden for element e
  for (Index e = 0; e < num_elements_; ++e) {
    for (int a = 0; a < 8; ++a) {
      const Index v = mesh.elements(e, a);
      for (Index i = node_elements.offsets[v]; i < node_elements.offsets[v + 1]; ++i) {
        const Index c = colour_of_[node_elements.items[i]];
        if (c >= 0) taken_by[c] = e;
      }
    }
    Index c = 0;
    while (c < static_cast<Index>(taken_by.size()) && taken_by[c] == e) ++c;
    if (c == static_cast<Index>(taken_by.size())) taken_by.push_back(-1);
    colour_of_[e] = c;
  }

  const Index colours = static_cast<Index>(taken_by.size());
  colour_offsets_.assign(std::size_t(colours) + 1, 0);
  for (Index e = 0; e < num_elements_; ++e) ++colour_offsets_[colour_of_[e] + 1];
  for (Index c = 0; c < colours; ++c) colour_offsets_[c + 1] += colour_offsets_[c];
  colour_elements_.resize(std::size_t(num_elements_));
  std::vector<Index> next(colour_offsets_.begin(), colour_offsets_.end() - 1);
  for (Index e = 0; e < num_elements_; ++e) colour_elements_[next[colour_of_[e]]++] = e;
}

Index Assembler::find_slot(Index row, Index col) const {
  if (row < 0 || row >= num_free_ || col < 0 || col >= num_free_) return -1;
  const Index* first = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[col];
  const Index* last = pattern_.innerIndexPtr() + pattern_.outerIndexPtr()[col + 1];
  const Index* it = std::lower_bound(first, last, row);
  return (it != last && *it == row) ? static_cast<Index>(it - pattern_.innerIndexPtr()) : -1;
}

void Assembler::check_matrix(const SparseMatrix& matrix) const {
  const bool same = matrix.rows() == num_free_ && matrix.cols() == num_free_ && matrix.isCompressed() &&
                    matrix.nonZeros() == pattern_.nonZeros() &&
                    std::equal(pattern_.outerIndexPtr(), pattern_.outerIndexPtr() + num_free_ + 1,
                               matrix.outerIndexPtr());
  if (same) return;  // the message below is built only on failure: no allocation per assembly
  throw InputError("Assembler::assemble: the matrix (" + std::to_string(matrix.rows()) + "×" +
                   std::to_string(matrix.cols()) + ", " + std::to_string(matrix.nonZeros()) +
                   " nonzeros) is not a compressed copy of pattern() (" + std::to_string(num_free_) + "×" +
                   std::to_string(num_free_) + ", " + std::to_string(pattern_.nonZeros()) + " nonzeros)");
}

}  // namespace elastoslide
