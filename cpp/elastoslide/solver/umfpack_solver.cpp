#include "elastoslide/solver/umfpack_solver.hpp"

#include <umfpack.h>

#include <algorithm>
#include <string>

namespace elastoslide {

namespace {

SolverError umfpack_failure(const char* call, int status) {
  return SolverError(std::string("UMFPACK: ") + call + " failed with status " +
                     std::to_string(status));
}

}  // namespace

UmfpackSolver::UmfpackSolver() : control_(UMFPACK_CONTROL), info_(UMFPACK_INFO) {
  umfpack_di_defaults(control_.data());
  control_[UMFPACK_PRL] = 0;  // the core never prints
  // No iterative refinement: Newton corrects its own iterates and the sensitivities'
  // solves are backward stable without it (their gradients hold central differences to
  // 1e-8); its default two steps took 2.5x the solves' time (bench `control`, snake floor).
  control_[UMFPACK_IRSTEP] = 0;
}

UmfpackSolver::~UmfpackSolver() {
  free_numeric();
  free_symbolic();
}

void UmfpackSolver::free_symbolic() {
  if (symbolic_ != nullptr) umfpack_di_free_symbolic(&symbolic_);
  symbolic_ = nullptr;
}

void UmfpackSolver::free_numeric() {
  if (numeric_ != nullptr) umfpack_di_free_numeric(&numeric_);
  numeric_ = nullptr;
}

void UmfpackSolver::analyze(const SparseMatrix& a) {
  require_square_compressed(a, "UmfpackSolver");
  free_numeric();
  free_symbolic();
  n_ = 0;

  const Index n = static_cast<Index>(a.rows());
  const Index nnz = static_cast<Index>(a.nonZeros());
  col_starts_.assign(a.outerIndexPtr(), a.outerIndexPtr() + n + 1);
  row_indices_.assign(a.innerIndexPtr(), a.innerIndexPtr() + nnz);
  values_.assign(a.valuePtr(), a.valuePtr() + nnz);
  wi_.assign(static_cast<size_t>(n), 0);
  w_.assign(5 * static_cast<size_t>(n), 0.0);
  rhs_copy_.assign(static_cast<size_t>(n), 0.0);

  // The values let UMFPACK choose its strategy and pivot order from the actual entries.
  const int status = umfpack_di_symbolic(n, n, col_starts_.data(), row_indices_.data(),
                                         values_.data(), &symbolic_, control_.data(), info_.data());
  if (status != UMFPACK_OK) {
    free_symbolic();
    throw umfpack_failure("umfpack_di_symbolic", status);
  }
  n_ = n;
}

void UmfpackSolver::factorize(const SparseMatrix& a) {
  if (symbolic_ == nullptr) analyze(a);
  const auto nnz = static_cast<Index>(values_.size());
  require_analyzed_pattern(a, n_, nnz, "UmfpackSolver");
  free_numeric();
  std::copy(a.valuePtr(), a.valuePtr() + nnz, values_.begin());

  const int status = umfpack_di_numeric(col_starts_.data(), row_indices_.data(), values_.data(),
                                        symbolic_, &numeric_, control_.data(), info_.data());
  if (status == UMFPACK_WARNING_singular_matrix) {
    free_numeric();  // factors exist but would divide by zero in solve()
    throw SolverError("UMFPACK: matrix is singular (" + std::to_string(n_) + "x" +
                      std::to_string(n_) + ", numerical rank < n)");
  }
  if (status != UMFPACK_OK) {
    free_numeric();
    throw umfpack_failure("umfpack_di_numeric", status);
  }
  factor_nonzeros_ = static_cast<Index>(info_[UMFPACK_LNZ] + info_[UMFPACK_UNZ]) - n_;
}

void UmfpackSolver::solve(const VecX& b, VecX& x) {
  if (numeric_ == nullptr) throw SolverError("UmfpackSolver: solve() before a successful factorize()");
  require_rhs_length(b, n_, "UmfpackSolver");
  const Scalar* rhs = b.data();
  if (&b == &x) {  // UMFPACK needs B intact while it writes X (iterative refinement)
    std::copy(b.data(), b.data() + n_, rhs_copy_.begin());
    rhs = rhs_copy_.data();
  }
  x.resize(n_);  // no-op when x already has length n
  const int status =
      umfpack_di_wsolve(UMFPACK_A, col_starts_.data(), row_indices_.data(), values_.data(),
                        x.data(), rhs, numeric_, control_.data(), info_.data(), wi_.data(),
                        w_.data());
  if (status != UMFPACK_OK) throw umfpack_failure("umfpack_di_wsolve", status);
}

}  // namespace elastoslide
