#include "elastoslide/contact/rough_plane.hpp"

#include <array>
#include <cmath>
#include <map>

#include "elastoslide/error.hpp"
#include "elastoslide/mesh/face_quadrature.hpp"

namespace elastoslide {

NormalPressure parse_normal_pressure(const std::string& name) {
  if (name == "weight") return NormalPressure::weight;
  if (name == "reaction") return NormalPressure::reaction;
  throw InputError("unknown normal_pressure '" + name + "': choose 'weight' or 'reaction'");
}

namespace {
Scalar checked_mu(Scalar mu) {
  require(std::isfinite(mu) && mu >= 0, "the friction coefficient mu must be finite and >= 0, got " + std::to_string(mu));
  return mu;
}
}  // namespace

RoughPlane::RoughPlane(Scalar mu, Scalar epsilon_, NormalPressure pressure, FrictionLaw law_)
    : RoughPlane(FrictionCoefficients{checked_mu(mu), mu, mu}, epsilon_, pressure, law_, AnisotropicForm::direction) {}

ContactKind parse_contact_kind(const std::string& name) {
  if (name == "bilateral") return ContactKind::bilateral;
  if (name == "unilateral") return ContactKind::unilateral;
  throw InputError("unknown contact '" + name + "': choose 'bilateral' or 'unilateral'");
}

const char* contact_kind_name(ContactKind kind) { return kind == ContactKind::bilateral ? "bilateral" : "unilateral"; }

RoughPlane::RoughPlane(FrictionCoefficients coefficients_, Scalar epsilon_, NormalPressure pressure, FrictionLaw law_,
                       AnisotropicForm form_, ContactKind contact_, Scalar contact_stiffness_)
    : coefficients(coefficients_),
      epsilon(epsilon_),
      normal_pressure(pressure),
      law(law_),
      form(form_),
      contact(contact_),
      contact_stiffness(contact_stiffness_) {
  coefficients.validate();
  require(std::isfinite(contact_stiffness) && contact_stiffness >= 0,
          "the contact stiffness must be finite and >= 0 [Pa/m] (0: the default), got " +
              std::to_string(contact_stiffness));
  require(contact == ContactKind::bilateral || normal_pressure == NormalPressure::weight,
          "normal_pressure 'reaction' is the bilateral constraint's: unilateral contact computes the normal "
          "pressure itself (leave normal_pressure at 'weight')");
  require(std::isfinite(epsilon) && epsilon > 0,
          "the friction regularization epsilon must be a finite positive speed [m/s], got " + std::to_string(epsilon));
}

bool RoughPlane::body_frame() const {
  if (form == AnisotropicForm::per_axis) return true;
  if (field) return field->anisotropic();  // the plane's own coefficients are unused
  if (!coefficients.isotropic()) return true;
  for (const FrictionPatch& p : patches)
    if (!p.coefficients.isotropic()) return true;
  return false;
}

void RoughPlane::add_patch(const FrictionPatch& p) {
  const std::string where = "friction patch " + std::to_string(patches.size()) + ": ";
  require(!field, where + "the plane has a friction field (a plane has patches or a field, not both)");
  require(std::isfinite(p.x_min) && std::isfinite(p.x_max) && std::isfinite(p.z_min) && std::isfinite(p.z_max) &&
              p.x_min < p.x_max && p.z_min < p.z_max,
          where + "the rectangle must be finite with x_min < x_max and z_min < z_max");
  try {
    p.coefficients.validate();
  } catch (const InputError& e) {
    throw InputError(where + e.what());
  }
  for (std::size_t k = 0; k < patches.size(); ++k) {
    const FrictionPatch& q = patches[k];
    require(p.x_max <= q.x_min || q.x_max <= p.x_min || p.z_max <= q.z_min || q.z_max <= p.z_min,
            where + "overlaps friction patch " + std::to_string(k));
  }
  patches.push_back(p);
}

void RoughPlane::set_field(std::shared_ptr<const FrictionField> field_) {
  require(field_ != nullptr, "the friction field is missing");
  require(patches.empty(), "the plane has friction patches: a plane has patches or a field, not both");
  field = std::move(field_);
}

ContactZone::ContactZone(const HexMesh& mesh, const std::vector<Face>& faces) {
  require(!faces.empty(), "the contact zone has no faces");
  const std::map<Index, Scalar> area = lumped_areas(mesh, faces);
  std::map<Index, std::map<Index, Scalar>> axis;  // node -> Σ_faces (area share · ∂N_m/∂Z) per node m
  static constexpr Scalar corner_s[4] = {-1, 1, 1, -1}, corner_t[4] = {-1, -1, 1, 1};
  for (const Face& f : faces) {
    const auto& local = hex8::faces[f.local_face];
    std::array<Scalar, 4> share{};
    integrate_face(mesh, f, [&](const auto&, const auto& n, const Vec3&, Scalar da) {
      for (int k = 0; k < 4; ++k) share[k] += n[k] * da;
    });
    const Mat83 x = mesh.element_nodes(f.element);
    for (int k = 0; k < 4; ++k) {
      const Scalar s = corner_s[k], t = corner_t[k];
      const Eigen::Matrix<Scalar, 4, 2> dn{{-0.25 * (1 - t), -0.25 * (1 - s)}, {0.25 * (1 - t), -0.25 * (1 + s)},
                                           {0.25 * (1 + t), 0.25 * (1 + s)}, {-0.25 * (1 + t), 0.25 * (1 - s)}};
      Mat2 jac = Mat2::Zero();  // ∂(X, Z)/∂(s, t)
      for (int m = 0; m < 4; ++m) {
        jac.col(0) += dn(m, 0) * Vec2(x(local[m], 0), x(local[m], 2));
        jac.col(1) += dn(m, 1) * Vec2(x(local[m], 0), x(local[m], 2));
      }
      require(std::abs(jac.determinant()) > 1e-12 * jac.squaredNorm(),
              "a contact face must lie in a plane Y = const (element " + std::to_string(f.element) + ")");
      const Eigen::Matrix<Scalar, 4, 2> grad = dn * jac.inverse();  // ∂N_m/∂(X, Z)
      std::map<Index, Scalar>& row = axis[mesh.elements(f.element, local[k])];
      for (int m = 0; m < 4; ++m) row[mesh.elements(f.element, local[m])] += share[k] * grad(m, 1);
    }
  }
  for (const auto& [node, a] : area) {
    nodes_.push_back(node);
    areas_.push_back(a);
    area_ += a;
    std::vector<AxisTerm>& stencil = axis_.emplace_back();
    for (const auto& [m, w] : axis[node])
      if (w != 0) stencil.push_back({m, w / a});
  }
}

}  // namespace elastoslide
