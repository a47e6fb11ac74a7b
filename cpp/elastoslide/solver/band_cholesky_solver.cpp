#include "elastoslide/solver/band_cholesky_solver.hpp"

#include <algorithm>
#include <string>

#include "elastoslide/error.hpp"

extern "C" {
// LAPACK (OpenBLAS's) band Cholesky.
void dpbtrf_(const char* uplo, const int* n, const int* kd, double* ab, const int* ldab, int* info);
}

namespace elastoslide {

Index BandCholeskySolver::upper_bandwidth(const SparseMatrix& a) {
  Index kd = 0;
  for (Index j = 0; j < a.outerSize(); ++j) {
    // Rows are sorted within a compressed column: the first one is the farthest above.
    const Index first = a.outerIndexPtr()[j];
    if (first < a.outerIndexPtr()[j + 1]) kd = std::max(kd, j - a.innerIndexPtr()[first]);
  }
  return kd;
}

double BandCholeskySolver::cholesky_flops(Index n, Index kd) {
  double flops = 0;
  for (Index j = 0; j < n; ++j) {
    const double c = static_cast<double>(std::min(kd, n - 1 - j) + 1);
    flops += c * c;
  }
  return flops;
}

Index BandCholeskySolver::band_entries(Index n, Index kd) {
  kd = std::min(kd, std::max<Index>(n - 1, 0));
  return n * (kd + 1) - kd * (kd + 1) / 2;
}

void BandCholeskySolver::analyze(const SparseMatrix& a) {
  require_square_compressed(a, "BandCholeskySolver");
  analyzed_ = factorized_ = false;
  n_ = static_cast<Index>(a.rows());
  nonzeros_ = static_cast<Index>(a.nonZeros());
  kd_ = upper_bandwidth(a);
  band_.assign(static_cast<std::size_t>(kd_ + 1) * static_cast<std::size_t>(n_), 0.0);
  analyzed_ = true;
}

void BandCholeskySolver::factorize(const SparseMatrix& a) {
  if (!analyzed_) analyze(a);
  require_analyzed_pattern(a, n_, nonzeros_, "BandCholeskySolver");
  factorized_ = false;
  std::fill(band_.begin(), band_.end(), 0.0);  // the last factor's fill-in
  const std::size_t ld = static_cast<std::size_t>(kd_ + 1);
  // A(i, j), i ≤ j, is the lower band's entry (j, i), at j − i + i (kd + 1).
  for (Index j = 0; j < n_; ++j) {
    for (Index k = a.outerIndexPtr()[j]; k < a.outerIndexPtr()[j + 1]; ++k) {
      const Index i = a.innerIndexPtr()[k];
      if (i > j) break;  // sorted rows: the lower triangle is not read
      if (i < j - kd_) throw InputError("BandCholeskySolver: factorize() needs the analyzed pattern");
      band_[static_cast<std::size_t>(j - i) + static_cast<std::size_t>(i) * ld] = a.valuePtr()[k];
    }
  }
  const int n = static_cast<int>(n_), kd = static_cast<int>(kd_), ldab = static_cast<int>(ld);
  int info = 0;
  if (n > 0) dpbtrf_("L", &n, &kd, band_.data(), &ldab, &info);
  if (info > 0) throw NotPositiveDefinite("band Cholesky (LAPACK dpbtrf)", info - 1, n_, "given order");
  if (info < 0) throw SolverError("band Cholesky: dpbtrf rejected argument " + std::to_string(-info));
  factorized_ = true;
}

void BandCholeskySolver::solve(const VecX& b, VecX& x) {
  if (!factorized_) throw SolverError("BandCholeskySolver: solve() before a successful factorize()");
  require_rhs_length(b, n_, "BandCholeskySolver");
  if (&x != &b) x = b;
  // L y = b, then Lᵀ x = y, column by column: each a contiguous axpy or dot product of
  // the column's band below the diagonal (LAPACK's dpbtrs took 1.3× as long at kd = 41).
  const std::size_t ld = static_cast<std::size_t>(kd_ + 1);
  Scalar* v = x.data();
  for (Index j = 0; j < n_; ++j) {
    const Scalar* column = band_.data() + static_cast<std::size_t>(j) * ld;
    const Index below = std::min(kd_, n_ - 1 - j);
    const Scalar vj = v[j] /= column[0];
    Eigen::Map<VecX>(v + j + 1, below).noalias() -= vj * Eigen::Map<const VecX>(column + 1, below);
  }
  for (Index j = n_ - 1; j >= 0; --j) {
    const Scalar* column = band_.data() + static_cast<std::size_t>(j) * ld;
    const Index below = std::min(kd_, n_ - 1 - j);
    v[j] = (v[j] - Eigen::Map<const VecX>(column + 1, below).dot(Eigen::Map<const VecX>(v + j + 1, below))) / column[0];
  }
}

}  // namespace elastoslide
