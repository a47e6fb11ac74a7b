#pragma once
/// @file step_controller.hpp
/// Automatic step size from the local error estimate (local_error.hpp), in the manner of
/// the elementary controller of ODE codes (Hairer, Nørsett & Wanner, Solving ODEs I,
/// §II.4) with the limits of FE codes' automatic incrementation (Abaqus, FEBio): a step
/// whose error ratio ρ = error / allowed exceeds 1 is rejected and retried smaller; an
/// accepted one sets the next step to h · clamp(safety · ρ^(−1/3), shrink, growth) (the
/// error is O(h³)), not growing right after a rejection or a Newton failure, nor by less
/// than `hold_below` (a factorization is reused across steps of one size). A Newton
/// failure or an inverted element cuts the step by `cut`. Steps stay within
/// [dt_min, dt_max].

#include <string>

#include "elastoslide/types.hpp"

namespace elastoslide {

struct StepControlOptions {
  /// Displacement error a step may add, its RMS over the body's mass (local_error.hpp), as
  /// a fraction of the body's size [-]. The default keeps the bench's workloads W1, W2 and
  /// W4–W7 within 1 % of their references (README, "Workloads with the public defaults").
  Scalar tolerance = 3.5e-6;
  Scalar dt_max = 0;       ///< largest step [s]; 0: no cap
  Scalar dt_min = 1e-10;   ///< a step cut below this is a SolverError [s]
  Scalar first_step = 0;   ///< the first adaptive step [s]; 0: from the initial acceleration (Simulation)
  Scalar safety = 0.9;     ///< factor on the step the estimate predicts [-]
  Scalar growth = 2.0;     ///< largest growth of the step after an accepted one [-]
  /// A step the estimate would let grow by less than this keeps its size: modified Newton
  /// keeps its factorization only while the mass term M/(βh²) stays put [-].
  Scalar hold_below = 1.25;
  Scalar shrink = 0.2;     ///< largest reduction from the estimate [-]
  Scalar cut = 0.5;        ///< reduction on a Newton failure or an inverted element [-]
  /// false: fixed steps of dt_max (cut on a failure, then growing back by `growth`), no
  /// error control: for Δt studies and the paper's fixed-step scheme.
  bool adaptive = true;
  /// Throws InputError naming the first bad value.
  void validate() const;
};

/// The step size between steps; the Simulation asks it for each step and reports back.
class StepController {
public:
  explicit StepController(const StepControlOptions& options);

  const StepControlOptions& options() const { return options_; }
  /// The step to try next [s].
  Scalar next() const { return next_; }
  void set_next(Scalar h) { next_ = clamp(h); }

  /// A step of size h converged with the error ratio ρ = error / allowed: true if it is
  /// accepted (ρ ≤ 1, or always when not adaptive); either way next() is updated.
  /// `planned`: the step next() had proposed (h is shorter where it lands on a target
  /// time; growth is then measured from the planned step).
  bool converged(Scalar h, Scalar ratio, Scalar planned);
  /// Newton did not converge or an element inverted in a step of size h: next() = cut · h.
  /// False if that is below dt_min.
  bool failed(Scalar h);

private:
  Scalar clamp(Scalar h) const;
  StepControlOptions options_;
  Scalar next_;
  bool hold_ = false;  // no growth right after a rejection or a failure
};

}  // namespace elastoslide
