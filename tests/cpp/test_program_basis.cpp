// The control programs' bases and the travelling wave's parameter derivatives against
// references: partition of unity and interpolation (hats, clamped B-spline), the Fourier
// series' closed form, and ∂M_a/∂θ against central differences.
#include <gtest/gtest.h>

#include <cmath>

#include "elastoslide/control/bspline_basis.hpp"
#include "elastoslide/control/fourier_basis.hpp"
#include "elastoslide/control/piecewise_linear_basis.hpp"
#include "elastoslide/control/wave_control.hpp"
#include "elastoslide/error.hpp"
#include "fd_check.hpp"

using namespace elastoslide;

TEST(PiecewiseLinearBasis, InterpolatesItsKnotValues) {
  const auto basis = std::make_shared<PiecewiseLinearBasis>(std::vector<Scalar>{0, 0.2, 0.5, 1});
  Eigen::VectorXd theta(4);
  theta << 1, -2, 3, 0.5;
  const BasisProgram f(basis, theta);
  EXPECT_DOUBLE_EQ(f.value(0.2), -2);
  EXPECT_NEAR(f.value(0.35), 0.5, 1e-15);  // midway between -2 and 3
  EXPECT_DOUBLE_EQ(f.value(-1), 1);         // constant beyond the ends
  EXPECT_DOUBLE_EQ(f.value(2), 0.5);
}

TEST(BSplineBasis, IsAPartitionOfUnityClampedAtTheEnds) {
  const BSplineBasis basis({0, 0.25, 0.5, 1});
  ASSERT_EQ(basis.size(), 6);
  VecX phi;
  for (Scalar t = 0; t <= 1; t += 0.01) {
    basis.evaluate(t, phi);
    EXPECT_NEAR(phi.sum(), 1, 1e-14) << t;
    EXPECT_GE(phi.minCoeff(), -1e-15);
  }
  basis.evaluate(0, phi);
  EXPECT_NEAR(phi[0], 1, 1e-15);
  basis.evaluate(1, phi);
  EXPECT_NEAR(phi[5], 1, 1e-15);
}

TEST(BSplineBasis, ReproducesAStraightLine) {
  // Control points at the Greville abscissae (mean of three consecutive knots) of
  // f(t) = t reproduce it exactly (cubic splines reproduce linear functions).
  const std::vector<Scalar> knots = {0, 0, 0, 0, 0.25, 0.5, 1, 1, 1, 1};
  VecX theta(6);
  for (int i = 0; i < 6; ++i) theta[i] = (knots[i + 1] + knots[i + 2] + knots[i + 3]) / 3;
  const BasisProgram f(std::make_shared<BSplineBasis>(std::vector<Scalar>{0, 0.25, 0.5, 1}), theta);
  for (Scalar t : {0.0, 0.1, 0.3, 0.77, 1.0}) EXPECT_NEAR(f.value(t), t, 1e-14);
}

TEST(FourierBasis, MatchesTheSeries) {
  const FourierBasis basis(0.5, 2);
  VecX phi;
  basis.evaluate(0.1, phi);
  const Scalar w = 2 * M_PI * 0.1 / 0.5;
  ASSERT_EQ(phi.size(), 5);
  EXPECT_DOUBLE_EQ(phi[0], 1);
  EXPECT_NEAR(phi[1], std::cos(w), 1e-15);
  EXPECT_NEAR(phi[2], std::sin(w), 1e-15);
  EXPECT_NEAR(phi[3], std::cos(2 * w), 1e-15);
  EXPECT_NEAR(phi[4], std::sin(2 * w), 1e-15);
}

TEST(ProgramBasis, KinksAreTheSameForEveryTheta) {
  // The adaptive steps land on them (TimeProgram::next_kink), so that the step sequence
  // does not move with θ: the hats' knots; the clamped spline's two ends (C² between).
  const PiecewiseLinearBasis hats({0.0, 0.25, 1.0});
  EXPECT_EQ(hats.next_kink(-1.0), 0.0);
  EXPECT_EQ(hats.next_kink(0.0), 0.25);
  EXPECT_EQ(hats.next_kink(0.5), 1.0);
  EXPECT_EQ(hats.next_kink(1.0), INFINITY);
  const BSplineBasis spline({0.0, 0.25, 0.5, 1.0});
  EXPECT_EQ(spline.next_kink(-1.0), 0.0);
  EXPECT_EQ(spline.next_kink(0.0), 1.0);
  EXPECT_EQ(spline.next_kink(1.0), INFINITY);
  EXPECT_EQ(FourierBasis(0.5, 3).next_kink(0.0), INFINITY);
  const BasisProgram program(std::make_shared<PiecewiseLinearBasis>(hats), VecX::Constant(3, 1.0));
  EXPECT_EQ(program.next_kink(0.1), 0.25);
}

TEST(ProgramBasis, BadInputNamesTheProblem) {
  EXPECT_THROW(PiecewiseLinearBasis({0.0}), InputError);
  EXPECT_THROW(BSplineBasis({0.0, 0.5, 0.5}), InputError);
  EXPECT_THROW(FourierBasis(0.0, 2), InputError);
  EXPECT_THROW(FourierBasis(1.0, 0), InputError);
  EXPECT_THROW(BasisProgram(std::make_shared<FourierBasis>(1.0, 1), VecX::Zero(2)), InputError);
}

TEST(TravellingWaveControl, GradientMatchesCentralDifferences) {
  const TravellingWaveControl wave(std::make_shared<PiecewiseLinear>(std::vector<Scalar>{0, 0.2},
                                                                      std::vector<Scalar>{0, 1}));
  const std::vector<Scalar> z = {0.0, 0.013, 0.05, 0.1};
  VecX theta(4);
  theta << 2e-3, 0.5, 0.1, 0.3;
  const Scalar t = 0.37;
  Eigen::MatrixXd analytic(4, z.size());
  wave.gradient(theta, t, z, analytic);
  // In scaled parameters θ_j = s_j x_j so that one FD step fits all.
  const VecX scale = theta.cwiseAbs();
  auto f = [&](const VecX& x) {
    std::vector<Scalar> out;
    wave.field(x.cwiseProduct(scale))->sample(t, z, out);
    return Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(out.data(), out.size()));
  };
  const Eigen::MatrixXd fd = elastoslide::testing::fd_jacobian(f, VecX::Ones(4), 1e-6);
  const Eigen::MatrixXd expected = analytic.transpose() * scale.asDiagonal();
  EXPECT_LT(elastoslide::testing::relative_error(expected, fd), 1e-8);
}
