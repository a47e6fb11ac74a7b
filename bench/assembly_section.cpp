// The "assembly" and "cholmod" sections on the clamped beam: Model::evaluate (residual +
// tangent, and the residual alone) at 1 and 2 threads, then CHOLMOD and the band Cholesky
// on the tangent it assembled, which is symmetric positive definite with the clamp.
#include <omp.h>

#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/model.hpp"
#include "elastoslide/solver/band_cholesky_solver.hpp"
#include "elastoslide/solver/cholmod_solver.hpp"
#include "machine.hpp"
#include "peak_rss.hpp"
#include "problem_data.hpp"
#include "sections.hpp"
#include "timing.hpp"

namespace bench {
namespace {

struct AssemblyResult {
  Divisions mesh;
  Index elements = 0, dofs = 0, nonzeros = 0;
  double setup_seconds = 0;
  std::vector<int> threads;
  std::vector<Timing> timings;           // per thread count
  std::vector<Timing> residual_timings;  // the residual alone (Newton's other evaluations), per thread count
  double peak_rss_mib = -1;              // of model, assembly and CHOLMOD factorization together
};

struct CholmodResult {
  Divisions mesh;
  Index dofs = 0, nonzeros = 0, factor_nonzeros = 0;
  double analyze_seconds = 0, relative_residual = 0;
  Timing factorize, solve;
  // The band Cholesky on the same matrix, and which of the two AutomaticSolver takes.
  Index bandwidth = 0;
  double cholmod_flops = 0, band_flops = 0, band_relative_residual = 0;
  Timing band_factorize, band_solve;
  std::string automatic_choice;
};

void assemble_and_factor(const Divisions& d, int max_threads, double budget, AssemblyResult& asm_out,
                         CholmodResult& chol_out) {
  reset_peak_rss();
  auto start = Clock::now();
  HexMesh mesh = make_beam_mesh(beam_length, beam_width, beam_height, d.nz, d.nx, d.ny);
  const std::vector<NodeComponent> clamped = node_components(mesh.node_set("tail"), {0, 1, 2});
  const Model model(std::move(mesh), StVenantKirchhoff(paper), ElementTechnology::stabilized, clamped, {});
  asm_out.setup_seconds = seconds_since(start);
  const NodeArray u = NodeArray::Zero(model.mesh().num_nodes(), 3);
  const LoadState loads;
  SparseMatrix tangent = model.assembler().pattern();
  VecX residual;
  asm_out.mesh = chol_out.mesh = d;
  asm_out.elements = model.mesh().num_elements();
  asm_out.dofs = chol_out.dofs = model.dofs().num_free();
  asm_out.nonzeros = chol_out.nonzeros = static_cast<Index>(tangent.nonZeros());
  for (int t = 1; t <= max_threads; ++t) {
    omp_set_num_threads(t);
    asm_out.threads.push_back(t);
    asm_out.timings.push_back(time_repeated(5, 500, budget, [&] {
      const Evaluation ev = model.evaluate(u, loads, residual, &tangent);
      if (!ev.admissible()) throw std::runtime_error("assembly benchmark: inadmissible state");
    }));
    asm_out.residual_timings.push_back(time_repeated(5, 2000, budget, [&] {
      if (!model.evaluate(u, loads, residual, nullptr).admissible())
        throw std::runtime_error("assembly benchmark: inadmissible state");
    }));
  }
  std::cerr << "[bench] assembly " << d.name() << " (" << asm_out.dofs << " dofs): " << asm_out.timings.front().median
            << " s (1 thread), " << asm_out.timings.back().median << " s (" << max_threads << ")\n";

  // The tangent at zero displacement with the tail clamped: the SPD stiffness.
  CholmodSolver solver;
  start = Clock::now();
  solver.analyze(tangent);
  chol_out.analyze_seconds = seconds_since(start);
  chol_out.factorize = time_repeated(3, 200, budget, [&] { solver.factorize(tangent); });
  chol_out.factor_nonzeros = solver.factor_nonzeros();
  const VecX b = VecX::Ones(asm_out.dofs);
  VecX x;
  chol_out.solve = time_repeated(10, 2000, budget, [&] { solver.solve(b, x); });
  chol_out.relative_residual = (tangent * x - b).norm() / b.norm();
  chol_out.cholmod_flops = solver.flops();
  asm_out.peak_rss_mib = peak_rss_mib();

  BandCholeskySolver band;
  band.analyze(tangent);
  chol_out.bandwidth = band.bandwidth();
  chol_out.band_flops = BandCholeskySolver::cholesky_flops(asm_out.dofs, band.bandwidth());
  chol_out.band_factorize = time_repeated(3, 200, budget, [&] { band.factorize(tangent); });
  chol_out.band_solve = time_repeated(10, 2000, budget, [&] { band.solve(b, x); });
  chol_out.band_relative_residual = (tangent * x - b).norm() / b.norm();
  AutomaticSolver automatic;
  automatic.factorize(tangent);
  chol_out.automatic_choice = automatic.name();
  std::cerr << "[bench] cholmod " << d.name() << ": analyze " << chol_out.analyze_seconds << " s, factorize "
            << chol_out.factorize.median << " s, solve " << chol_out.solve.median << " s, nnz(L) "
            << chol_out.factor_nonzeros << "\n";
}

}  // namespace

void assembly_and_cholmod_sections(Json& json, bool quick) {
  std::vector<AssemblyResult> assembly;
  std::vector<CholmodResult> cholmod;
  const std::vector<Divisions> meshes = quick ? std::vector<Divisions>{{10, 1, 1}, {20, 2, 2}}
                                              : std::vector<Divisions>{{40, 2, 2}, {80, 4, 4}, {160, 8, 8}, {320, 8, 8}};
  const double budget = quick ? 0.01 : 0.25;  // [s] of timed calls per measurement, at least
  for (const Divisions& d : meshes) {
    assembly.emplace_back();
    cholmod.emplace_back();
    assemble_and_factor(d, 2, budget, assembly.back(), cholmod.back());
  }
  json.begin_object("assembly");
  json.field("what", "Model::evaluate: residual + tangent (residual_*: the residual alone), stabilized element, "
                     "St. Venant-Kirchhoff, paper data, beam 0.1 x 0.005 x 0.005 m clamped at the tail, zero "
                     "displacement");
  json.field("statistic", "median (and best) after one warm-up, of at least 5 calls and at least 0.25 s "
                          "(0.01 s with --quick), at most 500 calls");
  // Below this element count the Assembler runs one thread whatever the OpenMP setting.
  json.field("assembler_parallel_threshold", static_cast<int>(Assembler::parallel_threshold));
  json.field("peak_rss", "peak_rss_mib: the process's peak resident set size [MiB] over a case (model, assembly "
                         "and the CHOLMOD section's factorizations of its tangent), the peak reset before it");
  json.begin_array("cases");
  for (const AssemblyResult& a : assembly) {
    json.begin_object();
    json.field("mesh", a.mesh.name()).field("elements", a.elements).field("dofs", a.dofs);
    json.field("nonzeros", a.nonzeros).field("model_setup_seconds", a.setup_seconds);
    json.field("assembler_parallel", a.elements >= Assembler::parallel_threshold);
    json.begin_array("timings");
    for (std::size_t k = 0; k < a.threads.size(); ++k) {
      const Timing& t = a.timings[k];
      json.begin_object().field("threads", a.threads[k]).field("seconds", t.median).field("best_seconds", t.best);
      json.field("repetitions", t.repetitions).field("elements_per_s", a.elements / t.median);
      json.field("residual_seconds", a.residual_timings[k].median).field("residual_best_seconds", a.residual_timings[k].best);
      json.end_object();
    }
    json.end_array();
    json.field("speedup", a.timings.front().median / a.timings.back().median);
    json.field("peak_rss_mib", a.peak_rss_mib);
    json.end_object();
  }
  json.end_array().end_object();

  json.begin_object("cholmod");
  json.field("what", "CholmodSolver on the assembly section's tangents (SPD): analyze once, numeric factorization "
                     "with the symbolic analysis reused, solve with one right-hand side; band_*: BandCholeskySolver "
                     "(LAPACK dpbtrf in the DOF order) on the same matrix; flops: sum of squared factor column "
                     "counts of each; automatic_choice: the one AutomaticSolver (linear_solver = auto) takes");
  json.field("statistic", "median (and best) after one warm-up, of at least 3 factorizations / 10 solves and at "
                          "least 0.25 s (0.01 s with --quick); analyze: one call");
  json.field("blas_threads", blas_threads());
  json.begin_array("cases");
  for (const CholmodResult& c : cholmod) {
    json.begin_object();
    json.field("mesh", c.mesh.name()).field("dofs", c.dofs).field("nonzeros", c.nonzeros);
    json.field("analyze_seconds", c.analyze_seconds).field("factorize_seconds", c.factorize.median);
    json.field("factorize_best_seconds", c.factorize.best).field("factorize_repetitions", c.factorize.repetitions);
    json.field("solve_seconds", c.solve.median).field("solve_best_seconds", c.solve.best);
    json.field("solve_repetitions", c.solve.repetitions);
    json.field("factor_nonzeros", c.factor_nonzeros).field("fill_ratio", double(c.factor_nonzeros) / c.nonzeros);
    json.field("solve_relative_residual", c.relative_residual);
    json.field("flops", c.cholmod_flops).field("bandwidth", c.bandwidth).field("band_flops", c.band_flops);
    json.field("band_factorize_seconds", c.band_factorize.median)
        .field("band_factorize_best_seconds", c.band_factorize.best);
    json.field("band_solve_seconds", c.band_solve.median).field("band_solve_best_seconds", c.band_solve.best);
    json.field("band_solve_relative_residual", c.band_relative_residual);
    json.field("automatic_choice", c.automatic_choice);
    json.end_object();
  }
  json.end_array().end_object();
}

}  // namespace bench
