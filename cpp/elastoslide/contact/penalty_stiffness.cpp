#include "elastoslide/contact/penalty_stiffness.hpp"

#include <algorithm>
#include <cmath>

#include "elastoslide/mesh/face_quadrature.hpp"

namespace elastoslide {

Scalar penalty_stiffness(const Model& model, const std::vector<Face>& faces, Scalar given) {
  if (given > 0) return given;
  Scalar smallest = INFINITY;
  for (const Face& f : faces) {
    Scalar area = 0;
    integrate_face(model.mesh(), f, [&](const auto&, const auto&, const Vec3&, Scalar da) { area += da; });
    smallest = std::min(smallest, area);
  }
  return 100 * constants_of(model.material()).young / std::sqrt(smallest);
}

}  // namespace elastoslide
