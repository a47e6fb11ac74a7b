#include "elastoslide/solver/cholmod_solver.hpp"

#include <algorithm>
#include <string>

namespace elastoslide {

CholmodSolver::Common::Common() {
  cholmod_start(&c);
  c.print = 0;  // the core never prints; failures are reported by exceptions
  // Supernodal (BLAS) when the factorization has more than 80 flops per factor entry,
  // simplicial below: on the thin 40×2×2 beam (42 flops/entry) simplicial factors in
  // 1.2 ms instead of 1.8 ms and solves in 0.04 ms instead of 0.05 ms; at 80×4×4
  // (121 flops/entry) supernodal wins, 34 ms against 51 ms. (CHOLMOD's default switch is 40.)
  c.supernodal = CHOLMOD_AUTO;
  c.supernodal_switch = 80;
  c.final_ll = 1;  // simplicial LLᵀ too (not LDLᵀ): a non-positive pivot is reported, as supernodal does
  // Orderings tried, the one with the fewest nonzeros in L kept. The DOF order itself
  // comes first: a beam meshed section by section is banded in it, and on slender meshes
  // a band beats nested dissection (160×8×8: nnz(L) 10.5 M and 2.8 GFLOP against METIS's
  // 11.5 M and 4.8 GFLOP).
  c.nmethods = 3;
  c.method[0].ordering = CHOLMOD_NATURAL;
  c.method[1].ordering = CHOLMOD_AMD;
  c.method[2].ordering = CHOLMOD_METIS;
  // Looser supernode amalgamation than CHOLMOD's (0.1, 0.05 zeros for supernodes of over
  // 16, 48 columns): a band's supernodes are otherwise narrow, BLAS runs at a third of
  // its speed, and at 160×8×8 the factorization takes 0.37 s instead of 0.21 s (with 28 %
  // more stored entries; the solve is unchanged, 13 ms).
  c.zrelax[1] = 0.3;
  c.zrelax[2] = 0.2;
}

CholmodSolver::Common::~Common() { cholmod_finish(&c); }

CholmodSolver::CholmodSolver() = default;

CholmodSolver::~CholmodSolver() {
  cholmod_free_dense(&e_, &common_.c);
  cholmod_free_dense(&y_, &common_.c);
  cholmod_free_dense(&x_, &common_.c);
  cholmod_free_factor(&factor_, &common_.c);
}

cholmod_sparse CholmodSolver::view(const SparseMatrix& a) const {
  // CHOLMOD's API is not const-correct, but analyze/factorize only read the matrix.
  cholmod_sparse s{};
  s.nrow = static_cast<size_t>(a.rows());
  s.ncol = static_cast<size_t>(a.cols());
  s.nzmax = static_cast<size_t>(a.nonZeros());
  s.p = const_cast<Index*>(a.outerIndexPtr());
  s.i = const_cast<Index*>(a.innerIndexPtr());
  s.nz = nullptr;
  s.x = const_cast<Scalar*>(a.valuePtr());
  s.z = nullptr;
  s.stype = 1;  // symmetric, upper triangle read
  s.itype = CHOLMOD_INT;
  s.xtype = CHOLMOD_REAL;
  s.dtype = CHOLMOD_DOUBLE;
  s.sorted = 1;  // Eigen keeps row indices sorted within a compressed column
  s.packed = 1;
  return s;
}

void CholmodSolver::fail(const char* call) const {
  throw SolverError(std::string("CHOLMOD: ") + call + " failed with status " +
                    std::to_string(common_.c.status));
}

void CholmodSolver::analyze(const SparseMatrix& a) {
  require_square_compressed(a, "CholmodSolver");
  cholmod_free_factor(&factor_, &common_.c);
  factorized_ = false;
  n_ = 0;
  nonzeros_ = 0;
  factor_nonzeros_ = 0;

  cholmod_sparse s = view(a);
  factor_ = cholmod_analyze(&s, &common_.c);
  if (factor_ == nullptr || common_.c.status < CHOLMOD_OK) {
    cholmod_free_factor(&factor_, &common_.c);  // leave the solver "never analyzed"
    fail("cholmod_analyze");
  }
  if (factor_->ordering == CHOLMOD_POSTORDERED && !factor_->is_super) {
    // The DOF order won, followed by CHOLMOD's postorder of the elimination tree: that
    // only relabels (same fill), but a permuted factor makes every cholmod_factorize
    // build a transposed, permuted copy of the matrix in fresh memory. Without it the
    // matrix is factored as given: the 40×2×2 beam in 2.3 ms instead of 5.4 ms. (The
    // factor keeps an identity Perm, so the solves stay as they are.)
    cholmod_common& c = common_.c;
    const int nmethods = c.nmethods, ordering = c.method[0].ordering, postorder = c.postorder;
    c.nmethods = 1;
    c.method[0].ordering = CHOLMOD_NATURAL;
    c.postorder = 0;
    cholmod_factor* natural = cholmod_analyze(&s, &c);
    c.nmethods = nmethods;
    c.method[0].ordering = ordering;
    c.postorder = postorder;
    if (natural != nullptr && c.status >= CHOLMOD_OK && !natural->is_super) {
      cholmod_free_factor(&factor_, &c);
      factor_ = natural;
    } else {
      cholmod_free_factor(&natural, &c);
    }
  }
  n_ = static_cast<Index>(a.rows());
  nonzeros_ = static_cast<Index>(a.nonZeros());
  // Exact nnz(L) for the chosen ordering, before supernodal amalgamation pads it.
  factor_nonzeros_ = static_cast<Index>(common_.c.lnz);
  flops_ = common_.c.fl;
}

void CholmodSolver::factorize(const SparseMatrix& a) {
  if (factor_ == nullptr) analyze(a);
  require_analyzed_pattern(a, n_, nonzeros_, "CholmodSolver");
  factorized_ = false;

  cholmod_sparse s = view(a);
  const int ok = cholmod_factorize(&s, factor_, &common_.c);
  if (!ok || common_.c.status < CHOLMOD_OK) fail("cholmod_factorize");
  // Not positive definite is only a CHOLMOD warning (status > 0, ok == TRUE).
  if (common_.c.status == CHOLMOD_NOT_POSDEF || factor_->minor < factor_->n) {
    throw NotPositiveDefinite("CHOLMOD", static_cast<Index>(std::min(factor_->minor, factor_->n)), n_,
                              "fill-reducing order");
  }
  if (!factor_->is_super) mark_consecutive_columns();
  factorized_ = true;
}

// Which columns of the simplicial factor have rows below the diagonal, all in one
// consecutive run (a band's, in the DOF order): solve_simplicial() treats those as
// contiguous vectors.
void CholmodSolver::mark_consecutive_columns() {
  const auto* start = static_cast<const Index*>(factor_->p);
  const auto* count = static_cast<const Index*>(factor_->nz);
  const auto* row = static_cast<const Index*>(factor_->i);
  consecutive_.resize(n_);
  for (Index j = 0; j < n_; ++j) {
    bool run = count[j] > 1;
    for (Index t = start[j] + 2; t < start[j] + count[j] && run; ++t) run = row[t] == row[t - 1] + 1;
    consecutive_[j] = run;
  }
}

void CholmodSolver::solve(const VecX& b, VecX& x) {
  if (!factorized_) throw SolverError("CholmodSolver: solve() before a successful factorize()");
  require_rhs_length(b, n_, "CholmodSolver");
  cholmod_dense rhs{};
  rhs.nrow = static_cast<size_t>(n_);
  rhs.ncol = 1;
  rhs.nzmax = static_cast<size_t>(n_);
  rhs.d = static_cast<size_t>(n_);
  rhs.x = const_cast<Scalar*>(b.data());
  rhs.z = nullptr;
  rhs.xtype = CHOLMOD_REAL;
  rhs.dtype = CHOLMOD_DOUBLE;

  if (!factor_->is_super && factor_->is_ll) {
    solve_simplicial(b, x);
    return;
  }
  // x_, y_, e_ are allocated by CHOLMOD on the first call and reused while n is unchanged.
  if (!cholmod_solve2(CHOLMOD_A, factor_, &rhs, nullptr, &x_, nullptr, &y_, &e_, &common_.c)) {
    fail("cholmod_solve2");
  }
  x.resize(n_);  // no-op when x already has length n
  const auto* solution = static_cast<const Scalar*>(x_->x);
  std::copy(solution, solution + n_, x.data());
}

// A = Pᵀ L Lᵀ P with CHOLMOD's simplicial column storage of L (diagonal first in each
// column): y = P b, L z = y, Lᵀ w = z, x = Pᵀ w. Done here because cholmod_solve2
// reallocates its workspaces at every call for a simplicial factor.
void CholmodSolver::solve_simplicial(const VecX& b, VecX& x) {
  const auto* start = static_cast<const Index*>(factor_->p);
  const auto* count = static_cast<const Index*>(factor_->nz);
  const auto* row = static_cast<const Index*>(factor_->i);
  const auto* value = static_cast<const Scalar*>(factor_->x);
  const auto* perm = static_cast<const Index*>(factor_->Perm);
  permuted_.resize(n_);
  Scalar* y = permuted_.data();
  for (Index k = 0; k < n_; ++k) y[k] = b[perm[k]];
  // Columns of consecutive rows are contiguous axpy / dot products; the others are
  // gathered and scattered.
  for (Index j = 0; j < n_; ++j) {
    const Scalar yj = y[j] /= value[start[j]];
    const Index begin = start[j] + 1, end = start[j] + count[j];
    if (consecutive_[j]) {
      Eigen::Map<VecX>(y + row[begin], end - begin) -= yj * Eigen::Map<const VecX>(value + begin, end - begin);
    } else {
      for (Index t = begin; t < end; ++t) y[row[t]] -= value[t] * yj;
    }
  }
  for (Index j = n_ - 1; j >= 0; --j) {
    Scalar yj = y[j];
    const Index begin = start[j] + 1, end = start[j] + count[j];
    if (consecutive_[j]) {
      yj -= Eigen::Map<const VecX>(value + begin, end - begin).dot(Eigen::Map<const VecX>(y + row[begin], end - begin));
    } else {
      for (Index t = begin; t < end; ++t) yj -= value[t] * y[row[t]];
    }
    y[j] = yj / value[start[j]];
  }
  x.resize(n_);
  for (Index k = 0; k < n_; ++k) x[perm[k]] = y[k];
}

}  // namespace elastoslide
