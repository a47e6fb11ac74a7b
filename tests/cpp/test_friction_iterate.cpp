// Newton's friction iterates (contact/friction_iterate.hpp): at a drag that satisfies the
// paper's law (3.5) the condensed linearization is the law's own force and tangent (for
// any augmentation r); with r = 1/c it is the law whatever the drag; for a fixed velocity
// the iterates' own Newton update converges to the law from any drag; and a soft gait
// solved with and without the iterates takes the same path.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "elastoslide/contact/friction_iterate.hpp"
#include "elastoslide/contact/rough_plane.hpp"
#include "elastoslide/loads/moment_field.hpp"
#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/simulation.hpp"

using namespace elastoslide;

namespace {

constexpr Scalar eps = 1e-4, bound = 3e-4;  // ε [m/s], μN [N]
constexpr Scalar c = eps / bound;            // the law's compliance [m/(N·s)]

// Inside the regularization, beyond it and far beyond, oblique (not on |v| = ε, where
// the law's derivative is not defined).
std::vector<Vec2> velocities() {
  std::vector<Vec2> v;
  for (Scalar speed : {0.3 * eps, 0.99 * eps, 1.01 * eps, 3 * eps, 40 * eps})
    for (Scalar angle : {0.3, 2.0, -2.7}) v.push_back(speed * Vec2(std::cos(angle), std::sin(angle)));
  return v;
}

Vec2 law_drag(const Vec2& v) { return bound * regularized_direction(FrictionLaw::paper, v, eps).value; }
Mat2 law_damping(const Vec2& v) { return bound * regularized_direction(FrictionLaw::paper, v, eps).derivative; }

}  // namespace

TEST(FrictionIterate, AtTheLawsDragItIsTheLawsForceAndTangent) {
  for (Scalar r : {1e-3 / c, 0.1 / c, 1 / c})
    for (const Vec2& v : velocities()) {
      const FrictionIterate it = friction_iterate(bound, eps, r, law_drag(v), v);
      EXPECT_LE((it.drag - law_drag(v)).norm(), 1e-12 * bound) << "r c = " << r * c << ", |v|/ε = " << v.norm() / eps;
      EXPECT_LE(it.defect.norm(), 1e-12 * bound);
      EXPECT_LE((it.damping - law_damping(v)).norm(), 1e-10 * law_damping(v).norm());
    }
}

TEST(FrictionIterate, AugmentationOneOverCIsThePrimalLaw) {
  // r = 1/c makes z = v/c: the drag and damping no longer depend on λ.
  const std::vector<Vec2> drags{Vec2::Zero(), Vec2(0.5 * bound, -0.2 * bound), Vec2(-2 * bound, 3 * bound)};
  for (const Vec2& lambda : drags)
    for (const Vec2& v : velocities()) {
      const FrictionIterate it = friction_iterate(bound, eps, 1 / c, lambda, v);
      EXPECT_LE((it.drag - law_drag(v)).norm(), 1e-12 * bound);
      EXPECT_LE((it.damping - law_damping(v)).norm(), 1e-10 * law_damping(v).norm());
    }
}

TEST(FrictionIterate, LocalNewtonConvergesToTheLaw) {
  // At a fixed velocity, the iterates' update λ ← λ − A⁻¹C is Newton on C(λ) = 0: from
  // rest, from the opposite slip and from outside the disk it ends at the law's drag.
  const std::vector<Vec2> starts{Vec2::Zero(), Vec2(-bound, 0), Vec2(2 * bound, 2 * bound)};
  for (Scalar r : {1e-3 / c, 0.1 / c})
    for (const Vec2& v : velocities())
      for (Vec2 lambda : starts) {
        int k = 0;
        for (; k < 30 && (lambda - law_drag(v)).norm() > 1e-13 * bound; ++k)
          lambda -= friction_iterate(bound, eps, r, lambda, v).defect;
        EXPECT_LE((lambda - law_drag(v)).norm(), 1e-13 * bound)
            << "r c = " << r * c << ", v/ε = " << v.transpose() / eps << ", after " << k;
      }
}

TEST(FrictionIterate, SoftGaitTakesTheSamePathWithAndWithoutThem) {
  // The W5 soft gait (Neo-Hookean E = 1e5 Pa, a muscle wave of amplitude 0.5·2πEI/l),
  // 20×2×2, 0.1 s in fixed 1 ms steps with Newton to 1e-12: the friction iterates change
  // Newton's path, not its answer.
  const Scalar L = 0.1, B = 0.005, E = 1e5;
  const HexMesh mesh = make_beam_mesh(L, B, B, 20, 2, 2);
  DynamicLoads loads;
  loads.gravity = 9.81;
  const Scalar I = B * B * B * B / 12;
  const Program envelope = std::make_shared<PiecewiseLinear>(std::vector<Scalar>{0, 0.05}, std::vector<Scalar>{0, 1});
  loads.active_moments = {ActiveMoment(mesh, std::make_shared<TravellingWave>(0.5 * 2 * M_PI * E * I / L, 0.1, 0.1, 0.0, envelope))};
  std::vector<NodeArray> ends;
  for (bool iterates : {true, false}) {
    SimulationOptions o;
    o.steps.adaptive = false;
    o.steps.dt_max = 1e-3;
    o.newton.residual_tolerance = 1e-12;
    o.friction_iterates = iterates;
    Simulation sim(mesh, NeoHookean(ElasticConstants(E, 0.48, 1.7e3)), ElementTechnology::stabilized,
                   FloorSpec{RoughPlane(1.0, eps, NormalPressure::weight)}, loads, o);
    sim.initialize(nullptr, nullptr);
    sim.advance(0.1);
    ends.push_back(sim.snapshot().displacement);
  }
  const Scalar size = ends[1].cwiseAbs().maxCoeff();
  EXPECT_GT(size, 1e-4);  // it moved: 0.1 mm and more
  // Newton's 1e-12 of the force scale leaves ~1e-12 of the displacement (measured 3e-13).
  EXPECT_LE((ends[0] - ends[1]).cwiseAbs().maxCoeff(), 1e-10 * size);
}
