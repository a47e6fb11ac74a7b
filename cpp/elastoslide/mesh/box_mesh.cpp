#include "elastoslide/mesh/box_mesh.hpp"

#include <cmath>
#include <limits>
#include <sstream>

#include "elastoslide/error.hpp"

namespace elastoslide {

namespace {

void require_size(Scalar value, const char* name) {
  if (!(std::isfinite(value) && value > 0)) {
    std::ostringstream msg;
    msg << "make_beam_mesh: " << name << " must be finite and positive [m], got " << value;
    throw InputError(msg.str());
  }
}

void require_divisions(Index value, const char* name) {
  if (value < 1)
    throw InputError(std::string("make_beam_mesh: ") + name + " must be >= 1, got " + std::to_string(value));
}

void require_section(Scalar value, const char* name, std::size_t k, Scalar z) {
  if (!(std::isfinite(value) && value > 0)) {
    std::ostringstream msg;
    msg << "make_profiled_beam_mesh: " << name << " at section " << k << " (Z = " << z
        << " m) must be finite and positive [m], got " << value;
    throw InputError(msg.str());
  }
}

// 3 DOFs per node must fit the solvers' int indices (counted in double: no overflow).
void require_int_dofs(Index nz, Index nx, Index ny, const char* who) {
  const double node_count = (double(nz) + 1) * (double(nx) + 1) * (double(ny) + 1);
  if (3 * node_count > std::numeric_limits<Index>::max()) {
    std::ostringstream msg;
    msg << who << ": " << node_count << " nodes is too many for int DOF indices";
    throw InputError(msg.str());
  }
}

}  // namespace

HexMesh make_beam_mesh(Scalar length, Scalar width, Scalar height, Index nz, Index nx, Index ny) {
  require_size(length, "length");
  require_size(width, "width");
  require_size(height, "height");
  require_divisions(nz, "nz");
  require_divisions(nx, "nx");
  require_divisions(ny, "ny");
  require_int_dofs(nz, nx, ny, "make_beam_mesh");  // before the section arrays are sized
  const std::size_t sections = static_cast<std::size_t>(nz) + 1;
  return make_profiled_beam_mesh(length, std::vector<Scalar>(sections, width), std::vector<Scalar>(sections, height),
                                 nx, ny);
}

HexMesh make_profiled_beam_mesh(Scalar length, const std::vector<Scalar>& widths, const std::vector<Scalar>& heights,
                                Index nx, Index ny) {
  require_size(length, "length");
  require_divisions(nx, "nx");
  require_divisions(ny, "ny");
  if (widths.size() < 2)
    throw InputError("make_profiled_beam_mesh: widths must hold one value per section, at least 2 (nz + 1), got " +
                     std::to_string(widths.size()));
  if (heights.size() != widths.size())
    throw InputError("make_profiled_beam_mesh: heights has " + std::to_string(heights.size()) +
                     " values and widths " + std::to_string(widths.size()) + "; give one of each per section");
  const Index nz = static_cast<Index>(widths.size()) - 1;
  auto section_z = [&](Index k) { return length * (Scalar(k) / nz); };  // k/nz is exactly 1 at the head
  for (std::size_t k = 0; k < widths.size(); ++k) {
    require_section(widths[k], "width", k, section_z(static_cast<Index>(k)));
    require_section(heights[k], "height", k, section_z(static_cast<Index>(k)));
  }

  require_int_dofs(nz, nx, ny, "make_profiled_beam_mesh");

  const Index px = nx + 1, py = ny + 1;
  auto node_id = [&](Index i, Index j, Index k) { return (k * py + j) * px + i; };

  NodeArray nodes((nz + 1) * py * px, 3);
  for (Index k = 0; k <= nz; ++k)
    for (Index j = 0; j <= ny; ++j)
      for (Index i = 0; i <= nx; ++i) {
        // i/nx is exactly 1 at the last node, so the box ends land exactly on ±b_k/2, h_k, l.
        const Index id = node_id(i, j, k);
        nodes(id, 0) = -0.5 * widths[k] + widths[k] * (Scalar(i) / nx);
        nodes(id, 1) = heights[k] * (Scalar(j) / ny);
        nodes(id, 2) = section_z(k);
      }

  ElementArray elements(nz * ny * nx, 8);
  for (Index k = 0; k < nz; ++k)
    for (Index j = 0; j < ny; ++j)
      for (Index i = 0; i < nx; ++i) {
        const Index e = (k * ny + j) * nx + i;
        // hex8 corners (ξ, η, ζ) ↦ (i, j, k) offsets: 0(-,-,-) 1(+,-,-) 2(+,+,-) 3(-,+,-), then ζ=+.
        for (int dk = 0; dk < 2; ++dk) {
          elements(e, 4 * dk + 0) = node_id(i, j, k + dk);
          elements(e, 4 * dk + 1) = node_id(i + 1, j, k + dk);
          elements(e, 4 * dk + 2) = node_id(i + 1, j + 1, k + dk);
          elements(e, 4 * dk + 3) = node_id(i, j + 1, k + dk);
        }
      }

  HexMesh mesh = make_hex_mesh(std::move(nodes), std::move(elements));

  std::vector<Index> tail, head, bottom, top;
  for (Index j = 0; j <= ny; ++j)
    for (Index i = 0; i <= nx; ++i) {
      tail.push_back(node_id(i, j, 0));
      head.push_back(node_id(i, j, nz));
    }
  for (Index k = 0; k <= nz; ++k)
    for (Index i = 0; i <= nx; ++i) {
      bottom.push_back(node_id(i, 0, k));
      top.push_back(node_id(i, ny, k));
    }
  add_node_set(mesh, "tail", std::move(tail));
  add_node_set(mesh, "head", std::move(head));
  add_node_set(mesh, "bottom", std::move(bottom));
  add_node_set(mesh, "top", std::move(top));

  std::vector<Face> tail_faces, head_faces, bottom_faces, top_faces;
  for (Index j = 0; j < ny; ++j)
    for (Index i = 0; i < nx; ++i) {
      tail_faces.push_back({(0 * ny + j) * nx + i, 0});
      head_faces.push_back({((nz - 1) * ny + j) * nx + i, 1});
    }
  for (Index k = 0; k < nz; ++k)
    for (Index i = 0; i < nx; ++i) {
      bottom_faces.push_back({(k * ny + 0) * nx + i, 2});
      top_faces.push_back({(k * ny + ny - 1) * nx + i, 4});
    }
  add_face_set(mesh, "tail", std::move(tail_faces));
  add_face_set(mesh, "head", std::move(head_faces));
  add_face_set(mesh, "bottom", std::move(bottom_faces));
  add_face_set(mesh, "top", std::move(top_faces));
  return mesh;
}

}  // namespace elastoslide
