#pragma once
/// @file hex8_kernel.hpp
/// Total Lagrangian hex8 kernels: strain energy, internal force ∫ Bᵀ S dV and
/// consistent tangent (material part Bᵀ ℂ B plus geometric part ∇Nᵀ S ∇N: the
/// paper's K + K_NL + K_S of (2.11)). Pure functions of the element's reference
/// geometry, its nodal displacements and the material.
///
/// Two element technologies:
/// - `plain`: full 2×2×2 Gauss integration. Locks in bending (parasitic shear, and
///   volumetric locking as ν → 0.5); kept to show the difference.
/// - `stabilized` (default): the mean-strain hexahedron with energy-sampling
///   stabilization of P. Krysl, "Mean-strain 8-node hexahedron with optimized
///   energy-sampling stabilization for large-strain deformation", IJNME 103 (2015)
///   650–670. The element energy is
///       Π_e = V W(F̄) + φ [ Σ_q w_q W_s(F_q) − V W_s(F̄) ],
///   F̄ the volume-averaged deformation gradient, W_s the same law with the
///   stabilization constants (E_s = E, ν_s = 0). Why this one: it is a sum of
///   hyperelastic energies, so it is objective, passes the patch test (the bracket
///   vanishes for homogeneous F), has an exact symmetric tangent, and its hourglass
///   stiffness comes from a compatible full-integration energy with no
///   enhanced-strain parameters, so it does not develop the spurious hourglass
///   instability of EAS/incompatible modes under compression (Wriggers & Reese
///   1996). The volumetric response sits only in W(F̄) (one constraint per element:
///   no volumetric locking), and ν_s = 0 keeps it out of the stabilization too.
///   φ follows Krysl's rule "choose φ so that the element bends correctly", derived
///   here with the Poisson contraction included (see stabilization_parameter()).
///
/// The kernels' bodies (hex8_kernel_impl.hpp) are compiled once per instruction set
/// (hex8_kernel_variant.cpp); plain_element() and stabilized_element() call the set
/// kernel_isa.hpp chose for this CPU, or the one they are given.

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <type_traits>

#include "elastoslide/element/hex8.hpp"
#include "elastoslide/element/hex8_kernel_abi.hpp"
#include "elastoslide/element/kernel_isa.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/material/elastic_constants.hpp"
#include "elastoslide/material/neo_hookean.hpp"
#include "elastoslide/material/st_venant_kirchhoff.hpp"

namespace elastoslide {

enum class ElementTechnology { plain, stabilized };

/// "stabilized" | "plain" -> ElementTechnology; InputError naming the value otherwise.
inline ElementTechnology parse_element_technology(const std::string& name) {
  if (name == "stabilized") return ElementTechnology::stabilized;
  if (name == "plain") return ElementTechnology::plain;
  throw InputError("unknown element '" + name + "': choose 'stabilized' (default) or 'plain'");
}

/// Energy [J], internal force [N] (24, node-major) and tangent [N/m] (24×24) of one element.
struct ElementResult {
  Scalar energy = 0;
  Vec24 force = Vec24::Zero();
  Mat24 tangent = Mat24::Zero();
  void clear() { energy = 0; force.setZero(); tangent.setZero(); }
};

/// Where a kernel adds its results: energy, force and, if `tangent` is not null, the
/// tangent (which must be symmetric on entry, e.g. zero). Lets the assembly pass its own
/// element buffers, and skip the tangent's storage for a residual alone.
struct ElementOutput {
  Scalar& energy;
  Vec24& force;
  Mat24* tangent;
  ElementOutput(Scalar& energy_, Vec24& force_, Mat24* tangent_) : energy(energy_), force(force_), tangent(tangent_) {}
  ElementOutput(ElementResult& r, bool with_tangent) : ElementOutput(r.energy, r.force, with_tangent ? &r.tangent : nullptr) {}
};

/// An active fibre stress σ at each of the 8 Gauss points [Pa]: the second Piola–Kirchhoff
/// stress σ e_Z ⊗ e_Z added to the material's there, with no energy of its own (the active
/// moments' muscle stress, active_moment.hpp). Adding it to S gives its force
/// ∫ σ (∂N_a/∂Z) F e_Z dV and its load stiffness through the geometric term.
using FibreStress = std::array<Scalar, 8>;

/// F = I + H and the Green strain E = ½(H + Hᵀ + HᵀH) (not ½(FᵀF − I): no cancellation
/// at small strain) from the displacement gradient H; false if det F ≤ 0.
inline bool point_kinematics(const Mat3& h, Mat3& f, Mat3& e) {
  f = Mat3::Identity() + h;
  e = 0.5 * (h + h.transpose() + h.transpose() * h);
  return f.determinant() > 0;
}

/// Stabilization parameter φ of an element of a body whose long axis is Z, for a
/// material of Poisson's ratio ν.
///
/// Within a rectangular element of edges a_z (the edge most aligned with Z), a_x, a_y,
/// pure bending in the x–z plane leaves, after the mean strain is removed, the
/// fluctuation ε_zz = κξ, ε_yy = −νκξ (the Poisson contraction, tied to the mean by
/// compatibility), and the parasitic shears γ_xz = κζ and γ_xy = −νκη that a
/// trilinear field cannot avoid (ξ, η, ζ centred coordinates). The stabilization
/// energy of that field with E_s = E, ν_s = 0 is (E/2)κ²⟨ξ²⟩ [1 + ν² + ½((a_z/a_x)² +
/// ν²(a_y/a_x)²)]; setting φ times it equal to the exact (E/2)κ²⟨ξ²⟩ gives
///   φ = 1 / [1 + ν² + ½ ((a_z/a_x)² + ν² (a_y/a_x)²)],
/// taken for the worse of the two bending planes. For ν = 0 this is Krysl's
/// φ = Φ/(1+Φ), Φ = 2 a_x²/a_z².
inline Scalar stabilization_parameter(const hex8::Geometry& geo, Scalar poisson) {
  int axial = 0;
  for (int j = 1; j < 3; ++j)
    if (std::abs(geo.edges(2, j)) / geo.edges.col(j).norm() > std::abs(geo.edges(2, axial)) / geo.edges.col(axial).norm())
      axial = j;
  const Scalar az = geo.edges.col(axial).norm();
  const Scalar a1 = geo.edges.col((axial + 1) % 3).norm(), a2 = geo.edges.col((axial + 2) % 3).norm();
  const Scalar nu2 = poisson * poisson;
  auto bending = [&](Scalar lateral, Scalar other) {
    return (az / lateral) * (az / lateral) + nu2 * (other / lateral) * (other / lateral);
  };
  return 1 / (1 + nu2 + 0.5 * std::max(bending(a1, a2), bending(a2, a1)));
}

/// Stabilization constants: E_s = E, ν_s = 0 (no volumetric stiffness in the
/// stabilization, hence no volumetric locking), same density.
inline ElasticConstants stabilization_constants(const ElasticConstants& c) {
  return ElasticConstants(c.young, 0.0, c.density);
}

namespace hex8_detail {

/// The call of one element to a kernel table: the arguments' addresses.
inline ElastoslideHex8Call call_of(const void* law, const void* stab, Scalar phi, const hex8::Geometry& geo,
                                   const Mat83& u, const ElementOutput& out, const FibreStress* fibre) {
  return {law, stab, phi, &geo, u.data(), &out.energy, out.force.data(), out.tangent ? out.tangent->data() : nullptr,
          fibre ? fibre->data() : nullptr};
}

template <class Law>
constexpr bool is_kernel_law = std::is_same_v<Law, StVenantKirchhoff> || std::is_same_v<Law, NeoHookean>;

}  // namespace hex8_detail

/// Full-integration (2×2×2) element, with the fibre stress `fibre` if given, evaluated by
/// `kernels` (default: the set chosen for this CPU). Adds to `out`; returns false on det F ≤ 0.
template <class Law>
bool plain_element(const Law& law, const hex8::Geometry& geo, const Mat83& u, const ElementOutput& out,
                   const FibreStress* fibre = nullptr, const ElastoslideHex8Kernels& kernels = active_hex8_kernels()) {
  static_assert(hex8_detail::is_kernel_law<Law>, "the hex8 kernels are compiled for StVenantKirchhoff and NeoHookean");
  const ElastoslideHex8Call c = hex8_detail::call_of(&law, nullptr, 0, geo, u, out, fibre);
  return std::is_same_v<Law, StVenantKirchhoff> ? kernels.plain_st_venant_kirchhoff(&c) : kernels.plain_neo_hookean(&c);
}

template <class Law>
bool plain_element(const Law& law, const hex8::Geometry& geo, const Mat83& u, bool with_tangent, ElementResult& out) {
  return plain_element(law, geo, u, ElementOutput(out, with_tangent));
}

/// Mean-strain element with energy-sampling stabilization (see the file comment).
/// `stab` is the same law with stabilization_constants(); `phi` from
/// stabilization_parameter(); the fibre stress `fibre`, if given, acts at the Gauss points
/// with their full volume; `kernels` as for plain_element(). Adds to `out`; returns false
/// on det F ≤ 0.
template <class Law>
bool stabilized_element(const Law& law, const Law& stab, Scalar phi, const hex8::Geometry& geo, const Mat83& u,
                        const ElementOutput& out, const FibreStress* fibre = nullptr,
                        const ElastoslideHex8Kernels& kernels = active_hex8_kernels()) {
  static_assert(hex8_detail::is_kernel_law<Law>, "the hex8 kernels are compiled for StVenantKirchhoff and NeoHookean");
  const ElastoslideHex8Call c = hex8_detail::call_of(&law, &stab, phi, geo, u, out, fibre);
  return std::is_same_v<Law, StVenantKirchhoff> ? kernels.stabilized_st_venant_kirchhoff(&c)
                                                : kernels.stabilized_neo_hookean(&c);
}

template <class Law>
bool stabilized_element(const Law& law, const Law& stab, Scalar phi, const hex8::Geometry& geo, const Mat83& u,
                        bool with_tangent, ElementResult& out) {
  return stabilized_element(law, stab, phi, geo, u, ElementOutput(out, with_tangent));
}

}  // namespace elastoslide
