#pragma once
/// @file cholmod_solver.hpp
/// Sparse Cholesky (LLᵀ, supernodal or simplicial) through SuiteSparse CHOLMOD, for symmetric positive
/// definite matrices (mass-dominated Newmark tangents, static stiffness with supports).

#include <cholmod.h>

#include <vector>

#include "elastoslide/error.hpp"
#include "elastoslide/solver/linear_solver.hpp"

namespace elastoslide {

/// Cholesky A = LLᵀ of a symmetric positive definite n×n matrix.
///
/// The matrix is passed to CHOLMOD as a view (no copy) of the Eigen CSC arrays with
/// stype = 1, so only the upper triangle (row ≤ column) is read; the lower one is ignored
/// and need not be exactly symmetric. Ordering: the given (DOF) order, AMD or METIS,
/// whichever fills least.
/// analyze() runs cholmod_analyze once; factorize() only the numeric cholmod_factorize;
/// solve() uses cholmod_solve2 with persistent workspaces (supernodal factors) or its own
/// triangular solves (simplicial ones), so it does not allocate after the first call. Not copyable (owns the cholmod_common and the factor).
class CholmodSolver final : public LinearSolver {
public:
  CholmodSolver();
  ~CholmodSolver() override;
  CholmodSolver(const CholmodSolver&) = delete;
  CholmodSolver& operator=(const CholmodSolver&) = delete;

  void analyze(const SparseMatrix& a) override;
  /// @throws NotPositiveDefinite if a pivot is ≤ 0; SolverError on any other CHOLMOD failure.
  void factorize(const SparseMatrix& a) override;
  void solve(const VecX& b, VecX& x) override;
  const char* name() const override { return "cholmod"; }
  /// nnz(L) including the diagonal, excluding the explicit zeros of supernodal amalgamation.
  Index factor_nonzeros() const override { return factorized_ ? factor_nonzeros_ : 0; }
  /// The factorization's flop count for the chosen ordering, Σ_j c_j² over the columns'
  /// entries c_j (CHOLMOD's Common->fl); 0 before analyze().
  double flops() const { return factor_ ? flops_ : 0; }

private:
  /// cholmod_start in the constructor, cholmod_finish in the destructor; declared first so
  /// it outlives every CHOLMOD object below.
  struct Common {
    Common();
    ~Common();
    Common(const Common&) = delete;
    Common& operator=(const Common&) = delete;
    cholmod_common c;
  };

  cholmod_sparse view(const SparseMatrix& a) const;
  [[noreturn]] void fail(const char* call) const;
  void solve_simplicial(const VecX& b, VecX& x);
  void mark_consecutive_columns();

  Common common_;
  cholmod_factor* factor_ = nullptr;
  cholmod_dense* x_ = nullptr;  // solution, reused by cholmod_solve2
  cholmod_dense* y_ = nullptr;  // workspace
  cholmod_dense* e_ = nullptr;  // workspace
  VecX permuted_;               // workspace of solve_simplicial()
  std::vector<char> consecutive_;  // per simplicial factor column: rows below the diagonal, consecutive
  Index n_ = 0;
  Index nonzeros_ = 0;  // of the analyzed pattern (both triangles)
  Index factor_nonzeros_ = 0;
  double flops_ = 0;
  bool factorized_ = false;
};

}  // namespace elastoslide
