#pragma once
// Whole dynamic runs of scenario B1, shared by the B1, scaling and refined-mesh sections.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "elastoslide/model/run_timings.hpp"
#include "json.hpp"
#include "problem_data.hpp"

namespace bench {

// B1's step policy: the default SimulationOptions but fixed steps of 2 ms, the largest
// whose CoM history stays within 1 % of the dt-converged one (B1_dt_check measures it).
constexpr double b1_dt = 2e-3;

struct RunResult {
  Divisions mesh;
  Index dofs = 0;
  double t_end = 0, dt = 0, timed_from = 0, setup_seconds = 0, run_seconds = 0;
  std::size_t steps = 0;
  long long iterations = 0;
  double min_step = 0, max_step = 0;
  RunTimings timings;  // of the timed part
  Vec3 com_start = Vec3::Zero(), com_end = Vec3::Zero();
  std::vector<Vec3> com_samples;  // at k · sample_interval
  double max_excursion() const {
    double m = 0;
    for (const Vec3& c : com_samples) m = std::max(m, (c - com_start).norm());
    return m;
  }
};

/// B1: the paper's beam on the rough plane (μ = 1, ε = 1e-4 m/s, weight), g = 9.81, end
/// couples M_tail = −M_head = −2e-3 sin(2πt/0.5) N·m, default options except fixed steps of
/// `dt` (the per-step cost comparable across meshes and with earlier sessions; the
/// workloads section runs it with the step control).
/// Steps to `timed_from` untimed, then to t_end timed (wall, steps, split of that part);
/// the CoM is sampled every sample_interval throughout.
RunResult run_b1(const Divisions& d, double t_end, double dt, double timed_from = 0);

/// Writes a run's report: mesh, threads, wall time, steps and Newton iterations, the CoM
/// and the time split.
void write_run(Json& json, const RunResult& r);

inline constexpr const char* split_note =
    "time_split is Simulation::timings(): wall time inside advance() in Model::evaluate (assembly, with the "
    "friction terms), in the numeric factorizations and in the solves; other_seconds is the remainder (Newmark "
    "vector work, energies, step control). wall_seconds also counts the snapshots between advance() calls. "
    "Newton is modified Newton (SimulationOptions default): residual_evaluations are the cheap corrections, "
    "tangent_evaluations and factorizations the refreshes of the factored tangent.";

}  // namespace bench
