#pragma once
/// @file active_moment.hpp
/// An internal active (muscle) bending moment M_a(Z, t) about the body's +Y axis (in the
/// plane) or its lateral +X axis (out of the plane, lifting), applied as an active fibre
/// stress along the body's axis: the second Piola–Kirchhoff stress
///   S_a = σ_a e_Z ⊗ e_Z,   σ_a(X, Z, t) = M_a(Z, t) (X − X̄) / I   (axis Y),
/// linear across the width, whose resultant on every cross-section is the bending
/// moment M_a (∫ σ_a (X − X̄) dA = M_a) with no axial force. M_a > 0 tensions the +X
/// side: the body curves toward +X, as under a tail couple −M_a with a head couple +M_a.
/// About X the lever is the height instead, σ_a = M_a (Y − Ȳ) / I_X: M_a > 0 tensions the
/// top (+Y) side and the body curves up, toward +Y (a clamped tail's head rises; a body
/// lying on the floor raises its ends). Both may act together (two active moments).
///
/// Being a stress, it adds ∫ σ_a E_ZZ dV to the potential, whose nodal forces
///   f_a = ∫ σ_a (∂N_a/∂Z) F e_Z dV
/// sum to zero and have zero moment about any point for any deformation (F S_a Fᵀ is
/// symmetric): muscles move the body only through friction. The load stiffness is
/// ∫ σ_a (∂N_a/∂Z)(∂N_b/∂Z) dV · 1 (symmetric, within the element): the geometric
/// stiffness of S_a, which the element kernels add with their own (hex8_kernel.hpp).
///
/// X̄ and I are the section's at each station (the 2×2×2 Gauss points' distinct Z, where M_a
/// is sampled and σ_a evaluated): X̄(Z) = ∫ X dA / A, I(Z) = ∫ (X − X̄)² dA over the section
/// Z (Y in place of X about the X axis), so a profiled or round body bends at M_a / (E I(Z))
/// everywhere. They come from the Gauss points' own area shares, so ∫ σ_a (X − X̄) dA = M_a
/// holds in the element quadrature. That needs elements between sections Z = const (∂Z/∂ξ =
/// ∂Z/∂η = 0: the structured beams); a mesh of other elements is taken as prismatic, with the
/// mean section's X̄ = ∫ X dV / V and I = ∫ (X − X̄)² dV / L, L its length.

#include <string>
#include <vector>

#include "elastoslide/element/hex8.hpp"
#include "elastoslide/element/hex8_kernel.hpp"
#include "elastoslide/loads/moment_field.hpp"
#include "elastoslide/mesh/hex_mesh.hpp"

namespace elastoslide {

/// The axis an active moment bends about: Y (in the plane) or X (out of it).
enum class BendingAxis { Y, X };

/// "Y" | "X"; InputError naming the value otherwise.
BendingAxis parse_bending_axis(const std::string& name);

class ActiveMoment {
public:
  ActiveMoment(const HexMesh& mesh, Field field, BendingAxis axis = BendingAxis::Y);

  BendingAxis axis() const { return axis_; }
  /// Distinct Z of the Gauss points, increasing [m]: where M_a is sampled.
  const std::vector<Scalar>& stations() const { return stations_; }
  /// M_a at the stations at time t into `moments` [N·m].
  void sample(Scalar t, std::vector<Scalar>& moments) const { field_->sample(t, stations_, moments); }
  Scalar next_kink(Scalar t) const { return field_->next_kink(t); }
  /// X̄ (Ȳ about X) of the section at each station [m].
  const std::vector<Scalar>& centroids() const { return centroids_; }
  /// I (I_X about X) of the section at each station [m⁴].
  const std::vector<Scalar>& second_moments() const { return second_moments_; }

  /// σ_a at the Gauss points of element e for the moments `moments` at the stations [Pa]
  /// (the element kernels add it to their stress: hex8_kernel.hpp's FibreStress).
  void add_fibre_stress(Index e, const std::vector<Scalar>& moments, FibreStress& sigma) const {
    for (int q = 0; q < 8; ++q) {
      const std::size_t k = 8 * static_cast<std::size_t>(e) + q;
      sigma[q] += moments[station_of_[k]] * lever_[k];
    }
  }
  /// Adds element e's active nodal forces f_a (24) for the moments `moments` at the
  /// stations; `geometry` is the element's, `u` its nodal displacements. (Newton's
  /// evaluations take them, with their stiffness, from the element kernel instead:
  /// add_fibre_stress().)
  void add_element(Index e, const hex8::Geometry& geometry, const Mat83& u, const std::vector<Scalar>& moments,
                   Vec24& force) const;

private:
  Field field_;
  BendingAxis axis_;
  std::vector<Scalar> stations_;
  std::vector<Index> station_of_;  // per Gauss point (8 e + q)
  std::vector<Scalar> lever_;      // (X_q − X̄) / I per Gauss point [1/m³]
  std::vector<Scalar> centroids_, second_moments_;  // per station
};

}  // namespace elastoslide
