#include "elastoslide/loads/active_moment.hpp"

#include <algorithm>
#include <cmath>

#include "elastoslide/error.hpp"

namespace elastoslide {

BendingAxis parse_bending_axis(const std::string& name) {
  if (name == "Y") return BendingAxis::Y;
  if (name == "X") return BendingAxis::X;
  throw InputError("unknown active moment axis '" + name + "': choose 'Y' (in the plane) or 'X' (out of it)");
}

ActiveMoment::ActiveMoment(const HexMesh& mesh, Field field, BendingAxis axis) : field_(std::move(field)), axis_(axis) {
  const int across = axis == BendingAxis::Y ? 0 : 1;  // the lever's coordinate: X, or Y about the X axis
  require(field_ != nullptr, "an active moment needs a moment field");
  const Index ne = mesh.num_elements();
  require(ne > 0, "an active moment needs a mesh with elements");
  const auto& rule = gauss_2x2x2();
  std::vector<Vec3> points(8 * ne);
  std::vector<Scalar> dvol(8 * ne);
  Scalar volume = 0, first = 0;
  for (Index e = 0; e < ne; ++e) {
    const Mat83 x = mesh.element_nodes(e);
    const hex8::Geometry g = hex8::geometry(x);
    for (int q = 0; q < 8; ++q) {
      points[8 * e + q] = x.transpose() * hex8::shape(rule[q].xi);
      dvol[8 * e + q] = g.dvol[q];
      volume += g.dvol[q];
      first += g.dvol[q] * points[8 * e + q][across];
    }
  }
  centroid_ = first / volume;
  const Scalar length = mesh.nodes.col(2).maxCoeff() - mesh.nodes.col(2).minCoeff();
  require(length > 0, "an active moment needs a body of non-zero length in Z");
  for (std::size_t k = 0; k < points.size(); ++k) second_moment_ += dvol[k] * std::pow(points[k][across] - centroid_, 2);
  second_moment_ /= length;
  require(second_moment_ > 0, std::string("an active moment needs a body of non-zero extent in ") + (across ? "Y" : "X"));

  // Stations: the Gauss points' Z, merged within round-off of the body's length.
  std::vector<Scalar> z(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) z[k] = points[k][2];
  std::vector<Scalar> sorted = z;
  std::sort(sorted.begin(), sorted.end());
  const Scalar tol = 1e-9 * length;
  for (Scalar v : sorted)
    if (stations_.empty() || v - stations_.back() > tol) stations_.push_back(v);
  station_of_.resize(points.size());
  lever_.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto it = std::lower_bound(stations_.begin(), stations_.end(), z[k] - tol);
    station_of_[k] = static_cast<Index>(it - stations_.begin());
    lever_[k] = (points[k][across] - centroid_) / second_moment_;
  }
}

void ActiveMoment::add_element(Index e, const hex8::Geometry& geometry, const Mat83& u,
                               const std::vector<Scalar>& moments, Vec24& force) const {
  for (int q = 0; q < 8; ++q) {
    const std::size_t k = 8 * static_cast<std::size_t>(e) + q;
    const Scalar s = moments[station_of_[k]] * lever_[k] * geometry.dvol[q];  // σ_a dV
    const auto dz = geometry.grad(q).col(2);                                  // ∂N_a/∂Z
    const Vec3 fibre = Vec3::UnitZ() + u.transpose() * dz;                   // F e_Z
    for (int a = 0; a < 8; ++a) force.segment<3>(3 * a) += (s * dz[a]) * fibre;
  }
}

}  // namespace elastoslide
