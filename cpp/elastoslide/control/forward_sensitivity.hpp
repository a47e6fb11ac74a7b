#pragma once
/// @file forward_sensitivity.hpp
/// Forward (direct) sensitivities S_u = du/dθ, S_v, S_a of a run of the α-family
/// (integrator.hpp) to the control parameters θ, the gradient of the discrete map: the
/// run's step sequence is held fixed, so what is differentiated is the sequence of step
/// equations as solved (its values are those of the converged Newton iterates), not the
/// adaptive run whose steps would move with θ.
///
/// Each step's equation r(u_{n+1}; u_n, v_n, a_n, θ) = (1 − α_m) M a_{n+1} + α_m M a_n
/// + (1 − α_f) G_{n+1} + α_f G_n = 0, with the Newmark a_{n+1}, v_{n+1} and
/// G = f_int + f_a − f_ext − f_C, differentiated totally:
///   A S_u' = −( M [(1 − α_m) S_a⁰ + α_m S_a] + (1 − α_f)(C S_v⁰ + ∂G/∂θ) + α_f S_G ),
///   S_a⁰ = −(S_u + h S_v)/(βh²) − (1/(2β) − 1) S_a,  S_v⁰ = S_v + h(1 − γ) S_a + hγ S_a⁰,
///   S_a' = S_a⁰ + S_u'/(βh²),  S_v' = S_v⁰ + (γ/(βh)) S_u',
///   S_G' = −( M [(1 − α_m) S_a' + α_m S_a] + α_f S_G ) / (1 − α_f),
/// A the exact step matrix at the converged state (Simulation::step_jacobian(): stiffness,
/// follower-load stiffness, friction tangent C = −∂f_C/∂v, mass), factored once a step and
/// solved for all parameters; ∂G/∂θ = ∂(f_a − f_ext)/∂θ from the loads' ∂M/∂θ
/// (controlled_loads.hpp). The start is at rest in a θ-independent equilibrium (the
/// controlled loads zero), so S_u = S_v = 0 and M S_a = −∂G/∂θ at t = 0.

#include <memory>
#include <vector>

#include "elastoslide/control/controlled_loads.hpp"
#include "elastoslide/model/simulation.hpp"
#include "elastoslide/solver/linear_solver.hpp"

namespace elastoslide {

class ForwardSensitivity {
public:
  /// Tracks `sim`, run with `controls.apply(…, theta)`'s loads and initialized at a
  /// θ-independent state. InputError for schemes or contact modes without step_jacobian().
  ForwardSensitivity(Simulation& sim, const ControlledLoads& controls, VecX theta);

  /// Sets the sensitivities of the initial state (call after sim.initialize()).
  void start();
  /// Propagates them over the step sim has just accepted (its step callback).
  void step();

  const Eigen::MatrixXd& displacement() const { return su_; }  ///< du/dθ (free DOFs × parameters)
  const Eigen::MatrixXd& velocity() const { return sv_; }
  /// −∂f_C/∂v per contact point at the last step's end (its step matrix's friction part).
  const std::vector<Mat2>& damping() const { return damping_; }
  const Eigen::MatrixXd& acceleration() const { return sa_; }
  /// ∂M_k/∂θ of the couples at the current time (couples × parameters).
  const Eigen::MatrixXd& couple_gradient() const { return couple_gradient_; }

private:
  /// ∂G/∂θ at the current state and time into g_theta_.
  void load_gradient();

  Simulation& sim_;
  const ControlledLoads& controls_;
  VecX theta_;
  std::unique_ptr<LinearSolver> solver_;
  SparseMatrix jacobian_, mass_;
  std::vector<Mat2> damping_;
  Eigen::MatrixXd su_, sv_, sa_, sg_, sa0_, sv0_, rhs_, inertia_, mass_inertia_, g_theta_, couple_gradient_;
  std::vector<Eigen::MatrixXd> active_gradient_;
  LoadState unit_;  // loads of one parameter's ∂M/∂θ
  NodeArray u_full_, f_ext_, f_active_;
};

}  // namespace elastoslide
