#pragma once
/// @file local_error.hpp
/// Local error estimate of the α-family (integrator.hpp), after Zienkiewicz & Xie, EESD 20
/// (1991) 871–887: with exact start values the scheme's displacement after one step
/// differs from the exact one by c h³ u''' + O(h⁴), and u''' ≈ (a_{n+1} − a_n)/h, so
///   e = c h² (a_{n+1} − a_n),   c = β − 1/6 + (α_m − α_f)/2.
/// The α-shift enters because the algorithmic acceleration lags the exact one by
/// (α_m − α_f) h (c = 1/12 for the trapezoidal rule, ZX's value; 1/9 for Bossak at
/// ρ∞ = ½; 0.106 for HHT α = −0.3).
///
/// tests/cpp/test_local_error.cpp checks it against the true local error of a linear
/// vibration in the norm below (ratio 0.88–0.96, both O(h³)). Right after a change of the
/// step size the α-shift still belongs to the old step, which the estimate does not see
/// (an O(Δh h² a') term for α_m − α_f ≠ 0); the controller's growth limit keeps that small.
///
/// The error of a step is this estimate's RMS over the body's mass, √(eᵀ M e / m) with the
/// consistent mass M and the body's mass m (the L² norm of the error field per unit mass,
/// as ODE codes take an RMS norm: Hairer, Nørsett & Wanner, Solving ODEs I, §II.4): a
/// rigid translation's error counts in full, a few contact points' spikes in proportion
/// to their mass, and a finer mesh does not change it. The largest nodal error (the norm
/// before) follows those spikes: it took 1.7x the steps on the soft gait (W5), both runs
/// within 1 % of their reference (README, "Workloads with the public defaults").
/// The step controller compares it with a tolerance times the body's size, so the
/// tolerance is the RMS displacement error a step may add, as a fraction of the body.

#include <algorithm>
#include <cmath>

#include "elastoslide/solver/sparse_matrix.hpp"
#include "elastoslide/time/integrator.hpp"

namespace elastoslide {

/// c of e = c h² (a_{n+1} − a_n) [-].
inline Scalar local_error_coefficient(const IntegratorParameters& p) {
  if (p.scheme == TimeScheme::midpoint) return p.beta - 1.0 / 6.0;  // state interpolated at ½: no lag
  return p.beta - 1.0 / 6.0 + 0.5 * (p.alpha_m - p.alpha_f);
}

/// The body's mass-weighted RMS of x, √(xᵀ M x / m), for M the consistent mass on the free
/// DOFs and m the body's mass; `work` receives M x (x's unit).
inline Scalar mass_rms(const SparseMatrix& mass, Scalar body_mass, const VecX& x, VecX& work) {
  work.noalias() = mass * x;
  return std::sqrt(std::max(Scalar(0), x.dot(work)) / body_mass);
}

/// A step's RMS displacement error over the body's mass, |c| h² √(Δaᵀ M Δa / m) with
/// Δa = a_new − a_old on the free DOFs [m]; `difference` and `work` are workspaces.
inline Scalar local_displacement_error(const IntegratorParameters& p, Scalar h, const VecX& a_new, const VecX& a_old,
                                       const SparseMatrix& mass, Scalar body_mass, VecX& difference, VecX& work) {
  difference = a_new - a_old;
  return std::abs(local_error_coefficient(p)) * h * h * mass_rms(mass, body_mass, difference, work);
}

}  // namespace elastoslide
