// The "kernel" section: single-thread throughput of the element residual + tangent, in
// elements/s and GFLOP/s against a dense GEMM on the same core.
#include <cmath>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "distorted_element.hpp"
#include "elastoslide/element/hex8_kernel.hpp"
#include "elastoslide/material/material.hpp"
#include "problem_data.hpp"
#include "sections.hpp"
#include "timing.hpp"

namespace bench {
namespace {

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

}  // namespace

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
  json.field("flops_per_point_order", "st_venant_kirchhoff, neo_hookean (analytic count, see kernel_section.cpp)");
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

}  // namespace bench
