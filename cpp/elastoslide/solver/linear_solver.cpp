#include "elastoslide/solver/linear_solver.hpp"

#include "elastoslide/error.hpp"
#include "elastoslide/solver/cholmod_solver.hpp"
#include "elastoslide/solver/umfpack_solver.hpp"

namespace elastoslide {

std::unique_ptr<LinearSolver> make_linear_solver(LinearSolverKind kind) {
  switch (kind) {
    case LinearSolverKind::cholmod:
      return std::make_unique<CholmodSolver>();
    case LinearSolverKind::umfpack:
      return std::make_unique<UmfpackSolver>();
    case LinearSolverKind::automatic:
      return std::make_unique<AutomaticSolver>();
  }
  throw InputError("make_linear_solver: unknown LinearSolverKind " +
                   std::to_string(static_cast<int>(kind)));
}

LinearSolverKind unsymmetric_solver_kind(LinearSolverKind requested, const std::string& why) {
  require(requested != LinearSolverKind::cholmod,
          "the linear solver 'cholmod' needs a symmetric matrix, but " + why + ": choose 'umfpack' or 'auto'");
  return LinearSolverKind::umfpack;
}

LinearSolverKind parse_linear_solver_kind(const std::string& name) {
  if (name == "cholmod") return LinearSolverKind::cholmod;
  if (name == "umfpack") return LinearSolverKind::umfpack;
  if (name == "auto") return LinearSolverKind::automatic;
  throw InputError("unknown linear solver '" + name + "'; choose one of: cholmod, umfpack, auto");
}

AutomaticSolver::AutomaticSolver()
    : cholmod_(std::make_unique<CholmodSolver>()), umfpack_(std::make_unique<UmfpackSolver>()) {}

AutomaticSolver::~AutomaticSolver() = default;

LinearSolver& AutomaticSolver::active() {
  return used_fallback_ ? static_cast<LinearSolver&>(*umfpack_) : *cholmod_;
}

const LinearSolver& AutomaticSolver::active() const {
  return used_fallback_ ? static_cast<const LinearSolver&>(*umfpack_) : *cholmod_;
}

void AutomaticSolver::analyze(const SparseMatrix& a) {
  analyzed_ = false;
  umfpack_analyzed_ = false;  // UMFPACK is analyzed only if a fallback ever needs it
  used_fallback_ = false;
  cholmod_->analyze(a);
  analyzed_ = true;
}

void AutomaticSolver::factorize(const SparseMatrix& a) {
  if (!analyzed_) analyze(a);
  used_fallback_ = false;
  try {
    cholmod_->factorize(a);
    return;
  } catch (const NotPositiveDefinite&) {
    // Indefinite this time: LU for this factorization only, Cholesky is tried again next time.
  }
  used_fallback_ = true;  // the last factorization is now UMFPACK's, even if it throws
  if (!umfpack_analyzed_) {
    umfpack_->analyze(a);
    umfpack_analyzed_ = true;
  }
  umfpack_->factorize(a);
}

void AutomaticSolver::solve(const VecX& b, VecX& x) { active().solve(b, x); }

const char* AutomaticSolver::name() const { return active().name(); }

Index AutomaticSolver::factor_nonzeros() const { return active().factor_nonzeros(); }

}  // namespace elastoslide
