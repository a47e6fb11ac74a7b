// Materials: stress = ∂W/∂E and tangent = ∂S/∂E by central differences, the small-strain
// limit, and parameter validation. Reference: the definitions S = ∂W/∂E, ℂ = ∂S/∂E.
#include <gtest/gtest.h>

#include <cmath>

#include "elastoslide/material/material.hpp"
#include "fd_check.hpp"

using namespace elastoslide;
using elastoslide::testing::fd_jacobian;
using elastoslide::testing::relative_error;

namespace {

// Engineering Voigt strain vector -> symmetric tensor.
Mat3 from_engineering(const Eigen::VectorXd& v) {
  Mat3 e;
  e << v[0], 0.5 * v[3], 0.5 * v[5], 0.5 * v[3], v[1], 0.5 * v[4], 0.5 * v[5], 0.5 * v[4], v[2];
  return e;
}

// A finite (≈15 %) non-diagonal Green strain.
Eigen::VectorXd finite_strain() {
  Eigen::VectorXd v(6);
  v << 0.12, -0.08, 0.05, 0.09, -0.06, 0.04;
  return v;
}

template <class Law>
class MaterialTest : public ::testing::Test {
protected:
  Law law{ElasticConstants(1.7e8, 0.48, 1.7e3)};
};
using Laws = ::testing::Types<StVenantKirchhoff, NeoHookean>;
TYPED_TEST_SUITE(MaterialTest, Laws);

TYPED_TEST(MaterialTest, StressIsEnergyDerivative) {
  const auto& law = this->law;
  auto energy = [&](const Eigen::VectorXd& v) {
    Eigen::VectorXd w(1);
    w[0] = law.energy(from_engineering(v));
    return w;
  };
  const Eigen::VectorXd v = finite_strain();
  Mat3 s;
  Mat6 c;
  ASSERT_TRUE(law.stress_tangent(from_engineering(v), s, c));
  // ∂W/∂(engineering strain) is the Voigt stress vector.
  const Eigen::MatrixXd fd = fd_jacobian(energy, v, 1e-6).transpose();
  EXPECT_LT(relative_error(to_voigt(s), fd), 1e-7);
}

TYPED_TEST(MaterialTest, TangentIsStressDerivative) {
  const auto& law = this->law;
  auto stress = [&](const Eigen::VectorXd& v) {
    Mat3 s;
    Mat6 c;
    law.stress_tangent(from_engineering(v), s, c);
    return Eigen::VectorXd(to_voigt(s));
  };
  const Eigen::VectorXd v = finite_strain();
  Mat3 s;
  Mat6 c;
  ASSERT_TRUE(law.stress_tangent(from_engineering(v), s, c));
  EXPECT_LT(relative_error(c, fd_jacobian(stress, v, 1e-6)), 1e-6);
  EXPECT_LT((c - c.transpose()).norm(), 1e-12 * c.norm());
}

TYPED_TEST(MaterialTest, ResponseMatchesStressTangentAndEnergy) {
  // response() without ℂ (the residual-only path) and with it, against stress_tangent()
  // and energy(): the same formulas, so equal to round-off (1e-14 relative), at a finite
  // and a zero strain.
  for (const Mat3& e : {from_engineering(finite_strain()), Mat3::Zero().eval()}) {
    Mat3 s, s_with_c, s_full;
    Mat6 c, c_full;
    Scalar w = 0, w_with_c = 0;
    ASSERT_TRUE(this->law.response(e, s, w, nullptr));
    ASSERT_TRUE(this->law.response(e, s_with_c, w_with_c, &c));
    ASSERT_TRUE(this->law.stress_tangent(e, s_full, c_full));
    const Scalar w_full = this->law.energy(e);
    for (const Mat3* si : {&s, &s_with_c}) EXPECT_LE((*si - s_full).norm(), 1e-14 * (1 + s_full.norm()));
    for (Scalar wi : {w, w_with_c}) EXPECT_NEAR(wi, w_full, 1e-14 * (1 + std::abs(w_full)));
    EXPECT_LE((c - c_full).norm(), 1e-14 * c_full.norm());
  }
}

TYPED_TEST(MaterialTest, SmallStrainLimitIsHooke) {
  // At E = 0 both laws have the isotropic Hooke tangent with λ, μ of (E, ν).
  const ElasticConstants k(1.7e8, 0.48, 1.7e3);
  Mat3 s;
  Mat6 c;
  ASSERT_TRUE(this->law.stress_tangent(Mat3::Zero(), s, c));
  EXPECT_LT(s.norm(), 1e-6);
  EXPECT_NEAR(c(0, 0), k.lambda() + 2 * k.mu(), 1e-9 * k.lambda());
  EXPECT_NEAR(c(0, 1), k.lambda(), 1e-9 * k.lambda());
  EXPECT_NEAR(c(3, 3), k.mu(), 1e-9 * k.lambda());
}

TEST(ElasticConstants, RejectsNonPhysicalValues) {
  EXPECT_THROW(ElasticConstants(0.0, 0.3, 1e3), InputError);
  EXPECT_THROW(ElasticConstants(-1.0, 0.3, 1e3), InputError);
  EXPECT_THROW(ElasticConstants(1e8, 0.5, 1e3), InputError);
  EXPECT_THROW(ElasticConstants(1e8, -1.0, 1e3), InputError);
  EXPECT_THROW(ElasticConstants(1e8, 0.3, 0.0), InputError);
  EXPECT_THROW(ElasticConstants(NAN, 0.3, 1e3), InputError);
  EXPECT_THROW(ElasticConstants(1e8, NAN, 1e3), InputError);
  try {
    ElasticConstants(1e8, 0.7, 1e3);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("Poisson"), std::string::npos);
  }
}

TEST(NeoHookean, RejectsInvertedStrain) {
  const NeoHookean law(ElasticConstants(1e6, 0.3, 1e3));
  Mat3 s;
  Mat6 c;
  // E = -0.5 I gives C = 0: no admissible stress.
  EXPECT_FALSE(law.stress_tangent(-0.5 * Mat3::Identity(), s, c));
  Scalar w = 0;
  EXPECT_FALSE(law.response(-0.5 * Mat3::Identity(), s, w, nullptr));
  EXPECT_TRUE(std::isinf(law.energy(-0.5 * Mat3::Identity())));
}

}  // namespace
