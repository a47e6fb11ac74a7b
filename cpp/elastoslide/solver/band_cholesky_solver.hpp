#pragma once
/// @file band_cholesky_solver.hpp
/// Cholesky of a symmetric positive definite band matrix in its given order, by LAPACK's
/// blocked band factorization (dpbtrf; Golub & Van Loan, Matrix Computations,
/// §4.3). A beam meshed section by section is banded in its DOF order, and its factor
/// fills that band almost completely (160×8×8: 10.7 M band entries against CHOLMOD's
/// nnz(L) of 10.5 M), so the band stores nothing extra. There LAPACK's blocks of the band
/// run at about twice the speed of CHOLMOD's supernodes (bench: 0.22 s against 0.38 s).

#include <vector>

#include "elastoslide/solver/linear_solver.hpp"

namespace elastoslide {

/// A = LLᵀ of a symmetric positive definite n×n matrix, stored as its lower band of
/// half-bandwidth kd (LAPACK's 'L' band storage, (kd + 1) × n: OpenBLAS factors it 1.4×
/// (160×8×8) to 5× (40×2×2) faster than the 'U' one). Like CholmodSolver it reads the
/// upper triangle (row ≤ column) only. analyze() finds kd; factorize() copies
/// the values into the band and factors it in place; solve() does not allocate once x is
/// sized. A wide band costs n (kd + 1) entries: AutomaticSolver takes it only where its
/// flops come near those of CHOLMOD's best ordering.
class BandCholeskySolver final : public LinearSolver {
public:
  void analyze(const SparseMatrix& a) override;
  /// @throws NotPositiveDefinite if a pivot is ≤ 0 (the column is in the given order).
  void factorize(const SparseMatrix& a) override;
  void solve(const VecX& b, VecX& x) override;
  const char* name() const override { return "band"; }
  /// The band's entries, diagonal included: n (kd + 1) − kd (kd + 1) / 2.
  Index factor_nonzeros() const override { return factorized_ ? band_entries(n_, kd_) : 0; }

  /// Half-bandwidth of the analyzed pattern: the largest column − row of its upper triangle.
  Index bandwidth() const { return kd_; }
  /// Σ_j c_j², c_j the entries of column j of the band factor: the measure of CHOLMOD's
  /// flop count (cholmod_common::fl), for comparing the two.
  static double cholesky_flops(Index n, Index kd);
  /// The half-bandwidth of the upper triangle of `a`.
  static Index upper_bandwidth(const SparseMatrix& a);

private:
  static Index band_entries(Index n, Index kd);

  std::vector<Scalar> band_;  // (kd + 1) × n, column-major; entry (i, j), i ≥ j, at i − j + j (kd + 1)
  Index n_ = 0, kd_ = 0;
  Index nonzeros_ = 0;  // of the analyzed pattern (both triangles)
  bool analyzed_ = false, factorized_ = false;
};

}  // namespace elastoslide
