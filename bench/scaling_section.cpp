// The "scaling" section: B1's cost per step as the mesh is refined along the length, and
// the exponent of its growth with the DOFs.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "b1_run.hpp"
#include "sections.hpp"

namespace bench {
namespace {

/// Slope of the least-squares line through (log x, log y).
double log_log_slope(const std::vector<double>& x, const std::vector<double>& y) {
  double mx = 0, my = 0;
  for (std::size_t k = 0; k < x.size(); ++k) mx += std::log(x[k]), my += std::log(y[k]);
  mx /= x.size();
  my /= y.size();
  double sxy = 0, sxx = 0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    sxy += (std::log(x[k]) - mx) * (std::log(y[k]) - my);
    sxx += (std::log(x[k]) - mx) * (std::log(x[k]) - mx);
  }
  return sxy / sxx;
}

}  // namespace

void scaling_section(Json& json, bool quick, int threads) {
  omp_set_num_threads(threads);
  // B1's loading and step policy; the ramp of the first steps (dt/1000 growing x1.5) is
  // stepped untimed, then 0.1 s (50 steps of 2 ms) is timed.
  const std::vector<Divisions> meshes = quick ? std::vector<Divisions>{{10, 1, 1}, {20, 1, 1}}
                                              : std::vector<Divisions>{{40, 2, 2}, {80, 2, 2}, {160, 2, 2}, {320, 2, 2}};
  const double from = quick ? 0.01 : 0.05, until = quick ? 0.02 : 0.15;
  // Each timed window is short (0.07-0.7 s), and single runs on this VM vary by ±15 %,
  // which moved the fitted exponent between 0.97 and 1.17: the median of 5 trials per
  // mesh is used, the trials taken round-robin over the meshes so that a slow spell of
  // the machine is shared by all of them.
  const int trials = quick ? 1 : 5;
  std::vector<std::vector<RunResult>> runs(meshes.size());
  for (int k = 0; k < trials; ++k)
    for (std::size_t m = 0; m < meshes.size(); ++m) runs[m].push_back(run_b1(meshes[m], until, b1_dt, from));
  std::vector<double> dofs, per_step;
  json.begin_object("scaling");
  json.field("what", "seconds per step of B1 refined along the length (divisions Z x 2 x 2), B1's step policy, "
                     "timed from t = timed_from to t_end after an untimed start; of each mesh's trials, the "
                     "median one is reported");
  json.field("trials", trials);
  json.begin_array("cases");
  for (std::vector<RunResult>& trial_runs : runs) {
    std::sort(trial_runs.begin(), trial_runs.end(),
              [](const RunResult& a, const RunResult& b) { return a.run_seconds < b.run_seconds; });
    const RunResult& r = trial_runs[trial_runs.size() / 2];
    std::vector<double> trial_per_step;
    for (const RunResult& t : trial_runs) trial_per_step.push_back(t.run_seconds / t.steps);
    dofs.push_back(r.dofs);
    per_step.push_back(r.run_seconds / r.steps);
    json.begin_object();
    write_run(json, r);
    json.field("seconds_per_step_trials", trial_per_step);
    json.end_object();
  }
  json.end_array();
  json.field("exponent", log_log_slope(dofs, per_step));
  json.field("exponent_meaning", "least-squares slope of log(seconds per step) against log(DOFs); the target is "
                                 "<= 1.15");
  json.end_object();
}

}  // namespace bench
