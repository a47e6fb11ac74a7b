#pragma once
/// @file neo_hookean.hpp
/// Compressible Neo-Hookean material (Ciarlet/Simo form), stable in compression:
///   W = μ/2 (tr C - 3) - μ ln J + λ/2 (ln J)²,   C = 2E + I,  J = √det C,
///   S = μ (I - C⁻¹) + λ ln J C⁻¹,
///   ℂ = λ C⁻¹⊗C⁻¹ + 2(μ - λ ln J) 𝕀_{C⁻¹},  𝕀_{C⁻¹,IJKL} = ½(C⁻¹_IK C⁻¹_JL + C⁻¹_IL C⁻¹_JK).
/// It linearizes to the same (λ, μ) as St. Venant–Kirchhoff at E = 0.

#include <cmath>

#include "elastoslide/material/elastic_constants.hpp"

namespace elastoslide {

class NeoHookean {
public:
  explicit NeoHookean(const ElasticConstants& constants)
      : constants_(constants), lambda_(constants.lambda()), mu_(constants.mu()) {}

  const ElasticConstants& constants() const { return constants_; }
  NeoHookean with_constants(const ElasticConstants& c) const { return NeoHookean(c); }

  /// Strain energy density [J/m³]; +infinity for det C ≤ 0 (inverted material).
  Scalar energy(const Mat3& e) const {
    const Scalar det_minus_one = det_c_minus_one(e);
    if (!(det_minus_one > -1)) return INFINITY;
    return energy(e, 0.5 * std::log1p(det_minus_one));
  }

  /// S [Pa], W [J/m³] and, if `c` is given, ℂ (6×6 Voigt on engineering strain
  /// increments), from one det C, one logarithm and one C⁻¹; residual-only evaluations
  /// pass no `c`. Returns false, leaving the outputs unspecified, when det C ≤ 0.
  bool response(const Mat3& e, Mat3& s, Scalar& w, Mat6* c) const {
    const Scalar det_minus_one = det_c_minus_one(e);
    if (!(det_minus_one > -1)) return false;
    const Scalar log_j = 0.5 * std::log1p(det_minus_one);
    const Mat3 ci = (2 * e + Mat3::Identity()).inverse();
    // I − C⁻¹ = C⁻¹ (2E): no cancellation at small strain.
    s = mu_ * ci * (2 * e) + lambda_ * log_j * ci;
    w = energy(e, log_j);
    if (!c) return true;
    const Scalar m = mu_ - lambda_ * log_j;
    for (int a = 0; a < 6; ++a) {
      const int i = voigt_i[a], j = voigt_j[a];
      for (int b = a; b < 6; ++b) {
        const int k = voigt_i[b], l = voigt_j[b];
        (*c)(a, b) = lambda_ * ci(i, j) * ci(k, l) + m * (ci(i, k) * ci(j, l) + ci(i, l) * ci(j, k));
        (*c)(b, a) = (*c)(a, b);
      }
    }
    return true;
  }

  /// S and ℂ (see response()); false when det C ≤ 0.
  bool stress_tangent(const Mat3& e, Mat3& s, Mat6& c) const {
    Scalar w;
    return response(e, s, w, &c);
  }

private:
  Scalar energy(const Mat3& e, Scalar log_j) const { return mu_ * e.trace() - mu_ * log_j + 0.5 * lambda_ * log_j * log_j; }

  // det C − 1 = tr A + ½((tr A)² − tr A²) + det A with A = 2E, free of cancellation.
  static Scalar det_c_minus_one(const Mat3& e) {
    const Mat3 a = 2 * e;
    const Scalar tr = a.trace();
    return tr + 0.5 * (tr * tr - (a * a).trace()) + a.determinant();
  }

  ElasticConstants constants_;
  Scalar lambda_, mu_;
};

}  // namespace elastoslide
