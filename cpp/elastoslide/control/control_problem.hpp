#pragma once
/// @file control_problem.hpp
/// The control problem's evaluator: a run of T seconds of a body whose loads the
/// parameters θ drive (controlled_loads.hpp), from rest in the equilibrium under its weight
/// with the controlled loads zero (θ-independent; the controls act from t = 0), scored by
/// an objective (objective.hpp); its value and, by forward sensitivities
/// (forward_sensitivity.hpp), its exact gradient for the run's step sequence.

#include <optional>
#include <vector>

#include "elastoslide/control/controlled_loads.hpp"
#include "elastoslide/control/objective.hpp"
#include "elastoslide/model/simulation.hpp"

namespace elastoslide {

/// One evaluation: J, its terms J_k, dJ/dθ and dJ_k/dθ (empty without the gradient), the
/// step end times of the run (its step sequence), the end snapshot, and the run's timings.
struct ControlEvaluation {
  Scalar value = 0;
  std::vector<Scalar> terms;
  VecX gradient;                  ///< Σ w_k dJ_k/dθ (parameters)
  Eigen::MatrixXd term_gradients;  ///< dJ_k/dθ, one column a term (parameters × terms)
  std::vector<Scalar> step_times;
  Snapshot end;
  RunTimings timings;
};

class ControlProblem {
public:
  /// Newton's residual tolerance of the problem's runs at most [-]: the gradient is the
  /// derivative of the converged steps' J, and a value solved only to the run default
  /// (1e-6) is off it by more than the gradient checks' 1e-5 (measured 1.5e-3 in central
  /// differences), which an optimizer's line search would see.
  static constexpr Scalar newton_tolerance = 1e-9;

  /// InputError if t_end ≤ 0, or the controls do not fit the loads. `options`' Newton
  /// tolerance is tightened to newton_tolerance.
  ControlProblem(HexMesh mesh, Material material, ElementTechnology technology, std::optional<FloorSpec> floor,
                 DynamicLoads loads, ControlledLoads controls, Objective objective, Scalar t_end,
                 SimulationOptions options, std::vector<ObstacleSpec> obstacles = {});

  Index size() const { return controls_.size(); }
  const ControlledLoads& controls() const { return controls_; }
  const Objective& objective() const { return objective_; }
  Scalar t_end() const { return t_end_; }
  /// The start's displacement (N×3): the equilibrium under the weight, controlled loads zero [m].
  const NodeArray& initial_displacement() const { return rest_; }

  /// Runs with parameters θ. `gradient`: also dJ/dθ and each term's dJ_k/dθ, in the one
  /// forward-sensitivity pass (InputError for the midpoint and
  /// incremental schemes and "reaction" normal forces). `step_times`: if not empty, the
  /// step end times to take (increasing, ending at t_end), as a gradient's run returned
  /// them, so that values at nearby θ share its step sequence; else the options' steps.
  ControlEvaluation evaluate(const VecX& theta, bool gradient, const std::vector<Scalar>& step_times = {}) const;

private:
  HexMesh mesh_;
  Material material_;
  ElementTechnology technology_;
  std::optional<FloorSpec> floor_;
  std::vector<ObstacleSpec> obstacles_;  // evaluated without gradients: they refuse step sensitivities
  DynamicLoads loads_;
  ControlledLoads controls_;
  Objective objective_;
  Scalar t_end_;
  SimulationOptions options_;
  NodeArray rest_;  // the initial displacement, with the controlled loads zero
};

}  // namespace elastoslide
