// The "workloads" section: the motions users run, with the public defaults (workloads.hpp),
// each against a reference run at a 100x tighter tolerance.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "elastoslide/model/simulation.hpp"
#include "peak_rss.hpp"
#include "problem_data.hpp"
#include "sections.hpp"
#include "timing.hpp"
#include "workloads.hpp"

namespace bench {
namespace {

struct WorkloadRun {
  double wall_seconds = 0;        // initialize() and the steps
  double initialize_seconds = 0;  // the gravity preload and a₀, before the first step
  std::size_t steps = 0;
  long long iterations = 0, factorizations = 0, rejections = 0;
  double min_step = 0, max_step = 0;
  std::vector<Vec3> com;          // at k · sample_interval, k = 0 …
  std::vector<double> rotation;   // same instants [rad]
  std::string failure;            // empty if it completed
  double peak_rss_mib = 0;        // the process's peak resident memory during the run
};

/// A workload run longer than this is stopped and reported as not completed, should a run
/// crawl without stalling (stall_watch.hpp stops the tipping floor W9, which held the bench
/// for hours before) [s].
constexpr double workload_wall_budget = 600;

/// Runs `w` among `obstacles` with `options`, sampling the CoM and the rotation every
/// sample_interval.
WorkloadRun run_workload(const workloads::Workload& w, const SimulationOptions& options,
                         const std::vector<ObstacleSpec>& obstacles) {
  WorkloadRun out;
  reset_peak_rss();
  Simulation sim(w.mesh, w.material, ElementTechnology::stabilized,
                 FloorSpec{w.floor}, w.loads, options, obstacles);
  const auto start = Clock::now();
  sim.set_step_callback([&] {
    if (seconds_since(start) > workload_wall_budget)
      throw std::runtime_error("stopped after the bench's wall budget of " + std::to_string(workload_wall_budget) +
                               " s at t = " + std::to_string(sim.time()) + " s");
  });
  sim.initialize(nullptr, nullptr);
  out.initialize_seconds = seconds_since(start);
  auto sample = [&](const Snapshot& s) {
    out.com.push_back(s.com);
    out.rotation.push_back(s.rotation);
  };
  sample(sim.snapshot());
  try {
    // As Simulation.run() outputs (Simulation::advance_to_output).
    const int samples = static_cast<int>(std::lround(w.t_end / sample_interval));
    for (int k = 1; k <= samples; ++k)
      sample(sim.advance_to_output(std::min(k * sample_interval, w.t_end), sample_interval, w.t_end));
  } catch (const std::exception& e) {
    out.failure = e.what();
  }
  out.wall_seconds = seconds_since(start);
  out.steps = sim.steps().size();
  out.min_step = std::numeric_limits<double>::infinity();
  for (const StepRecord& r : sim.steps()) {
    out.iterations += r.iterations;
    out.rejections += r.rejections;
    out.min_step = std::min(out.min_step, r.dt);
    out.max_step = std::max(out.max_step, r.dt);
  }
  out.factorizations = sim.timings().factorizations;
  out.peak_rss_mib = peak_rss_mib();
  return out;
}

/// Largest difference of a run's sampled series from the reference's, relative to the
/// reference's largest excursion from its start; NaN where that excursion is below
/// `floor` (nothing to measure, e.g. the CoM of a point-symmetric spin).
template <class T, class Norm>
double relative_history_difference(const std::vector<T>& run, const std::vector<T>& reference, Norm norm,
                                   double floor) {
  double largest = 0, difference = 0;
  for (std::size_t k = 0; k < reference.size(); ++k) largest = std::max(largest, norm(reference[k] - reference[0]));
  for (std::size_t k = 0; k < std::min(run.size(), reference.size()); ++k)
    difference = std::max(difference, norm(run[k] - reference[k]));
  return largest > floor ? difference / largest : std::numeric_limits<double>::quiet_NaN();
}

/// The least-squares slope of the sampled CoM's Z over the samples at t >= from [m/s].
double mean_speed(const std::vector<Vec3>& com, double from) {
  double n = 0, st = 0, sz = 0, stt = 0, stz = 0;
  for (std::size_t k = 0; k < com.size(); ++k) {
    const double t = k * sample_interval;
    if (t < from - 1e-9) continue;
    n += 1, st += t, sz += com[k][2], stt += t * t, stz += t * com[k][2];
  }
  return n > 1 ? (n * stz - st * sz) / (n * stt - st * st) : std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

void workloads_section(Json& json, bool quick, int threads, const std::vector<std::string>& names, double t_end) {
  omp_set_num_threads(threads);
  json.begin_object("workloads");
  std::ostringstream tolerance;  // as the value reads (std::to_string keeps 6 decimals)
  tolerance << SimulationOptions{}.steps.tolerance;
  json.field("what", "the motions users run, each with the public defaults (SimulationOptions{}: " +
                         std::string("Bossak rho_inf = 0.5, step tolerance ") + tolerance.str() +
                         " of the body size, RMS over its mass, no step cap) against a reference run of the "
                         "same model with a 100x tighter tolerance and Newton to 1e-12");
  json.field("criterion", "com_error: largest CoM distance from the reference's over the run (sampled every 0.01 s) "
                          "relative to the reference's largest CoM excursion; rotation_error: the same for the "
                          "body's rotation about Y (Kabsch fit of the nodes in the plane). Each must be <= 0.01 "
                          "where it applies (null where the reference's excursion is below 1e-6 of the body length, resp. 1e-3 rad). "
                          "A workload whose history hangs on round-off (mean_speed_from given: W10, whose history "
                          "moves by round_off_com_error when its pegs move by 1e-9 of their X) is held instead to "
                          "mean_speed_error: its least-squares CoM speed along Z from mean_speed_from on, relative "
                          "to the reference's (round_off_mean_speed_error: the perturbed run's from the run's).");
  json.begin_array("cases");
  for (const std::string& name : names) {
    workloads::Workload w = workloads::make(name, quick);
    w.t_end = std::min(w.t_end, t_end);
    const SimulationOptions defaults;
    SimulationOptions tight = defaults;
    tight.steps.tolerance = defaults.steps.tolerance / 100;
    tight.newton.residual_tolerance = 1e-12;
    const WorkloadRun run = run_workload(w, defaults, w.obstacles);
    WorkloadRun reference;  // not run when the defaults did not complete: nothing to compare
    if (run.failure.empty()) reference = run_workload(w, tight, w.obstacles);
    else reference.failure = "not run: the run with the defaults did not complete";
    const bool by_mean_speed = w.mean_speed_from >= 0;
    std::cerr << "[bench] " << name << ": " << run.wall_seconds << " s, " << run.steps << " steps (reference "
              << reference.wall_seconds << " s)\n";
    const double com_error = relative_history_difference(
        run.com, reference.com, [](const Vec3& d) { return d.norm(); }, 1e-6 * workloads::length);
    const double rotation_error = relative_history_difference(
        run.rotation, reference.rotation, [](double d) { return std::abs(d); }, 1e-3);
    json.begin_object();
    json.field("name", name).field("what", w.what).field("t_end", w.t_end);
    json.field("mesh", std::to_string(w.mesh.num_elements()) + " elements");
    for (const auto& [key, value] : w.parameters) json.field(key.c_str(), value);
    json.field("completed", run.failure.empty());
    if (!run.failure.empty()) json.field("failure", run.failure);
    json.field("wall_seconds", run.wall_seconds).field("wall_per_simulated_second", run.wall_seconds / w.t_end);
    json.field("steps", run.steps).field("newton_iterations", run.iterations);
    json.field("factorizations", run.factorizations).field("rejections", run.rejections);
    json.field("iterations_per_step", double(run.iterations) / std::max<std::size_t>(run.steps, 1));
    json.field("min_step", run.min_step).field("max_step", run.max_step);
    json.field("initialize_seconds", run.initialize_seconds);
    json.field("seconds_per_step",
               (run.wall_seconds - run.initialize_seconds) / std::max<std::size_t>(run.steps, 1));
    json.field("com_error", com_error).field("rotation_error", rotation_error);
    json.field("peak_rss_mib", run.peak_rss_mib);
    bool within = !(com_error > 0.01) && !(rotation_error > 0.01);
    if (by_mean_speed && run.failure.empty()) {
      const WorkloadRun perturbed = run_workload(w, defaults, w.perturbed_obstacles);
      const double speed = mean_speed(run.com, w.mean_speed_from);
      const double reference_speed = mean_speed(reference.com, w.mean_speed_from);
      const double speed_error = std::abs(speed - reference_speed) / std::abs(reference_speed);
      json.field("mean_speed_from", w.mean_speed_from).field("mean_speed", speed);
      json.field("reference_mean_speed", reference_speed).field("mean_speed_error", speed_error);
      json.field("round_off_mean_speed_error",
                 std::abs(mean_speed(perturbed.com, w.mean_speed_from) - speed) / std::abs(reference_speed));
      json.field("round_off_com_error", relative_history_difference(
                                            perturbed.com, run.com, [](const Vec3& d) { return d.norm(); },
                                            1e-6 * workloads::length));
      within = speed_error <= 0.01;  // NaN (no reference speed) fails
    }
    json.field("within_1_percent", within && run.failure.empty());
    json.field("reference_wall_seconds", reference.wall_seconds).field("reference_steps", reference.steps);
    json.field("reference_completed", reference.failure.empty());
    json.end_object();
  }
  json.end_array().end_object();
}

}  // namespace bench
