#pragma once
/// @file band_lu_solver.hpp
/// LU with partial pivoting of a band matrix in its given order, by LAPACK's band
/// factorization (dgbtrf; Golub & Van Loan, Matrix Computations, §4.3): for the matrices
/// that are not symmetric (the forward sensitivities' exact step matrix under body-frame
/// friction) on a beam meshed section by section, banded in its DOF order as for
/// BandCholeskySolver. There (40×2×2, half-bandwidth 53) it factors in 0.86 ms and solves
/// 16 right-hand sides at once in 0.83 ms, against UMFPACK's ~4 ms and ~1.6 ms.

#include <vector>

#include "elastoslide/solver/linear_solver.hpp"

namespace elastoslide {

/// A = P L U of an n×n matrix stored as its band, kl sub- and ku super-diagonals (LAPACK's
/// general band storage with kl extra rows for the pivoting's fill, (2 kl + ku + 1) × n).
/// analyze() finds kl and ku from the pattern; factorize() copies the values into the band
/// and factors it in place.
class BandLuSolver final : public LinearSolver {
public:
  void analyze(const SparseMatrix& a) override;
  /// @throws SolverError saying "singular" for an exactly zero pivot.
  void factorize(const SparseMatrix& a) override;
  void solve(const VecX& b, VecX& x) override;
  /// Every column of `b` at once (one dgbtrs).
  void solve_columns(Eigen::MatrixXd& b) override;
  const char* name() const override { return "band_lu"; }
  /// The band's entries, the pivoting's fill included: n (2 kl + ku + 1).
  Index factor_nonzeros() const override { return factorized_ ? n_ * (2 * kl_ + ku_ + 1) : 0; }

  Index lower_bandwidth() const { return kl_; }
  Index upper_bandwidth() const { return ku_; }

private:
  std::vector<Scalar> band_;  // (2 kl + ku + 1) × n, column-major; A(i, j) at kl + ku + i − j + j ld
  std::vector<int> pivots_;
  Index n_ = 0, kl_ = 0, ku_ = 0;
  Index nonzeros_ = 0;  // of the analyzed pattern
  bool analyzed_ = false, factorized_ = false;
};

}  // namespace elastoslide
