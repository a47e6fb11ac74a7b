#pragma once
/// @file hex8_kernel_impl.hpp
/// The bodies of the hex8 kernels of hex8_kernel.hpp (see there for the elements and
/// their energies). Included only by hex8_kernel_variant.cpp, which compiles them once per
/// instruction set; the rest of the core calls them through hex8_kernel.hpp's dispatch.

#include "elastoslide/element/hex8_kernel.hpp"

namespace elastoslide {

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

/// Full-integration (2×2×2) element, with the fibre stress `fibre` if given. Adds to
/// `out`; returns false on det F ≤ 0.
template <class Law>
bool plain(const Law& law, const hex8::Geometry& geo, const Mat83& u, const ElementOutput& out, const FibreStress* fibre) {
  return add_points(geo, u, 1, [&](int p, const Mat3& e, Mat3& s, Scalar& w, Mat6* c) {
    if (!law.response(e, s, w, c)) return false;
    weigh(geo.dvol[p - 1], s, w, c);
    add_fibre_stress(fibre, p - 1, geo.dvol[p - 1], s);
    return true;
  }, out);
}

/// Mean-strain element with energy-sampling stabilization (see the file comment).
/// `stab` is the same law with stabilization_constants(); `phi` from
/// stabilization_parameter(); the fibre stress `fibre`, if given, acts at the Gauss points
/// with their full volume. Adds to `out`; returns false on det F ≤ 0.
template <class Law>
bool stabilized(const Law& law, const Law& stab, Scalar phi, const hex8::Geometry& geo, const Mat83& u,
                const ElementOutput& out, const FibreStress* fibre) {
  return add_points(geo, u, 0, [&](int p, const Mat3& e, Mat3& s, Scalar& w, Mat6* c) {
    if (p > 0) {  // Gauss point p − 1: φ W_s
      if (!stab.response(e, s, w, c)) return false;
      weigh(phi * geo.dvol[p - 1], s, w, c);
      add_fibre_stress(fibre, p - 1, geo.dvol[p - 1], s);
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
    weigh(geo.volume, s, w, c);
    return true;
  }, out);
}

}  // namespace hex8_detail

}  // namespace elastoslide
