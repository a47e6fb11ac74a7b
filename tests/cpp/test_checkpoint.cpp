// A checkpoint continues a run exactly: a simulation restored from a state() taken
// between advance() calls ends where the uninterrupted one does, after the same number
// of factorizations (modified Newton's reused tangent is factored again on restore),
// for the three Newmark-family schemes and both normal-pressure modes, and on friction
// fields (the factored tangent's samples are part of the checkpoint); HHT continues from the
// run's own forces F_n, which the checkpoint holds.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>

#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/simulation.hpp"

using namespace elastoslide;

namespace {

struct Case {
  const char* name;
  IntegratorParameters integrator;
  NormalPressure pressure;
};

// μ = 0.6 + 8 X + 4 Z [1/m] (0.58 to 1.02 under the beam), anisotropic: (μ, 1.5 μ, 2 μ).
class LinearField final : public FrictionField {
public:
  explicit LinearField(bool anisotropic) : anisotropic_(anisotropic) {}
  FrictionCoefficients at(Scalar x, Scalar z) const override {
    const Scalar mu = 0.6 + 8 * x + 4 * z;
    return anisotropic_ ? FrictionCoefficients{mu, 1.5 * mu, 2 * mu} : FrictionCoefficients{mu, mu, mu};
  }
  bool anisotropic() const override { return anisotropic_; }

private:
  bool anisotropic_;
};

// The paper's beam (10×2×2) turned by a tail torque 3e-3 sin(2πt/0.05) N·m on the
// rough plane (μ = 1, or `field`; ε = 1e-4 m/s): stick and slip within the first 20 ms.
std::unique_ptr<Simulation> turning_beam(const Case& c, std::shared_ptr<const FrictionField> field = nullptr) {
  const HexMesh mesh = make_beam_mesh(0.1, 0.005, 0.005, 10, 2, 2);
  DynamicLoads loads;
  loads.gravity = 9.81;
  loads.couples = {SectionCouple(mesh, mesh.face_set("tail"))};
  loads.couple_programs = {std::make_shared<Sine>(3e-3, 0.05, 0.0)};
  SimulationOptions options;
  options.integrator = c.integrator;
  RoughPlane plane(1.0, 1e-4, c.pressure);
  if (field) plane.set_field(std::move(field));
  return std::make_unique<Simulation>(mesh, StVenantKirchhoff(ElasticConstants(1.7e8, 0.48, 1.7e3)),
                                      ElementTechnology::stabilized, FloorSpec{plane}, loads, options);
}

Scalar max_abs(const NodeArray& a) { return a.cwiseAbs().maxCoeff(); }

}  // namespace

TEST(Checkpoint, RestoredRunContinuesAsTheUninterruptedOne) {
  int reusing = 0;  // cases in which a factorization served several steps
  for (const Case& c : {Case{"bossak", bossak(), NormalPressure::weight},
                        Case{"trapezoidal", trapezoidal(), NormalPressure::weight},
                        Case{"hht -0.3", hht(-0.3), NormalPressure::reaction},
                        Case{"midpoint", midpoint(), NormalPressure::weight}}) {
    SCOPED_TRACE(c.name);
    const auto whole = turning_beam(c);
    whole->initialize(nullptr, nullptr);
    for (int k = 1; k <= 5; ++k) whole->advance(0.002 * k);
    const SimulationState checkpoint = whole->state();
    ASSERT_GT(checkpoint.factored.step_size, 0);  // a factorization is held for reuse
    const int factorizations_before = whole->timings().factorizations;
    const std::size_t steps_before = whole->steps().size();
    for (int k = 6; k <= 10; ++k) whole->advance(0.002 * k);
    const int factorizations = whole->timings().factorizations - factorizations_before;
    const std::size_t steps = whole->steps().size() - steps_before;
    if (factorizations < static_cast<int>(steps)) ++reusing;  // HHT: 6 in 10 steps

    const auto resumed = turning_beam(c);
    resumed->restore(checkpoint);
    for (int k = 6; k <= 10; ++k) resumed->advance(0.002 * k);
    EXPECT_EQ(resumed->timings().factorizations, factorizations);
    EXPECT_EQ(resumed->steps().size(), steps);
    const Snapshot a = whole->snapshot(), b = resumed->snapshot();
    // Same operations in the same order: equal to round-off (1e-12 relative).
    EXPECT_LE(max_abs(b.displacement - a.displacement), 1e-12 * max_abs(a.displacement));
    EXPECT_LE(max_abs(b.velocity - a.velocity), 1e-12 * max_abs(a.velocity));
    EXPECT_NEAR(b.energy.friction_dissipation, a.energy.friction_dissipation, 1e-12 * a.energy.friction_dissipation);
  }
  EXPECT_GE(reusing, 1);  // so the factor restored mattered
}

TEST(Checkpoint, OnAFrictionFieldTheRestoredFactorIsTheOneTheRunHeld) {
  // Checkpoints every 2 ms up to 18 ms, each continued to 20 ms: equal to round-off (1e-12
  // relative), among them ones whose next step reuses the restored factor outright (no
  // factorization, no rejection: 2 and 1 of 9), made with the samples of an earlier
  // step's start. Restored with other samples (μ = 2 everywhere) they differ by 3e-10
  // relative; with the state's own, not measurably here (the beam moves little between).
  const Case c{"bossak", bossak(), NormalPressure::weight};
  for (const bool anisotropic : {false, true}) {
    SCOPED_TRACE(anisotropic ? "anisotropic" : "isotropic");
    const auto field = std::make_shared<LinearField>(anisotropic);
    const auto whole = turning_beam(c, field);
    whole->initialize(nullptr, nullptr);
    std::vector<SimulationState> checkpoints;
    for (int k = 1; k <= 10; ++k) {
      whole->advance(0.002 * k);
      if (k < 10) checkpoints.push_back(whole->state());
    }
    const Snapshot a = whole->snapshot();
    int reused = 0;
    for (std::size_t j = 0; j < checkpoints.size(); ++j) {
      const SimulationState& checkpoint = checkpoints[j];
      const auto resumed = turning_beam(c, field);
      resumed->restore(checkpoint);
      for (int k = static_cast<int>(j) + 2; k <= 10; ++k) resumed->advance(0.002 * k);  // the same targets
      const StepRecord& first = resumed->steps().front();
      if (checkpoint.factored.step_size > 0 && first.factorizations == 0 && first.rejections == 0) ++reused;
      const Snapshot b = resumed->snapshot();
      EXPECT_LE(max_abs(b.displacement - a.displacement), 1e-12 * max_abs(a.displacement)) << checkpoint.time;
      EXPECT_LE(max_abs(b.velocity - a.velocity), 1e-12 * max_abs(a.velocity)) << checkpoint.time;
    }
    std::cout << "[checkpoint on a friction field] " << (anisotropic ? "anisotropic" : "isotropic") << ": " << reused
              << " of " << checkpoints.size() << " continuations reuse the restored factor at once\n";
    EXPECT_GE(reused, 1);
  }
}

TEST(Checkpoint, MalformedTangentPointIsRejected) {
  const auto sim = turning_beam({"trapezoidal", trapezoidal(), NormalPressure::weight});
  sim->initialize(nullptr, nullptr);
  sim->advance(0.002);
  SimulationState s = sim->state();
  s.factored.u.resize(3);
  const auto other = turning_beam({"trapezoidal", trapezoidal(), NormalPressure::weight});
  EXPECT_THROW(other->restore(s), InputError);
}

TEST(Checkpoint, MalformedForcesAreRejected) {
  const auto sim = turning_beam({"hht -0.3", hht(-0.3), NormalPressure::weight});
  sim->initialize(nullptr, nullptr);
  sim->advance(0.002);
  const SimulationState good = sim->state();
  ASSERT_EQ(good.forces.size(), good.u.size());
  for (const bool wrong_size : {true, false}) {
    SimulationState s = good;
    if (wrong_size) s.friction.resize(3);
    else s.forces[0] = NAN;
    const auto other = turning_beam({"hht -0.3", hht(-0.3), NormalPressure::weight});
    try {
      other->restore(s);
      ADD_FAILURE() << "no error for " << (wrong_size ? "a wrong size" : "a NaN");
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("forces are malformed"), std::string::npos) << e.what();
    }
  }
}
