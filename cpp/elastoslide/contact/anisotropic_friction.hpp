#pragma once
/// @file anisotropic_friction.hpp
/// Friction that depends on the body's own axis (snake belly scales; Hu, Nirody, Scott &
/// Shelley, PNAS 106 (2009) 10081). At a contact point the local axis t is the in-plane
/// unit projection of F e_Z (the material's long axis there), n = e_Y × t; in (X, Z)
/// components n = (t_Z, −t_X). Coefficients: μ_forward when sliding head-ward (v·t > 0),
/// μ_backward tail-ward, μ_lateral across.
///
/// - direction (default): the paper's regularized direction ŭ = Φ_ε(v) of (3.5), split
///   on the body frame:  f = −N [μ_lat (ŭ·n) n + μ_long (ŭ·t) t]
///   = −N [μ_lat ŭ + (μ_long − μ_lat)(ŭ·t) t].  With equal coefficients this is the
///   isotropic law −μ N Φ_ε(v) exactly. PyElastica's current rod-plane contact splits
///   the same way (RodPlaneContactWithAnisotropicFriction, and AnisotropicFrictionalPlane
///   through the same kernel, _calculate_contact_forces_rod_plane_with_anisotropic_friction:
///   the unit total slip velocity's axial and sideways parts, each times its coefficient).
/// - per_axis: each body-frame component regularized on its own, as early PyElastica
///   releases did (elastica.interaction.anisotropic_friction: the sign of each component
///   apart):  f = −N [μ_lat φ_ε(v·n) n + μ_long φ_ε(v·t) t],  φ_ε the scalar
///   (3.5). It is not isotropic even with equal coefficients: sliding at 45° to the axis
///   well above ε its resultant is √2 μ N, along (−1, −1)/√2 in the body frame, where
///   the direction form gives μ N against the velocity.
///
/// μ_long switches between backward and forward over the ε scale of the velocity along
/// the axis, so that the law stays C¹:  μ_long = μ̄ + δ ψ(v·t/ε), μ̄ = (μ_f + μ_b)/2,
/// δ = (μ_f − μ_b)/2, ψ(s) = s (3 − s²)/2 for |s| < 1, sign(s) beyond.
///
/// The tangent has a velocity part −∂f/∂v (non-symmetric for the direction form once the
/// coefficients differ) and an axis part −∂f/∂g with respect to the unnormalized in-plane
/// axis g (t = g/|g|), through which the force turns with the body: the step matrix is
/// then non-symmetric and solved by LU (linear_solver.hpp).

#include <string>

#include "elastoslide/contact/regularized_coulomb.hpp"

namespace elastoslide {

/// Body-frame friction coefficients [-], each finite and ≥ 0.
struct FrictionCoefficients {
  Scalar forward = 1, backward = 1, lateral = 1;
  bool isotropic() const { return forward == backward && backward == lateral; }
  /// InputError naming the coefficient that is negative or not finite.
  void validate() const;
};

enum class AnisotropicForm { direction, per_axis };

/// "direction" | "per_axis"; InputError naming the value otherwise.
AnisotropicForm parse_anisotropic_form(const std::string& name);
const char* anisotropic_form_name(AnisotropicForm form);

/// The friction force of one contact point and its derivatives.
struct BodyFrameFriction {
  Vec2 force;         ///< f (X, Z) [N]
  Mat2 damping;       ///< −∂f/∂v [N·s/m]
  Mat2 axis_stiffness;  ///< −∂f/∂g, g the unnormalized in-plane axis (X, Z) [N per unit of g]
};

/// f at sliding velocity `velocity` (X, Z) [m/s] with normal force `normal` [N] (clipped
/// at 0) and in-plane axis `axis` (X, Z components of F e_Z, |axis| > 0).
BodyFrameFriction body_frame_friction(FrictionLaw law, AnisotropicForm form, const FrictionCoefficients& mu,
                                      Scalar normal, Scalar epsilon, const Vec2& velocity, const Vec2& axis);

}  // namespace elastoslide
