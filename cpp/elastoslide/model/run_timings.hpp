#pragma once
/// @file run_timings.hpp
/// Where a dynamic run's wall time goes: accumulated by the Simulation over its advance()
/// calls, so that benchmarks and users can see what a step costs without a profiler.

#include <chrono>

#include "elastoslide/types.hpp"

namespace elastoslide {

using Clock = std::chrono::steady_clock;

/// Wall-clock seconds since `start`.
inline double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Wall-clock seconds and counts accumulated over advance() (the static preload of
/// initialize() is not included). other = total − assembly − factorization − solve: the
/// time integrator's vector work, friction, energies, step control.
struct RunTimings {
  double total_seconds = 0;          ///< inside advance() [s]
  double assembly_seconds = 0;       ///< Model::evaluate: element kernels, scatter, loads [s]
  double factorization_seconds = 0;  ///< numeric factorizations of the step tangent [s]
  double solve_seconds = 0;          ///< forward/back substitutions [s]
  long long residual_evaluations = 0;  ///< assemblies of the residual alone
  long long tangent_evaluations = 0;   ///< assemblies of residual and tangent
  long long factorizations = 0;
  long long solves = 0;
  double other_seconds() const { return total_seconds - assembly_seconds - factorization_seconds - solve_seconds; }
};

}  // namespace elastoslide
