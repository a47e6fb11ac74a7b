// Bindings of cpp/elastoslide/mesh: HexMesh and the structured beam meshes (box, profiled, round).
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "conversion.hpp"
#include "elastoslide/mesh/boundary_faces.hpp"
#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/mesh/hex_mesh.hpp"
#include "elastoslide/mesh/round_beam_mesh.hpp"

namespace elastoslide::bindings {

void define_mesh(py::module_& m) {
  py::class_<HexMesh>(m, "HexMesh", "Validated 8-node hexahedral mesh with named node and face sets.")
      .def(py::init([](const py::handle& nodes, const py::handle& elements) {
             return make_hex_mesh(to_node_array(nodes, "nodes"), to_element_array(elements, "elements"));
           }),
           py::arg("nodes"), py::arg("elements"))
      .def_property_readonly("nodes", [](const HexMesh& h) { return h.nodes; }, "(N, 3) reference coordinates [m]")
      .def_property_readonly("elements", [](const HexMesh& h) { return h.elements; }, "(E, 8) connectivity")
      .def_property_readonly("num_nodes", &HexMesh::num_nodes)
      .def_property_readonly("num_elements", &HexMesh::num_elements)
      .def_property_readonly("node_set_names",
                             [](const HexMesh& h) {
                               std::vector<std::string> names;
                               for (const auto& kv : h.node_sets) names.push_back(kv.first);
                               return names;
                             })
      .def_property_readonly("face_set_names",
                             [](const HexMesh& h) {
                               std::vector<std::string> names;
                               for (const auto& kv : h.face_sets) names.push_back(kv.first);
                               return names;
                             })
      .def("node_set", &HexMesh::node_set, py::arg("name"), "Sorted node ids of set `name`.")
      .def(
          "face_set",
          [](const HexMesh& h, const std::string& name) {
            std::vector<std::pair<Index, int>> out;
            for (const Face& f : h.face_set(name)) out.emplace_back(f.element, f.local_face);
            return out;
          },
          py::arg("name"), "(element, local face) pairs of set `name`.")
      .def(
          "add_node_set",
          [](HexMesh& h, const std::string& name, std::vector<Index> nodes) { add_node_set(h, name, std::move(nodes)); },
          py::arg("name"), py::arg("nodes"))
      .def(
          "add_face_set",
          [](HexMesh& h, const std::string& name, const std::vector<std::pair<Index, int>>& faces) {
            std::vector<Face> f;
            for (const auto& [e, k] : faces) f.push_back({e, k});
            add_face_set(h, name, std::move(f));
          },
          py::arg("name"), py::arg("faces"))
      .def(
          "boundary_faces", [](const HexMesh& h) { return face_node_ids(h, boundary_faces(h)); },
          "(F, 4) node ids of the faces no two elements share, counter-clockwise seen from outside.")
      .def(
          "boundary_face_elements",
          [](const HexMesh& h) {
            std::vector<Index> out;
            for (const Face& f : boundary_faces(h)) out.push_back(f.element);
            return out;
          },
          "(F,) the element of each boundary face, in boundary_faces' order.")
      .def(
          "faces_of_quads",
          [](const HexMesh& h, const std::vector<std::array<Index, 4>>& quads) {
            std::vector<std::pair<Index, int>> out;
            for (const Face& f : faces_of_quads(h, quads)) out.emplace_back(f.element, f.local_face);
            return out;
          },
          py::arg("quads"), "(element, local face) pairs that the quadrilaterals (Q, 4) are.");

  m.def("make_beam_mesh", &make_beam_mesh, py::arg("length"), py::arg("width"), py::arg("height"), py::arg("nz"),
        py::arg("nx"), py::arg("ny"),
        "Structured mesh of X∈[-b/2,b/2], Y∈[0,h], Z∈[0,l] with sets tail, head, bottom, top.");
  m.def("make_profiled_beam_mesh", &make_profiled_beam_mesh, py::arg("length"), py::arg("widths"), py::arg("heights"),
        py::arg("nx"), py::arg("ny"),
        "The structured beam with section k spanning X∈[-b_k/2,b_k/2], Y∈[0,h_k] at Z_k = l k/nz "
        "(one width and height per section); sets tail, head, bottom, top.");
  m.def("make_round_beam_mesh", &make_round_beam_mesh, py::arg("length"), py::arg("radii"), py::arg("n_around"),
        py::arg("n_radial"),
        "O-grid mesh of a round beam, section k the disk of radius r_k centred on (0, r_k) at Z_k = l k/nz; "
        "sets tail, head, surface, bottom (the lower half of the surface).");
}

}  // namespace elastoslide::bindings
