#pragma once
/// @file controlled_loads.hpp
/// Which loads of a run the parameter vector θ drives, and how: couples whose moment is a
/// basis program (program_basis.hpp) and active moments that are a travelling wave
/// (wave_control.hpp). θ holds the couples' coefficients in order, then each wave's
/// (A, T, λ, φ). Every load's value is linear in its moment, so ∂f/∂θ_j is the load
/// evaluated with the moments ∂M/∂θ_j (couple_gradient(), active_gradient()).

#include <vector>

#include "elastoslide/control/program_basis.hpp"
#include "elastoslide/control/wave_control.hpp"
#include "elastoslide/model/simulation.hpp"

namespace elastoslide {

/// Couple `couple` of the run (its index in DynamicLoads::couples) follows `basis`.
struct CoupleControl {
  Index couple;
  Basis basis;
};

/// Active moment `active_moment` of the run is the wave of TravellingWaveControl.
struct WaveControl {
  Index active_moment;
  TravellingWaveControl wave;
};

class ControlledLoads {
public:
  /// InputError if a load is controlled twice or a basis is missing.
  ControlledLoads(std::vector<CoupleControl> couples, std::vector<WaveControl> waves);

  Index size() const { return size_; }  ///< number of parameters
  const std::vector<CoupleControl>& couples() const { return couples_; }
  const std::vector<WaveControl>& waves() const { return waves_; }

  /// `base` with the controlled loads set from θ. InputError if θ has the wrong size or a
  /// control names a load `base` lacks.
  DynamicLoads apply(const HexMesh& mesh, const DynamicLoads& base, const VecX& theta) const;
  /// `base` with every controlled load zero: the θ-independent state at rest.
  DynamicLoads at_rest(const HexMesh& mesh, const DynamicLoads& base) const;

  /// ∂M_k/∂θ of each of `num_couples` couples at t into row k of `out` (num_couples × size()).
  void couple_gradient(Scalar t, Index num_couples, Eigen::MatrixXd& out) const;
  /// ∂M_a/∂θ at the stations of each active moment k at t into out[k] (size() × stations).
  void active_gradient(const VecX& theta, Scalar t, const std::vector<ActiveMoment>& active,
                       std::vector<Eigen::MatrixXd>& out) const;

private:
  void check(const DynamicLoads& base) const;
  std::vector<CoupleControl> couples_;
  std::vector<WaveControl> waves_;
  std::vector<Index> offset_;  // of each control's parameters in θ: couples, then waves
  Index size_ = 0;
  mutable VecX work_;
};

}  // namespace elastoslide
