#pragma once
/// @file wave_control.hpp
/// The serpenoid travelling wave of loads/moment_field.hpp with its parameters as
/// controls: θ = (A, T, λ, φ) in
///   M_a(Z, t) = e(t) A sin ψ,   ψ = 2π (t/T − Z/λ) + φ,
/// and their derivatives ∂M_a/∂A = e sin ψ, ∂M_a/∂T = −e A cos ψ 2πt/T²,
/// ∂M_a/∂λ = e A cos ψ 2πZ/λ², ∂M_a/∂φ = e A cos ψ. The envelope e(t) is fixed.

#include <vector>

#include "elastoslide/loads/moment_field.hpp"

namespace elastoslide {

class TravellingWaveControl {
public:
  static constexpr Index size = 4;  ///< A [N·m], T [s], λ [m], φ [rad]

  /// InputError without an envelope.
  explicit TravellingWaveControl(Program envelope);

  /// The wave for θ (InputError as TravellingWave's for a bad T or λ).
  Field field(const VecX& theta) const;
  /// ∂M_a(z_k, t)/∂θ_j into row j, column k of `out` (4 × z.size()).
  void gradient(const VecX& theta, Scalar t, const std::vector<Scalar>& z, Eigen::Ref<Eigen::MatrixXd> out) const;

private:
  Program envelope_;
};

}  // namespace elastoslide
