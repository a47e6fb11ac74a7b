// The obstacles' distances: gradients and Hessians against central differences of the
// distance itself, the exact distances of the signed-distance shapes at points of known
// distance, and the terrain's interpolation against a quadratic surface it reproduces.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "elastoslide/contact/box_obstacle.hpp"
#include "elastoslide/contact/half_space.hpp"
#include "elastoslide/contact/height_field.hpp"
#include "elastoslide/contact/peg.hpp"
#include "elastoslide/error.hpp"
#include "fd_check.hpp"

using namespace elastoslide;
using elastoslide::testing::fd_jacobian;
using elastoslide::testing::relative_error;

namespace {

// ∇d and ∇∇d at x against central differences of d and of ∇d (step 1e-6 of the 1e-2 m
// scale: truncation ~1e-8 relative, round-off ~1e-10): 1e-6 relative; value() against d.
void expect_consistent(const Obstacle& o, const Vec3& x) {
  const auto value = [&](const Eigen::VectorXd& p) {
    return Eigen::VectorXd::Constant(1, o.distance(Vec3(p)).value);
  };
  const auto gradient = [&](const Eigen::VectorXd& p) { return Eigen::VectorXd(o.distance(Vec3(p)).gradient); };
  const Distance d = o.distance(x);
  EXPECT_NEAR(o.value(x), d.value, 1e-15) << "value() is distance()'s d: " << o.describe();
  const Eigen::MatrixXd g = fd_jacobian(value, x, 1e-8);
  EXPECT_LT(relative_error(d.gradient.transpose(), g), 1e-6) << o.describe() << " at " << x.transpose();
  const Eigen::MatrixXd h = fd_jacobian(gradient, x, 1e-8);
  if (h.norm() < 1e-9) EXPECT_LT(d.hessian.norm(), 1e-6) << o.describe();
  else EXPECT_LT(relative_error(d.hessian, h), 1e-6) << o.describe() << " at " << x.transpose();
}

}  // namespace

TEST(HalfSpace, DistanceIsTheHeightAboveTheIncline) {
  const Scalar theta = 0.3;
  const HalfSpace incline(Vec3(0, 0.01, 0), Vec3(-std::sin(theta), std::cos(theta), 0));
  // A point 2 mm along the normal from a point of the plane.
  const Vec3 on = Vec3(0, 0.01, 0) + 0.05 * Vec3(std::cos(theta), std::sin(theta), 0) + Vec3(0, 0, 0.3);
  EXPECT_NEAR(incline.distance(on + 0.002 * incline.normal()).value, 0.002, 1e-15);
  EXPECT_NEAR(incline.normal().norm(), 1, 1e-15);
  expect_consistent(incline, Vec3(0.01, 0.02, -0.03));
  EXPECT_THROW(HalfSpace(Vec3(0, 0, 0), Vec3(0, 0, 0)), InputError);
  EXPECT_THROW(HalfSpace(Vec3(NAN, 0, 0), Vec3(0, 1, 0)), InputError);
}

TEST(Peg, DistanceFromItsAxisLessTheRadius) {
  const Peg peg(0.02, 0.05, 0.004);
  EXPECT_NEAR(peg.distance(Vec3(0.02 + 0.003, 0.7, 0.05 + 0.004)).value, 0.005 - 0.004, 1e-15);  // 3-4-5
  EXPECT_NEAR(peg.distance(Vec3(0.02 + 0.001, 0, 0.05)).value, -0.003, 1e-15);
  expect_consistent(peg, Vec3(0.027, 0.001, 0.043));  // outside
  expect_consistent(peg, Vec3(0.021, 0.001, 0.052));  // inside
  EXPECT_THROW(Peg(0, 0, 0), InputError);
  EXPECT_THROW(Peg(0, INFINITY, 0.01), InputError);
}

TEST(BoxObstacle, ExactDistanceToFacesEdgesAndCorners) {
  const BoxObstacle box(Vec3(0, 0, 0), Vec3(0.01, 0.02, 0.03));
  EXPECT_NEAR(box.distance(Vec3(0.013, 0.01, 0.01)).value, 0.003, 1e-15);                 // face
  EXPECT_NEAR(box.distance(Vec3(0.013, 0.024, 0.01)).value, 0.005, 1e-15);                // edge: 3-4-5
  EXPECT_NEAR(box.distance(Vec3(-0.002, -0.003, 0.036)).value, 0.007, 1e-15);             // corner: 2-3-6
  EXPECT_NEAR(box.distance(Vec3(0.009, 0.01, 0.015)).value, -0.001, 1e-15);               // inside, nearest X face
  expect_consistent(box, Vec3(0.013, 0.01, 0.01));
  expect_consistent(box, Vec3(0.013, 0.024, 0.01));
  expect_consistent(box, Vec3(-0.002, -0.003, 0.036));
  expect_consistent(box, Vec3(0.009, 0.01, 0.015));
  EXPECT_THROW(BoxObstacle(Vec3(0, 0, 0), Vec3(0.01, 0, 0.01)), InputError);
}

TEST(HeightField, ReproducesAQuadraticTerrainAwayFromItsEdges) {
  // Catmull–Rom slopes are exact for quadratics, and the cubic Hermite interpolant with
  // exact slopes reproduces them, so f = a X² + b X Z + c Z is exact in the cells whose
  // slopes are central differences (all but the edge cells).
  const Scalar a = 3, b = -2, c = 0.1;
  std::vector<Scalar> xs, zs, heights;
  for (int i = 0; i <= 8; ++i) xs.push_back(-0.04 + 0.01 * i);
  for (int j = 0; j <= 6; ++j) zs.push_back(0.02 * j);
  for (Scalar z : zs)
    for (Scalar x : xs) heights.push_back(a * x * x + b * x * z + c * z);
  const HeightField terrain(xs, zs, heights);
  for (const Vec3 p : {Vec3(-0.013, 0.01, 0.031), Vec3(0.004, -0.02, 0.077), Vec3(0.019, 0.0, 0.05)}) {
    const HeightField::Height f = terrain.height(p[0], p[2]);
    EXPECT_NEAR(f.value, a * p[0] * p[0] + b * p[0] * p[2] + c * p[2], 1e-15);
    EXPECT_NEAR(f.dx, 2 * a * p[0] + b * p[2], 1e-13);
    EXPECT_NEAR(f.dz, b * p[0] + c, 1e-13);
    EXPECT_NEAR(f.dxx, 2 * a, 1e-10);
    EXPECT_NEAR(f.dxz, b, 1e-10);
    EXPECT_NEAR(f.dzz, 0, 1e-10);
    EXPECT_NEAR(terrain.distance(p).value, p[1] - f.value, 1e-15);
    expect_consistent(terrain, p);
  }
  // Beyond the grid the edge heights continue, flat.
  EXPECT_NEAR(terrain.height(0.1, 0.05).value, terrain.height(0.04, 0.05).value, 1e-15);
  EXPECT_EQ(terrain.height(0.1, 0.05).dx, 0);
}

TEST(HeightField, NamedErrorsForABadGrid) {
  EXPECT_THROW(HeightField({0}, {0, 1}, {0, 0}), InputError);
  EXPECT_THROW(HeightField({0, 1}, {0, 0}, {0, 0, 0, 0}), InputError);           // not increasing
  EXPECT_THROW(HeightField({0, 1}, {0, 1}, {0, 0, 0}), InputError);              // size
  EXPECT_THROW(HeightField({0, 1}, {0, 1}, {0, NAN, 0, 0}), InputError);         // NaN height
  try {
    HeightField({0, 1}, {0, 1}, {0, 0, INFINITY, 0});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("height 2"), std::string::npos) << e.what();
  }
}
