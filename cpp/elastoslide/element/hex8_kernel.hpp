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
#include <array>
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

namespace hex8_detail {

/// Adds the UPPER 8-row slabs of one point's tangent to k, from F and the point's
/// weighted S and ℂ (w S, w ℂ; grad: dN/dX there). The lower part below the slabs is left
/// stale: finish_tangent() mirrors it once per element.
///
/// Layout, chosen for SIMD: Bᵀ (24×6, column-major, δE = B δu in engineering Voigt) and
/// (ℂB)ᵀ = Bᵀℂ are tall matrices whose 24-long columns are three 8-double vectors;
/// column j of Bᵀ(ℂB) is then Bᵀ times the j-th row of Bᵀℂ, computed only for the
/// 8-row slabs that reach the diagonal (rows < 8⌈(j+1)/8⌉): 2/3 of the full product.
template <class Grad>
void add_point_tangent(const Grad& grad, const Mat3& f, const Mat3& s, const Mat6& c, Mat24& k) {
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
  const Eigen::Matrix<Scalar, 24, 6> cbt = bt * c;  // (ℂB)ᵀ, ℂ symmetric
  for (int j = 0; j < 24; ++j) {
    const Vec6 cb = cbt.row(j).transpose();
    k.col(j).segment<8>(0).noalias() += bt.topRows<8>() * cb;
    if (j >= 8) k.col(j).segment<8>(8).noalias() += bt.middleRows<8>(8) * cb;
    if (j >= 16) k.col(j).segment<8>(16).noalias() += bt.bottomRows<8>() * cb;
  }
  // Geometric stiffness δ_ij ∇N_aᵀ S ∇N_b, upper node blocks (a ≤ b).
  const Eigen::Matrix<Scalar, 8, 3> gs = grad * s;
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

/// Adds the energy, force and (if out.tangent) tangent of an element's points p ∈
/// [first, 9): p = 0 the mean gradient, p = q + 1 Gauss point q (Geometry::gradients).
/// `point(p, E, S, W, ℂ)` sets the point's weighted stress w_p S, energy w_p W and, if ℂ
/// is not null, w_p ℂ; false if the law rejects E. The nine displacement gradients come
/// from one product H = uᵀ G, and the force f_a = Σ_p (w_p F_p S_p) ∇N_a,p from one
/// more, G (w P)ᵀ stacked. Returns false if a point has det F ≤ 0 or a rejected strain
/// (the result is then incomplete).
template <class Point>
bool add_points(const hex8::Geometry& geo, const Mat83& u, int first, Point&& point, const ElementOutput& out) {
  // lazyProduct: coefficient-wise, as Eigen does for small products only below 20 in sum of sizes.
  const Eigen::Matrix<Scalar, 3, 27> h = u.transpose().lazyProduct(geo.gradients);
  Eigen::Matrix<Scalar, 3, 27> wp = Eigen::Matrix<Scalar, 3, 27>::Zero();  // columns 3p…3p+2: w_p P_p
  bool ok = true;
  for (int p = first; p < 9; ++p) {
    Mat3 f, e, s;
    Mat6 c;  // read only with a tangent
    Scalar w;
    if (!point_kinematics(h.middleCols<3>(3 * p), f, e) || !point(p, e, s, w, out.tangent ? &c : nullptr)) {
      ok = false;
      continue;
    }
    out.energy += w;
    wp.middleCols<3>(3 * p).noalias() = f * s;
    if (out.tangent) add_point_tangent(geo.gradients.middleCols<3>(3 * p), f, s, c, *out.tangent);
  }
  const Mat83 fa = geo.gradients.lazyProduct(wp.transpose());
  for (int a = 0; a < 8; ++a) out.force.segment<3>(3 * a) += fa.row(a).transpose();
  finish_tangent(out);
  return ok;
}

/// Scales a point's S, W and (if given) ℂ by its weight w.
inline void weigh(Scalar w, Mat3& s, Scalar& energy, Mat6* c) {
  s *= w;
  energy *= w;
  if (c) *c *= w;
}

/// Adds Gauss point q's fibre stress, if any, weighted by its volume dvol, to its S.
inline void add_fibre_stress(const FibreStress* fibre, int q, Scalar dvol, Mat3& s) {
  if (fibre) s(2, 2) += dvol * (*fibre)[q];
}

}  // namespace hex8_detail

/// Full-integration (2×2×2) element, with the fibre stress `fibre` if given. Adds to
/// `out`; returns false on det F ≤ 0.
template <class Law>
bool plain_element(const Law& law, const hex8::Geometry& geo, const Mat83& u, const ElementOutput& out,
                   const FibreStress* fibre = nullptr) {
  return hex8_detail::add_points(geo, u, 1, [&](int p, const Mat3& e, Mat3& s, Scalar& w, Mat6* c) {
    if (!law.response(e, s, w, c)) return false;
    hex8_detail::weigh(geo.dvol[p - 1], s, w, c);
    hex8_detail::add_fibre_stress(fibre, p - 1, geo.dvol[p - 1], s);
    return true;
  }, out);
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
/// stabilization_parameter(); the fibre stress `fibre`, if given, acts at the Gauss points
/// with their full volume. Adds to `out`; returns false on det F ≤ 0.
template <class Law>
bool stabilized_element(const Law& law, const Law& stab, Scalar phi, const hex8::Geometry& geo, const Mat83& u,
                        const ElementOutput& out, const FibreStress* fibre = nullptr) {
  return hex8_detail::add_points(geo, u, 0, [&](int p, const Mat3& e, Mat3& s, Scalar& w, Mat6* c) {
    if (p > 0) {  // Gauss point p − 1: φ W_s
      if (!stab.response(e, s, w, c)) return false;
      hex8_detail::weigh(phi * geo.dvol[p - 1], s, w, c);
      hex8_detail::add_fibre_stress(fibre, p - 1, geo.dvol[p - 1], s);
      return true;
    }
    // The two mean-strain terms V W(F̄) − φ V W_s(F̄) share F̄ and B: one point with
    // S − φ S_s and ℂ − φ ℂ_s.
    Mat3 s_stab;
    Mat6 c_stab;
    Scalar w_stab;
    if (!law.response(e, s, w, c) || !stab.response(e, s_stab, w_stab, c ? &c_stab : nullptr)) return false;
    s -= phi * s_stab;
    w -= phi * w_stab;
    if (c) *c -= phi * c_stab;
    hex8_detail::weigh(geo.volume, s, w, c);
    return true;
  }, out);
}

template <class Law>
bool stabilized_element(const Law& law, const Law& stab, Scalar phi, const hex8::Geometry& geo, const Mat83& u,
                        bool with_tangent, ElementResult& out) {
  return stabilized_element(law, stab, phi, geo, u, ElementOutput(out, with_tangent));
}

}  // namespace elastoslide
