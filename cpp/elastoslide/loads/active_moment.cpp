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
  const Scalar length = mesh.nodes.col(2).maxCoeff() - mesh.nodes.col(2).minCoeff();
  require(length > 0, "an active moment needs a body of non-zero length in Z");
  const auto& rule = gauss_2x2x2();
  std::vector<Vec3> points(8 * ne);
  std::vector<Scalar> dvol(8 * ne), darea(8 * ne);
  // Each Gauss point's share of its cross-section's area, dA = dV / (w_ζ ∂Z/∂ζ), where the
  // element's ζ = const surfaces are sections Z = const (∂Z/∂ξ = ∂Z/∂η = 0: the structured
  // beams, prismatic or profiled). A mesh whose elements are not so is taken as prismatic.
  bool sectioned = true;
  for (Index e = 0; e < ne; ++e) {
    const Mat83 x = mesh.element_nodes(e);
    const hex8::Geometry g = hex8::geometry(x);
    for (int q = 0; q < 8; ++q) {
      const std::size_t k = 8 * static_cast<std::size_t>(e) + q;
      points[k] = x.transpose() * hex8::shape(rule[q].xi);
      dvol[k] = g.dvol[q];
      const Vec3 dz_dxi = (x.col(2).transpose() * hex8::shape_derivatives(rule[q].xi)).transpose();
      sectioned = sectioned && std::abs(dz_dxi[0]) + std::abs(dz_dxi[1]) <= 1e-9 * std::abs(dz_dxi[2]);
      if (sectioned) darea[k] = g.dvol[q] / std::abs(dz_dxi[2]);  // w_ξ w_η |det J_XY| (w_ζ = 1)
    }
  }

  // Stations: the Gauss points' Z, merged within round-off of the body's length.
  std::vector<Scalar> z(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) z[k] = points[k][2];
  std::vector<Scalar> sorted = z;
  std::sort(sorted.begin(), sorted.end());
  const Scalar tol = 1e-9 * length;
  for (Scalar v : sorted)
    if (stations_.empty() || v - stations_.back() > tol) stations_.push_back(v);
  station_of_.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto it = std::lower_bound(stations_.begin(), stations_.end(), z[k] - tol);
    station_of_[k] = static_cast<Index>(it - stations_.begin());
  }

  // X̄ and I of the section at each station, or of the mean section (∫ · dV / L) all along.
  const std::size_t ns = stations_.size();
  std::vector<Scalar> weight(ns, 0.0), first(ns, 0.0);
  auto group = [&](std::size_t k) { return sectioned ? static_cast<std::size_t>(station_of_[k]) : 0; };
  auto share = [&](std::size_t k) { return sectioned ? darea[k] : dvol[k] / length; };
  for (std::size_t k = 0; k < points.size(); ++k) {
    weight[group(k)] += share(k);
    first[group(k)] += share(k) * points[k][across];
  }
  centroids_.assign(ns, 0.0);
  second_moments_.assign(ns, 0.0);
  for (std::size_t s = 0; s < (sectioned ? ns : 1); ++s) centroids_[s] = first[s] / weight[s];
  for (std::size_t k = 0; k < points.size(); ++k)
    second_moments_[group(k)] += share(k) * std::pow(points[k][across] - centroids_[group(k)], 2);
  if (!sectioned) {
    centroids_.assign(ns, centroids_[0]);
    second_moments_.assign(ns, second_moments_[0]);
  }
  for (Scalar i : second_moments_)
    require(i > 0, std::string("an active moment needs a body of non-zero extent in ") + (across ? "Y" : "X"));
  lever_.resize(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const std::size_t s = static_cast<std::size_t>(station_of_[k]);
    lever_[k] = (points[k][across] - centroids_[s]) / second_moments_[s];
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
