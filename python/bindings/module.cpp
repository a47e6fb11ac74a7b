// elastoslide._core: the C++ core, one define_<area>() per binding file.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "elastoslide/error.hpp"

namespace py = pybind11;

namespace elastoslide::bindings {
void define_build_info(py::module_& m);
void define_mesh(py::module_& m);
void define_material(py::module_& m);
void define_loads(py::module_& m);
void define_model(py::module_& m);
void define_solver(py::module_& m);
void define_obstacles(py::module_& m);
void define_simulation(py::module_& m);
void define_time(py::module_& m);
void define_control(py::module_& m);
}  // namespace elastoslide::bindings

PYBIND11_MODULE(_core, m) {
  m.doc() = "elastoslide C++ core (private: use the elastoslide package)";
  // InputError -> ValueError; SolverError -> elastoslide.SolverError (a RuntimeError).
  // Released handle: the type lives as long as the module, not as a static destructor.
  static py::handle solver_error =
      py::exception<elastoslide::SolverError>(m, "SolverError", PyExc_RuntimeError).release();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const elastoslide::InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const elastoslide::SolverError& e) {
      py::object err = py::reinterpret_borrow<py::object>(solver_error)(e.what());
      err.attr("time") = e.time();
      err.attr("residuals") = py::cast(e.residuals());
      PyErr_SetObject(solver_error.ptr(), err.ptr());
    }
  });
  elastoslide::bindings::define_build_info(m);
  elastoslide::bindings::define_mesh(m);
  elastoslide::bindings::define_material(m);
  elastoslide::bindings::define_loads(m);
  elastoslide::bindings::define_model(m);
  elastoslide::bindings::define_solver(m);
  elastoslide::bindings::define_obstacles(m);
  elastoslide::bindings::define_simulation(m);
  elastoslide::bindings::define_time(m);
  elastoslide::bindings::define_control(m);
}
