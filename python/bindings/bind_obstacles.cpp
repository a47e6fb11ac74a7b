// Bindings: the world's rigid obstacles (contact/obstacle.hpp and its shapes) and an
// obstacle's contact parameters (obstacle_contact.hpp).
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <array>
#include <optional>

#include "elastoslide/contact/box_obstacle.hpp"
#include "elastoslide/contact/half_space.hpp"
#include "elastoslide/contact/height_field.hpp"
#include "elastoslide/contact/obstacle_contact.hpp"
#include "elastoslide/contact/peg.hpp"

namespace py = pybind11;

namespace elastoslide::bindings {

void define_obstacles(py::module_& m) {
  py::class_<Obstacle, std::shared_ptr<Obstacle>>(m, "Obstacle", "A rigid obstacle: its distance d(x), > 0 outside.")
      .def(
          "distance",
          [](const Obstacle& o, const Vec3& x) {
            const Distance d = o.distance(x);
            return py::make_tuple(d.value, d.gradient, d.hessian);
          },
          py::arg("x"), "(d, ∇d, ∇∇d) at the point x [m].")
      .def("describe", &Obstacle::describe);
  py::class_<HalfSpace, Obstacle, std::shared_ptr<HalfSpace>>(m, "HalfSpace")
      .def(py::init<const Vec3&, const Vec3&>(), py::arg("point"), py::arg("normal"))
      .def_property_readonly("point", &HalfSpace::point)
      .def_property_readonly("normal", &HalfSpace::normal);
  py::class_<Peg, Obstacle, std::shared_ptr<Peg>>(m, "Peg")
      .def(py::init<Scalar, Scalar, Scalar>(), py::arg("x"), py::arg("z"), py::arg("radius"));
  py::class_<BoxObstacle, Obstacle, std::shared_ptr<BoxObstacle>>(m, "BoxObstacle")
      .def(py::init<const Vec3&, const Vec3&>(), py::arg("lower"), py::arg("upper"));
  py::class_<HeightField, Obstacle, std::shared_ptr<HeightField>>(m, "HeightField")
      .def(py::init<std::vector<Scalar>, std::vector<Scalar>, std::vector<Scalar>>(), py::arg("x"), py::arg("z"),
           py::arg("heights"))
      .def(
          "height", [](const HeightField& h, Scalar x, Scalar z) { return h.height(x, z).value; }, py::arg("x"),
          py::arg("z"), "f(X, Z), the interpolated terrain height [m].");

  py::class_<ObstacleSpec>(m, "ObstacleSpec", "An obstacle with its friction and the face set that may touch it.")
      .def(py::init([](std::shared_ptr<Obstacle> obstacle, Scalar mu, Scalar epsilon, const std::string& law,
                       Scalar contact_stiffness, const std::string& face_set,
                       std::optional<std::array<Scalar, 3>> body_frame, const std::string& form) {
             ObstacleSpec s{std::move(obstacle), mu, epsilon, parse_friction_law(law), contact_stiffness, face_set};
             if (body_frame) s.body_frame = FrictionCoefficients{(*body_frame)[0], (*body_frame)[1], (*body_frame)[2]};
             s.form = parse_anisotropic_form(form);
             s.validate();
             return s;
           }),
           py::kw_only(), py::arg("obstacle"), py::arg("mu"), py::arg("epsilon"), py::arg("law"),
           py::arg("contact_stiffness"), py::arg("face_set"), py::arg("body_frame") = py::none(),
           py::arg("form") = "direction",
           "body_frame: (forward, backward, lateral) coefficients instead of mu; form: 'direction' or 'per_axis'.");
  m.def("require_obstacle_fits", &require_obstacle_fits, py::arg("mesh"), py::arg("spec"),
        "ValueError unless the obstacle's face set of the mesh exists and is not empty and no node lies inside it.");
}

}  // namespace elastoslide::bindings
