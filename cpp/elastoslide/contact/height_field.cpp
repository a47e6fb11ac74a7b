#include "elastoslide/contact/height_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "elastoslide/error.hpp"

namespace elastoslide {

namespace {

void require_grid(const std::vector<Scalar>& c, const char* name) {
  require(c.size() >= 2, std::string("a height field needs at least 2 grid coordinates along ") + name);
  for (std::size_t i = 0; i < c.size(); ++i) {
    require(std::isfinite(c[i]), std::string("a height field's ") + name + " coordinates must be finite");
    require(i == 0 || c[i] > c[i - 1], std::string("a height field's ") + name + " coordinates must increase strictly");
  }
}

/// The 1D cubic Hermite interpolant through the grid values with the slopes
/// m_i = (h_{i+1} − h_{i−1}) / (x_{i+1} − x_{i−1}) (one-sided at the ends, the indices
/// clamped), written as weights on the values of nodes i−1 … i+2 of the cell [x_i, x_{i+1}]
/// holding x (clamped to the grid): of the value, its first and its second derivative.
struct Stencil {
  std::array<Index, 4> node;
  std::array<std::array<Scalar, 4>, 3> weight;
};

Stencil stencil(const std::vector<Scalar>& grid, Scalar x) {
  const Index last = static_cast<Index>(grid.size()) - 1;
  const Scalar at = std::clamp(x, grid.front(), grid.back());
  const bool outside = x < grid.front() || x > grid.back();  // the edge value continues, flat
  const Index i = std::min<Index>(static_cast<Index>(std::upper_bound(grid.begin(), grid.end(), at) - grid.begin()) - 1,
                                  last - 1);
  const auto clamp = [&](Index k) { return std::clamp<Index>(k, 0, last); };
  Stencil s;
  for (int k = 0; k < 4; ++k) s.node[k] = clamp(i - 1 + k);
  const Scalar h = grid[i + 1] - grid[i], t = (at - grid[i]) / h;
  // Hermite basis H00, H10, H01, H11 and their t-derivatives.
  const std::array<std::array<Scalar, 4>, 3> basis{{
      {2 * t * t * t - 3 * t * t + 1, t * t * t - 2 * t * t + t, -2 * t * t * t + 3 * t * t, t * t * t - t * t},
      {6 * t * t - 6 * t, 3 * t * t - 4 * t + 1, -6 * t * t + 6 * t, 3 * t * t - 2 * t},
      {12 * t - 6, 6 * t - 4, -12 * t + 6, 6 * t - 2},
  }};
  // Slopes as weights on the stencil's values: m_i on nodes (0, 2), m_{i+1} on (1, 3).
  const Scalar left = grid[clamp(i + 1)] - grid[clamp(i - 1)], right = grid[clamp(i + 2)] - grid[i];
  for (int d = 0; d < 3; ++d) {
    const Scalar scale = d == 0 ? 1 : d == 1 ? 1 / h : 1 / (h * h);
    const auto& b = basis[d];
    std::array<Scalar, 4> w{0, b[0], b[2], 0};
    w[0] -= b[1] * h / left, w[2] += b[1] * h / left;
    w[1] -= b[3] * h / right, w[3] += b[3] * h / right;
    for (int k = 0; k < 4; ++k) s.weight[d][k] = outside && d > 0 ? 0 : scale * w[k];
  }
  return s;
}

}  // namespace

HeightField::HeightField(std::vector<Scalar> xs, std::vector<Scalar> zs, std::vector<Scalar> heights)
    : xs_(std::move(xs)), zs_(std::move(zs)), heights_(std::move(heights)) {
  require_grid(xs_, "X");
  require_grid(zs_, "Z");
  require(heights_.size() == xs_.size() * zs_.size(),
          "a height field needs one height per grid point (" + std::to_string(xs_.size()) + " × " +
              std::to_string(zs_.size()) + "), got " + std::to_string(heights_.size()));
  for (std::size_t k = 0; k < heights_.size(); ++k)
    require(std::isfinite(heights_[k]), "a height field's height " + std::to_string(k) + " is not finite");
}

Scalar HeightField::at(Index i, Index j) const { return heights_[static_cast<std::size_t>(j) * xs_.size() + i]; }

HeightField::Height HeightField::height(Scalar x, Scalar z) const {
  const Stencil sx = stencil(xs_, x), sz = stencil(zs_, z);
  Height f{0, 0, 0, 0, 0, 0};
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      const Scalar h = at(sx.node[a], sz.node[b]);
      f.value += sx.weight[0][a] * sz.weight[0][b] * h;
      f.dx += sx.weight[1][a] * sz.weight[0][b] * h;
      f.dz += sx.weight[0][a] * sz.weight[1][b] * h;
      f.dxx += sx.weight[2][a] * sz.weight[0][b] * h;
      f.dxz += sx.weight[1][a] * sz.weight[1][b] * h;
      f.dzz += sx.weight[0][a] * sz.weight[2][b] * h;
    }
  return f;
}

Distance HeightField::distance(const Vec3& p) const {
  const Height f = height(p[0], p[2]);
  Mat3 hessian = Mat3::Zero();
  hessian(0, 0) = -f.dxx;
  hessian(0, 2) = hessian(2, 0) = -f.dxz;
  hessian(2, 2) = -f.dzz;
  return {p[1] - f.value, Vec3(-f.dx, 1, -f.dz), hessian};
}

std::string HeightField::describe() const {
  return "the terrain on X ∈ [" + six_digits(xs_.front()) + ", " + six_digits(xs_.back()) + "], Z ∈ [" +
         six_digits(zs_.front()) + ", " + six_digits(zs_.back()) + "] m";
}

}  // namespace elastoslide
