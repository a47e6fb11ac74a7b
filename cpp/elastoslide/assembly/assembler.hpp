#pragma once
/// @file assembler.hpp
/// Global assembly of element vectors and matrices into the reduced (free × free) system:
/// the sparsity pattern is built once, each element keeps precomputed value slots, and
/// elements are coloured so that OpenMP threads scatter without races or atomics.

#include <algorithm>
#include <exception>
#include <vector>

#include "elastoslide/assembly/dof_map.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/mesh/hex_mesh.hpp"
#include "elastoslide/solver/sparse_matrix.hpp"
#include "elastoslide/types.hpp"

namespace elastoslide {

/// A contiguous read-only range of indices (element ids of one colour).
struct IndexRange {
  const Index* first = nullptr;
  const Index* last = nullptr;
  const Index* begin() const { return first; }
  const Index* end() const { return last; }
  Index size() const { return static_cast<Index>(last - first); }
};

/// Scatters hex8 element contributions into the free × free CSC matrix and the free residual.
///
/// Built once per (mesh, constraints); holds no reference to either afterwards. The pattern
/// couples all DOFs of nodes that share an element (plus every free diagonal), is compressed,
/// sorted, and stores both triangles. Memory: about 2.4 KB per element for the slot table.
///
/// Determinism: a matrix or residual entry receives its element contributions in colour
/// order, and within a colour from at most one element, so results are bitwise identical
/// for any number of threads.
class Assembler {
public:
  static constexpr int element_dofs = 24;  ///< 8 nodes × 3 components, node-major
  /// Meshes with fewer elements are assembled by one thread.
  static constexpr Index parallel_threshold = 2048;

  /// InputError if `dofs` is not for `mesh.num_nodes()` nodes or the pattern would not fit
  /// int indices. Each of `coupled_groups` (node ids) is coupled all-to-all in the
  /// pattern as well: loads whose stiffness links a whole section (follower couples).
  Assembler(const HexMesh& mesh, const DofMap& dofs, const std::vector<std::vector<Index>>& coupled_groups = {});

  Index num_elements() const { return num_elements_; }
  Index num_free() const { return num_free_; }
  Index num_colours() const { return static_cast<Index>(colour_offsets_.size()) - 1; }

  /// num_free × num_free pattern with zero values. Analyze it once; copy it to get the
  /// matrix that assemble() fills (the copy shares this exact index structure).
  const SparseMatrix& pattern() const { return pattern_; }

  /// The 24 free equations of element `e` (node-major local DOFs), -1 where constrained.
  const Index* element_equations(Index e) const { return equations_.data() + std::size_t(e) * element_dofs; }
  /// The 24×24 value slots of element `e`, column-major like Mat24: entry b·24 + a is the
  /// index into valuePtr() of (equation a, equation b), -1 if either is constrained.
  const Index* element_slots(Index e) const { return slots_.data() + std::size_t(e) * element_dofs * element_dofs; }
  /// Index into valuePtr() of entry (row, col) of the free system, -1 if not in the pattern.
  Index find_slot(Index row, Index col) const;

  Index element_colour(Index e) const { return colour_of_[e]; }
  /// The elements of colour `c` (0 ≤ c < num_colours()), increasing; no two share a node.
  IndexRange colour_elements(Index c) const {
    return {colour_elements_.data() + colour_offsets_[c], colour_elements_.data() + colour_offsets_[c + 1]};
  }

  /// Zeroes, then assembles the residual (size num_free, resized if needed) and, if
  /// `with_matrix`, the values of `matrix` (which must be a copy of pattern(); when
  /// `with_matrix` is false `matrix` is not touched).
  ///
  /// `fn(Index e, Vec24& f, Mat24& k)` is called exactly once for every element, from
  /// several threads at once (it must only write f, k and per-element data of e). f and k
  /// arrive zeroed; fn adds or assigns into them (k is discarded if !with_matrix — use
  /// assemble_vector() to skip computing it). No heap allocation. If fn throws, the
  /// remaining elements are still visited and the exception of the lowest-numbered failing
  /// element is rethrown afterwards (matrix and residual are then incomplete).
  template <class ElementFn>
  void assemble(ElementFn&& fn, SparseMatrix& matrix, VecX& residual, bool with_matrix = true) const {
    if (with_matrix) {
      check_matrix(matrix);
      std::fill(matrix.valuePtr(), matrix.valuePtr() + matrix.nonZeros(), Scalar(0));
    }
    zero_residual(residual);
    Scalar* values = with_matrix ? matrix.valuePtr() : nullptr;
    for_each_element_coloured([&](Index e) {
      Vec24 f = Vec24::Zero();
      Mat24 k = Mat24::Zero();
      fn(e, f, k);
      scatter_vector(e, f, residual.data());
      if (values) scatter_matrix(e, k, values);
    });
  }

  /// Residual-only assembly: `fn(Index e, Vec24& f)` with f zeroed, otherwise as assemble().
  template <class ElementVectorFn>
  void assemble_vector(ElementVectorFn&& fn, VecX& residual) const {
    zero_residual(residual);
    for_each_element_coloured([&](Index e) {
      Vec24 f = Vec24::Zero();
      fn(e, f);
      scatter_vector(e, f, residual.data());
    });
  }

  /// Adds one element's f and k into `residual` (size num_free) and `matrix` (a copy of
  /// pattern()), skipping constrained DOFs. Serial use, or concurrently only for elements
  /// of one colour.
  void scatter_add_element(Index e, const Vec24& f, const Mat24& k, SparseMatrix& matrix, VecX& residual) const {
    scatter_vector(e, f, residual.data());
    scatter_matrix(e, k, matrix.valuePtr());
  }
  /// Adds one element's f into `residual` (size num_free); same thread rule.
  void scatter_add_element_vector(Index e, const Vec24& f, VecX& residual) const {
    scatter_vector(e, f, residual.data());
  }

private:
  void check_matrix(const SparseMatrix& matrix) const;  // InputError unless shaped like pattern_
  void zero_residual(VecX& residual) const {
    if (residual.size() != num_free_) residual.resize(num_free_);
    residual.setZero();
  }

  void scatter_vector(Index e, const Vec24& f, Scalar* residual) const {
    const Index* eq = element_equations(e);
    for (int a = 0; a < element_dofs; ++a)
      if (eq[a] >= 0) residual[eq[a]] += f[a];
  }
  void scatter_matrix(Index e, const Mat24& k, Scalar* values) const {
    const Index* eq = element_equations(e);
    const Index* slot = element_slots(e);
    const Scalar* kv = k.data();  // column-major, like the slot table
    for (int b = 0; b < element_dofs; ++b) {
      if (eq[b] < 0) continue;
      for (int a = b * element_dofs; a < (b + 1) * element_dofs; ++a)
        if (slot[a] >= 0) values[slot[a]] += kv[a];
    }
  }

  // Runs body(e) for every element, colour after colour, threads splitting each colour.
  // Small meshes run serially: waking the threads and the barriers of the colours cost
  // more than the work (measured on 2 cores: 0.016 s with 2 threads vs 6e-5 s with 1 for
  // 10 elements, the threads also competing with OpenBLAS's spinning ones).
  template <class Body>
  void for_each_element_coloured(Body&& body) const {
    std::exception_ptr error;
    Index error_element = num_elements_;
    auto visit = [&](Index e) {
      try {
        body(e);
      } catch (...) {
        // An exception must not leave a parallel region; keep the lowest element's.
#pragma omp critical(elastoslide_assembler_error)
        {
          if (e < error_element) {
            error_element = e;
            error = std::current_exception();
          }
        }
      }
    };
    if (num_elements_ < parallel_threshold) {
      // No OpenMP region at all, not even a one-thread one: entering it makes libgomp
      // re-dock the pool threads that CHOLMOD's parallel regions left, a futex wake-up per
      // call (a quarter of the run time of small models, seen with perf).
      for (Index e : colour_elements_) visit(e);
    } else {
#pragma omp parallel
      {
        for (Index c = 0; c < num_colours(); ++c) {
          const Index begin = colour_offsets_[c], end = colour_offsets_[c + 1];
#pragma omp for schedule(static)
          for (Index i = begin; i < end; ++i) visit(colour_elements_[i]);
          // implicit barrier: the next colour starts after this one is complete
        }
      }
    }
    if (error) std::rethrow_exception(error);
  }

  Index num_elements_ = 0;
  Index num_free_ = 0;
  SparseMatrix pattern_;
  std::vector<Index> equations_;        // E × 24
  std::vector<Index> slots_;            // E × 576, column-major per element
  std::vector<Index> colour_of_;        // E
  std::vector<Index> colour_offsets_;   // num_colours + 1
  std::vector<Index> colour_elements_;  // E, grouped by colour
};

}  // namespace elastoslide
