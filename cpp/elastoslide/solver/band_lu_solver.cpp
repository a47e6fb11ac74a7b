#include "elastoslide/solver/band_lu_solver.hpp"

#include <algorithm>
#include <string>

#include "elastoslide/error.hpp"

extern "C" {
// LAPACK (OpenBLAS's) band LU and its solve.
void dgbtrf_(const int* m, const int* n, const int* kl, const int* ku, double* ab, const int* ldab, int* ipiv,
             int* info);
void dgbtrs_(const char* trans, const int* n, const int* kl, const int* ku, const int* nrhs, const double* ab,
             const int* ldab, const int* ipiv, double* b, const int* ldb, int* info);
}

namespace elastoslide {

void BandLuSolver::analyze(const SparseMatrix& a) {
  require_square_compressed(a, "BandLuSolver");
  analyzed_ = factorized_ = false;
  n_ = static_cast<Index>(a.rows());
  nonzeros_ = static_cast<Index>(a.nonZeros());
  kl_ = ku_ = 0;
  for (Index j = 0; j < a.outerSize(); ++j)
    for (Index k = a.outerIndexPtr()[j]; k < a.outerIndexPtr()[j + 1]; ++k) {
      const Index i = a.innerIndexPtr()[k];
      kl_ = std::max(kl_, i - j);
      ku_ = std::max(ku_, j - i);
    }
  band_.assign(static_cast<std::size_t>(2 * kl_ + ku_ + 1) * static_cast<std::size_t>(n_), 0.0);
  pivots_.assign(static_cast<std::size_t>(n_), 0);
  analyzed_ = true;
}

void BandLuSolver::factorize(const SparseMatrix& a) {
  if (!analyzed_) analyze(a);
  require_analyzed_pattern(a, n_, nonzeros_, "BandLuSolver");
  factorized_ = false;
  std::fill(band_.begin(), band_.end(), 0.0);  // the last factor's fill-in
  const std::size_t ld = static_cast<std::size_t>(2 * kl_ + ku_ + 1);
  for (Index j = 0; j < n_; ++j)
    for (Index k = a.outerIndexPtr()[j]; k < a.outerIndexPtr()[j + 1]; ++k) {
      const Index i = a.innerIndexPtr()[k];
      if (i - j > kl_ || j - i > ku_) throw InputError("BandLuSolver: factorize() needs the analyzed pattern");
      band_[static_cast<std::size_t>(kl_ + ku_ + i - j) + static_cast<std::size_t>(j) * ld] = a.valuePtr()[k];
    }
  const int n = static_cast<int>(n_), kl = static_cast<int>(kl_), ku = static_cast<int>(ku_),
            ldab = static_cast<int>(ld);
  int info = 0;
  if (n > 0) dgbtrf_(&n, &n, &kl, &ku, band_.data(), &ldab, pivots_.data(), &info);
  if (info > 0)
    throw SolverError("band LU (LAPACK dgbtrf): matrix is singular (" + std::to_string(n_) + "x" +
                      std::to_string(n_) + ", zero pivot in column " + std::to_string(info - 1) + ")");
  if (info < 0) throw SolverError("band LU: dgbtrf rejected argument " + std::to_string(-info));
  factorized_ = true;
}

void BandLuSolver::solve(const VecX& b, VecX& x) {
  if (!factorized_) throw SolverError("BandLuSolver: solve() before a successful factorize()");
  require_rhs_length(b, n_, "BandLuSolver");
  if (&x != &b) x = b;
  const int n = static_cast<int>(n_), kl = static_cast<int>(kl_), ku = static_cast<int>(ku_),
            ldab = static_cast<int>(2 * kl_ + ku_ + 1), nrhs = 1;
  int info = 0;
  if (n > 0) dgbtrs_("N", &n, &kl, &ku, &nrhs, band_.data(), &ldab, pivots_.data(), x.data(), &n, &info);
  if (info < 0) throw SolverError("band LU: dgbtrs rejected argument " + std::to_string(-info));
}

void BandLuSolver::solve_columns(Eigen::MatrixXd& b) {
  if (!factorized_) throw SolverError("BandLuSolver: solve() before a successful factorize()");
  if (b.rows() != n_) throw InputError("BandLuSolver: right-hand sides of " + std::to_string(b.rows()) +
                                       " rows for a matrix of " + std::to_string(n_));
  const int n = static_cast<int>(n_), kl = static_cast<int>(kl_), ku = static_cast<int>(ku_),
            ldab = static_cast<int>(2 * kl_ + ku_ + 1), nrhs = static_cast<int>(b.cols());
  int info = 0;
  if (n > 0 && nrhs > 0)
    dgbtrs_("N", &n, &kl, &ku, &nrhs, band_.data(), &ldab, pivots_.data(), b.data(), &n, &info);
  if (info < 0) throw SolverError("band LU: dgbtrs rejected argument " + std::to_string(-info));
}

}  // namespace elastoslide
