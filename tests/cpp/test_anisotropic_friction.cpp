// Body-frame friction (contact/anisotropic_friction.hpp): the isotropic case is the paper's
// law, the velocity and axis parts of the tangent match central differences of the force,
// the per-axis form's √2 at 45°, both forms against the rod simulators' kinetic friction,
// the smooth forward/backward switch, named errors.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "elastoslide/contact/rough_plane.hpp"
#include "elastoslide/error.hpp"
#include "fd_check.hpp"

using namespace elastoslide;
using elastoslide::testing::fd_jacobian;
using elastoslide::testing::relative_error;

namespace {

constexpr Scalar eps = 1e-4, normal = 3e-4;  // [m/s], [N]
const FrictionCoefficients snake{1.0, 1.5, 2.0};  // forward : backward : lateral

// Velocities at rest, inside the regularization, between ε and 2ε and far outside, in
// directions oblique to every axis below; axes of several lengths and directions.
std::vector<Vec2> velocities() {
  std::vector<Vec2> v{Vec2::Zero()};
  for (Scalar speed : {0.3 * eps, 0.8 * eps, 1.5 * eps, 40 * eps})
    for (Scalar angle : {0.3, 1.9, -2.7, 3.0}) v.push_back(speed * Vec2(std::cos(angle), std::sin(angle)));
  return v;
}
std::vector<Vec2> axes() { return {Vec2(0, 1), Vec2(0.3, 0.9), Vec2(-1.2, -0.4), Vec2(0.05, -1.1)}; }

// Whether the law has a kink within a relative `margin` of v: the paper law's |v| = ε,
// the per-axis form's |v·t| = ε and |v·n| = ε.
bool near_kink(FrictionLaw law, AnisotropicForm form, const Vec2& v, const Vec2& axis, Scalar margin) {
  if (law != FrictionLaw::paper) return false;
  const Vec2 t = axis.normalized(), n(t[1], -t[0]);
  auto close = [&](Scalar s) { return std::abs(std::abs(s) - eps) < margin * eps; };
  return form == AnisotropicForm::direction ? close(v.norm()) : close(v.dot(t)) || close(v.dot(n));
}

}  // namespace

TEST(AnisotropicFriction, EqualCoefficientsAreTheIsotropicLaw) {
  // The direction form with μ_f = μ_b = μ_lat = μ is −μ N Φ_ε(v) for any axis (1e-12).
  for (FrictionLaw law : {FrictionLaw::paper, FrictionLaw::smooth}) {
    const RoughPlane isotropic(0.8, eps, NormalPressure::weight, law);
    ASSERT_FALSE(isotropic.body_frame());
    for (const Vec2& v : velocities())
      for (const Vec2& axis : axes()) {
        const ContactPointFriction today = friction_at(isotropic, normal, v);
        const BodyFrameFriction f =
            body_frame_friction(law, AnisotropicForm::direction, {0.8, 0.8, 0.8}, normal, eps, v, axis);
        EXPECT_LE((f.force - today.force).norm(), 1e-12 * (today.force.norm() + 1e-300));
        EXPECT_LE((f.damping - today.damping).norm(), 1e-12 * today.damping.norm());
        EXPECT_LE(f.axis_stiffness.norm(), 1e-12 * today.damping.norm() * eps);
      }
  }
}

TEST(AnisotropicFriction, TangentMatchesCentralDifferences) {
  // −∂f/∂v and −∂f/∂g against central differences of f, both forms, both laws, the
  // snake's 1 : 1.5 : 2 coefficients (1e-6).
  for (FrictionLaw law : {FrictionLaw::paper, FrictionLaw::smooth})
    for (AnisotropicForm form : {AnisotropicForm::direction, AnisotropicForm::per_axis})
      for (const Vec2& v : velocities())
        for (const Vec2& axis : axes()) {
          if (near_kink(law, form, v, axis, 1e-3)) continue;  // central differences straddle a jump of the slope
          SCOPED_TRACE(std::string(friction_law_name(law)) + " " + anisotropic_form_name(form) +
                       " v/eps = (" + std::to_string(v[0] / eps) + ", " + std::to_string(v[1] / eps) + ")");
          const BodyFrameFriction f = body_frame_friction(law, form, snake, normal, eps, v, axis);
          const auto of_v = [&](const Eigen::VectorXd& w) {
            return Eigen::VectorXd(body_frame_friction(law, form, snake, normal, eps, w, axis).force);
          };
          const auto of_axis = [&](const Eigen::VectorXd& g) {
            return Eigen::VectorXd(body_frame_friction(law, form, snake, normal, eps, v, g).force);
          };
          const Eigen::MatrixXd dv = fd_jacobian(of_v, v, 1e-6 * eps), dg = fd_jacobian(of_axis, axis, 1e-7);
          // A derivative that vanishes (the per-axis form saturated in both components, the
          // force at rest for any axis) is checked absolutely.
          const auto check = [&](const Mat2& analytic, const Eigen::MatrixXd& fd, Scalar scale) {
            if (fd.norm() > 1e-9 * scale) EXPECT_LT(relative_error(analytic, fd), 1e-6);
            else EXPECT_LE(analytic.norm(), 1e-9 * scale);
          };
          check(-f.damping, dv, normal / eps);
          check(-f.axis_stiffness, dg, normal);
        }
}

TEST(AnisotropicFriction, DirectionFormDecomposesOnTheBodyFrame) {
  // Well above ε, sliding at angle θ to the axis t = e_Z: f = −N (μ_lat sin θ, μ_long cos θ)
  // in (X, Z), μ_long = μ_f for cos θ > 0 and μ_b otherwise. Its tangent is not symmetric.
  for (Scalar theta : {0.0, 0.25 * M_PI, 0.6 * M_PI, M_PI, -0.3}) {
    const Vec2 v = 50 * eps * Vec2(std::sin(theta), std::cos(theta));
    const BodyFrameFriction f = body_frame_friction(FrictionLaw::paper, AnisotropicForm::direction, snake, normal,
                                                    eps, v, Vec2(0, 1));
    const Scalar mu_long = std::cos(theta) > 0 ? snake.forward : snake.backward;
    EXPECT_NEAR(f.force[0], -normal * snake.lateral * std::sin(theta), 1e-15);
    EXPECT_NEAR(f.force[1], -normal * mu_long * std::cos(theta), 1e-15);
  }
  const BodyFrameFriction f = body_frame_friction(FrictionLaw::paper, AnisotropicForm::direction, snake, normal, eps,
                                                  Vec2(30 * eps, 20 * eps), Vec2(0, 1));
  EXPECT_GT((f.damping - f.damping.transpose()).norm(), 1e-3 * f.damping.norm());
}

TEST(AnisotropicFriction, PerAxisFormIsSqrt2AtFortyFiveDegrees) {
  // Equal coefficients, 45° to the axis, far above ε: the per-axis resultant is √2 μ N
  // along (−1, −1)/√2; the direction form's is μ N against the velocity.
  const FrictionCoefficients equal{0.7, 0.7, 0.7};
  const Vec2 v = 100 * eps * Vec2(1, 1).normalized();
  const BodyFrameFriction per_axis =
      body_frame_friction(FrictionLaw::paper, AnisotropicForm::per_axis, equal, normal, eps, v, Vec2(0, 1));
  EXPECT_NEAR(per_axis.force.norm(), std::sqrt(2.0) * 0.7 * normal, 1e-15);
  const BodyFrameFriction direction =
      body_frame_friction(FrictionLaw::paper, AnisotropicForm::direction, equal, normal, eps, v, Vec2(0, 1));
  EXPECT_NEAR(direction.force.norm(), 0.7 * normal, 1e-15);
  // The per-axis form depends on the axis even with equal coefficients.
  const RoughPlane plane(equal, eps, NormalPressure::weight, FrictionLaw::paper, AnisotropicForm::per_axis);
  EXPECT_TRUE(plane.body_frame());
}

TEST(AnisotropicFriction, FormsAreTheRodSimulatorsKineticFriction) {
  // Well above ε in both body-frame components, the two forms are the kinetic friction
  // of PyElastica's rod-plane contacts, written out here from their formulas (t the
  // axis, n across it, û = v/|v|, μ_long by the sign of v·t):
  //  - direction = its current kernel (_calculate_contact_forces_rod_plane_with_anisotropic_friction,
  //    behind RodPlaneContactWithAnisotropicFriction and AnisotropicFrictionalPlane):
  //    the unit total slip velocity split on the axes, f = −N [μ_long (û·t) t + μ_lat (û·n) n];
  //  - per_axis = its early anisotropic_friction: each component's sign on its own,
  //    f = −N [μ_long sign(v·t) t + μ_lat sign(v·n) n].
  for (const Vec2& axis : axes())
    for (Scalar angle : {0.3, 1.9, -2.7, 3.0, -1.0}) {
      const Vec2 v = 1000 * eps * Vec2(std::cos(angle), std::sin(angle));  // 0.1 m/s
      const Vec2 t = axis.normalized(), n(t[1], -t[0]), u = v.normalized();
      ASSERT_GT(std::min(std::abs(v.dot(t)), std::abs(v.dot(n))), 2 * eps);  // both components saturated
      const Scalar mu_long = v.dot(t) > 0 ? snake.forward : snake.backward;
      const Vec2 unit_split = -normal * (mu_long * u.dot(t) * t + snake.lateral * u.dot(n) * n);
      const Vec2 signs = -normal * (mu_long * std::copysign(1.0, v.dot(t)) * t +
                                    snake.lateral * std::copysign(1.0, v.dot(n)) * n);
      for (FrictionLaw law : {FrictionLaw::paper, FrictionLaw::smooth}) {
        const Vec2 direction = body_frame_friction(law, AnisotropicForm::direction, snake, normal, eps, v, axis).force;
        const Vec2 per_axis = body_frame_friction(law, AnisotropicForm::per_axis, snake, normal, eps, v, axis).force;
        EXPECT_LT((direction - unit_split).norm(), 1e-12 * normal);
        EXPECT_LT((per_axis - signs).norm(), 1e-12 * normal);
        EXPECT_GT((direction - signs).norm(), 0.1 * normal);  // the two forms differ off the axes
      }
    }
}

TEST(AnisotropicFriction, LongitudinalCoefficientSwitchesSmoothlyOverEpsilon) {
  // Sliding along t: |f| = N μ_f at v·t ≥ ε, N μ_b at v·t ≤ −ε (smooth law: beyond 2ε,
  // where Φ has reached 1), continuous in between.
  const auto along = [&](Scalar s) {
    return body_frame_friction(FrictionLaw::smooth, AnisotropicForm::direction, snake, normal, eps, Vec2(0, s * eps),
                               Vec2(0, 1)).force[1];
  };
  EXPECT_NEAR(along(2.5), -normal * snake.forward, 1e-15);
  EXPECT_NEAR(along(-2.5), normal * snake.backward, 1e-15);
  Scalar previous = along(-3);
  for (Scalar s = -3; s <= 3; s += 1e-3) {  // monotone and without jumps
    const Scalar f = along(s);
    EXPECT_LE(f, previous + 1e-18);
    EXPECT_LT(std::abs(f - previous), 1e-2 * normal);
    previous = f;
  }
}

TEST(AnisotropicFriction, NamedErrors) {
  EXPECT_EQ(parse_anisotropic_form("direction"), AnisotropicForm::direction);
  EXPECT_EQ(parse_anisotropic_form("per_axis"), AnisotropicForm::per_axis);
  EXPECT_THROW(parse_anisotropic_form("rod"), InputError);
  for (const FrictionCoefficients& bad : {FrictionCoefficients{-1, 1, 1}, FrictionCoefficients{1, NAN, 1},
                                          FrictionCoefficients{1, 1, INFINITY}}) {
    try {
      RoughPlane(bad, eps, NormalPressure::weight, FrictionLaw::paper, AnisotropicForm::direction);
      ADD_FAILURE() << "accepted a bad coefficient";
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(bad.forward < 0 ? "forward" : std::isnan(bad.backward) ? "backward" : "lateral"),
                std::string::npos)
          << what;
    }
  }
}
