// The "machine" section: the hardware, the build, the thread settings, and the load the
// other processes put on the machine while the bench ran.
#include "machine.hpp"

#include <dlfcn.h>
#include <sys/resource.h>
#include <unistd.h>

#include <cstdlib>
#include <ctime>
#include <fstream>
#include <limits>
#include <string>
#include <thread>

#include <Eigen/Core>

#include "elastoslide/build_info.hpp"
#include "elastoslide/element/kernel_isa.hpp"

namespace bench {

using namespace elastoslide;

int blas_threads() {
  using Getter = int (*)();
  void* sym = dlsym(RTLD_DEFAULT, "openblas_get_num_threads");
  return sym ? reinterpret_cast<Getter>(sym)() : -1;
}

namespace {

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

}  // namespace

MachineLoad MachineLoad::now() { return {load_average_1min(), machine_cpu_seconds(), own_cpu_seconds()}; }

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

}  // namespace bench
