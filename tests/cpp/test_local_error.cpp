// The local error estimate of the α-family (time/local_error.hpp) against the true local
// error of one step, on a linear oscillator: a floating beam in small free vibration.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>

#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/simulation.hpp"
#include "elastoslide/time/local_error.hpp"

using namespace elastoslide;

namespace {

const HexMesh mesh = make_beam_mesh(0.1, 0.01, 0.01, 4, 1, 1);  // largest extent 0.1 m
constexpr Scalar size = 0.1;

std::unique_ptr<Simulation> beam(const IntegratorParameters& p, Scalar dt) {
  SimulationOptions options;
  options.integrator = p;
  options.steps.adaptive = false;
  options.steps.dt_max = dt;
  options.steps.tolerance = 1;  // the estimate is then StepRecord::error × size
  options.newton.residual_tolerance = 1e-13;
  auto sim = std::make_unique<Simulation>(mesh, StVenantKirchhoff(ElasticConstants(1e7, 0.3, 1e3)),
                                          ElementTechnology::stabilized, std::nullopt, DynamicLoads{}, options);
  // A small (linear) vibration: bending and stretching velocities of 1 cm/s.
  NodeArray v0 = NodeArray::Zero(mesh.num_nodes(), 3);
  for (Index n = 0; n < mesh.num_nodes(); ++n) {
    const Scalar z = mesh.nodes(n, 2) / 0.1 - 0.5;
    v0(n, 0) = 1e-2 * (z * z - 1.0 / 12);
    v0(n, 2) = 1e-2 * z;
  }
  const NodeArray u0 = NodeArray::Zero(mesh.num_nodes(), 3);
  sim->initialize(&u0, &v0);
  return sim;
}

struct OneStep {
  Scalar estimate, truth;
};

// One step of size h from the state the scheme reaches at t0 = 1e-4 s in steps of h (the
// α-shift of its acceleration then belongs to h), against 64 steps of h/64 from that state.
OneStep one_step(const IntegratorParameters& p, Scalar h) {
  const auto warm = beam(p, h);
  warm->advance(1e-4);
  const SimulationState start = warm->state();
  const auto coarse = beam(p, h), fine = beam(p, h / 64);
  coarse->restore(start);
  fine->restore(start);
  coarse->advance(start.time + h);
  fine->advance(start.time + h);
  // In the estimate's norm: the RMS over the body's mass.
  const VecX difference = coarse->free_displacement() - fine->free_displacement();
  VecX work;
  const Scalar truth = mass_rms(coarse->mass(), coarse->model().total_mass(), difference, work);
  return {coarse->steps().back().error * size, truth};
}

}  // namespace

TEST(LocalError, EstimateConvergesAtThirdOrderAndMatchesTheTrueError) {
  struct Case {
    const char* name;
    IntegratorParameters p;
  };
  const Scalar h0 = 5e-6;
  for (const Case& c : {Case{"trapezoidal", trapezoidal()}, Case{"bossak 0.5", bossak(0.5)}, Case{"hht -0.3", hht(-0.3)}}) {
    SCOPED_TRACE(c.name);
    const OneStep a = one_step(c.p, h0 / 2), b = one_step(c.p, h0 / 4), d = one_step(c.p, h0 / 8);
    const Scalar estimate_order = std::log2(b.estimate / d.estimate), true_order = std::log2(b.truth / d.truth);
    std::cout << "[local error, " << c.name << "] estimate/true at h0/2, /4, /8: " << a.estimate / a.truth << ", "
              << b.estimate / b.truth << ", " << d.estimate / d.truth << "; observed orders: estimate "
              << estimate_order << ", true " << true_order << " (c = " << local_error_coefficient(c.p) << ")\n";
    EXPECT_NEAR(estimate_order, 3, 0.2);
    EXPECT_NEAR(true_order, 3, 0.2);
    EXPECT_NEAR(d.estimate / d.truth, 1, 0.2);  // the estimate is the leading term of the error
  }
}
