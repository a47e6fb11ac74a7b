#include "elastoslide/mesh/round_beam_mesh.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <sstream>

#include "elastoslide/error.hpp"

namespace elastoslide {

namespace {

using Point2 = Eigen::Matrix<Scalar, 2, 1>;  // (X, Y) in a section

// The centre square's corners lie at this fraction of the radius: the ring's radial
// thickness (r − a at the corners, r − a/√2 mid-side) then matches the square's elements
// in size for n_radial ≈ n_around / 8.
constexpr Scalar centre_fraction = 0.5;

// The circumradius, over r, of the regular n-gon whose centroidal second moment
// (n/24) ρ⁴ sin(2π/n) (2 + cos(2π/n)) is the disk's π r⁴/4: straight-edged elements cannot
// follow the circle, and a beam's bending, the quantity it exists for, follows I.
Scalar disk_equivalent_circumradius(Index n) {
  const Scalar a = 2 * M_PI / Scalar(n);
  return std::pow(M_PI / 4 / (Scalar(n) / 24 * std::sin(a) * (2 + std::cos(a))), 0.25);
}

// (x, y) turned by `quadrant` quarter turns counter-clockwise, exactly (no trigonometry:
// the axis nodes land exactly on the axes, the lowest on Y = 0).
Point2 quarter_turns(Point2 p, Index quadrant) {
  switch (quadrant % 4) {
    case 0: return p;
    case 1: return Point2(-p[1], p[0]);
    case 2: return Point2(-p[0], -p[1]);
    default: return Point2(p[1], -p[0]);
  }
}

// The O-grid of the unit disk centred at the origin, and its quadrilaterals (ccw).
struct DiskGrid {
  std::vector<Point2> points;
  std::vector<std::array<Index, 4>> quads;
  std::vector<Index> outer_quads;  // the ring's outermost quads, by angle from +X (ccw)
};

DiskGrid disk_grid(Index m, Index n_radial) {
  const Index around = 4 * m, centre_points = (m + 1) * (m + 1);
  const Scalar a = centre_fraction;
  DiskGrid grid;
  // Centre square (u, v) ∈ [0, m]²: the square with corners (0, −a), (a, 0), (0, a), (−a, 0).
  for (Index v = 0; v <= m; ++v)
    for (Index u = 0; u <= m; ++u) {
      const Scalar s = Scalar(u) / m, t = Scalar(v) / m;
      grid.points.push_back(Point2(a * (s - t), a * (s + t - 1)));
    }
  // Ring nodes (g, j), j = 1..n_radial, g the index around from +X (ccw); j = 0 is the
  // square's boundary, where ring block k (angles 90°k..90°(k+1)) meets side k.
  auto ring_point = [&](Index g, Index j) -> Index {
    g %= around;
    if (j > 0) return centre_points + (j - 1) * around + g;
    const Index k = g / m, i = g % m;
    const Index u[4] = {m, m - i, 0, i}, v[4] = {i, m, m - i, 0};
    return v[k] * (m + 1) + u[k];
  };
  for (Index j = 1; j <= n_radial; ++j)
    for (Index g = 0; g < around; ++g) {
      const Index k = g / m;
      const Scalar t = Scalar(g % m) / m, phi = 0.5 * M_PI * t;
      const Point2 inner = a * ((1 - t) * quarter_turns(Point2(1, 0), k) + t * quarter_turns(Point2(0, 1), k));
      const Point2 outer = quarter_turns(Point2(std::cos(phi), std::sin(phi)), k);
      const Scalar w = Scalar(j) / n_radial;  // exactly 1 on the circle
      grid.points.push_back((1 - w) * inner + w * outer);
    }
  for (Index v = 0; v < m; ++v)
    for (Index u = 0; u < m; ++u) {
      const Index p = v * (m + 1) + u;
      grid.quads.push_back({p, p + 1, p + m + 2, p + m + 1});
    }
  // Ring quads: radial first (ξ outward), then around (η ccw), so ξ = +1 is the outer face.
  for (Index j = 0; j < n_radial; ++j)
    for (Index g = 0; g < around; ++g) {
      if (j == n_radial - 1) grid.outer_quads.push_back(static_cast<Index>(grid.quads.size()));
      grid.quads.push_back({ring_point(g, j), ring_point(g, j + 1), ring_point(g + 1, j + 1), ring_point(g + 1, j)});
    }
  return grid;
}

}  // namespace

HexMesh make_round_beam_mesh(Scalar length, const std::vector<Scalar>& radii, Index n_around, Index n_radial) {
  if (!(std::isfinite(length) && length > 0)) {
    std::ostringstream msg;
    msg << "make_round_beam_mesh: length must be finite and positive [m], got " << length;
    throw InputError(msg.str());
  }
  if (radii.size() < 2)
    throw InputError("make_round_beam_mesh: radii must hold one value per section, at least 2 (nz + 1), got " +
                     std::to_string(radii.size()));
  if (n_around < 4 || n_around % 4 != 0)
    throw InputError("make_round_beam_mesh: n_around (elements around the circle) must be a multiple of 4, >= 4, got " +
                     std::to_string(n_around));
  if (n_radial < 1)
    throw InputError("make_round_beam_mesh: n_radial (ring elements from the centre square to the circle) must be >= 1, "
                     "got " + std::to_string(n_radial));
  const Index nz = static_cast<Index>(radii.size()) - 1;
  auto section_z = [&](Index k) { return length * (Scalar(k) / nz); };  // k/nz is exactly 1 at the head
  for (std::size_t k = 0; k < radii.size(); ++k)
    if (!(std::isfinite(radii[k]) && radii[k] > 0)) {
      std::ostringstream msg;
      msg << "make_round_beam_mesh: radius at section " << k << " (Z = " << section_z(static_cast<Index>(k))
          << " m) must be finite and positive [m], got " << radii[k];
      throw InputError(msg.str());
    }
  const Index m = n_around / 4;
  const double section_points = (double(m) + 1) * (double(m) + 1) + double(n_around) * double(n_radial);
  if (3 * section_points * double(radii.size()) > std::numeric_limits<Index>::max()) {
    std::ostringstream msg;
    msg << "make_round_beam_mesh: " << section_points * double(radii.size()) << " nodes is too many for int DOF indices";
    throw InputError(msg.str());
  }

  const DiskGrid grid = disk_grid(m, n_radial);
  const Scalar circumradius = disk_equivalent_circumradius(n_around);
  const Index np = static_cast<Index>(grid.points.size()), nq = static_cast<Index>(grid.quads.size());
  NodeArray nodes((nz + 1) * np, 3);
  for (Index k = 0; k <= nz; ++k) {
    const Scalar r = circumradius * radii[k];
    for (Index p = 0; p < np; ++p) {
      nodes(k * np + p, 0) = r * grid.points[p][0];
      nodes(k * np + p, 1) = r + r * grid.points[p][1];
      nodes(k * np + p, 2) = section_z(k);
    }
  }
  ElementArray elements(nz * nq, 8);
  for (Index k = 0; k < nz; ++k)
    for (Index q = 0; q < nq; ++q)
      for (int a = 0; a < 4; ++a) {
        elements(k * nq + q, a) = k * np + grid.quads[q][a];
        elements(k * nq + q, 4 + a) = (k + 1) * np + grid.quads[q][a];
      }
  HexMesh mesh = make_hex_mesh(std::move(nodes), std::move(elements));

  std::vector<Face> tail, head, surface, bottom;
  for (Index q = 0; q < nq; ++q) {
    tail.push_back({q, 0});
    head.push_back({(nz - 1) * nq + q, 1});
  }
  for (Index k = 0; k < nz; ++k)
    for (std::size_t g = 0; g < grid.outer_quads.size(); ++g) {
      const Face face{k * nq + grid.outer_quads[g], 3};
      surface.push_back(face);
      if (static_cast<Index>(g) >= 2 * m) bottom.push_back(face);  // blocks 2 and 3: angles 180°..360°
    }
  const std::array<std::pair<const char*, std::vector<Face>*>, 4> sets{
      {{"tail", &tail}, {"head", &head}, {"surface", &surface}, {"bottom", &bottom}}};
  for (const auto& [name, faces] : sets) {
    add_node_set(mesh, name, nodes_of_faces(mesh, *faces));
    add_face_set(mesh, name, std::move(*faces));
  }
  return mesh;
}

}  // namespace elastoslide
