#pragma once
/// @file newton.hpp
/// Newton–Raphson on the consistent tangent with a line search, optionally as modified
/// Newton (the factorization of an earlier tangent reused while it converges fast).
/// The system is any object with
///   bool evaluate(const VecX& x, VecX& residual, SparseMatrix* tangent);
/// returning false where x is inadmissible (an inverted element, det F ≤ 0); the
/// line search then shortens the step. `tangent` null asks for the residual alone.
/// The solver owns no state between calls except the caller's LinearSolver, whose
/// symbolic analysis (and, with reuse, numeric factorization) is reused.
///
/// A system may also say how its tangent moves with the state, so that a reused factor
/// still fits: with methods
///   bool factor_frame(const VecX& x);   // true if x is rotated against the factored state
///   void to_factor_frame(VecX& r);      // rotate a residual into the factored state's frame
///   void from_factor_frame(VecX& dx);   // rotate a correction back
/// a correction with a reused factor P of the tangent at state x_f is R P⁻¹ Rᵀ r, R the
/// rotation from x_f to x. An objective tangent turns with the body, K(R x) = R K(x) Rᵀ,
/// so a spinning body keeps its factor.
///
/// A system may also carry iterates of its own besides x (friction forces,
/// friction_iterate.hpp), with methods
///   void step_fraction(Scalar alpha);  // the next evaluation tries x + α Δx
///   void accept_iterate();             // the last evaluation's point is the iterate
///   void save_iterate(); void restore_iterate();  // for the watchdog's return

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "elastoslide/solver/linear_solver.hpp"

namespace elastoslide {

struct NewtonOptions {
  /// Iterations at most. Frictional contact points coming to rest make Newton converge
  /// linearly for a while (each iteration stops a few; the W5 soft gait needs 40-80 at
  /// times), so the budget is large and stagnation ends a hopeless solve early instead.
  int max_iterations = 100;
  /// Fails when ‖r‖ has not fallen tenfold over this many iterations (0: never).
  int stagnation_window = 30;
  /// Converged when ‖r‖ ≤ residual_tolerance · max(reference force, ‖r₀‖), or, without
  /// scale_by_initial_residual, ‖r‖ ≤ residual_tolerance · reference force (a time step,
  /// whose initial residual measures only how far the predictor was off).
  Scalar residual_tolerance = 1e-9;
  bool scale_by_initial_residual = true;
  /// ... or when the energy norm |Δx·r| has fallen by this factor from the first iteration,
  Scalar energy_tolerance = 1e-22;
  /// ... or when the correction is below this fraction of the solution, ‖Δx‖ ≤ tol ‖x‖
  /// (the residual's round-off floor: e.g. a stiff body far from its reference position).
  Scalar increment_tolerance = 1e-13;
  /// Line-search trials after the full step.
  int max_backtracks = 10;
  /// Modified Newton: keep the last factorization for the next corrections (and, when the
  /// caller says so, for the next solve of the same system) while each correction made
  /// with it lowers ‖r‖ by the factor reuse_contraction at least; otherwise refactor at
  /// the current iterate. Convergence is tested exactly as with plain Newton; only the
  /// corrections differ. Corrections with a reused factor take no line search: one that
  /// does not lower ‖r‖ is discarded and the tangent refactored.
  bool reuse_factorization = false;
  Scalar reuse_contraction = 0.5;
  /// With reuse: Anderson acceleration of the corrections made with a reused factor over
  /// this many previous ones (0: plain modified Newton; at most 8). The corrections
  /// x ↦ x − P⁻¹r(x) of one factor P form a fixed-point map; mixing the last few (a
  /// secant model of the change of the tangent since P, like GMRES on the linear part)
  /// saves corrections where the friction terms have moved away from P (B1: 10 % fewer).
  int reuse_acceleration_depth = 5;
  /// Watchdog (Chamberlain, Powell, Lemaréchal & Pedersen, Math. Prog. Study 16 (1982)):
  /// full Newton steps that raise ‖r‖ are kept up to this many times in a row; if none
  /// gets below the residual where they began, Newton returns there and line-searches
  /// that iteration's direction (and takes no more such steps in this solve). A contact
  /// point that a step takes across the kink of the friction law, or into rest, raises
  /// ‖r‖ although the next step from there converges; a line search would creep over the
  /// kink in steps of 10 % (the W5 soft gait: 30 iterations at 0.9 contraction). 0: off.
  int nonmonotone_steps = 2;
};

/// Whether System has the factor-frame methods above.
template <class System, class = void>
struct has_factor_frame : std::false_type {};
template <class System>
struct has_factor_frame<System, std::void_t<decltype(std::declval<System&>().factor_frame(std::declval<const VecX&>()))>>
    : std::true_type {};

/// Whether System carries iterates of its own (the methods above).
template <class System, class = void>
struct has_own_iterate : std::false_type {};
template <class System>
struct has_own_iterate<System, std::void_t<decltype(std::declval<System&>().accept_iterate())>> : std::true_type {};

struct NewtonReport {
  bool converged = false;
  int iterations = 0;                  ///< linear solves done
  std::vector<Scalar> residual_norms;  ///< ‖r‖ before each iteration and at the end [N]
  std::vector<Scalar> energy_norms;    ///< |Δx·r| of each iteration [J]
  int backtracks = 0;                  ///< line-search trials beyond the full step, all iterations
  int factorizations = 0;              ///< numeric factorizations of the tangent
  int rejected_reuses = 0;             ///< corrections with a reused factor that were discarded
  double factorization_seconds = 0;    ///< wall time in LinearSolver::factorize [s]
  double solve_seconds = 0;            ///< wall time in LinearSolver::solve [s]
  std::string failure;                 ///< why it did not converge (empty if it did)
  bool inadmissible = false;           ///< it failed because the iterates invert an element
  /// Back to a fresh report, keeping the vectors' storage.
  void reset() {
    converged = false;
    iterations = backtracks = factorizations = rejected_reuses = 0;
    inadmissible = false;
    residual_norms.clear();
    energy_norms.clear();
    factorization_seconds = solve_seconds = 0;
    failure.clear();
  }
};

/// Newton's vectors, kept by a caller that solves repeatedly so that no solve allocates.
struct NewtonWorkspace {
  VecX r, dx, trial, r_trial, step;
  // Anderson acceleration: the previous iterate and correction, and the differences of
  // the last ones (columns, a circular buffer of reuse_acceleration_depth).
  VecX x_previous, dx_previous;
  VecX reference_x, reference_r, reference_dx;  // the watchdog's return point and its direction
  Eigen::MatrixXd x_differences, dx_differences;
  Eigen::Matrix<Scalar, 8, 8> gram;  // dx_differences' dot products, updated column by column
};

/// Solves residual(x) = 0 from the initial guess `x` (updated in place). `tangent`
/// must carry the system's sparsity pattern; `solver` must have analyzed it.
/// `factor_of_system`: the solver holds a factorization of this system's tangent at some
/// earlier state (e.g. the previous time step's); used only with reuse_factorization.
///
/// The tangent is assembled only where a factorization needs it: line-search trials and
/// the iterates that end the solve evaluate the residual alone.
/// Into `report` (reset first), with the vectors of `work`: no allocation once these are
/// sized, unless the solve fails (the failure message).
template <class System>
void newton_solve(System& system, VecX& x, SparseMatrix& tangent, LinearSolver& solver, Scalar reference_force,
                  const NewtonOptions& options, bool factor_of_system, NewtonReport& report, NewtonWorkspace& work) {
  using Clock = std::chrono::steady_clock;
  report.reset();
  VecX &r = work.r, &dx = work.dx, &trial = work.trial, &r_trial = work.r_trial, &step = work.step;
  for (VecX* v : {&r, &dx, &trial, &r_trial, &step, &work.x_previous, &work.dx_previous}) v->resize(x.size());
  const int depth = options.reuse_factorization ? std::clamp(options.reuse_acceleration_depth, 0, 8) : 0;
  work.x_differences.resize(x.size(), depth);
  work.dx_differences.resize(x.size(), depth);
  int stored = 0, next_column = 0;  // Anderson history of the current factor: columns 0 … stored−1
  bool have_previous = false;
  int watching = 0;           // watchdog steps since the return point (−1: none allowed any more)
  Scalar reference_norm = 0;  // ‖r‖ there
  auto fraction = [&](Scalar alpha) {
    if constexpr (has_own_iterate<System>::value) system.step_fraction(alpha);
  };
  auto accept = [&] {
    if constexpr (has_own_iterate<System>::value) system.accept_iterate();
  };
  auto forget_history = [&] { stored = next_column = 0, have_previous = false; };
  // Without reuse every iteration factors the tangent at its iterate: assemble it with the
  // first residual. With a reusable factor the first iteration tries that one first.
  bool have_factor = options.reuse_factorization && factor_of_system;
  bool tangent_at_x = !have_factor;
  fraction(0);
  if (!system.evaluate(x, r, tangent_at_x ? &tangent : nullptr)) {
    report.failure = "the initial guess is inadmissible (an element with det F <= 0)";
    report.inadmissible = true;
    return;
  }
  accept();
  const Scalar tolerance = options.residual_tolerance * (options.scale_by_initial_residual ? std::max(reference_force, r.norm()) : reference_force);
  Scalar energy0 = 0;
  for (;;) {
    const Scalar norm = r.norm();
    report.residual_norms.push_back(norm);
    if (!std::isfinite(norm)) {
      report.failure = "the residual is not finite";
      return;
    }
    if (norm <= tolerance) break;
    if (report.iterations >= options.max_iterations) {
      report.failure = "no convergence in " + std::to_string(options.max_iterations) + " iterations";
      return;
    }
    const int window = options.stagnation_window;
    if (window > 0 && report.iterations >= window &&
        norm > 0.1 * report.residual_norms[report.residual_norms.size() - 1 - window]) {
      report.failure = "the residual stagnated (not reduced tenfold in " + std::to_string(window) +
                       " iterations, at " + std::to_string(norm) + " N)";
      return;
    }
    const bool fresh = !have_factor;  // a Newton direction, from the tangent at x
    if (fresh && !tangent_at_x) {
      fraction(0);
      if (!system.evaluate(x, r, &tangent)) {
        report.failure = "the iterate became inadmissible";  // not reached: x was admissible
        return;
      }
      accept();
    }
    const auto start = Clock::now();
    if (fresh) {
      solver.factorize(tangent);
      ++report.factorizations;
      have_factor = true;
      forget_history();  // a new fixed-point map
    }
    const auto factored = Clock::now();
    bool rotated = false;
    if constexpr (has_factor_frame<System>::value) {
      if (!fresh && system.factor_frame(x)) {
        rotated = true;
        trial = r;
        system.to_factor_frame(trial);
        solver.solve(trial, dx);
        system.from_factor_frame(dx);
      }
    }
    if (!rotated) solver.solve(r, dx);
    dx = -dx;
    report.factorization_seconds += std::chrono::duration<double>(factored - start).count();
    report.solve_seconds += std::chrono::duration<double>(Clock::now() - factored).count();
    tangent_at_x = false;
    ++report.iterations;
    const Scalar energy = std::abs(dx.dot(r));
    report.energy_norms.push_back(energy);
    if (energy0 == 0) energy0 = energy;
    // At round-off level the residual may stall above a tight tolerance: accept the
    // step when the energy or increment norm says the correction is negligible.
    if (report.iterations > 1 &&
        (energy <= options.energy_tolerance * energy0 || dx.norm() <= options.increment_tolerance * x.norm())) {
      x += dx;
      fraction(1);
      if (!system.evaluate(x, r, nullptr)) {
        report.failure = "the last correction made an element inadmissible";
        report.inadmissible = true;
        return;
      }
      accept();
      report.residual_norms.push_back(r.norm());
      break;
    }
    step = dx;
    if (depth > 0) {
      if (have_previous) {
        const int c = next_column;
        work.x_differences.col(c) = x - work.x_previous;
        work.dx_differences.col(c) = dx - work.dx_previous;
        next_column = (next_column + 1) % depth;
        stored = std::min(stored + 1, depth);
        for (int i = 0; i < stored; ++i)
          work.gram(c, i) = work.gram(i, c) = work.dx_differences.col(c).dot(work.dx_differences.col(i));
      }
      work.x_previous = x;
      work.dx_previous = dx;
      have_previous = true;
      if (!fresh && stored > 0) {
        // γ = argmin ‖Δx − D γ‖ (D: the correction differences), by the normal equations
        // (fixed-size storage: no allocation); step = Δx − (X + D) γ.
        Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 8, 8> normal = work.gram.topLeftCorner(stored, stored);
        Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 8, 1> rhs(stored);
        for (int i = 0; i < stored; ++i) rhs[i] = work.dx_differences.col(i).dot(dx);
        normal.diagonal().array() += 1e-14 * normal.trace();
        const Eigen::Matrix<Scalar, Eigen::Dynamic, 1, 0, 8, 1> gamma = normal.ldlt().solve(rhs);
        for (int i = 0; i < stored; ++i)
          step -= gamma[i] * (work.x_differences.col(i) + work.dx_differences.col(i));
      }
    }
    if (!fresh) {
      // Modified Newton step with a factor of an earlier tangent: kept if it lowers ‖r‖;
      // the factor is kept while each such step contracts ‖r‖ by reuse_contraction.
      trial = x + step;
      fraction(1);
      const bool admissible = system.evaluate(trial, r_trial, nullptr) && std::isfinite(r_trial.squaredNorm());
      const Scalar trial_norm = admissible ? r_trial.norm() : norm;
      // Half the iteration budget spent on one factor: refactor, so that a slow but
      // steady contraction cannot run into max_iterations.
      if (!admissible || trial_norm > options.reuse_contraction * norm ||
          report.iterations >= options.max_iterations / 2)
        have_factor = false;
      if (admissible && trial_norm < norm) {
        x = trial;
        r = r_trial;
        accept();
      } else {
        ++report.rejected_reuses;
        if (report.iterations == 1) energy0 = 0;  // the energy scale comes from a kept correction
      }
      if (!have_factor) forget_history();
      continue;
    }
    bool full_known = false, full_admissible = false;  // the full step from x, evaluated in r_trial
    if (watching >= 0) {
      // The full step: kept if it gets below the residual of the return point (or of x),
      // or as a watchdog step; otherwise back to the return point, if any, for the search.
      trial = x + dx;
      fraction(1);
      const bool admissible = system.evaluate(trial, r_trial, nullptr) && std::isfinite(r_trial.squaredNorm());
      full_known = true;
      full_admissible = admissible;
      bool keep = admissible && r_trial.norm() < (watching > 0 ? reference_norm : norm);
      if (keep) {
        watching = 0;
      } else if (admissible && watching < options.nonmonotone_steps) {
        if (watching == 0) {
          work.reference_x = x;
          work.reference_r = r;
          work.reference_dx = dx;
          reference_norm = norm;
          if constexpr (has_own_iterate<System>::value) system.save_iterate();
        }
        ++watching;
        keep = true;
      } else if (watching > 0) {
        x = work.reference_x;
        r = work.reference_r;
        dx = work.reference_dx;
        if constexpr (has_own_iterate<System>::value) system.restore_iterate();
        watching = -1;
        full_known = false;
      }
      if (keep) {
        x = trial;
        r = r_trial;
        accept();
        // A watchdog step's tangent is a poor model: the next iteration refactors.
        have_factor = options.reuse_factorization && watching == 0;
        continue;
      }
    }
    // A line search on the slope s(α) = Δx·r(x + αΔx) (Crisfield; Bonet & Wood §7.6),
    // which for a conservative system is dΠ/dα: α moves to the secant zero of s until
    // |s| ≤ ½|s(0)|. An inadmissible trial (det F ≤ 0) halves α.
    const Scalar current = r.norm();
    const Scalar s0 = dx.dot(r);
    Scalar alpha = 1;
    bool accepted = false;
    for (int k = 0; k <= options.max_backtracks; ++k) {
      trial = x + alpha * dx;
      const bool known = k == 0 && full_known;
      if (!known) fraction(alpha);
      if (known ? !full_admissible
                : !system.evaluate(trial, r_trial, nullptr) || !std::isfinite(r_trial.squaredNorm())) {
        alpha *= 0.5;
        ++report.backtracks;
        continue;
      }
      accepted = true;
      // Accept a full step that lowers the residual; otherwise look along Δx.
      if (k == 0 && r_trial.norm() < current) break;
      const Scalar s = dx.dot(r_trial);
      // Accept: slope small enough, still descending (no minimum before α), or not a descent direction.
      if (std::abs(s) <= 0.5 * std::abs(s0) || s * s0 > 0 || s0 >= 0 || k == options.max_backtracks) break;
      alpha = std::max(0.1 * alpha, alpha * s0 / (s0 - s));
      ++report.backtracks;
    }
    if (!accepted) {
      report.failure = "the line search found no admissible step (every trial inverts an element)";
      report.inadmissible = true;
      return;
    }
    x = trial;
    r = r_trial;
    accept();
    // Plain Newton factors the next tangent; modified Newton keeps this factor, unless
    // the line search had to shorten the step (the tangent is then a poor model).
    have_factor = options.reuse_factorization && alpha == 1;
  }
  report.converged = true;
}

/// As above, returning the report, with temporary vectors.
template <class System>
NewtonReport newton_solve(System& system, VecX& x, SparseMatrix& tangent, LinearSolver& solver,
                          Scalar reference_force, const NewtonOptions& options) {
  NewtonReport report;
  NewtonWorkspace work;
  newton_solve(system, x, tangent, solver, reference_force, options, false, report, work);
  return report;
}

}  // namespace elastoslide
