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

#include <algorithm>
#include <cmath>
#include <string>

#include "elastoslide/element/hex8.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/material/elastic_constants.hpp"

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

/// Deformation gradient F = I + Σ_a u_a ⊗ ∇N_a from material gradients `grad` (8×3)
/// and nodal displacements `u` (8×3).
inline Mat3 deformation_gradient(const Mat83& grad, const Mat83& u) {
  return Mat3::Identity() + u.transpose() * grad;
}

namespace hex8_detail {

/// Adds weight w times a point's force and (if out.tangent) the UPPER 8-row slabs of its
/// tangent, from F, S and ℂ at the point (grad: dN/dX there). The tangent's lower part
/// below the slabs is left stale: finish_tangent() mirrors it once per element.
///
/// Layout, chosen for SIMD: Bᵀ (24×6, column-major, δE = B δu in engineering Voigt) and
/// (ℂB)ᵀ = Bᵀ(wℂ) are tall matrices whose 24-long columns are three 8-double vectors;
/// column j of Bᵀ(ℂB) is then Bᵀ times the j-th row of Bᵀ(wℂ), computed only for the
/// 8-row slabs that reach the diagonal (rows < 8⌈(j+1)/8⌉): 2/3 of the full product.
inline void add_point(const Mat83& grad, Scalar w, const Mat3& f, const Mat3& s, const Mat6& c, const ElementOutput& out) {
  // f_a = P ∇N_a with P = F S the first Piola–Kirchhoff stress.
  const Eigen::Matrix<Scalar, 8, 3> fa = grad * (w * f * s).transpose();
  for (int a = 0; a < 8; ++a) out.force.segment<3>(3 * a) += fa.row(a).transpose();
  if (!out.tangent) return;
  Mat24& k = *out.tangent;

  Eigen::Matrix<Scalar, 24, 6> bt;
  for (int a = 0; a < 8; ++a) {
    const Scalar g0 = grad(a, 0), g1 = grad(a, 1), g2 = grad(a, 2);
    for (int i = 0; i < 3; ++i) {
      const int row = 3 * a + i;
      bt(row, 0) = f(i, 0) * g0;
      bt(row, 1) = f(i, 1) * g1;
      bt(row, 2) = f(i, 2) * g2;
      bt(row, 3) = f(i, 0) * g1 + f(i, 1) * g0;
      bt(row, 4) = f(i, 1) * g2 + f(i, 2) * g1;
      bt(row, 5) = f(i, 2) * g0 + f(i, 0) * g2;
    }
  }
  const Eigen::Matrix<Scalar, 24, 6> cbt = bt * (w * c);  // (ℂB)ᵀ, ℂ symmetric
  for (int j = 0; j < 24; ++j) {
    const Vec6 cb = cbt.row(j).transpose();
    k.col(j).segment<8>(0).noalias() += bt.topRows<8>() * cb;
    if (j >= 8) k.col(j).segment<8>(8).noalias() += bt.middleRows<8>(8) * cb;
    if (j >= 16) k.col(j).segment<8>(16).noalias() += bt.bottomRows<8>() * cb;
  }
  // Geometric stiffness δ_ij ∇N_aᵀ S ∇N_b, upper node blocks (a ≤ b).
  const Eigen::Matrix<Scalar, 8, 3> gs = grad * (w * s);
  for (int b = 0; b < 8; ++b)
    for (int a = 0; a <= b; ++a) {
      const Scalar g = gs.row(a).dot(grad.row(b));
      for (int i = 0; i < 3; ++i) k(3 * a + i, 3 * b + i) += g;
    }
}

/// Mirrors the upper triangle of an element tangent into the lower one.
inline void finish_tangent(const ElementOutput& out) {
  if (!out.tangent) return;
  Mat24& k = *out.tangent;
  for (int j = 0; j < 24; ++j)
    for (int i = j + 1; i < 24; ++i) k(i, j) = k(j, i);
}

/// H, F and the Green strain E = ½(H + Hᵀ + HᵀH) (not ½(FᵀF − I): no cancellation at
/// small strain) at a point; false if det F ≤ 0.
inline bool point_kinematics(const Mat83& grad, const Mat83& u, Mat3& f, Mat3& e) {
  const Mat3 h = u.transpose() * grad;  // displacement gradient H
  f = Mat3::Identity() + h;
  e = 0.5 * (h + h.transpose() + h.transpose() * h);
  return f.determinant() > 0;
}

/// One point of weight w: energy, force and the upper tangent slabs (see add_point).
template <class Law>
bool add_law_point(const Law& law, const Mat83& grad, Scalar w, const Mat83& u, const ElementOutput& out) {
  Mat3 f, e, s;
  Mat6 c;  // read by add_point only with a tangent
  Scalar energy;
  if (!point_kinematics(grad, u, f, e) || !law.response(e, s, energy, out.tangent ? &c : nullptr)) return false;
  out.energy += w * energy;
  add_point(grad, w, f, s, c, out);
  return true;
}

}  // namespace hex8_detail

/// Adds `scale` times one integration point's energy, force and (if `with_tangent`)
/// tangent to `out`; `dvol` is the point's reference volume. Returns false if
/// det F ≤ 0 or the law rejects the strain (the result is then incomplete).
template <class Law>
bool add_integration_point(const Law& law, const Mat83& grad, Scalar dvol, const Mat83& u, Scalar scale,
                           bool with_tangent, ElementResult& out) {
  const ElementOutput o(out, with_tangent);
  const bool ok = hex8_detail::add_law_point(law, grad, scale * dvol, u, o);
  hex8_detail::finish_tangent(o);
  return ok;
}

/// Full-integration (2×2×2) element. Adds to `out`; returns false on det F ≤ 0.
template <class Law>
bool plain_element(const Law& law, const hex8::Geometry& geo, const Mat83& u, const ElementOutput& out) {
  bool ok = true;
  for (int q = 0; q < 8; ++q) ok &= hex8_detail::add_law_point(law, geo.grad[q], geo.dvol[q], u, out);
  hex8_detail::finish_tangent(out);
  return ok;
}

template <class Law>
bool plain_element(const Law& law, const hex8::Geometry& geo, const Mat83& u, bool with_tangent, ElementResult& out) {
  return plain_element(law, geo, u, ElementOutput(out, with_tangent));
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

/// Mean-strain element with energy-sampling stabilization (see the file comment).
/// `stab` is the same law with stabilization_constants(); `phi` from
/// stabilization_parameter(). Adds to `out`; returns false on det F ≤ 0.
template <class Law>
bool stabilized_element(const Law& law, const Law& stab, Scalar phi, const hex8::Geometry& geo, const Mat83& u,
                        const ElementOutput& out) {
  // The two mean-strain terms V W(F̄) − φ V W_s(F̄) share F̄ and B: one point with
  // S = S − φ S_s and ℂ = ℂ − φ ℂ_s.
  Mat3 f, e, s, s_stab;
  Mat6 c, c_stab;  // only with a tangent
  Scalar w, w_stab;
  const bool tangent = out.tangent != nullptr;
  bool ok = hex8_detail::point_kinematics(geo.mean_grad, u, f, e) &&
            law.response(e, s, w, tangent ? &c : nullptr) && stab.response(e, s_stab, w_stab, tangent ? &c_stab : nullptr);
  if (ok) {
    out.energy += geo.volume * (w - phi * w_stab);
    if (tangent) c -= phi * c_stab;
    hex8_detail::add_point(geo.mean_grad, geo.volume, f, s - phi * s_stab, c, out);
  }
  for (int q = 0; q < 8; ++q) ok &= hex8_detail::add_law_point(stab, geo.grad[q], phi * geo.dvol[q], u, out);
  hex8_detail::finish_tangent(out);
  return ok;
}

template <class Law>
bool stabilized_element(const Law& law, const Law& stab, Scalar phi, const hex8::Geometry& geo, const Mat83& u,
                        bool with_tangent, ElementResult& out) {
  return stabilized_element(law, stab, phi, geo, u, ElementOutput(out, with_tangent));
}

}  // namespace elastoslide
