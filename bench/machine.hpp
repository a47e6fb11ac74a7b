#pragma once
// The machine the bench ran on and what else it was doing (machine_section.cpp).

#include "json.hpp"

namespace bench {

/// BLAS threads of OpenBLAS (which CHOLMOD's supernodal factorization calls), or -1 if
/// the BLAS in use is not OpenBLAS.
int blas_threads();

/// What the machine was doing besides the benchmark, sampled at its start and end.
struct MachineLoad {
  double load_average = -1, machine_cpu = -1, own_cpu = 0;
  static MachineLoad now();
};

/// "machine": the hardware, build and thread settings, and the load from `start` to now
/// over the benchmark's `wall_seconds`.
void machine_section(Json& json, const MachineLoad& start, double wall_seconds);

}  // namespace bench
