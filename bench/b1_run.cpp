// Runs of scenario B1 through Simulation (b1_run.hpp).
#include "b1_run.hpp"

#include <omp.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <memory>
#include <utility>

#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/simulation.hpp"
#include "timing.hpp"

namespace bench {
namespace {

Program table(std::vector<Scalar> t, std::vector<Scalar> v) {
  return std::make_shared<PiecewiseLinear>(std::move(t), std::move(v));
}

RunTimings since(const RunTimings& now, const RunTimings& before) {
  RunTimings d;
  d.total_seconds = now.total_seconds - before.total_seconds;
  d.assembly_seconds = now.assembly_seconds - before.assembly_seconds;
  d.factorization_seconds = now.factorization_seconds - before.factorization_seconds;
  d.solve_seconds = now.solve_seconds - before.solve_seconds;
  d.residual_evaluations = now.residual_evaluations - before.residual_evaluations;
  d.tangent_evaluations = now.tangent_evaluations - before.tangent_evaluations;
  d.factorizations = now.factorizations - before.factorizations;
  d.solves = now.solves - before.solves;
  return d;
}

}  // namespace

RunResult run_b1(const Divisions& d, double t_end, double dt, double timed_from) {
  RunResult out;
  out.mesh = d;
  out.t_end = t_end;
  out.dt = dt;
  out.timed_from = timed_from;
  const auto start = Clock::now();
  const HexMesh mesh = make_beam_mesh(beam_length, beam_width, beam_height, d.nz, d.nx, d.ny);
  DynamicLoads loads;
  loads.gravity = gravity;
  loads.couples = {SectionCouple(mesh, mesh.face_set("tail")), SectionCouple(mesh, mesh.face_set("head"))};
  std::vector<Scalar> t, m_tail, m_head;
  for (int k = 0; k < 200; ++k) {
    t.push_back(2.0 * k / 199);
    m_head.push_back(2e-3 * std::sin(2 * M_PI * t.back() / 0.5));
    m_tail.push_back(-m_head.back());
  }
  loads.couple_programs = {table(t, m_tail), table(t, m_head)};
  SimulationOptions options;
  options.steps.dt_max = dt;
  options.steps.adaptive = false;
  Simulation sim(mesh, StVenantKirchhoff(paper), ElementTechnology::stabilized,
                 FloorSpec{RoughPlane(1.0, 1e-4, NormalPressure::weight)}, loads, options);
  sim.initialize(nullptr, nullptr);
  out.setup_seconds = seconds_since(start);
  out.dofs = sim.model().dofs().num_free();
  out.com_start = sim.snapshot().com;
  const int samples = static_cast<int>(std::lround(t_end / sample_interval));
  auto advance_to = [&](double until) {
    for (int k = static_cast<int>(out.com_samples.size()) + 1; k <= samples && k * sample_interval <= until + 1e-12;
         ++k) {
      sim.advance(k * sample_interval);
      out.com_samples.push_back(sim.snapshot().com);
    }
    sim.advance(until);
  };
  advance_to(timed_from);
  const std::size_t steps_before = sim.steps().size();
  const RunTimings before = sim.timings();
  const auto run_start = Clock::now();
  advance_to(t_end);
  out.run_seconds = seconds_since(run_start);
  out.timings = since(sim.timings(), before);
  out.com_end = sim.snapshot().com;
  out.steps = sim.steps().size() - steps_before;
  out.min_step = std::numeric_limits<double>::infinity();
  for (std::size_t k = steps_before; k < sim.steps().size(); ++k) {
    const StepRecord& s = sim.steps()[k];
    out.iterations += s.iterations;
    out.min_step = std::min(out.min_step, s.dt);
    out.max_step = std::max(out.max_step, s.dt);
  }
  std::cerr << "[bench] B1 " << d.name() << " dt " << dt << " from " << timed_from << " to " << t_end << " s: "
            << out.run_seconds << " s, " << out.steps << " steps, " << out.iterations << " Newton iterations\n";
  return out;
}

void write_run(Json& json, const RunResult& r) {
  json.field("mesh", r.mesh.name()).field("dofs", r.dofs).field("t_end", r.t_end).field("dt", r.dt);
  if (r.timed_from > 0) json.field("timed_from", r.timed_from);
  json.field("threads", omp_get_max_threads());
  json.field("setup_seconds", r.setup_seconds).field("wall_seconds", r.run_seconds);
  json.field("steps", r.steps).field("newton_iterations", r.iterations);
  json.field("iterations_per_step", double(r.iterations) / r.steps);
  json.field("seconds_per_step", r.run_seconds / r.steps);
  json.field("seconds_per_iteration", r.run_seconds / r.iterations);
  json.field("min_step", r.min_step).field("max_step", r.max_step);
  json.field("com_start", r.com_start).field("com_final", r.com_end);
  json.field("com_travel", (r.com_end - r.com_start).norm());
  json.field("com_max_excursion", r.max_excursion());
  const RunTimings& t = r.timings;
  json.begin_object("time_split");
  json.field("assembly_seconds", t.assembly_seconds).field("factorization_seconds", t.factorization_seconds);
  json.field("solve_seconds", t.solve_seconds).field("other_seconds", t.other_seconds());
  json.field("advance_seconds", t.total_seconds);
  json.field("residual_evaluations", t.residual_evaluations).field("tangent_evaluations", t.tangent_evaluations);
  json.field("factorizations", t.factorizations).field("solves", t.solves);
  json.field("evaluations_per_step", double(t.residual_evaluations + t.tangent_evaluations) / r.steps);
  json.field("factorizations_per_step", double(t.factorizations) / r.steps);
  json.end_object();
}

}  // namespace bench
