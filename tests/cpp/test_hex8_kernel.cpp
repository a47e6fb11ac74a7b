// hex8 kernels: force = ∂Π/∂u and tangent = ∂f/∂u by central differences (both
// elements, both materials, finite deformation of a distorted element), objectivity
// under a 90° rigid rotation, and constant-strain consistency of the stabilized element.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

#include "elastoslide/element/hex8_kernel.hpp"
#include "elastoslide/material/material.hpp"
#include "distorted_element.hpp"
#include "fd_check.hpp"

using namespace elastoslide;
using elastoslide::testing::distorted_element;
using elastoslide::testing::fd_jacobian;
using elastoslide::testing::finite_displacement;
using elastoslide::testing::relative_error;

namespace {

Eigen::Map<const Eigen::VectorXd> flat(const Mat83& u) {
  // Mat83 is column-major; copy node-major.
  static thread_local Eigen::VectorXd v(24);
  for (int a = 0; a < 8; ++a) v.segment<3>(3 * a) = u.row(a).transpose();
  return Eigen::Map<const Eigen::VectorXd>(v.data(), 24);
}
Mat83 unflat(const Eigen::VectorXd& v) {
  Mat83 u;
  for (int a = 0; a < 8; ++a) u.row(a) = v.segment<3>(3 * a).transpose();
  return u;
}

template <class Law>
ElementResult evaluate(ElementTechnology tech, const Law& law, const hex8::Geometry& geo, const Mat83& u,
                       bool with_tangent = true) {
  ElementResult r;
  bool ok = tech == ElementTechnology::plain
                ? plain_element(law, geo, u, with_tangent, r)
                : stabilized_element(law, law.with_constants(stabilization_constants(law.constants())),
                                     stabilization_parameter(geo, law.constants().poisson), geo, u, with_tangent, r);
  EXPECT_TRUE(ok);
  return r;
}

struct Case {
  ElementTechnology tech;
  bool neo_hookean;
};

class KernelTest : public ::testing::TestWithParam<Case> {
protected:
  template <class Fn>
  void with_law(Fn&& fn) {
    const ElasticConstants k(1.7e8, 0.48, 1.7e3);
    if (GetParam().neo_hookean) fn(NeoHookean(k)); else fn(StVenantKirchhoff(k));
  }
};

TEST_P(KernelTest, ForceIsEnergyGradient) {
  with_law([&](const auto& law) {
    const Mat83 x = distorted_element();
    const hex8::Geometry geo = hex8::geometry(x);
    const Eigen::VectorXd u0 = flat(finite_displacement(x));
    auto energy = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd w(1);
      w[0] = evaluate(GetParam().tech, law, geo, unflat(v)).energy;
      return w;
    };
    const ElementResult r = evaluate(GetParam().tech, law, geo, unflat(u0));
    const Eigen::MatrixXd fd = fd_jacobian(energy, u0, 1e-7).transpose();
    EXPECT_LT(relative_error(r.force, fd), 1e-6);
  });
}

TEST_P(KernelTest, TangentIsForceDerivative) {
  with_law([&](const auto& law) {
    const Mat83 x = distorted_element();
    const hex8::Geometry geo = hex8::geometry(x);
    const Eigen::VectorXd u0 = flat(finite_displacement(x));
    auto force = [&](const Eigen::VectorXd& v) {
      return Eigen::VectorXd(evaluate(GetParam().tech, law, geo, unflat(v)).force);
    };
    const ElementResult r = evaluate(GetParam().tech, law, geo, unflat(u0));
    EXPECT_LT(relative_error(r.tangent, fd_jacobian(force, u0, 1e-8)), 1e-6);
    EXPECT_LT((r.tangent - r.tangent.transpose()).norm(), 1e-12 * r.tangent.norm());
  });
}

TEST_P(KernelTest, ResidualOnlyEvaluationMatchesTheFullOne) {
  // Without the tangent the laws' stress() path is taken: same force and energy to
  // round-off (1e-13 relative).
  with_law([&](const auto& law) {
    const Mat83 x = distorted_element();
    const hex8::Geometry geo = hex8::geometry(x);
    const Mat83 u = finite_displacement(x);
    const ElementResult full = evaluate(GetParam().tech, law, geo, u);
    const ElementResult residual = evaluate(GetParam().tech, law, geo, u, false);
    EXPECT_LE((residual.force - full.force).norm(), 1e-13 * full.force.norm());
    EXPECT_NEAR(residual.energy, full.energy, 1e-13 * std::abs(full.energy));
  });
}

TEST_P(KernelTest, RigidRotationIsStressFree) {
  with_law([&](const auto& law) {
    const Mat83 x = distorted_element();
    const hex8::Geometry geo = hex8::geometry(x);
    // 90° about an oblique axis: u = (R - I) X.
    const Mat3 rot = Eigen::AngleAxisd(M_PI / 2, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const Mat83 u = x * (rot - Mat3::Identity()).transpose();
    const ElementResult r = evaluate(GetParam().tech, law, geo, u);
    // Reference scale: the force of a 1 % stretch.
    const ElementResult ref = evaluate(GetParam().tech, law, geo, 0.01 * x);
    EXPECT_LT(r.force.norm(), 1e-10 * ref.force.norm());
    EXPECT_LT(std::abs(r.energy), 1e-10 * ref.energy);
  });
}

INSTANTIATE_TEST_SUITE_P(ElementsAndMaterials, KernelTest,
                         ::testing::Values(Case{ElementTechnology::plain, false}, Case{ElementTechnology::plain, true},
                                           Case{ElementTechnology::stabilized, false},
                                           Case{ElementTechnology::stabilized, true}),
                         [](const auto& info) {
                           return std::string(info.param.tech == ElementTechnology::plain ? "Plain" : "Stabilized") +
                                  (info.param.neo_hookean ? "NeoHookean" : "StVenantKirchhoff");
                         });

TEST(StabilizedElement, HomogeneousDeformationMatchesPlain) {
  // For homogeneous F the stabilization bracket vanishes: both elements give the
  // exact ∫ P ∇N dV of the same constant stress.
  const StVenantKirchhoff law(ElasticConstants(1.7e8, 0.48, 1.7e3));
  const Mat83 x = distorted_element();
  const hex8::Geometry geo = hex8::geometry(x);
  Mat3 a;
  a << 0.2, 0.05, 0.0, -0.03, -0.1, 0.02, 0.01, 0.0, 0.3;
  const Mat83 u = x * a.transpose();
  const ElementResult p = evaluate(ElementTechnology::plain, law, geo, u);
  const ElementResult s = evaluate(ElementTechnology::stabilized, law, geo, u);
  EXPECT_LT((p.force - s.force).norm(), 1e-12 * p.force.norm());
  EXPECT_NEAR(p.energy, s.energy, 1e-12 * p.energy);
}

TEST(StabilizationParameter, ExactBendingValues) {
  // ν = 0 reduces to Krysl's φ = Φ/(1+Φ), Φ = 2 a_x²/a_z²: cube 2/3, 2:1:1 brick 1/3.
  Mat83 x;
  for (int a = 0; a < 8; ++a)
    for (int j = 0; j < 3; ++j) x(a, j) = 0.5 * (1 + hex8::corners[a][j]);
  EXPECT_NEAR(stabilization_parameter(hex8::geometry(x), 0.0), 2.0 / 3.0, 1e-14);
  // Cube, ν = 0.48: 1 / (1 + ν² + (1 + ν²)/2).
  EXPECT_NEAR(stabilization_parameter(hex8::geometry(x), 0.48), 1 / (1.5 * (1 + 0.48 * 0.48)), 1e-14);
  Mat83 brick = x;
  brick.col(2) *= 2.0;  // long along Z
  EXPECT_NEAR(stabilization_parameter(hex8::geometry(brick), 0.0), 1.0 / 3.0, 1e-14);
  // Short along Z (a_z = 1, a_x = a_y = 2): the axial edge is the Z one, not the longest.
  Mat83 slab = x;
  slab.col(0) *= 2.0;
  slab.col(1) *= 2.0;
  EXPECT_NEAR(stabilization_parameter(hex8::geometry(slab), 0.0), 1 / (1 + 0.5 * 0.25), 1e-14);
}

TEST(PlainElement, InvertedElementIsReported) {
  const StVenantKirchhoff law(ElasticConstants(1e6, 0.3, 1e3));
  const Mat83 x = distorted_element();
  const hex8::Geometry geo = hex8::geometry(x);
  ElementResult r;
  // u = -2X maps X to -X: det F = -1 everywhere.
  EXPECT_FALSE(plain_element(law, geo, Mat83(-2 * x), true, r));
}

}  // namespace
