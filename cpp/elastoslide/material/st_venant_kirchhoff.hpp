#pragma once
/// @file st_venant_kirchhoff.hpp
/// St. Venant–Kirchhoff material: the paper's linear elastic isotropic law at
/// finite strain, S = λ tr(E) I + 2μ E, with constant tangent C = ∂S/∂E.

#include "elastoslide/material/elastic_constants.hpp"

namespace elastoslide {

class StVenantKirchhoff {
public:
  explicit StVenantKirchhoff(const ElasticConstants& constants)
      : constants_(constants), lambda_(constants.lambda()), mu_(constants.mu()) {}

  const ElasticConstants& constants() const { return constants_; }
  /// The same law with other constants (the stabilization material of the element).
  StVenantKirchhoff with_constants(const ElasticConstants& c) const { return StVenantKirchhoff(c); }

  /// Strain energy density W(E) = λ/2 tr(E)² + μ E:E [J/m³]; E is the Green strain.
  Scalar energy(const Mat3& e) const {
    const Scalar tr = e.trace();
    return 0.5 * lambda_ * tr * tr + mu_ * e.squaredNorm();
  }

  /// Second Piola–Kirchhoff stress S [Pa], W [J/m³] and, if `c` is given, the tangent
  /// ℂ (6×6 Voigt, acting on the engineering strain increment [dE11 dE22 dE33 2dE12
  /// 2dE23 2dE31]); residual-only evaluations pass no `c`. Always admissible: true.
  bool response(const Mat3& e, Mat3& s, Scalar& w, Mat6* c) const {
    s = lambda_ * e.trace() * Mat3::Identity() + 2 * mu_ * e;
    w = energy(e);
    if (c) {
      c->setZero();
      c->topLeftCorner<3, 3>().setConstant(lambda_);
      c->topLeftCorner<3, 3>().diagonal().array() += 2 * mu_;
      c->bottomRightCorner<3, 3>().diagonal().setConstant(mu_);
    }
    return true;
  }

  /// S and ℂ (see response()). Returns true.
  bool stress_tangent(const Mat3& e, Mat3& s, Mat6& c) const {
    Scalar w;
    return response(e, s, w, &c);
  }

private:
  ElasticConstants constants_;
  Scalar lambda_, mu_;
};

}  // namespace elastoslide
