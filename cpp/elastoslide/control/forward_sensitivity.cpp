#include "elastoslide/control/forward_sensitivity.hpp"

namespace elastoslide {

ForwardSensitivity::ForwardSensitivity(Simulation& sim, const ControlledLoads& controls, VecX theta)
    : sim_(sim), controls_(controls), theta_(std::move(theta)) {
  // The exact step Jacobian of body-frame friction is not symmetric (the forward run may
  // have solved with its symmetric part, with any solver): an LU then.
  solver_ = sim.step_jacobian_unsymmetric() ? make_unsymmetric_solver(sim.model().assembler().pattern())
                                            : make_linear_solver(sim.options().linear_solver);
  const IntegratorParameters& p = sim.options().integrator;
  require(p.scheme == TimeScheme::newmark, "gradients need an integrator of the alpha family "
                                           "('bossak', 'hht' or 'trapezoidal')");
  require(theta_.size() == controls.size(), "the sensitivities need one value per control parameter");
  mass_ = sim.mass();
  mass_.prune(Scalar(0));  // the pattern's structural zeros (2/3 of it) cost the products
  unit_.couple_moments.assign(sim.model().couples().size(), 0.0);
  unit_.nodal_load_factors.assign(sim.model().nodal_loads().size(), 0.0);
  unit_.active_moments.resize(sim.model().active_moments().size());
}

void ForwardSensitivity::load_gradient() {
  const Model& model = sim_.model();
  const Index n = model.dofs().num_free(), np = controls_.size();
  const Scalar t = sim_.time();
  controls_.couple_gradient(t, static_cast<Index>(model.couples().size()), couple_gradient_);
  const bool active = !controls_.waves().empty();
  if (active) controls_.active_gradient(theta_, t, model.active_moments(), active_gradient_);
  model.displacement_from_free(sim_.free_displacement(), LoadState{}, u_full_);
  g_theta_.setZero(n, np);
  for (Index j = 0; j < np; ++j) {
    for (std::size_t k = 0; k < unit_.couple_moments.size(); ++k)
      unit_.couple_moments[k] = couple_gradient_(static_cast<Index>(k), j);
    VecX col = VecX::Zero(n);
    if (couple_gradient_.col(j).any()) {
      model.external_forces(u_full_, unit_).swap(f_ext_);
      col -= model.free_from_displacement(f_ext_);
    }
    if (active) {
      bool any = false;
      for (std::size_t k = 0; k < unit_.active_moments.size(); ++k) {
        const Eigen::VectorXd row = active_gradient_[k].row(j).transpose();
        unit_.active_moments[k].assign(row.data(), row.data() + row.size());
        any = any || row.any();
      }
      if (any) {
        model.active_forces(u_full_, unit_, f_active_);
        col += model.free_from_displacement(f_active_);
      }
      for (auto& m : unit_.active_moments) m.clear();
    }
    g_theta_.col(j) = col;
  }
}

void ForwardSensitivity::start() {
  const Index n = sim_.model().dofs().num_free(), np = controls_.size();
  su_.setZero(n, np);
  sv_.setZero(n, np);
  load_gradient();
  // M a₀ = −G₀ with u₀, v₀ independent of θ: M S_a = −∂G/∂θ, and S_G = ∂G/∂θ.
  const auto mass_solver = make_linear_solver(LinearSolverKind::cholmod);
  mass_solver->factorize(sim_.mass());
  sa_ = -g_theta_;
  mass_solver->solve_columns(sa_);
  sg_ = g_theta_;
}

void ForwardSensitivity::step() {
  const IntegratorParameters& p = sim_.options().integrator;
  const Scalar h = sim_.steps().back().dt;
  const Scalar cm = 1 / (p.beta * h * h), w = 1 - p.alpha_f;
  sim_.step_jacobian(jacobian_, damping_);
  solver_->factorize(jacobian_);
  load_gradient();

  sa0_ = -cm * (su_ + h * sv_) - (0.5 / p.beta - 1) * sa_;
  sv0_ = sv_ + h * (1 - p.gamma) * sa_ + (h * p.gamma) * sa0_;
  // C S_v⁰: the friction tangent acts on each contact point's (X, Z) pair.
  rhs_ = w * g_theta_ + p.alpha_f * sg_;
  const auto& equations = sim_.contact_equations();
  for (std::size_t c = 0; c < equations.size(); ++c)
    for (int i = 0; i < 2; ++i) {
      if (equations[c][i] < 0) continue;
      for (int k = 0; k < 2; ++k)
        if (equations[c][k] >= 0) rhs_.row(equations[c][i]) += (w * damping_[c](i, k)) * sv0_.row(equations[c][k]);
    }
  const SparseMatrix& mass = mass_;
  // Dense operands of the sparse products evaluated first (Eigen would re-evaluate an
  // expression operand per nonzero).
  inertia_.noalias() = (1 - p.alpha_m) * sa0_ + p.alpha_m * sa_;
  mass_inertia_.noalias() = mass * inertia_;
  rhs_ += mass_inertia_;
  su_ = -rhs_;
  solver_->solve_columns(su_);
  // The new S_G from the step equation itself (no separate K and C needed); only HHT's
  // α_f > 0 uses it.
  if (p.alpha_f != 0) {
    rhs_.noalias() = mass * su_;
    sg_ = -(mass_inertia_ + ((1 - p.alpha_m) * cm) * rhs_ + p.alpha_f * sg_) / w;
  }
  sa_ = sa0_ + cm * su_;
  sv_ = sv0_ + (p.gamma / (p.beta * h)) * su_;
}

}  // namespace elastoslide
