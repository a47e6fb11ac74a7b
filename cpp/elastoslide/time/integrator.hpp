#pragma once
/// @file integrator.hpp
/// Implicit time integration schemes for M a + f_int(u) = f_ext + f_C, the paper's
/// (2.7), with their named presets.
///
/// - Newmark (β, γ) with full Newton equilibrium iterations at every step on the
///   consistent tangent M/(βΔt²) + (γ/(βΔt)) C + K; the trapezoidal rule β = 1/4,
///   γ = 1/2 (default: second order, no numerical dissipation).
/// - HHT-α (Hilber–Hughes–Taylor 1977): forces evaluated at t_{n+1+α},
///   α ∈ [−1/3, 0], β = (1−α)²/4, γ = 1/2 − α; second order, damps high frequencies.
/// - midpoint: the implicit midpoint rule, forces evaluated at (u_{n+½}, v_{n+½}, t_{n+½})
///   with the trapezoidal kinematics (generalized-α with α_m = α_f = ½). Second order, no
///   numerical dissipation, and it conserves linear and angular momentum exactly when
///   only internal forces act (Simo & Tarnow 1992): the check for actuated free bodies.
/// - incremental: the paper's (3.12), one linearized Newmark increment per step from
///   the tangents at the step start, the forces carried as accumulated increments,
///   with no equilibrium correction (kept to compare against).

#include <string>

#include "elastoslide/error.hpp"
#include "elastoslide/types.hpp"

namespace elastoslide {

enum class TimeScheme { newmark, midpoint, incremental };

struct IntegratorParameters {
  TimeScheme scheme = TimeScheme::newmark;
  Scalar beta = 0.25;
  Scalar gamma = 0.5;
  Scalar alpha = 0;  ///< HHT-α (0: plain Newmark)
};

inline IntegratorParameters trapezoidal() { return {}; }

inline IntegratorParameters hht(Scalar alpha) {
  require(alpha >= -1.0 / 3.0 && alpha <= 0, "HHT alpha must lie in [-1/3, 0], got " + std::to_string(alpha));
  return {TimeScheme::newmark, 0.25 * (1 - alpha) * (1 - alpha), 0.5 - alpha, alpha};
}

inline IntegratorParameters midpoint() { return {TimeScheme::midpoint, 0.25, 0.5, 0}; }

inline IntegratorParameters incremental() { return {TimeScheme::incremental, 0.25, 0.5, 0}; }

/// "trapezoidal" | "hht" (with `alpha`) | "midpoint" | "incremental"; InputError otherwise.
inline IntegratorParameters parse_integrator(const std::string& name, Scalar alpha) {
  if (name == "trapezoidal") return trapezoidal();
  if (name == "hht") return hht(alpha);
  if (name == "midpoint") return midpoint();
  if (name == "incremental") return incremental();
  throw InputError("unknown integrator '" + name + "': choose 'trapezoidal', 'hht', 'midpoint' or 'incremental'");
}

}  // namespace elastoslide
