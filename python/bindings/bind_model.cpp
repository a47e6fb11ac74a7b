// Bindings of cpp/elastoslide/model and loads/section_couple: the Model, its load state
// and section couples.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "conversion.hpp"
#include "elastoslide/model/model.hpp"

namespace elastoslide::bindings {

void define_model(py::module_& m) {
  py::class_<SectionCouple>(m, "SectionCouple",
                            "Torque about +Y on a cross-section as couple forces (follower or dead).")
      .def(py::init([](const HexMesh& mesh, const std::string& face_set, bool follower) {
             return SectionCouple(mesh, mesh.face_set(face_set), follower);
           }),
           py::arg("mesh"), py::arg("face_set"), py::arg("follower") = true)
      .def_static(
          "at_section",
          [](const HexMesh& mesh, Scalar z, bool follower) {
            return SectionCouple(mesh, section_faces(mesh, to_finite(z, "z")), follower);
          },
          py::arg("mesh"), py::arg("z"), py::arg("follower") = true, "Couple on the cross-section Z = z.")
      .def_property_readonly("follower", &SectionCouple::follower)
      .def_property_readonly("nodes", &SectionCouple::nodes)
      .def_property_readonly("weights", &SectionCouple::weights)
      .def_property_readonly("second_moment", &SectionCouple::second_moment, "∫(X − X_c)² dA [m⁴]")
      .def(
          "angle", [](const SectionCouple& c, const py::handle& x) { return c.angle(to_node_array(x, "positions")); },
          py::arg("positions"), "Section angle about +Y [rad] of current positions (N, 3).")
      .def(
          "forces",
          [](const SectionCouple& c, const py::handle& x, Scalar moment) {
            const NodeArray pos = to_node_array(x, "positions");
            NodeArray f = NodeArray::Zero(pos.rows(), 3);
            c.add_forces(pos, to_finite(moment, "moment"), f);
            return f;
          },
          py::arg("positions"), py::arg("moment"), "Nodal forces (N, 3) [N] of moment [N·m].");

  py::class_<LoadState>(m, "LoadState", "Load magnitudes at one instant.")
      .def(py::init([](std::vector<Scalar> moments, const Vec3& acceleration) {
             for (Scalar v : moments) to_finite(v, "couple moment");
             for (int i = 0; i < 3; ++i) to_finite(acceleration[i], "body acceleration");
             LoadState state;
             state.couple_moments = std::move(moments);
             state.body_acceleration = acceleration;
             return state;
           }),
           py::arg("couple_moments") = std::vector<Scalar>{}, py::arg("body_acceleration") = Vec3::Zero().eval())
      .def_readwrite("couple_moments", &LoadState::couple_moments)
      .def_readwrite("active_moments", &LoadState::active_moments, "M_a at the stations of each active moment [N·m]")
      .def_readwrite("body_acceleration", &LoadState::body_acceleration);

  py::class_<Model>(m, "Model", "Mesh, material, element technology, constraints and couples.")
      .def(py::init([](const HexMesh& mesh, const py::handle& material, const std::string& element,
                       const std::vector<std::pair<Index, int>>& constrained, std::vector<SectionCouple> couples,
                       std::vector<ActiveMoment> active_moments) {
             return Model(mesh, to_material(material), parse_element_technology(element), constrained,
                          std::move(couples), {}, std::move(active_moments));
           }),
           py::arg("mesh"), py::arg("material"), py::arg("element") = "stabilized",
           py::arg("constrained") = std::vector<std::pair<Index, int>>{},
           py::arg("couples") = std::vector<SectionCouple>{},
           py::arg("active_moments") = std::vector<ActiveMoment>{})
      .def_property_readonly("num_free_dofs", [](const Model& model) { return model.dofs().num_free(); })
      .def_property_readonly("total_mass", &Model::total_mass, "[kg]")
      .def_property_readonly("nodal_masses", &Model::nodal_masses, "row sums of the consistent mass [kg]")
      .def(
          "strain_energy",
          [](const Model& model, const py::handle& u) {
            VecX r;
            LoadState unloaded;
            unloaded.couple_moments.assign(model.couples().size(), 0.0);
            const Evaluation ev = model.evaluate(to_node_array(u, "displacement"), unloaded, r, nullptr);
            if (!ev.admissible())
              throw InputError("the displacement inverts element " + std::to_string(ev.inverted_element) + " (det F <= 0)");
            return ev.strain_energy;
          },
          py::arg("displacement"), "Strain energy [J] of a displacement field (N, 3).")
      .def(
          "element_strain_stress",
          [](const Model& model, const py::handle& u) {
            Eigen::Matrix<Scalar, Eigen::Dynamic, 6, Eigen::RowMajor> green, cauchy;
            model.element_strain_stress(to_node_array(u, "displacement"), green, cauchy);
            return py::make_tuple(green, cauchy);
          },
          py::arg("displacement"), "(Green strain, Cauchy stress [Pa]) per element, (E, 6) Voigt xx yy zz xy yz zx.")
      .def(
          "element_von_mises",
          [](const Model& model, const py::handle& u) {
            return model.element_von_mises(to_node_array(u, "displacement"));
          },
          py::arg("displacement"), "Von Mises stress √(3 J₂) of each element's Cauchy stress (E,) [Pa].")
      .def(
          "nodal_residual",
          [](const Model& model, const py::handle& u, const LoadState& loads) {
            return model.nodal_residual(to_node_array(u, "displacement"), loads);
          },
          py::arg("displacement"), py::arg("loads"), "f_int − f_ext per node (N, 3) [N].");
}

}  // namespace elastoslide::bindings
