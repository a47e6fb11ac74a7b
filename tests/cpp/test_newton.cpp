// newton_solve on small systems with known solutions: quadratic convergence of Newton,
// modified Newton's factor reuse, the line search at an inadmissible region, and the
// Anderson history restarting with each new factor (a linear 2×2 system, where
// Anderson mixing of two corrections of one fixed factor is exact), and the watchdog's
// non-monotone steps over the kink of the friction law and back from diverging steps.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "elastoslide/solver/cholmod_solver.hpp"
#include "elastoslide/solver/newton.hpp"

using namespace elastoslide;

namespace {

SparseMatrix dense_pattern(Index n) {
  std::vector<Eigen::Triplet<Scalar>> t;
  for (Index i = 0; i < n; ++i)
    for (Index j = 0; j < n; ++j) t.emplace_back(i, j, 1.0);
  SparseMatrix a(n, n);
  a.setFromTriplets(t.begin(), t.end());
  return a;
}

void set_values(SparseMatrix& k, const Eigen::MatrixXd& m) {
  for (Index c = 0; c < k.outerSize(); ++c)
    for (SparseMatrix::InnerIterator it(k, c); it; ++it) it.valueRef() = m(it.row(), it.col());
}

// r(x) = A x + c x³ − b (componentwise cube), SPD tangent A + 3c diag(x²); optionally
// inadmissible for x_0 > barrier (as an inverted element would be).
struct CubicSystem {
  Eigen::MatrixXd a;
  VecX b;
  Scalar c = 1;
  Scalar barrier = INFINITY;
  bool evaluate(const VecX& x, VecX& r, SparseMatrix* k) {
    if (x[0] > barrier) return false;
    r = a * x + c * x.array().cube().matrix() - b;
    if (k) set_values(*k, a + Eigen::MatrixXd((3 * c * x.array().square()).matrix().asDiagonal()));
    return true;
  }
};

CubicSystem cubic() {
  CubicSystem s;
  s.a.resize(3, 3);
  s.a << 4, 1, 0, 1, 3, 1, 0, 1, 2;
  s.b = VecX::Constant(3, 10.0);
  return s;
}

struct Solved {
  NewtonReport report;
  VecX x;
};

// From x = 0, reference force ‖b‖.
Solved solve_from_zero(CubicSystem& s, const NewtonOptions& o) {
  SparseMatrix k = dense_pattern(3);
  CholmodSolver solver;
  Solved out{{}, VecX::Zero(3)};
  out.report = newton_solve(s, out.x, k, solver, s.b.norm(), o);
  return out;
}

// r(x) = A x − b, with the tangent the solver factors taken from a script (one matrix
// per factorization, the last repeated): a stand-in for a tangent that changes between
// refactorizations, as friction's does.
struct ScriptedLinearSystem {
  Eigen::MatrixXd a;
  VecX b;
  std::vector<Eigen::MatrixXd> tangents;
  int assembled = 0;
  bool evaluate(const VecX& x, VecX& r, SparseMatrix* k) {
    r = a * x - b;
    if (k) set_values(*k, tangents[std::min<std::size_t>(assembled++, tangents.size() - 1)]);
    return true;
  }
};

}  // namespace

TEST(Newton, ConvergesQuadratically) {
  CubicSystem s = cubic();
  NewtonOptions o;
  o.residual_tolerance = 1e-14;
  const auto [rep, x] = solve_from_zero(s, o);
  ASSERT_TRUE(rep.converged) << rep.failure;
  VecX r;
  s.evaluate(x, r, nullptr);
  EXPECT_LT(r.norm(), 1e-13 * s.b.norm());
  // In the quadratic range (‖r‖ < 0.1 ‖r₀‖) and above round-off: ‖r_{k+1}‖ ≤ C ‖r_k‖²
  // with C = 10/‖r₀‖ (measured: 17.3, …, 1.07, 0.040, 8.5e-5, 4.0e-10, 4e-15).
  const auto& n = rep.residual_norms;
  int checked = 0;
  for (std::size_t i = 0; i + 1 < n.size(); ++i) {
    if (n[i] >= 0.1 * n[0] || n[i + 1] <= 1e-12 * n[0]) continue;
    EXPECT_LT(n[i + 1], 10 * n[i] * n[i] / n[0]) << "iteration " << i;
    ++checked;
  }
  EXPECT_GE(checked, 3);
  EXPECT_EQ(rep.factorizations, rep.iterations);  // plain Newton: a factorization per iteration
}

TEST(Newton, ModifiedNewtonReachesTheSameSolutionWithFewerFactorizations) {
  CubicSystem s = cubic();
  NewtonOptions o;
  o.residual_tolerance = 1e-12;
  const Solved newton = solve_from_zero(s, o);
  ASSERT_TRUE(newton.report.converged);
  o.reuse_factorization = true;
  const Solved modified = solve_from_zero(s, o);
  ASSERT_TRUE(modified.report.converged) << modified.report.failure;
  EXPECT_LT((modified.x - newton.x).norm(), 1e-10 * newton.x.norm());
  EXPECT_LT(modified.report.factorizations, modified.report.iterations);
}

TEST(Newton, LineSearchStaysOutOfTheInadmissibleRegion) {
  // From x = 0 the first Newton step reaches x_0 = 2.2, beyond x_0 = 1.6 where the system
  // is inadmissible (the solution's x_0 is 1.43): the step is shortened, and Newton
  // converges.
  CubicSystem s = cubic();
  s.barrier = 1.6;
  const auto [rep, x] = solve_from_zero(s, NewtonOptions{});
  ASSERT_TRUE(rep.converged) << rep.failure;
  EXPECT_GT(rep.backtracks, 0);
  EXPECT_LE(x[0], s.barrier);
}

TEST(Newton, AndersonHistoryRestartsWithEachFactor) {
  // A linear 2×2 system. The first factor (T0) is poor: its first accelerated correction
  // contracts ‖r‖ by only 0.55, so Newton refactors with T1. After T1's fresh correction,
  // two more made with T1 give two differences of T1's fixed-point map, which span the
  // 2-dimensional error: Anderson mixing over them ends at the exact solution, 5
  // iterations in all. (With a difference left over from T0's map, as the history kept
  // before this was fixed, it took 13 iterations and 6 factorizations.)
  ScriptedLinearSystem s;
  s.a.resize(2, 2);
  s.a << 2, 0.5, 0.5, 1;
  s.b = VecX::Constant(2, 1.0);
  Eigen::MatrixXd t0(2, 2), t1(2, 2);
  t0 << 8, 0, 0, 1.2;
  t1 << 3, 0, 0, 1.5;
  s.tangents = {t0, t1};
  SparseMatrix k = dense_pattern(2);
  CholmodSolver solver;
  NewtonOptions o;
  o.reuse_factorization = true;
  o.residual_tolerance = 1e-13;
  VecX x = VecX::Zero(2);
  const NewtonReport rep = newton_solve(s, x, k, solver, s.b.norm(), o);
  ASSERT_TRUE(rep.converged) << rep.failure;
  EXPECT_EQ(rep.factorizations, 2);
  EXPECT_EQ(rep.iterations, 5);
  EXPECT_LT(rep.residual_norms.back(), 1e-13 * rep.residual_norms.front());
  EXPECT_LT((x - s.a.ldlt().solve(s.b)).norm(), 1e-13);
}

namespace {

// One contact point of the paper's law in 1D: r(x) = c (x − x*) + μN φ_ε(x), φ = x/ε
// inside |x| ≤ ε, sign(x) beyond (its slope jumps from 0 to 1/ε at the kink).
struct KinkSystem {
  Scalar c = 1, bound = 1, epsilon = 1e-3, target = 0.9995;
  bool evaluate(const VecX& x, VecX& r, SparseMatrix* k) {
    const bool inside = std::abs(x[0]) <= epsilon;
    r.resize(1);
    r[0] = c * (x[0] - target) + bound * (inside ? x[0] / epsilon : std::copysign(1.0, x[0]));
    if (k) k->valuePtr()[0] = c + (inside ? bound / epsilon : 0.0);
    return true;
  }
};

// r(x) = atan(x): full Newton steps from |x| > 1.39 grow without bound.
struct ArctanSystem {
  bool evaluate(const VecX& x, VecX& r, SparseMatrix* k) {
    r = x.array().atan().matrix();
    if (k) k->valuePtr()[0] = 1 / (1 + x[0] * x[0]);
    return true;
  }
};

template <class System>
Solved solve_1d(System& s, Scalar x0, int nonmonotone_steps) {
  SparseMatrix k = dense_pattern(1);
  CholmodSolver solver;
  NewtonOptions o;
  o.residual_tolerance = 1e-13;
  o.nonmonotone_steps = nonmonotone_steps;
  Solved out{{}, VecX::Constant(1, x0)};
  out.report = newton_solve(s, out.x, k, solver, 1.0, o);
  return out;
}

}  // namespace

TEST(Newton, WatchdogStepsCrossTheKinkOfTheFrictionLaw) {
  // From the slip side (x = 0.5) the solution sticks just inside the kink, at
  // x = c x*/(c + μN/ε) = 9.985e-4 < ε. The full step lands inside |x| ≤ ε with a larger
  // residual (1.5 from 0.5); a line search creeps towards the kink at 0.9 per iteration
  // and stagnates (the W5 soft gait's steps); the watchdog keeps the step and converges
  // from there in one more.
  KinkSystem s;
  const Solved monotone = solve_1d(s, 0.5, 0);
  EXPECT_FALSE(monotone.report.converged);
  EXPECT_NE(monotone.report.failure.find("stagnated"), std::string::npos) << monotone.report.failure;
  const Solved watchdog = solve_1d(s, 0.5, 2);
  ASSERT_TRUE(watchdog.report.converged) << watchdog.report.failure;
  EXPECT_NEAR(watchdog.x[0], s.c * s.target / (s.c + s.bound / s.epsilon), 1e-15);
  EXPECT_EQ(watchdog.report.iterations, 2);
  EXPECT_EQ(watchdog.report.backtracks, 0);
}

TEST(Newton, WatchdogReturnsWhenTheFullStepsDiverge) {
  // From x = 2 the full Newton steps of atan grow (‖r‖ 1.107 → 1.295 → 1.499): after two
  // watchdog steps Newton returns to x = 2 and takes the line search's step from there,
  // the one a monotone Newton takes first, and converges to 0.
  ArctanSystem s;
  const Solved monotone = solve_1d(s, 2.0, 0);
  const Solved watchdog = solve_1d(s, 2.0, 2);
  ASSERT_TRUE(monotone.report.converged) << monotone.report.failure;
  ASSERT_TRUE(watchdog.report.converged) << watchdog.report.failure;
  EXPECT_LT(std::abs(watchdog.x[0]), 1e-13);
  const auto& n = watchdog.report.residual_norms;
  ASSERT_GE(n.size(), 4u);
  EXPECT_GT(n[1], n[0]);
  EXPECT_GT(n[2], n[1]);
  EXPECT_EQ(n[3], monotone.report.residual_norms[1]);
}
