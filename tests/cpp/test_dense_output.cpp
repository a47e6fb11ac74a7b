// Output within a step (Simulation::advance_over, snapshot_at): the interpolant takes the
// step's own states at its ends, is exact on free fall (a parabola) where linear
// interpolation is not, survives a checkpoint, and refuses times outside the last step.
// advance_to_output lands on outputs sparser than the step and interpolates denser ones,
// which then leave the steps as they would be without outputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <vector>

#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/simulation.hpp"

using namespace elastoslide;

namespace {

Scalar max_abs(const NodeArray& a) { return a.cwiseAbs().maxCoeff(); }

// The paper's beam (10×2×2) turned by a tail torque 3e-3 sin(2πt/0.05) N·m on the rough
// plane (μ = 1, ε = 1e-4 m/s): stick and slip within the first 20 ms.
std::unique_ptr<Simulation> turning_beam() {
  const HexMesh mesh = make_beam_mesh(0.1, 0.005, 0.005, 10, 2, 2);
  DynamicLoads loads;
  loads.gravity = 9.81;
  loads.couples = {SectionCouple(mesh, mesh.face_set("tail"))};
  loads.couple_programs = {std::make_shared<Sine>(3e-3, 0.05, 0.0)};
  return std::make_unique<Simulation>(mesh, StVenantKirchhoff(ElasticConstants(1.7e8, 0.48, 1.7e3)),
                                      ElementTechnology::stabilized, FloorSpec{RoughPlane(1.0, 1e-4, NormalPressure::weight)}, loads,
                                      SimulationOptions{});
}

// A floating beam thrown under gravity: free fall, u(t) = v0 t − ½ g t² e_Y, which every
// scheme of the α-family integrates exactly (constant acceleration).
std::unique_ptr<Simulation> thrown_beam(const Vec3& v0) {
  const HexMesh mesh = make_beam_mesh(0.1, 0.01, 0.01, 4, 1, 1);
  DynamicLoads loads;
  loads.gravity = 9.81;
  auto sim = std::make_unique<Simulation>(mesh, StVenantKirchhoff(ElasticConstants(1e7, 0.3, 1e3)),
                                          ElementTechnology::stabilized, std::nullopt, loads, SimulationOptions{});
  const NodeArray u0 = NodeArray::Zero(mesh.num_nodes(), 3);
  const NodeArray v = v0.transpose().replicate(mesh.num_nodes(), 1);
  sim->initialize(&u0, &v);
  return sim;
}

void expect_same_state(const Snapshot& a, const Snapshot& b, Scalar rel) {
  EXPECT_LE(max_abs(a.displacement - b.displacement), rel * max_abs(b.displacement));
  EXPECT_LE(max_abs(a.velocity - b.velocity), rel * max_abs(b.velocity));
  EXPECT_LE((a.friction_traction - b.friction_traction).cwiseAbs().maxCoeff(),
            rel * b.friction_traction.cwiseAbs().maxCoeff());
  EXPECT_LE((a.normal_force - b.normal_force).cwiseAbs().maxCoeff(), rel * b.normal_force.cwiseAbs().maxCoeff());
  EXPECT_NEAR(a.energy.friction_dissipation, b.energy.friction_dissipation, rel * b.energy.friction_dissipation);
  EXPECT_NEAR(a.rotation, b.rotation, rel * std::abs(b.rotation) + 1e-300);
}

}  // namespace

TEST(DenseOutput, AtTheEndsOfTheStepItIsTheStepsStates) {
  const auto sim = turning_beam();
  sim->initialize(nullptr, nullptr);
  std::vector<Snapshot> states;  // after each accepted step
  sim->set_step_callback([&] { states.push_back(sim->snapshot()); });
  sim->advance_over(0.0123);
  ASSERT_GE(states.size(), 3u);
  EXPECT_GE(sim->time(), 0.0123);
  EXPECT_LT(sim->time() - sim->steps().back().dt, 0.0123);  // the last step covers the time
  const Snapshot& start = states[states.size() - 2];
  expect_same_state(sim->snapshot_at(start.time), start, 1e-14);
  expect_same_state(sim->snapshot_at(sim->time()), states.back(), 0);
  const Snapshot mid = sim->snapshot_at(0.0123);
  EXPECT_EQ(mid.time, 0.0123);
  // In between: between the ends, for the energy account (linear) exactly.
  const Scalar th = (0.0123 - start.time) / sim->steps().back().dt;
  EXPECT_NEAR(mid.energy.friction_dissipation,
              (1 - th) * start.energy.friction_dissipation + th * states.back().energy.friction_dissipation, 1e-15);
}

TEST(DenseOutput, ItIsExactOnFreeFall) {
  // The cubic Hermite interpolant of the step's end displacements and velocities holds a
  // parabola exactly; linear interpolation would be off by g h²/8 at the middle (1.2e-6 m
  // for a 1 ms step).
  const Vec3 v0(0.1, 0.2, -0.05), g(0, -9.81, 0);
  const auto sim = thrown_beam(v0);
  const Scalar t = 0.0123;
  sim->advance_over(t);
  const Scalar h = sim->steps().back().dt;
  ASSERT_GT(t - (sim->time() - h), 0.2 * h);  // well inside the step
  ASSERT_LT(sim->time() - t, 0.8 * h);
  const Snapshot s = sim->snapshot_at(t);
  const Vec3 u = v0 * t + 0.5 * g * t * t, v = v0 + g * t;
  for (Index n = 0; n < s.displacement.rows(); ++n) {
    EXPECT_LE((s.displacement.row(n).transpose() - u).norm(), 1e-12 * u.norm()) << n;
    EXPECT_LE((s.velocity.row(n).transpose() - v).norm(), 1e-12 * v.norm()) << n;
  }
  std::cout << "[dense output] free fall: step [" << sim->time() - h << ", " << sim->time() << "] s, output at " << t
            << " s\n";
}

TEST(DenseOutput, ACheckpointKeepsTheStepForOutput) {
  const auto whole = turning_beam();
  whole->initialize(nullptr, nullptr);
  whole->advance_over(0.0123);
  const SimulationState checkpoint = whole->state();
  const auto resumed = turning_beam();
  resumed->restore(checkpoint);
  expect_same_state(resumed->snapshot_at(0.0123), whole->snapshot_at(0.0123), 1e-14);
}

TEST(DenseOutput, OutsideTheLastStepIsAnInputError) {
  const auto sim = turning_beam();
  sim->initialize(nullptr, nullptr);
  EXPECT_EQ(sim->snapshot_at(0).time, 0);                // the state itself
  EXPECT_THROW(sim->snapshot_at(1e-3), InputError);      // no step taken yet
  sim->advance_over(0.005);
  const Scalar start = sim->time() - sim->steps().back().dt;
  EXPECT_THROW(sim->snapshot_at(start - 1e-6), InputError);
  EXPECT_THROW(sim->snapshot_at(sim->time() + 1e-6), InputError);
  EXPECT_THROW(sim->snapshot_at(NAN), InputError);
}

TEST(DenseOutput, OutputsDenserThanTheStepDoNotChangeTheSteps) {
  // The turning beam to 0.02 s: without outputs, and with an output every 0.1 ms (its
  // steps are ~1 ms, so landing would cap each at 0.1 ms). The dense series must take the
  // very same steps and end in the same state, and each output must be the state at its
  // time (the step covering it).
  const Scalar end = 0.02, interval = 1e-4;
  const auto free = turning_beam();
  free->initialize(nullptr, nullptr);
  free->advance(end);
  const auto dense = turning_beam();
  dense->initialize(nullptr, nullptr);
  for (int k = 1; k <= 200; ++k) {
    const Scalar t = std::min(k * interval, end);
    const Snapshot s = dense->advance_to_output(t, interval, end);
    ASSERT_EQ(s.time, t);
    ASSERT_LE(t, dense->time());
    ASSERT_GE(t, dense->time() - dense->steps().back().dt - 1e-15);
  }
  ASSERT_GT(free->steps().size(), 5u);
  ASSERT_EQ(dense->steps().size(), free->steps().size());
  for (std::size_t k = 0; k < free->steps().size(); ++k) EXPECT_EQ(dense->steps()[k].dt, free->steps()[k].dt) << k;
  expect_same_state(dense->snapshot(), free->snapshot(), 0);
}

TEST(DenseOutput, OutputsSparserThanTheStepAreLandedOn) {
  // Every 5 ms against ~1 ms steps: each output is a step's end.
  const Scalar end = 0.02, interval = 5e-3;
  const auto sim = turning_beam();
  sim->initialize(nullptr, nullptr);
  for (int k = 1; k <= 4; ++k) {
    const Snapshot s = sim->advance_to_output(k * interval, interval, end);
    EXPECT_EQ(s.time, k * interval);
    EXPECT_NEAR(sim->time(), k * interval, 1e-15);
  }
  EXPECT_THROW(sim->advance_to_output(0.025, 0, end), InputError);
}
