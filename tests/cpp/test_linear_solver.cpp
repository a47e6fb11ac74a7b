// Tests of the sparse direct solvers: residuals of solves, symbolic reuse across
// refactorizations, failure modes (indefinite, singular, bad input) and no allocation in solve().

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "elastoslide/error.hpp"
#include "elastoslide/solver/band_cholesky_solver.hpp"
#include "elastoslide/solver/band_lu_solver.hpp"
#include "elastoslide/solver/cholmod_solver.hpp"
#include "elastoslide/solver/linear_solver.hpp"
#include "elastoslide/solver/sparse_matrix.hpp"
#include "elastoslide/solver/umfpack_solver.hpp"

// ---- heap allocation counter ------------------------------------------------------------
// malloc/calloc/realloc are interposed for this executable (glibc allows replacing them and
// exports the real ones as __libc_*), so allocations by Eigen, CHOLMOD, UMFPACK and BLAS are
// all seen. Counting is switched on only around the calls under test. Under
// AddressSanitizer (make sanitize), which owns malloc, its allocation hook counts instead.
namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
inline void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1);
}
}  // namespace

#if defined(__SANITIZE_ADDRESS__)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*)(const volatile void*, size_t),
                                                         void (*)(const volatile void*));  // libasan
namespace {
void on_malloc(const volatile void*, size_t) { count(); }
void on_free(const volatile void*) {}
const int hooks_installed = __sanitizer_install_malloc_and_free_hooks(on_malloc, on_free);
}  // namespace
#else
extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void __libc_free(void*);
}

extern "C" {
void* malloc(size_t size) {
  count();
  return __libc_malloc(size);
}
void* calloc(size_t count_, size_t size) {
  count();
  return __libc_calloc(count_, size);
}
void* realloc(void* p, size_t size) {
  count();
  return __libc_realloc(p, size);
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace es = elastoslide;
using es::Index;
using es::Scalar;
using es::SparseMatrix;
using es::VecX;

namespace {

/// 7-point finite-difference operator on an m×m×m grid (n = m³), Dirichlet borders:
/// diagonal 6 + shift, -1 to each grid neighbour, plus a skew term ±convection on the
/// x-neighbours (a central-difference convection, which makes A unsymmetric). Full pattern.
SparseMatrix grid_operator(int m, Scalar shift, Scalar convection = 0.0) {
  const int n = m * m * m;
  auto id = [m](int i, int j, int k) { return i + m * (j + m * k); };
  std::vector<Eigen::Triplet<Scalar, Index>> entries;
  entries.reserve(7 * static_cast<size_t>(n));
  for (int k = 0; k < m; ++k) {
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < m; ++i) {
        const int r = id(i, j, k);
        entries.emplace_back(r, r, 6.0 + shift);
        if (i > 0) entries.emplace_back(r, id(i - 1, j, k), -1.0 - convection);
        if (i + 1 < m) entries.emplace_back(r, id(i + 1, j, k), -1.0 + convection);
        if (j > 0) entries.emplace_back(r, id(i, j - 1, k), -1.0);
        if (j + 1 < m) entries.emplace_back(r, id(i, j + 1, k), -1.0);
        if (k > 0) entries.emplace_back(r, id(i, j, k - 1), -1.0);
        if (k + 1 < m) entries.emplace_back(r, id(i, j, k + 1), -1.0);
      }
    }
  }
  SparseMatrix a(n, n);
  a.setFromTriplets(entries.begin(), entries.end());
  a.makeCompressed();
  return a;
}

/// A deterministic, non-smooth right-hand side.
VecX test_rhs(Index n) {
  VecX b(n);
  for (Index i = 0; i < n; ++i) b[i] = std::sin(0.37 * i + 1.0) + 0.1 * (i % 7);
  return b;
}

Scalar relative_residual(const SparseMatrix& a, const VecX& x, const VecX& b) {
  return (a * x - b).norm() / b.norm();
}

/// Zeroes the values of row and column `c`, keeping them in the pattern.
void zero_row_and_column(SparseMatrix& a, Index c) {
  for (Index col = 0; col < a.outerSize(); ++col) {
    for (SparseMatrix::InnerIterator it(a, col); it; ++it) {
      if (it.row() == c || it.col() == c) it.valueRef() = 0.0;
    }
  }
}

constexpr int grid = 10;  // n = 1000

/// An SPD band matrix of half-bandwidth `band` (diagonally dominant), full pattern.
SparseMatrix band_matrix(Index n, Index band) {
  std::vector<Eigen::Triplet<Scalar>> t;
  for (Index i = 0; i < n; ++i)
    for (Index j = std::max<Index>(0, i - band); j <= std::min(n - 1, i + band); ++j)
      t.emplace_back(i, j, i == j ? 4.0 * band : -1.0 / (1 + std::abs(i - j)));
  SparseMatrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

}  // namespace

TEST(LinearSolver, CholmodSolvesSpdGridOperator) {
  const SparseMatrix a = grid_operator(grid, 0.1);
  const VecX b = test_rhs(a.rows());
  es::CholmodSolver solver;
  solver.analyze(a);
  solver.factorize(a);
  VecX x;
  solver.solve(b, x);
  ASSERT_EQ(x.size(), a.rows());
  EXPECT_LT(relative_residual(a, x, b), 1e-12);
  EXPECT_STREQ(solver.name(), "cholmod");
  // nnz(L) ≥ nnz(lower triangle of A) = (nnz(A) + n) / 2, and fill-in makes it larger than n.
  EXPECT_GT(solver.factor_nonzeros(), a.rows());
  EXPECT_GE(solver.factor_nonzeros(), (a.nonZeros() + a.rows()) / 2);
}

TEST(LinearSolver, CholmodSolvesChainWithLongRangeCouplings) {
  // A small, thin SPD matrix (simplicial factor): a chain of springs, diagonally
  // dominant, with a coupling (i, i + 37) at every 5th i, so that some factor columns
  // have consecutive rows below the diagonal (the contiguous solve path) and others gaps.
  const Index n = 200;
  std::vector<Eigen::Triplet<Scalar>> t;
  for (Index i = 0; i < n; ++i) {
    t.emplace_back(i, i, 4.0 + 0.01 * i);
    if (i + 1 < n) t.emplace_back(i, i + 1, -1.0), t.emplace_back(i + 1, i, -1.0);
    if (i % 5 == 0 && i + 37 < n) t.emplace_back(i, i + 37, -0.5), t.emplace_back(i + 37, i, -0.5);
  }
  SparseMatrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  const VecX b = test_rhs(n);
  es::CholmodSolver solver;
  solver.factorize(a);
  VecX x;
  solver.solve(b, x);
  EXPECT_LT(relative_residual(a, x, b), 1e-13);
}

TEST(LinearSolver, UmfpackSolvesSpdGridOperator) {
  const SparseMatrix a = grid_operator(grid, 0.1);
  const VecX b = test_rhs(a.rows());
  es::UmfpackSolver solver;
  solver.factorize(a);  // analyzes itself the first time
  VecX x;
  solver.solve(b, x);
  EXPECT_LT(relative_residual(a, x, b), 1e-12);
  EXPECT_STREQ(solver.name(), "umfpack");
  // L+U holds at least the pattern of A (no explicit zeros in A).
  EXPECT_GT(solver.factor_nonzeros(), a.rows());
  EXPECT_GE(solver.factor_nonzeros(), a.nonZeros());
}

TEST(LinearSolver, RefactorizationWithNewValuesReusesTheAnalysis) {
  for (auto kind : {es::LinearSolverKind::cholmod, es::LinearSolverKind::umfpack,
                    es::LinearSolverKind::automatic, es::LinearSolverKind::band}) {
    SparseMatrix a = grid_operator(grid, 0.1);
    auto solver = es::make_linear_solver(kind);
    solver->analyze(a);
    solver->factorize(a);
    const Index nnz_first = solver->factor_nonzeros();
    // Same pattern, new values: a stiffer diagonal and a scaled, still SPD, matrix.
    a = 3.0 * grid_operator(grid, 2.5);
    solver->factorize(a);
    const VecX b = test_rhs(a.rows());
    VecX x;
    solver->solve(b, x);
    EXPECT_LT(relative_residual(a, x, b), 1e-12) << solver->name();
    if (kind == es::LinearSolverKind::cholmod) {
      EXPECT_EQ(solver->factor_nonzeros(), nnz_first);  // the symbolic factor is unchanged
    }
    // A second right-hand side with the same factorization.
    const VecX b2 = VecX::Constant(a.rows(), 1.0);
    solver->solve(b2, x);
    EXPECT_LT(relative_residual(a, x, b2), 1e-12) << solver->name();
  }
}

TEST(LinearSolver, UmfpackSolvesUnsymmetricMatrix) {
  const SparseMatrix a = grid_operator(grid, 0.1, 0.6);
  ASSERT_GT((SparseMatrix(a.transpose()) - a).norm(), 1.0);  // really unsymmetric
  const VecX b = test_rhs(a.rows());
  es::UmfpackSolver solver;
  solver.analyze(a);
  solver.factorize(a);
  VecX x;
  solver.solve(b, x);
  EXPECT_LT(relative_residual(a, x, b), 1e-12);
}

TEST(LinearSolver, CholmodRejectsIndefiniteMatrixAndRecovers) {
  // The grid operator's eigenvalues lie in (0.24, 11.76): a shift of -3.1 makes it indefinite.
  const SparseMatrix indefinite = grid_operator(grid, -3.1);
  const SparseMatrix spd = grid_operator(grid, 0.1);
  es::CholmodSolver solver;
  solver.analyze(indefinite);
  try {
    solver.factorize(indefinite);
    FAIL() << "expected NotPositiveDefinite";
  } catch (const es::NotPositiveDefinite& e) {
    EXPECT_GE(e.column(), 0);
    EXPECT_LT(e.column(), indefinite.rows());
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(std::to_string(e.column())), std::string::npos);
  }
  VecX x;
  EXPECT_THROW(solver.solve(test_rhs(spd.rows()), x), es::SolverError);  // nothing factorized
  // The same analysis serves a positive definite matrix of that pattern afterwards.
  solver.factorize(spd);
  const VecX b = test_rhs(spd.rows());
  solver.solve(b, x);
  EXPECT_LT(relative_residual(spd, x, b), 1e-12);
}

TEST(LinearSolver, AutomaticFallsBackToUmfpackOnlyWhenNeeded) {
  const SparseMatrix indefinite = grid_operator(grid, -3.1);
  const SparseMatrix spd = grid_operator(grid, 0.1);
  const VecX b = test_rhs(spd.rows());
  auto solver = es::make_linear_solver(es::parse_linear_solver_kind("auto"));
  auto* automatic = dynamic_cast<es::AutomaticSolver*>(solver.get());
  ASSERT_NE(automatic, nullptr);
  VecX x;

  solver->factorize(indefinite);
  EXPECT_TRUE(automatic->used_fallback());
  EXPECT_STREQ(solver->name(), "umfpack");
  solver->solve(b, x);
  EXPECT_LT(relative_residual(indefinite, x, b), 1e-10);
  EXPECT_GT(solver->factor_nonzeros(), spd.rows());

  // Next factorization: CHOLMOD is tried again and succeeds.
  solver->factorize(spd);
  EXPECT_FALSE(automatic->used_fallback());
  EXPECT_STREQ(solver->name(), "cholmod");
  solver->solve(b, x);
  EXPECT_LT(relative_residual(spd, x, b), 1e-12);

  // And back to UMFPACK (its analysis reused) when definiteness is lost again.
  solver->factorize(indefinite);
  EXPECT_TRUE(automatic->used_fallback());
  solver->solve(b, x);
  EXPECT_LT(relative_residual(indefinite, x, b), 1e-10);
}

TEST(LinearSolver, SingularMatrixThrowsSolverError) {
  SparseMatrix a = grid_operator(grid, 0.1);
  zero_row_and_column(a, 123);  // numerically singular, pattern kept
  es::UmfpackSolver umfpack;
  try {
    umfpack.factorize(a);
    FAIL() << "expected SolverError";
  } catch (const es::SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
  }
  VecX x;
  EXPECT_THROW(umfpack.solve(test_rhs(a.rows()), x), es::SolverError);

  // Structurally singular: the empty row and column removed from the pattern.
  SparseMatrix pruned = a;
  pruned.prune(0.0);
  ASSERT_LT(pruned.nonZeros(), a.nonZeros());
  es::UmfpackSolver umfpack2;
  EXPECT_THROW(umfpack2.factorize(pruned), es::SolverError);

  // CHOLMOD sees a zero pivot; the automatic solver then fails in UMFPACK as well.
  es::CholmodSolver cholmod;
  EXPECT_THROW(cholmod.factorize(a), es::NotPositiveDefinite);
  es::AutomaticSolver automatic;
  EXPECT_THROW(automatic.factorize(a), es::SolverError);
}

TEST(LinearSolver, SolveDoesNotAllocateAfterTheFirstCall) {
  const SparseMatrix a = grid_operator(grid, 0.1);
  const VecX b = test_rhs(a.rows());
  for (auto kind : {es::LinearSolverKind::cholmod, es::LinearSolverKind::umfpack, es::LinearSolverKind::band}) {
    auto solver = es::make_linear_solver(kind);
    solver->factorize(a);
    VecX x;
    solver->solve(b, x);  // first call: workspaces and x are allocated
    allocations = 0;
    counting = true;
    for (int repeat = 0; repeat < 5; ++repeat) solver->solve(b, x);
    counting = false;
    EXPECT_EQ(allocations.load(), 0) << solver->name();
    EXPECT_LT(relative_residual(a, x, b), 1e-12) << solver->name();
  }
}

// A banded matrix (a beam meshed section by section is one in its DOF order): the DOF
// order fills least, and CHOLMOD then factors the matrix as given, without the permuted
// copy it would build in fresh memory at every factorization for a postordered one.
TEST(LinearSolver, CholmodFactorsABandInPlace) {
  const Index n = 600, band = 12;
  const SparseMatrix a = band_matrix(n, band);
  es::CholmodSolver solver;
  solver.factorize(a);
  EXPECT_EQ(solver.factor_nonzeros(), n * (band + 1) - band * (band + 1) / 2);  // the band, no fill
  allocations = 0;
  counting = true;
  for (int repeat = 0; repeat < 3; ++repeat) solver.factorize(a);
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  const VecX b = test_rhs(n);
  VecX x;
  solver.solve(b, x);
  EXPECT_LT(relative_residual(a, x, b), 1e-13);
}

TEST(LinearSolver, BandCholeskySolvesABandReadingItsUpperTriangle) {
  const Index n = 600, band = 12;
  const SparseMatrix a = band_matrix(n, band);
  SparseMatrix lower_changed = a;  // the lower triangle is not read: garbage there changes nothing
  for (Index col = 0; col < n; ++col)
    for (SparseMatrix::InnerIterator it(lower_changed, col); it; ++it)
      if (it.row() > col) it.valueRef() = 1e3;
  es::BandCholeskySolver solver;
  solver.analyze(lower_changed);
  EXPECT_EQ(solver.bandwidth(), band);
  solver.factorize(lower_changed);
  EXPECT_EQ(solver.factor_nonzeros(), n * (band + 1) - band * (band + 1) / 2);
  const VecX b = test_rhs(n);
  VecX x, reference;
  solver.solve(b, x);
  EXPECT_LT(relative_residual(a, x, b), 1e-13);
  es::CholmodSolver cholmod;
  cholmod.factorize(a);
  cholmod.solve(b, reference);
  EXPECT_LT((x - reference).norm(), 1e-13 * reference.norm());
  // Factorizing again with new values, and solving, allocate nothing.
  SparseMatrix scaled = 2.0 * lower_changed;
  allocations = 0;
  counting = true;
  solver.factorize(scaled);
  solver.solve(b, x);
  counting = false;
  EXPECT_EQ(allocations.load(), 0);
  EXPECT_LT((2.0 * x - reference).norm(), 1e-13 * reference.norm());
}

TEST(LinearSolver, BandFlopsAreCholmodsMeasure) {
  // On a band the DOF order fills least, so CHOLMOD's flop count is the band's own.
  const Index n = 600, band = 12;
  const SparseMatrix a = band_matrix(n, band);
  es::CholmodSolver cholmod;
  cholmod.analyze(a);
  EXPECT_DOUBLE_EQ(es::BandCholeskySolver::cholesky_flops(n, band), cholmod.flops());
  EXPECT_EQ(es::BandCholeskySolver::upper_bandwidth(a), band);
}

TEST(LinearSolver, BandCholeskyNamesTheColumnOfANonPositivePivot) {
  SparseMatrix a = band_matrix(300, 5);
  a.coeffRef(137, 137) = -1.0;  // the first 137 pivots are positive, this one is not
  es::BandCholeskySolver solver;
  try {
    solver.factorize(a);
    FAIL() << "expected NotPositiveDefinite";
  } catch (const es::NotPositiveDefinite& e) {
    EXPECT_EQ(e.column(), 137);
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
  }
  VecX x;
  EXPECT_THROW(solver.solve(VecX::Ones(300), x), es::SolverError);
}

TEST(LinearSolver, AutomaticTakesTheBandOnlyWhereItIsCheap) {
  // A band: as cheap as CHOLMOD, and faster. The grid operator in its natural order has
  // a band of m² = 100 that CHOLMOD's orderings beat many times over.
  es::AutomaticSolver on_band, on_grid;
  const SparseMatrix band = band_matrix(600, 12), grid_op = grid_operator(grid, 0.1);
  on_band.factorize(band);
  on_grid.factorize(grid_op);
  EXPECT_STREQ(on_band.name(), "band");
  EXPECT_STREQ(on_grid.name(), "cholmod");
  // An indefinite band falls back to UMFPACK, and the next factorization is the band's again.
  SparseMatrix indefinite = band;
  indefinite.coeffRef(50, 50) = -100.0;
  const VecX b = test_rhs(600);
  VecX x;
  on_band.factorize(indefinite);
  EXPECT_TRUE(on_band.used_fallback());
  on_band.solve(b, x);
  EXPECT_LT(relative_residual(indefinite, x, b), 1e-10);
  on_band.factorize(band);
  EXPECT_STREQ(on_band.name(), "band");
  on_band.solve(b, x);
  EXPECT_LT(relative_residual(band, x, b), 1e-13);
}

TEST(LinearSolver, BandLuSolvesAnUnsymmetricBandWithPivoting) {
  // A non-symmetric band (half-bandwidth 12) whose diagonal is small in some columns, so
  // partial pivoting swaps rows: the solution against the residual, one right-hand side and
  // several at once, and UMFPACK's.
  SparseMatrix a = band_matrix(600, 12);
  for (Index j = 0; j < a.outerSize(); ++j)
    for (SparseMatrix::InnerIterator it(a, j); it; ++it)
      if (it.row() != it.col()) it.valueRef() *= 1.0 + 0.5 * std::sin(it.row() + 2.0 * it.col());
      else if (j % 50 == 7) it.valueRef() = 1e-3;
  ASSERT_GT((SparseMatrix(a.transpose()) - a).norm(), 1.0);
  es::BandLuSolver band;
  band.factorize(a);
  EXPECT_EQ(band.lower_bandwidth(), 12);
  EXPECT_EQ(band.upper_bandwidth(), 12);
  const VecX b = test_rhs(600);
  VecX x;
  band.solve(b, x);
  EXPECT_LT(relative_residual(a, x, b), 1e-13);
  Eigen::MatrixXd columns(600, 3);
  columns << b, 2 * b, b.reverse();
  band.solve_columns(columns);
  EXPECT_LT((columns.col(0) - x).norm(), 1e-14 * x.norm());
  EXPECT_LT((columns.col(1) - 2 * x).norm(), 1e-14 * x.norm());
  EXPECT_LT(relative_residual(a, columns.col(2), b.reverse()), 1e-13);
  es::UmfpackSolver lu;
  lu.factorize(a);
  VecX y;
  lu.solve(b, y);
  EXPECT_LT((x - y).norm(), 1e-12 * y.norm());
  // The default solve_columns (column by column) agrees.
  Eigen::MatrixXd by_umfpack(600, 1);
  by_umfpack.col(0) = b;
  lu.solve_columns(by_umfpack);
  EXPECT_LT((by_umfpack.col(0) - y).norm(), 1e-15 * y.norm());
}

TEST(LinearSolver, UnsymmetricSolverIsTheBandsWhereTheCholeskyIsTheBands) {
  EXPECT_STREQ(es::make_unsymmetric_solver(band_matrix(600, 12))->name(), "band_lu");
  EXPECT_STREQ(es::make_unsymmetric_solver(grid_operator(grid, 0.1))->name(), "umfpack");
}

TEST(LinearSolver, BandLuNamesASingularMatrix) {
  SparseMatrix a = band_matrix(100, 3);
  zero_row_and_column(a, 40);
  es::BandLuSolver band;
  try {
    band.factorize(a);
    FAIL() << "no SolverError";
  } catch (const es::SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("singular"), std::string::npos) << e.what();
  }
  VecX x;
  EXPECT_THROW(band.solve(test_rhs(100), x), es::SolverError);  // nothing factorized
}

TEST(LinearSolver, SolveInPlace) {
  const SparseMatrix a = grid_operator(grid, 0.1, 0.3);
  const VecX b = test_rhs(a.rows());
  es::UmfpackSolver solver;
  solver.factorize(a);
  VecX x = b;
  solver.solve(x, x);
  EXPECT_LT(relative_residual(a, x, b), 1e-12);
}

TEST(LinearSolver, RejectsBadInput) {
  const SparseMatrix a = grid_operator(4, 0.1);
  const SparseMatrix other_pattern = grid_operator(5, 0.1);
  SparseMatrix rectangular(4, 5);
  rectangular.insert(0, 0) = 1.0;
  rectangular.makeCompressed();
  for (auto kind : {es::LinearSolverKind::cholmod, es::LinearSolverKind::umfpack,
                    es::LinearSolverKind::automatic, es::LinearSolverKind::band}) {
    auto solver = es::make_linear_solver(kind);
    EXPECT_THROW(solver->analyze(rectangular), es::InputError);
    VecX x;
    EXPECT_THROW(solver->solve(VecX::Ones(a.rows()), x), es::SolverError);  // not factorized
    solver->analyze(a);
    EXPECT_THROW(solver->factorize(other_pattern), es::InputError);
    solver->factorize(a);
    EXPECT_THROW(solver->solve(VecX::Ones(a.rows() + 1), x), es::InputError);
  }
}

TEST(LinearSolver, ParsesSolverKinds) {
  EXPECT_EQ(es::parse_linear_solver_kind("cholmod"), es::LinearSolverKind::cholmod);
  EXPECT_EQ(es::parse_linear_solver_kind("umfpack"), es::LinearSolverKind::umfpack);
  EXPECT_EQ(es::parse_linear_solver_kind("auto"), es::LinearSolverKind::automatic);
  EXPECT_EQ(es::parse_linear_solver_kind("band"), es::LinearSolverKind::band);
  try {
    es::parse_linear_solver_kind("bogus");
    FAIL() << "expected InputError";
  } catch (const es::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bogus"), std::string::npos) << what;
    EXPECT_NE(what.find("cholmod"), std::string::npos) << what;
    EXPECT_NE(what.find("umfpack"), std::string::npos) << what;
  }
  EXPECT_STREQ(es::make_linear_solver(es::LinearSolverKind::cholmod)->name(), "cholmod");
  EXPECT_STREQ(es::make_linear_solver(es::LinearSolverKind::umfpack)->name(), "umfpack");
  EXPECT_STREQ(es::make_linear_solver(es::LinearSolverKind::band)->name(), "band");
}
