#include "elastoslide/contact/anisotropic_friction.hpp"

#include <cmath>

#include "elastoslide/error.hpp"

namespace elastoslide {

namespace {

// The scalar regularization φ_ε and its slope: the 1D restriction of Φ_ε.
struct ScalarRegularization {
  Scalar value, slope;
};
ScalarRegularization regularized_scalar(FrictionLaw law, Scalar v, Scalar epsilon) {
  const RegularizedDirection d = regularized_direction(law, Vec2(v, 0), epsilon);
  return {d.value[0], d.derivative(0, 0)};
}

// μ_long(v·t) = μ̄ + δ ψ(v·t/ε) and its derivative with respect to v·t.
struct LongitudinalCoefficient {
  Scalar value, slope;
};
LongitudinalCoefficient longitudinal(const FrictionCoefficients& mu, Scalar along, Scalar epsilon) {
  const Scalar mean = 0.5 * (mu.forward + mu.backward), half = 0.5 * (mu.forward - mu.backward);
  const Scalar s = along / epsilon;
  if (std::abs(s) >= 1) return {mean + (s > 0 ? half : -half), 0};
  return {mean + half * 0.5 * s * (3 - s * s), half * 1.5 * (1 - s * s) / epsilon};
}

}  // namespace

void FrictionCoefficients::validate() const {
  for (const auto& [value, name] : {std::pair{forward, "forward"}, {backward, "backward"}, {lateral, "lateral"}})
    require(std::isfinite(value) && value >= 0,
            std::string("the ") + name + " friction coefficient must be finite and >= 0, got " + std::to_string(value));
}

AnisotropicForm parse_anisotropic_form(const std::string& name) {
  if (name == "direction") return AnisotropicForm::direction;
  if (name == "per_axis") return AnisotropicForm::per_axis;
  throw InputError("unknown anisotropic friction form '" + name + "': choose 'direction' or 'per_axis'");
}

const char* anisotropic_form_name(AnisotropicForm form) {
  return form == AnisotropicForm::direction ? "direction" : "per_axis";
}

BodyFrameFriction body_frame_friction(FrictionLaw law, AnisotropicForm form, const FrictionCoefficients& mu,
                                      Scalar normal, Scalar epsilon, const Vec2& v, const Vec2& axis) {
  const Scalar n_force = std::max(normal, Scalar(0));
  const Scalar length = axis.norm();
  const Vec2 t = axis / length;
  const Mat2 turn = (Mat2::Identity() - t * t.transpose()) / length;  // ∂t/∂g
  const Scalar along = v.dot(t);
  const LongitudinalCoefficient m = longitudinal(mu, along, epsilon);
  Vec2 force;
  Mat2 dv, dt;  // ∂f/∂v, ∂f/∂t (t treated as free) without the factor −N
  if (form == AnisotropicForm::direction) {
    const RegularizedDirection phi = regularized_direction(law, v, epsilon);
    const Scalar a = phi.value.dot(t), excess = m.value - mu.lateral;
    force = mu.lateral * phi.value + excess * a * t;
    dv = mu.lateral * phi.derivative + excess * t * (t.transpose() * phi.derivative) + a * m.slope * t * t.transpose();
    dt = excess * (a * Mat2::Identity() + t * phi.value.transpose()) + a * m.slope * t * v.transpose();
  } else {
    Mat2 rot;  // n = rot t
    rot << 0, 1, -1, 0;
    const Vec2 n = rot * t;
    const ScalarRegularization pn = regularized_scalar(law, v.dot(n), epsilon);
    const ScalarRegularization pt = regularized_scalar(law, along, epsilon);
    const Scalar long_slope = m.value * pt.slope + m.slope * pt.value;  // d(μ_long φ(v·t))/d(v·t)
    force = mu.lateral * pn.value * n + m.value * pt.value * t;
    dv = mu.lateral * pn.slope * n * n.transpose() + long_slope * t * t.transpose();
    dt = mu.lateral * (pn.value * rot + pn.slope * n * (rot.transpose() * v).transpose()) +
         m.value * pt.value * Mat2::Identity() + long_slope * t * v.transpose();
  }
  return {-n_force * force, n_force * dv, n_force * dt * turn};
}

}  // namespace elastoslide
