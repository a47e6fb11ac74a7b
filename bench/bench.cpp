// elastoslide_bench: timings of the element kernel, global assembly, CHOLMOD and whole
// dynamic runs, printed as one JSON object on stdout (progress goes to stderr).
//
//   elastoslide_bench [--quick] [--out FILE] [--only SECTION[,SECTION...]] [--workloads W1,...] [--t-end T]
//
// --quick: tiny sizes and short runs (the test suite's smoke run); --out: also write the
// JSON to FILE; --only: run only the named sections; --workloads: only these workloads;
// --t-end: each workload for at most T seconds. Plain std::chrono wall-clock timing. See bench/README.md.
#include <dlfcn.h>
#include <omp.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "elastoslide/build_info.hpp"
#include "elastoslide/control/bspline_basis.hpp"
#include "elastoslide/control/control_problem.hpp"
#include "elastoslide/element/hex8_kernel.hpp"
#include "elastoslide/material/material.hpp"
#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/model.hpp"
#include "elastoslide/model/simulation.hpp"
#include "elastoslide/solver/band_cholesky_solver.hpp"
#include "elastoslide/solver/cholmod_solver.hpp"
#include "distorted_element.hpp"
#include "workloads.hpp"

using namespace elastoslide;

namespace {

// ---------------------------------------------------------------------------------------
// Timing helpers

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Makes the compiler assume `value` is read and modified here: defeats hoisting a
/// loop-invariant kernel call out of the timing loop and dead-code elimination.
template <class T>
void escape(T& value) {
  asm volatile("" : : "r"(&value) : "memory");
}

/// Peak resident set size of this process [MiB] since the last reset_peak_rss() (VmHWM of
/// /proc/self/status), or -1 if unknown.
double peak_rss_mib() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024;  // "VmHWM:  123456 kB"
  return -1;
}

/// Restarts the peak of peak_rss_mib() from the current RSS (Linux ≥ 4.0: clear_refs "5").
void reset_peak_rss() { std::ofstream("/proc/self/clear_refs") << "5"; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/// Median and minimum wall time of repeated calls of fn(), after an untimed warm-up call
/// and a call that sizes the sample: at least `min_reps` calls and at least `budget`
/// seconds in all, at most `max_reps` calls (short calls are repeated more, so that a
/// burst of noise on the machine does not decide the median).
struct Timing {
  double median = 0, best = 0;
  int repetitions = 0;
};

template <class Fn>
Timing time_repeated(int min_reps, int max_reps, double budget, Fn&& fn) {
  fn();  // warm-up: first-call allocations (e.g. CHOLMOD's factor), caches, thread pool
  auto start = Clock::now();
  fn();
  const double first = seconds_since(start);  // sizes the sample
  const int reps = std::clamp(static_cast<int>(budget / std::max(first, 1e-9)), min_reps, max_reps);
  std::vector<double> t;
  for (int k = 0; k < reps; ++k) {
    start = Clock::now();
    fn();
    t.push_back(seconds_since(start));
  }
  return {median(t), *std::min_element(t.begin(), t.end()), reps};
}

// ---------------------------------------------------------------------------------------
// A minimal JSON writer: pretty-printed objects, inline number arrays, escaped strings,
// non-finite numbers as null.

class Json {
public:
  Json& begin_object(const char* key = nullptr) { return open(key, '{'); }
  Json& end_object() { return close('}'); }
  Json& begin_array(const char* key = nullptr) { return open(key, '['); }
  Json& end_array() { return close(']'); }

  Json& field(const char* key, double v) { return raw(key, number(v)); }
  Json& field(const char* key, long long v) { return raw(key, std::to_string(v)); }
  Json& field(const char* key, int v) { return field(key, static_cast<long long>(v)); }
  Json& field(const char* key, std::size_t v) { return field(key, static_cast<long long>(v)); }
  Json& field(const char* key, bool v) { return raw(key, v ? "true" : "false"); }
  Json& field(const char* key, const std::string& v) { return raw(key, quote(v)); }
  Json& field(const char* key, const char* v) { return raw(key, quote(v)); }
  Json& field(const char* key, const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t k = 0; k < v.size(); ++k) s += (k ? ", " : "") + number(v[k]);
    return raw(key, s + "]");
  }
  Json& field(const char* key, const Vec3& v) { return field(key, std::vector<double>{v[0], v[1], v[2]}); }

  std::string str() const { return out_ + "\n"; }

private:
  static std::string number(double v) {
    if (!std::isfinite(v)) return "null";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
  }
  static std::string quote(const std::string& s) {
    std::string q = "\"";
    for (unsigned char c : s) {
      switch (c) {
        case '"': q += "\\\""; break;
        case '\\': q += "\\\\"; break;
        case '\n': q += "\\n"; break;
        case '\r': q += "\\r"; break;
        case '\t': q += "\\t"; break;
        default:
          if (c < 0x20) {
            char buf[8];
            std::snprintf(buf, sizeof buf, "\\u%04x", c);
            q += buf;
          } else {
            q += static_cast<char>(c);
          }
      }
    }
    return q + "\"";
  }
  void item(const char* key) {
    if (!first_.empty()) {
      if (!first_.back()) out_ += ",";
      first_.back() = false;
      out_ += "\n" + std::string(2 * first_.size(), ' ');
    }
    if (key) out_ += quote(key) + ": ";
  }
  Json& raw(const char* key, const std::string& text) {
    item(key);
    out_ += text;
    return *this;
  }
  Json& open(const char* key, char bracket) {
    item(key);
    out_ += bracket;
    first_.push_back(true);
    return *this;
  }
  Json& close(char bracket) {
    const bool empty = first_.back();
    first_.pop_back();
    if (!empty) out_ += "\n" + std::string(2 * first_.size(), ' ');
    out_ += bracket;
    return *this;
  }

  std::string out_;
  std::vector<bool> first_;  // per open container: no item written yet
};

// ---------------------------------------------------------------------------------------
// Problem data

const ElasticConstants paper(1.7e8, 0.48, 1.7e3);  // the paper's E [Pa], ν, ρ [kg/m³]
constexpr Scalar beam_length = 0.1, beam_width = 0.005, beam_height = 0.005;  // [m]
constexpr Scalar gravity = 9.81;

struct Divisions {
  Index nz, nx, ny;  // along Z, X, Y
  std::string name() const { return std::to_string(nz) + "x" + std::to_string(nx) + "x" + std::to_string(ny); }
};

// ---------------------------------------------------------------------------------------
// 1. Kernel throughput

// Flops of one integration point with the tangent (hex8_detail::add_points), counted
// from the code (1 FMA = 2 flops; transcendental calls not counted):
//   H = uᵀ∇N            3×3 entries × 8 FMA                     72 FMA    144
//   F = I + H, det F    3 adds; cofactor expansion 9 mul + 5 add              17
//   E = ½(H + Hᵀ + HᵀH) HᵀH 27 FMA; 2×9 adds; 9 mul                         81
//   energy              energy += w·W                                         2
//   P = w F S           9 mul; 27 FMA                                        63
//   f_a = ∇N Pᵀ         8×3 entries × 3 FMA                     72 FMA    144
//   force += f_a        24 adds                                              24
//   Bᵀ (24×6)           24 rows × (3 mul + 3 × (2 mul + 1 add))             288
//   w ℂ                 36 mul                                               36
//   (ℂB)ᵀ = Bᵀ(wℂ)      24×6 entries × 6 FMA                   864 FMA   1728
//   K += Bᵀ(ℂB), upper  48 slabs (8 rows × 1 column) × 6 FMA × 8 rows   2304 FMA   4608
//   geometric, upper    w S 9; ∇N(wS) 72 FMA; 36 dots of 3 (5 flops); 36×3 adds  441
//   sum, material-independent                                          7576
// plus the law's response() with ℂ (S, W and the tangent):
//   St. Venant–Kirchhoff: S = λ tr E I + 2μE and ℂ diagonal 19, W 24        43
//   Neo-Hookean: one det C − 1 47; C⁻¹ (2E + I, cofactor inverse) 54;
//                S = μC⁻¹(2E) + λ ln J C⁻¹ 91; μ − λ ln J 2; ℂ 21 entries × 7 147;
//                W 9; the ½ of ln J 1 (log1p itself not counted)            351
// Per element: plain 8 points; stabilized 9 points (the mean-strain point once, with
// S − φS_s and ℂ − φℂ_s: 18 + 72 + 3 flops more) and 10 law evaluations. The upper
// tangent slabs are 61 % of the count; the lower triangle is mirrored, not computed.
constexpr double point_flops_common = 7576;
constexpr double point_flops_svk = 43;
constexpr double point_flops_neo_hookean = 351;
constexpr double stabilized_fusion_flops = 93;

double element_flops(bool plain, double law_flops) {
  return plain ? 8 * (point_flops_common + law_flops)
               : 9 * point_flops_common + 10 * law_flops + stabilized_fusion_flops;
}

// The distorted element and finite deformation of the kernel tests.
using elastoslide::testing::distorted_element;
using elastoslide::testing::finite_displacement;

struct KernelResult {
  std::string element, material;
  long long evaluations = 0;  // of the best trial
  double seconds = 0, points_per_element = 0, flops_per_element = 0, checksum = 0;
  std::vector<double> trial_rates;  // elements/s of each trial
};

/// Elements/s of one element kernel: an untimed warm-up, then `trials` timed trials of at
/// least `min_seconds` each; the fastest trial is reported (the others show the noise).
template <class Law>
KernelResult time_kernel(ElementTechnology tech, const Law& law, const char* material, double law_flops,
                         double min_seconds, int trials) {
  const Mat83 x = distorted_element();
  const hex8::Geometry geo = hex8::geometry(x);
  const Law stab = law.with_constants(stabilization_constants(law.constants()));
  const Scalar phi = stabilization_parameter(geo, law.constants().poisson);
  const bool plain = tech == ElementTechnology::plain;
  Mat83 u = finite_displacement(x);
  ElementResult r;
  KernelResult out;
  out.element = plain ? "plain" : "stabilized";
  out.material = material;
  out.points_per_element = plain ? 8 : 10;  // the mean-strain point counts for its two terms
  out.flops_per_element = element_flops(plain, law_flops);
  bool ok = true;
  auto trial = [&](double seconds, long long& evaluations) {
    constexpr int batch = 64;
    evaluations = 0;
    const auto start = Clock::now();
    double elapsed = 0;
    do {
      for (int k = 0; k < batch; ++k) {
        escape(u);
        r.clear();  // as Model::evaluate starts every element from a zeroed result
        ok &= plain ? plain_element(law, geo, u, true, r) : stabilized_element(law, stab, phi, geo, u, true, r);
        escape(r);
        out.checksum += r.energy + r.force[0] + r.tangent(0, 0);
      }
      evaluations += batch;
      elapsed = seconds_since(start);
    } while (elapsed < seconds);
    return elapsed;
  };
  long long n = 0;
  trial(0.25 * min_seconds, n);  // warm-up: caches, branch predictors, clock frequency
  for (int k = 0; k < trials; ++k) {
    const double seconds = trial(min_seconds, n);
    out.trial_rates.push_back(n / seconds);
    if (out.seconds == 0 || n / seconds > out.evaluations / out.seconds) out.seconds = seconds, out.evaluations = n;
  }
  if (!ok) throw std::runtime_error("kernel benchmark: the test element is inadmissible");
  return out;
}

/// GFLOP/s of a 1-thread Eigen 512×512 double product, best of 3 (after a warm-up).
double dense_gemm_gflops() {
  const int n = 512;
  const int threads = Eigen::nbThreads();
  Eigen::setNbThreads(1);
  const Eigen::MatrixXd a = Eigen::MatrixXd::Random(n, n), b = Eigen::MatrixXd::Random(n, n);
  Eigen::MatrixXd c(n, n);
  double best = std::numeric_limits<double>::infinity();
  for (int k = 0; k < 4; ++k) {
    const auto start = Clock::now();
    c.noalias() = a * b;
    escape(c);
    if (k > 0) best = std::min(best, seconds_since(start));
  }
  Eigen::setNbThreads(threads);
  if (!std::isfinite(c.sum())) throw std::runtime_error("dense GEMM produced a non-finite result");
  return 2.0 * n * n * n / best * 1e-9;
}

void kernel_section(Json& json, bool quick) {
  const double min_seconds = quick ? 0.02 : 0.3;
  const int trials = 3;
  std::vector<KernelResult> cases;
  for (ElementTechnology tech : {ElementTechnology::plain, ElementTechnology::stabilized}) {
    cases.push_back(time_kernel(tech, StVenantKirchhoff(paper), "st_venant_kirchhoff", point_flops_svk, min_seconds,
                                trials));
    cases.push_back(time_kernel(tech, NeoHookean(paper), "neo_hookean", point_flops_neo_hookean, min_seconds, trials));
  }
  const double gemm = dense_gemm_gflops();
  json.begin_object("kernel");
  json.field("threads", 1).field("min_seconds_per_trial", min_seconds).field("trials", trials);
  json.field("kernel_isa", std::string(active_hex8_kernels().isa));  // kernel_isa.hpp: the variant that ran
  json.field("statistic", "fastest of the trials, after an untimed warm-up");
  json.field("flops_per_point", std::vector<double>{point_flops_common + point_flops_svk,
                                                     point_flops_common + point_flops_neo_hookean});
  json.field("flops_per_point_order", "st_venant_kirchhoff, neo_hookean (analytic count, see bench.cpp)");
  json.field("dense_gemm_gflops", gemm).field("dense_gemm_size", 512);
  json.begin_array("cases");
  for (const KernelResult& k : cases) {
    const double eps = k.evaluations / k.seconds, gflops = eps * k.flops_per_element * 1e-9;
    json.begin_object();
    json.field("element", k.element).field("material", k.material);
    json.field("evaluations", k.evaluations).field("seconds", k.seconds);
    json.field("elements_per_s", eps).field("points_per_element", k.points_per_element);
    json.field("gauss_points_per_s", eps * k.points_per_element);
    json.field("flops_per_element", k.flops_per_element).field("gflops", gflops);
    json.field("fraction_of_dense_gemm", gflops / gemm).field("elements_per_s_trials", k.trial_rates);
    json.field("checksum", k.checksum);
    json.end_object();
    std::cerr << "[bench] kernel " << k.element << " " << k.material << ": " << eps << " elements/s, " << gflops
              << " GFLOP/s\n";
  }
  json.end_array().end_object();
  std::cerr << "[bench] dense GEMM 512: " << gemm << " GFLOP/s\n";
}

// ---------------------------------------------------------------------------------------
// 2./3. Assembly and CHOLMOD on the clamped beam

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

/// BLAS threads of OpenBLAS (which CHOLMOD's supernodal factorization calls), or -1 if
/// the BLAS in use is not OpenBLAS.
int blas_threads() {
  using Getter = int (*)();
  void* sym = dlsym(RTLD_DEFAULT, "openblas_get_num_threads");
  return sym ? reinterpret_cast<Getter>(sym)() : -1;
}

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

// ---------------------------------------------------------------------------------------
// 4./5. Whole dynamic runs (scenario B1)

constexpr double sample_interval = 0.01;  // [s] CoM sampling (as output_interval = 0.01 would)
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

/// B1: the paper's beam on the rough plane (μ = 1, ε = 1e-4 m/s, weight), g = 9.81, end
/// couples M_tail = −M_head = −2e-3 sin(2πt/0.5) N·m, default options except fixed steps of
/// `dt` (the per-step cost comparable across meshes and with earlier sessions; the
/// workloads section runs it with the step control).
/// Steps to `timed_from` untimed, then to t_end timed (wall, steps, split of that part);
/// the CoM is sampled every sample_interval throughout.
RunResult run_b1(const Divisions& d, double t_end, double dt, double timed_from = 0) {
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

constexpr const char* split_note =
    "time_split is Simulation::timings(): wall time inside advance() in Model::evaluate (assembly, with the "
    "friction terms), in the numeric factorizations and in the solves; other_seconds is the remainder (Newmark "
    "vector work, energies, step control). wall_seconds also counts the snapshots between advance() calls. "
    "Newton is modified Newton (SimulationOptions default): residual_evaluations are the cheap corrections, "
    "tangent_evaluations and factorizations the refreshes of the factored tangent.";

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

void b1_80x4x4_section(Json& json, int threads) {
  omp_set_num_threads(threads);
  const RunResult big = run_b1({80, 4, 4}, 0.1, 1e-3);
  json.begin_object("B1_80x4x4");
  json.field("what", "B1 on the 80 x 4 x 4 mesh to t = 0.1 s with dt = 1e-3 s (as before the factor reuse, to "
                     "compare per-step costs)");
  write_run(json, big);
  json.field("notes", split_note);
  json.end_object();
}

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

void section_refinement_section(Json& json, int threads) {
  omp_set_num_threads(threads);
  // 160 x 8 x 8: the ramp to the full step is stepped untimed, then 25 steps of 2 ms
  // timed (five output intervals: a step's cost varies with the stick/slip pattern).
  reset_peak_rss();
  const RunResult r = run_b1({160, 8, 8}, 0.056, b1_dt, 0.006);
  const double rss = peak_rss_mib();
  json.begin_object("B1_160x8x8");
  json.field("what", "B1 on the 160 x 8 x 8 mesh (section refined), B1's step policy: steps from t = timed_from "
                     "to t_end timed after the untimed ramp");
  write_run(json, r);
  json.field("peak_rss_mib", rss);
  json.field("notes", split_note);
  json.end_object();
  // The memory of the next mesh up: five fixed steps of B1 on 320 x 8 x 8.
  reset_peak_rss();
  const RunResult big = run_b1({320, 8, 8}, 0.01, b1_dt);
  json.begin_object("B1_320x8x8");
  json.field("what", "B1 on the 320 x 8 x 8 mesh, five steps of 2 ms: its peak memory");
  write_run(json, big);
  json.field("peak_rss_mib", peak_rss_mib());
  json.end_object();
}

// ---------------------------------------------------------------------------------------
// 6. Workloads: the motions users run, with the public defaults (workloads.hpp)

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

/// A workload run longer than this is stopped and reported as not completed (the tipping
/// floor W9 would otherwise hold the bench for hours) [s].
constexpr double workload_wall_budget = 300;

/// Runs `w` with `options`, sampling the CoM and the rotation every sample_interval.
WorkloadRun run_workload(const workloads::Workload& w, const SimulationOptions& options) {
  WorkloadRun out;
  reset_peak_rss();
  Simulation sim(w.mesh, w.material, ElementTechnology::stabilized,
                 FloorSpec{w.floor}, w.loads, options);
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
                          "where it applies (null where the reference's excursion is below 1e-6 of the body length, resp. 1e-3 rad).");
  json.begin_array("cases");
  for (const std::string& name : names) {
    workloads::Workload w = workloads::make(name, quick);
    w.t_end = std::min(w.t_end, t_end);
    const SimulationOptions defaults;
    SimulationOptions tight = defaults;
    tight.steps.tolerance = defaults.steps.tolerance / 100;
    tight.newton.residual_tolerance = 1e-12;
    const WorkloadRun run = run_workload(w, defaults);
    WorkloadRun reference;  // not run when the defaults did not complete: nothing to compare
    if (run.failure.empty()) reference = run_workload(w, tight);
    else reference.failure = "not run: the run with the defaults did not complete";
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
    json.field("within_1_percent", !(com_error > 0.01) && !(rotation_error > 0.01) && run.failure.empty());
    json.field("reference_wall_seconds", reference.wall_seconds).field("reference_steps", reference.steps);
    json.field("reference_completed", reference.failure.empty());
    json.end_object();
  }
  json.end_array().end_object();
}

// ---------------------------------------------------------------------------------------
// 7. Machine

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      return colon == std::string::npos ? line : line.substr(line.find_first_not_of(" \t", colon + 1));
    }
  return "unknown";
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buf;
}

/// The 1-minute load average (other processes compete for the cores: a busy machine
/// slows the multi-threaded sections most), or -1 if unknown.
double load_average_1min() {
  std::ifstream in("/proc/loadavg");
  double load = -1;
  in >> load;
  return in ? load : -1;
}

/// CPU seconds all processes have used so far (user + nice + system + irq + softirq of
/// /proc/stat), or -1 if unknown.
double machine_cpu_seconds() {
  std::ifstream in("/proc/stat");
  std::string cpu;
  double user = 0, nice = 0, system = 0, idle = 0, iowait = 0, irq = 0, softirq = 0;
  in >> cpu >> user >> nice >> system >> idle >> iowait >> irq >> softirq;
  return in && cpu == "cpu" ? (user + nice + system + irq + softirq) / sysconf(_SC_CLK_TCK) : -1;
}

/// CPU seconds this process has used so far.
double own_cpu_seconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

/// What the machine was doing besides the benchmark, sampled at its start and end.
struct MachineLoad {
  double load_average = -1, machine_cpu = -1, own_cpu = 0;
  static MachineLoad now() { return {load_average_1min(), machine_cpu_seconds(), own_cpu_seconds()}; }
};

void machine_section(Json& json, const MachineLoad& start, double wall_seconds) {
  const MachineLoad end = MachineLoad::now();
  const char* omp_env = std::getenv("OMP_NUM_THREADS");
  json.begin_object("machine");
  json.field("nproc", static_cast<int>(std::thread::hardware_concurrency()));
  json.field("cpu", cpu_model());
  json.field("compiler", std::string(__VERSION__));
  json.field("eigen", std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
                          std::to_string(EIGEN_MINOR_VERSION));
  json.field("simd", std::string(Eigen::SimdInstructionSetsInUse()));  // the core's baseline; the kernels: below
  const BuildInfo build = build_info();
  std::string kernel_isas;
  for (const std::string& isa : build.kernel_isas) kernel_isas += (kernel_isas.empty() ? "" : ", ") + isa;
  json.field("isa_baseline", build.isa_baseline).field("kernel_isas", kernel_isas);
  json.field("kernel_isa", std::string(active_hex8_kernels().isa));
  json.field("omp_num_threads_env", omp_env ? omp_env : "");
  for (const char* name : {"OMP_WAIT_POLICY", "OPENBLAS_THREAD_TIMEOUT"}) {
    const char* value = std::getenv(name);
    json.field(name, value ? value : "");
  }
  json.field("blas_threads", blas_threads());
  json.field("date", utc_now());
  json.field("load_average_start", start.load_average).field("load_average_end", end.load_average);
  json.field("benchmark_wall_seconds", wall_seconds);
  // Cores kept busy by other processes during the run, on average: the timings are only
  // clean when this is near zero (on a busy machine the OpenMP sections suffer most).
  const bool known = start.machine_cpu >= 0 && end.machine_cpu >= 0;
  json.field("other_processes_cores",
             known ? ((end.machine_cpu - start.machine_cpu) - (end.own_cpu - start.own_cpu)) / wall_seconds
                   : std::numeric_limits<double>::quiet_NaN());
  json.end_object();
}

// ---------------------------------------------------------------------------------------
// Control: the cost of an exact gradient (forward sensitivities) against the forward run

/// The paper's control problem (examples/control_lateral.toml): two end torques, cubic
/// B-splines of 8 coefficients each on [0, T], |M| <= 1.2e-3 N m, the largest lateral CoM
/// displacement less an effort penalty; evaluated at a dynamic program (coefficients
/// alternating at the bounds) on the step sequence of its adaptive run with steps <= 2 ms.
void control_section(Json& json, bool quick, int threads) {
  omp_set_num_threads(threads);
  const double t_end = quick ? 0.05 : 1.0;
  const HexMesh mesh = make_beam_mesh(0.1, 0.005, 0.005, 40, 2, 2);
  DynamicLoads loads;
  loads.couples = {SectionCouple(mesh, mesh.face_set("tail")), SectionCouple(mesh, mesh.face_set("head"))};
  loads.couple_programs = {std::make_shared<ConstantProgram>(0.0), std::make_shared<ConstantProgram>(0.0)};
  loads.gravity = 9.81;
  std::vector<Scalar> breakpoints;
  for (int k = 0; k <= 5; ++k) breakpoints.push_back(t_end * k / 5);
  const Basis spline = std::make_shared<BSplineBasis>(breakpoints);
  SimulationOptions options;
  options.steps.dt_max = 2e-3;
  const ControlProblem problem(mesh, StVenantKirchhoff(ElasticConstants(1.7e8, 0.48, 1.7e3)),
                               ElementTechnology::stabilized, FloorSpec{RoughPlane(1.0, 1e-4, NormalPressure::weight)},
                               loads, ControlledLoads({{0, spline}, {1, spline}}, {}),
                               Objective({{ObjectiveKind::com_displacement, -1, Vec2(1, 0)},
                                          {ObjectiveKind::effort, 1, Vec2::Zero()}}),
                               t_end, options);
  VecX theta(problem.size());
  for (Index j = 0; j < theta.size(); ++j) theta[j] = (j % 2 ? -1.2e-3 : 1.2e-3) * (j < 8 ? 1 : -1);
  const std::vector<Scalar> steps = problem.evaluate(theta, false).step_times;
  const int trials = quick ? 1 : 3;
  std::vector<double> forward, gradient;
  ControlEvaluation with;
  for (int k = 0; k < trials; ++k) {
    auto start = Clock::now();
    const ControlEvaluation value = problem.evaluate(theta, false, steps);
    forward.push_back(seconds_since(start));
    escape(value);
    start = Clock::now();
    with = problem.evaluate(theta, true, steps);
    gradient.push_back(seconds_since(start));
  }
  json.begin_object("control");
  json.field("what", "the paper's control problem (examples/control_lateral.toml, run in C++): 40 x 2 x 2 paper "
                     "beam, two end couples as cubic B-splines of 8 coefficients (16 parameters), objective "
                     "-CoM_x + effort; theta alternating at +-1.2e-3 N m; both evaluations on the step sequence of "
                     "its adaptive run (dt <= 2 ms); median of 3 trials (1 with --quick)");
  json.field("parameters", problem.size()).field("t_end", t_end).field("steps", static_cast<double>(steps.size()));
  json.field("forward_seconds", median(forward)).field("gradient_seconds", median(gradient));
  json.field("gradient_over_forward", median(gradient) / median(forward));
  json.field("value", with.value).field("gradient_norm", with.gradient.norm());
  json.field("target", "gradient_over_forward <= 3");
  json.end_object();
}

constexpr const char* usage = "usage: elastoslide_bench [--quick] [--out FILE] [--only SECTION[,SECTION...]] "
                              "[--workloads W1[,W2...]] [--t-end SECONDS]\n"
                              "sections: kernel, assembly (with cholmod), B1 (with B1_dt_check), B1_80x4x4, "
                              "scaling, B1_160x8x8, workloads, control; --workloads: which of W1-W9 the workloads "
                              "section runs (all by default); --t-end: runs them for at most this long (shortened runs for the accuracy test)";
const std::vector<std::string> section_names{"kernel",  "assembly",   "B1",       "B1_80x4x4",
                                             "scaling", "B1_160x8x8", "workloads", "control"};

/// The comma-separated `list`, each item one of `known` (a `what` of that name otherwise).
std::vector<std::string> split_list(const std::string& list, const std::vector<std::string>& known,
                                    const std::string& what) {
  std::vector<std::string> items;
  std::size_t start = 0;
  for (std::size_t comma; (comma = list.find(',', start)) != std::string::npos; start = comma + 1)
    items.push_back(list.substr(start, comma - start));
  items.push_back(list.substr(start));
  for (const std::string& item : items)
    if (std::find(known.begin(), known.end(), item) == known.end())
      throw std::invalid_argument("unknown " + what + " '" + item + "'; " + usage);
  return items;
}

int run(int argc, char** argv) {
  bool quick = false;
  std::string out_file;
  std::vector<std::string> only = section_names;
  std::vector<std::string> cases = workloads::names;
  double t_end = std::numeric_limits<double>::infinity();
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "--quick") {
      quick = true;
    } else if (arg == "--out" && k + 1 < argc) {
      out_file = argv[++k];
    } else if (arg == "--only" && k + 1 < argc) {
      only = split_list(argv[++k], section_names, "section");
    } else if (arg == "--workloads" && k + 1 < argc) {
      cases = split_list(argv[++k], workloads::names, "workload");
    } else if (arg == "--t-end" && k + 1 < argc) {
      t_end = std::stod(argv[++k]);
      if (!(t_end > 0)) throw std::invalid_argument("--t-end must be a positive time [s]; " + std::string(usage));
    } else if (arg == "-h" || arg == "--help") {
      std::cout << usage << "\n";
      return 0;
    } else {
      throw std::invalid_argument("unknown or incomplete argument '" + arg + "'; " + usage);
    }
  }
  auto wanted = [&](const char* name) { return std::find(only.begin(), only.end(), name) != only.end(); };
  // Open the output first: a bad path fails before minutes of benchmarking.
  std::ofstream out;
  if (!out_file.empty()) {
    out.open(out_file);
    if (!out) throw std::runtime_error("cannot open '" + out_file + "' for writing");
  }
  const MachineLoad load_at_start = MachineLoad::now();
  const auto start = Clock::now();
  const int default_threads = omp_get_max_threads();  // OMP_NUM_THREADS or the core count
  Json json;
  json.begin_object();
  json.field("benchmark", "elastoslide_bench").field("quick", quick);
  if (wanted("kernel")) kernel_section(json, quick);
  if (wanted("assembly")) assembly_and_cholmod_sections(json, quick);
  if (wanted("B1")) b1_sections(json, quick, default_threads);
  if (wanted("B1_80x4x4") && !quick) b1_80x4x4_section(json, default_threads);
  if (wanted("scaling")) scaling_section(json, quick, default_threads);
  if (wanted("B1_160x8x8") && !quick) section_refinement_section(json, default_threads);
  if (wanted("workloads")) workloads_section(json, quick, default_threads, cases, t_end);
  if (wanted("control")) control_section(json, quick, default_threads);
  machine_section(json, load_at_start, seconds_since(start));
  json.end_object();
  const std::string text = json.str();
  if (out.is_open()) {
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write '" + out_file + "'");
  }
  std::cout << text;
  return 0;
}

/// The assembly's OpenMP threads and OpenBLAS's (CHOLMOD's BLAS) share the cores, and by
/// default each pool's idle threads spin after their work (OpenBLAS's for 2^28 cycles,
/// ~0.1 s), slowing the other: at 160×8×8 an assembly after a factorization took twice as
/// long. Both libraries read their settings when they load, so the bench sets them (as
/// the Python package does, python/elastoslide/__init__.py) and runs itself again, unless
/// both are set already (values set by the caller are kept; setting both avoids the
/// re-execution, e.g. under valgrind).
void exec_with_thread_environment(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr && std::getenv("OPENBLAS_THREAD_TIMEOUT") != nullptr) return;
  setenv("OMP_WAIT_POLICY", "passive", 0);
  setenv("OPENBLAS_THREAD_TIMEOUT", "20", 0);  // 2^20 cycles, ~0.4 ms
  execv("/proc/self/exe", argv);  // returns only if it failed: run with the environment as it is
}

}  // namespace

int main(int argc, char** argv) {
  exec_with_thread_environment(argv);
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "elastoslide_bench: error: " << e.what() << "\n";
    return 1;
  }
}
