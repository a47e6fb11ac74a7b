// The symmetric positive semi-definite part of a friction damping (contact/symmetric_damping.hpp):
// against the eigen-decomposition it stands for, on the damping of the body-frame law where
// it is non-symmetric and indefinite.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "elastoslide/contact/anisotropic_friction.hpp"
#include "elastoslide/contact/symmetric_damping.hpp"

using namespace elastoslide;

namespace {

// The reference: sym(D) = Σ λ_i e_i e_iᵀ with every λ_i < 0 set to zero, from Eigen's solver.
Mat2 projected_by_eigen(const Mat2& d) {
  const Mat2 s = 0.5 * (d + d.transpose());
  const Eigen::SelfAdjointEigenSolver<Mat2> eigen(s);
  const Eigen::Matrix<Scalar, 2, 1> clamped = eigen.eigenvalues().cwiseMax(0);
  return eigen.eigenvectors() * clamped.asDiagonal() * eigen.eigenvectors().transpose();
}

}  // namespace

TEST(SymmetricDamping, PositiveDefiniteSymmetricMatricesAreKept) {
  Mat2 d;
  d << 3.0, -1.0, -1.0, 2.0;  // eigenvalues 2.5 ± √1.25 > 0
  EXPECT_EQ(positive_symmetric_part(d), d);
  EXPECT_EQ(positive_symmetric_part(Mat2::Identity() * 1e4), Mat2::Identity() * 1e4);
}

TEST(SymmetricDamping, MatchesTheEigenDecompositionWithNegativeEigenvaluesRemoved) {
  // Non-symmetric, indefinite, negative definite and singular cases (1e-14 relative).
  const Mat2 cases[] = {(Mat2() << 1.0, 2.0, 0.0, 0.0).finished(), (Mat2() << 0.0, 5.0, -1.0, 0.5).finished(),
                        (Mat2() << -2.0, 0.3, 0.1, -1.0).finished(), (Mat2() << 4.0, 2.0, 2.0, 1.0).finished(),
                        (Mat2() << 1e4, -7e3, 3e3, 2.0).finished()};
  for (const Mat2& d : cases) {
    const Mat2 p = positive_symmetric_part(d), reference = projected_by_eigen(d);
    EXPECT_LE((p - reference).norm(), 1e-14 * (d.norm() + 1)) << d;
    EXPECT_EQ(p(0, 1), p(1, 0));
  }
}

TEST(SymmetricDamping, BodyFrameSlipDampingBecomesPositiveSemiDefinite) {
  // The direction form slipping obliquely to the axis (1 : 1.5 : 2, |v| = 40 ε): its damping
  // is non-symmetric with an indefinite symmetric part; the projection's eigenvalues are ≥ 0
  // (to 1e-12 of its norm) and it keeps the positive one (1e-12).
  const Scalar eps = 1e-4;
  const Vec2 v = 40 * eps * Vec2(std::cos(0.7), std::sin(0.7));
  const BodyFrameFriction f = body_frame_friction(FrictionLaw::paper, AnisotropicForm::direction,
                                                  FrictionCoefficients{1.0, 1.5, 2.0}, 3e-4, eps, v, Vec2(0, 1));
  ASSERT_GT((f.damping - f.damping.transpose()).norm(), 1e-3 * f.damping.norm());
  const Mat2 s = 0.5 * (f.damping + f.damping.transpose());
  const Eigen::SelfAdjointEigenSolver<Mat2> before(s);
  ASSERT_LT(before.eigenvalues()[0], 0);
  const Eigen::SelfAdjointEigenSolver<Mat2> after(positive_symmetric_part(f.damping));
  EXPECT_GE(after.eigenvalues()[0], -1e-12 * s.norm());
  EXPECT_NEAR(after.eigenvalues()[1], before.eigenvalues()[1], 1e-12 * s.norm());
}
