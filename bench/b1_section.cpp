// The "B1" section, the paper's scenario on the 40 x 2 x 2 mesh with fixed steps, and
// "B1_dt_check": that step against halved ones and a dt-converged reference.
#include <omp.h>

#include <algorithm>
#include <string>
#include <vector>

#include "b1_run.hpp"
#include "elastoslide/model/simulation.hpp"
#include "sections.hpp"

namespace bench {
namespace {

constexpr const char* b1_what =
    "paper beam 0.1 x 0.005 x 0.005 m, SVK E = 1.7e8 Pa, nu = 0.48, rho = 1.7e3, stabilized; RoughPlane(mu = 1, "
    "eps = 1e-4, weight), g = 9.81; M_tail = -M_head = -2e-3 sin(2 pi t / 0.5) N m (follower couples, "
    "PiecewiseLinear, 200 samples on [0, 2]); default SimulationOptions except fixed steps of dt";

/// Largest distance between the sampled CoM histories of two runs of one scenario [m].
double com_history_difference(const RunResult& run, const RunResult& reference) {
  double history = 0;
  for (std::size_t k = 0; k < std::min(run.com_samples.size(), reference.com_samples.size()); ++k)
    history = std::max(history, (run.com_samples[k] - reference.com_samples[k]).norm());
  return history;
}

/// CoM of `run` against `reference`: the history difference relative to the reference's
/// largest excursion, and the final distance relative to the reference's net travel.
void write_com_comparison(Json& json, const RunResult& run, const RunResult& reference) {
  const double history = com_history_difference(run, reference);
  const double final_difference = (run.com_end - reference.com_end).norm();
  const double travel = (reference.com_end - reference.com_start).norm();
  json.field("max_history_difference", history);
  json.field("history_relative_to_max_excursion", history / reference.max_excursion());
  json.field("final_difference", final_difference).field("final_relative_to_travel", final_difference / travel);
}

}  // namespace

void b1_sections(Json& json, bool quick, int threads) {
  omp_set_num_threads(threads);
  const Divisions b1_mesh{40, 2, 2};
  const RunResult b1 = run_b1(b1_mesh, quick ? 0.05 : 2.0, b1_dt);
  json.begin_object("B1");
  json.field("what", b1_what);
  write_run(json, b1);
  json.field("wall_includes", "advance() in 0.01 s chunks with a snapshot after each; setup (model, static "
                              "equilibrium under the weight) is setup_seconds");
  json.field("step_policy", "SimulationOptions defaults (Bossak rho_inf 0.5, modified Newton with "
                            "reuse_contraction " +
                                std::to_string(SimulationOptions{}.newton.reuse_contraction).substr(0, 4) +
                                ") with fixed steps of 2e-3 s; see B1_dt_check and the workloads section (W1: the same with the "
                                "step control)");
  json.field("notes", split_note);
  json.end_object();
  if (quick) return;

  // dt-convergence of the CoM: B1 at halving largest steps against a 8x finer reference.
  const std::vector<double> steps{4e-3, 2e-3, 1e-3, 5e-4};
  const double reference_dt = 2.5e-4;
  std::vector<RunResult> runs;
  for (double dt : steps) runs.push_back(dt == b1_dt ? b1 : run_b1(b1_mesh, 2.0, dt));
  const RunResult reference = run_b1(b1_mesh, 2.0, reference_dt);
  json.begin_object("B1_dt_check");
  json.field("what", "B1 with the fixed step dt halved from 4e-3 to 5e-4 s, each compared with a dt = 2.5e-4 s "
                     "reference run (the dt-converged CoM); everything else as B1");
  json.field("criterion", "history_relative_to_max_excursion <= 0.01: the CoM trajectory, sampled every 0.01 s, "
                          "stays within 1 % of the reference's largest CoM excursion. The final CoM relative to "
                          "the net travel is given too: the opposite couples bend the beam back and forth, the "
                          "net travel is a tenth of the excursion, and that ratio is ill-conditioned.");
  json.field("reference_dt", reference_dt).field("reference_wall_seconds", reference.run_seconds);
  json.field("reference_steps", reference.steps);
  json.field("reference_com_max_excursion", reference.max_excursion());
  json.field("reference_com_travel", (reference.com_end - reference.com_start).norm());
  json.field("b1_dt", b1_dt);
  json.begin_array("runs");
  double largest_within = 0;
  for (const RunResult& r : runs) {
    json.begin_object();
    json.field("dt", r.dt).field("wall_seconds", r.run_seconds).field("steps", r.steps);
    json.field("newton_iterations", r.iterations);
    write_com_comparison(json, r, reference);
    const bool within = com_history_difference(r, reference) <= 0.01 * reference.max_excursion();
    if (within) largest_within = std::max(largest_within, r.dt);
    json.field("within_1_percent", within);
    json.end_object();
  }
  json.end_array();
  json.field("largest_dt_within_1_percent", largest_within);
  json.field("b1_within_1_percent", largest_within >= b1_dt);
  json.end_object();
}

}  // namespace bench
