// elastoslide_bench: timings of the element kernel, global assembly, CHOLMOD and whole
// dynamic runs, printed as one JSON object on stdout (progress goes to stderr).
//
//   elastoslide_bench [--quick] [--out FILE] [--only SECTION[,SECTION...]] [--workloads W1,...] [--t-end T]
//
// --quick: tiny sizes and short runs (the test suite's smoke run); --out: also write the
// JSON to FILE; --only: run only the named sections; --workloads: only these workloads;
// --t-end: each workload for at most T seconds. Plain std::chrono wall-clock timing. See bench/README.md.
//
// This file is the driver: the options, the sections asked for, in order, and the report.
// Each section is a file of its own (sections.hpp); what they share: timing.hpp,
// peak_rss.hpp, json.hpp, problem_data.hpp, b1_run.hpp, machine.hpp.
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "json.hpp"
#include "machine.hpp"
#include "sections.hpp"
#include "timing.hpp"
#include "workloads.hpp"

namespace bench {
namespace {

constexpr const char* usage = "usage: elastoslide_bench [--quick] [--out FILE] [--only SECTION[,SECTION...]] "
                              "[--workloads W1[,W2...]] [--t-end SECONDS]\n"
                              "sections: kernel, assembly (with cholmod), B1 (with B1_dt_check), B1_80x4x4, "
                              "scaling, B1_160x8x8, workloads, control; --workloads: which of W1-W10 the workloads "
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
}  // namespace bench

int main(int argc, char** argv) {
  bench::exec_with_thread_environment(argv);
  try {
    return bench::run(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "elastoslide_bench: error: " << e.what() << "\n";
    return 1;
  }
}
