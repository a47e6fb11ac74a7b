// Bindings of cpp/elastoslide/contact, time and model/simulation.
#include <array>
#include <cmath>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/stl.h>

#include "conversion.hpp"
#include "python_callable.hpp"
#include "run_arguments.hpp"
#include "elastoslide/contact/floor_contact.hpp"
#include "elastoslide/model/simulation.hpp"

namespace elastoslide::bindings {

namespace {

/// μ(x, z) from a Python callable of the place (x, z) [m]: a number (isotropic), or with
/// `anisotropic` the three coefficients (forward, backward, lateral).
class CallableFrictionField final : public FrictionField, PythonCallable {
public:
  CallableFrictionField(py::function f, bool anisotropic) : PythonCallable(std::move(f)), anisotropic_(anisotropic) {}
  bool anisotropic() const override { return anisotropic_; }
  FrictionCoefficients at(Scalar x, Scalar z) const override {
    py::gil_scoped_acquire gil;
    const auto where = [&] { return "(X, Z) = (" + std::to_string(x) + ", " + std::to_string(z) + ") m"; };
    py::object value;
    try {
      value = f_(x, z);
    } catch (const py::error_already_set& e) {
      if (e.matches(PyExc_KeyboardInterrupt)) throw;  // Ctrl-C: run() keeps what it has and raises it again
      rethrow_callable_error("the friction field callable", where(), e);
    }
    try {
      if (PyBool_Check(value.ptr())) throw py::cast_error();
      if (!anisotropic_) {
        const Scalar mu = value.cast<Scalar>();
        return {mu, mu, mu};
      }
      const auto mu = value.cast<std::array<Scalar, 3>>();
      return {mu[0], mu[1], mu[2]};
    } catch (const py::cast_error&) {
      throw InputError("the friction field callable must return " +
                       std::string(anisotropic_ ? "three numbers (forward, backward, lateral)"
                                                : "a number, mu (anisotropic=True: three, forward, backward, lateral)") +
                       ", got " + py::repr(value).cast<std::string>() + " at " + where());
    }
  }
  /// The sweep holds the GIL once.
  void sample(const std::vector<Vec2>& places, std::vector<FrictionCoefficients>& out) const override {
    py::gil_scoped_acquire gil;
    FrictionField::sample(places, out);
  }

private:
  bool anisotropic_;
};

/// An energy account as the checkpoint stores it: (kinetic, strain, external work,
/// friction dissipation, numerical, active work).
std::vector<Scalar> energy_list(const Energies& e) {
  return {e.kinetic, e.strain, e.external_work, e.friction_dissipation, e.numerical, e.active_work};
}

Energies energies_from(const std::vector<Scalar>& e, const char* what) {
  if (e.size() != 6) throw InputError(std::string("the checkpoint's ") + what + " is malformed");
  return {e[0], e[1], e[2], e[3], e[4], e[5]};
}

py::dict snapshot_dict(const Snapshot& s) {
  py::dict d;
  d["time"] = s.time;
  d["displacement"] = s.displacement;
  d["velocity"] = s.velocity;
  d["com"] = s.com;
  d["com_velocity"] = s.com_velocity;
  d["angular_momentum"] = s.angular_momentum;
  d["rotation"] = s.rotation;
  d["sliding_velocity"] = s.sliding_velocity;
  d["friction_traction"] = s.friction_traction;
  d["normal_force"] = s.normal_force;
  d["normal_pressure"] = s.normal_pressure;
  d["gap"] = s.gap;
  d["contact_state"] = s.contact_state;
  d["kinetic"] = s.energy.kinetic;
  d["strain"] = s.energy.strain;
  d["external_work"] = s.energy.external_work;
  d["friction_dissipation"] = s.energy.friction_dissipation;
  d["numerical"] = s.energy.numerical;
  d["active_work"] = s.energy.active_work;
  py::list obstacles;
  for (const ObstacleSnapshot& o : s.obstacles) {
    py::dict e;
    e["nodes"] = o.nodes;
    e["gap"] = o.gap;
    e["normal_force"] = o.normal_force;
    e["force"] = o.force;
    e["contact_state"] = o.contact_state;
    obstacles.append(e);
  }
  d["obstacles"] = obstacles;
  return d;
}

}  // namespace

void define_simulation(py::module_& m) {
  const RunOptions defaults;
  py::class_<FrictionField, std::shared_ptr<FrictionField>>(m, "FrictionField",
                                                            "Friction coefficients by place on the plane, mu(x, z).");
  py::class_<CallableFrictionField, FrictionField, std::shared_ptr<CallableFrictionField>>(
      m, "CallableFrictionField", "mu(x, z) from a Python callable (sampled per contact point per step).")
      .def(py::init<py::function, bool>(), py::arg("function"), py::arg("anisotropic") = false);

  py::class_<RoughPlane>(m, "RoughPlane", "Rigid plane Y = 0 with regularized Coulomb friction.")
      .def(py::init([](Scalar mu, Scalar epsilon, const std::string& pressure, const std::string& law,
                       std::optional<Scalar> forward, std::optional<Scalar> backward, std::optional<Scalar> lateral,
                       const std::string& form, const std::string& contact, Scalar contact_stiffness,
                       const std::vector<std::array<Scalar, 7>>& patches, std::shared_ptr<FrictionField> field) {
             // Body-frame coefficients not given take μ's value.
             const FrictionCoefficients coefficients{forward.value_or(mu), backward.value_or(mu), lateral.value_or(mu)};
             RoughPlane plane = !forward && !backward && !lateral && form == "direction" && contact == "bilateral" &&
                                        contact_stiffness == 0
                                    ? RoughPlane(mu, epsilon, parse_normal_pressure(pressure), parse_friction_law(law))
                                    : RoughPlane(coefficients, epsilon, parse_normal_pressure(pressure),
                                                 parse_friction_law(law), parse_anisotropic_form(form),
                                                 parse_contact_kind(contact), contact_stiffness);
             for (const auto& p : patches) plane.add_patch({p[0], p[1], p[2], p[3], {p[4], p[5], p[6]}});
             if (field) plane.set_field(std::move(field));
             return plane;
           }),
           py::arg("mu") = 1.0, py::arg("epsilon") = 1e-4, py::arg("normal_pressure") = "weight",
           py::arg("law") = "paper", py::arg("forward") = py::none(), py::arg("backward") = py::none(),
           py::arg("lateral") = py::none(), py::arg("form") = "direction", py::arg("contact") = "bilateral",
           py::arg("contact_stiffness") = 0.0, py::arg("patches") = std::vector<std::array<Scalar, 7>>{},
           py::arg("field") = nullptr,
           "patches: (x_min, x_max, z_min, z_max, forward, backward, lateral) each; field: a FrictionField "
           "(the plane's coefficients then unused)")
      .def_property_readonly("patches",
                             [](const RoughPlane& p) {
                               std::vector<std::array<Scalar, 7>> out;
                               for (const FrictionPatch& q : p.patches)
                                 out.push_back({q.x_min, q.x_max, q.z_min, q.z_max, q.coefficients.forward,
                                                q.coefficients.backward, q.coefficients.lateral});
                               return out;
                             })
      .def_property_readonly("contact", [](const RoughPlane& p) { return contact_kind_name(p.contact); })
      .def_readonly("contact_stiffness", &RoughPlane::contact_stiffness)
      .def_property_readonly("law", [](const RoughPlane& p) { return friction_law_name(p.law); })
      .def_property_readonly("form", [](const RoughPlane& p) { return anisotropic_form_name(p.form); })
      .def_property_readonly("body_frame", &RoughPlane::body_frame)
      .def_property_readonly("forward", [](const RoughPlane& p) { return p.coefficients.forward; })
      .def_property_readonly("backward", [](const RoughPlane& p) { return p.coefficients.backward; })
      .def_property_readonly("lateral", [](const RoughPlane& p) { return p.coefficients.lateral; })
      .def_readonly("epsilon", &RoughPlane::epsilon)
      .def_property_readonly("normal_pressure", [](const RoughPlane& p) {
        return p.normal_pressure == NormalPressure::weight ? "weight" : "reaction";
      });
  m.def(
      "require_floor_fits",
      [](const HexMesh& mesh, const RoughPlane& plane, const std::string& contact_set) {
        require_floor_fits(mesh, FloorSpec{plane, contact_set});
      },
      py::arg("mesh"), py::arg("plane"), py::arg("contact_set") = "bottom",
      "ValueError unless the contact face set of the mesh exists and, for bilateral contact, lies on Y = 0.");

  py::class_<RunOptions>(m, "SimulationOptions",
                         "The options of a dynamic run. Every default is the core's (SimulationOptions).")
      .def(py::init([](const std::string& integrator, Scalar alpha, Scalar rho_infinity, Scalar tolerance, Scalar dt,
                       Scalar dt_min, Scalar first_step, bool adaptive, Scalar newton_tolerance, int max_iterations,
                       const std::string& linear_solver) {
             RunOptions o;
             o.integrator = integrator;
             o.alpha = to_finite(alpha, "alpha");
             o.rho_infinity = to_finite(rho_infinity, "rho_infinity");
             o.linear_solver = linear_solver;
             SimulationOptions& s = o.options;
             s.integrator = parse_integrator(integrator, alpha, rho_infinity);
             s.steps.tolerance = tolerance;
             s.steps.dt_max = dt;
             s.steps.dt_min = dt_min;
             s.steps.first_step = first_step;
             s.steps.adaptive = adaptive;
             s.steps.validate();
             require(std::isfinite(newton_tolerance) && newton_tolerance > 0,
                     "newton_tolerance must be a finite positive number");
             require(max_iterations >= 1, "max_iterations must be >= 1");
             s.newton.residual_tolerance = newton_tolerance;
             s.newton.max_iterations = max_iterations;
             s.linear_solver = parse_linear_solver_kind(linear_solver);
             return o;
           }),
           py::kw_only(), py::arg("integrator") = defaults.integrator, py::arg("alpha") = defaults.alpha,
           py::arg("rho_infinity") = defaults.rho_infinity, py::arg("tolerance") = defaults.options.steps.tolerance,
           py::arg("dt") = defaults.options.steps.dt_max, py::arg("dt_min") = defaults.options.steps.dt_min,
           py::arg("first_step") = defaults.options.steps.first_step,
           py::arg("adaptive") = defaults.options.steps.adaptive,
           py::arg("newton_tolerance") = defaults.options.newton.residual_tolerance,
           py::arg("max_iterations") = defaults.options.newton.max_iterations,
           py::arg("linear_solver") = defaults.linear_solver)
      .def_readonly("integrator", &RunOptions::integrator)
      .def_readonly("alpha", &RunOptions::alpha)
      .def_readonly("rho_infinity", &RunOptions::rho_infinity)
      .def_readonly("linear_solver", &RunOptions::linear_solver)
      .def_property_readonly("tolerance", [](const RunOptions& o) { return o.options.steps.tolerance; })
      .def_property_readonly("dt", [](const RunOptions& o) { return o.options.steps.dt_max; })
      .def_property_readonly("dt_min", [](const RunOptions& o) { return o.options.steps.dt_min; })
      .def_property_readonly("first_step", [](const RunOptions& o) { return o.options.steps.first_step; })
      .def_property_readonly("adaptive", [](const RunOptions& o) { return o.options.steps.adaptive; })
      .def_property_readonly("newton_tolerance",
                             [](const RunOptions& o) { return o.options.newton.residual_tolerance; })
      .def_property_readonly("max_iterations", [](const RunOptions& o) { return o.options.newton.max_iterations; });

  py::class_<Simulation>(m, "Simulation", "Implicit dynamics on the rough plane (the core's run loop).")
      .def(py::init([](const HexMesh& mesh, const py::handle& material, const std::string& element,
                       std::optional<RoughPlane> plane, const std::string& contact_set,
                       std::vector<SectionCouple> couples, std::vector<std::shared_ptr<TimeProgram>> couple_programs,
                       const std::vector<std::pair<std::vector<Index>, Vec3>>& nodal_loads,
                       std::vector<std::shared_ptr<TimeProgram>> nodal_programs,
                       std::vector<ActiveMoment> active_moments, Scalar gravity,
                       const std::vector<std::pair<Index, int>>& clamped, const RunOptions& options,
                       std::vector<ObstacleSpec> obstacles) {
             DynamicLoads loads = make_dynamic_loads(std::move(couples), couple_programs, nodal_loads, nodal_programs,
                                                     std::move(active_moments), gravity, clamped);
             return std::make_unique<Simulation>(mesh, to_material(material), parse_element_technology(element),
                                                 make_floor(plane, contact_set), std::move(loads), options.options,
                                                 std::move(obstacles));
           }),
           py::kw_only(), py::arg("mesh"), py::arg("material"), py::arg("element"), py::arg("floor"),
           py::arg("contact_set") = "bottom", py::arg("couples") = std::vector<SectionCouple>{},
           py::arg("couple_programs") = std::vector<std::shared_ptr<TimeProgram>>{},
           py::arg("nodal_loads") = std::vector<std::pair<std::vector<Index>, Vec3>>{},
           py::arg("nodal_programs") = std::vector<std::shared_ptr<TimeProgram>>{},
           py::arg("active_moments") = std::vector<ActiveMoment>{}, py::arg("gravity") = 0.0,
           py::arg("clamped") = std::vector<std::pair<Index, int>>{}, py::arg("options") = RunOptions{},
           py::arg("obstacles") = std::vector<ObstacleSpec>{})
      .def(
          "initialize",
          [](Simulation& sim, const py::object& displacement, const py::object& velocity) {
            std::optional<NodeArray> u, v;
            if (!displacement.is_none()) u = to_node_array(displacement, "initial_displacement");
            if (!velocity.is_none()) v = to_node_array(velocity, "initial_velocity");
            py::gil_scoped_release release;
            sim.initialize(u ? &*u : nullptr, v ? &*v : nullptr);
          },
          py::arg("displacement") = py::none(), py::arg("velocity") = py::none())
      .def("advance", &Simulation::advance, py::arg("t_end"), py::call_guard<py::gil_scoped_release>(),
           "Steps to t_end exactly (SolverError if the step falls below dt_min).")
      .def(
          "advance_to_output",
          [](Simulation& sim, Scalar t, Scalar interval, Scalar end) {
            Snapshot s;
            {
              py::gil_scoped_release release;
              s = sim.advance_to_output(t, interval, end);
            }
            return snapshot_dict(s);
          },
          py::arg("t"), py::arg("interval"), py::arg("end"),
          "Moves to output time t of a series interval apart (landing on it unless the step is longer "
          "than the interval; then interpolated within the step), never past end; returns the snapshot at t.")
      .def("snapshot", [](const Simulation& sim) { return snapshot_dict(sim.snapshot()); })
      .def(
          "snapshot_at", [](const Simulation& sim, Scalar t) { return snapshot_dict(sim.snapshot_at(t)); },
          py::arg("t"), "The state at t within the last step, interpolated (ValueError outside it).")
      .def("state",
           [](const Simulation& sim) {
             const SimulationState st = sim.state();
             py::dict d;
             d["time"] = st.time;
             d["step_size"] = st.step_size;
             d["rotation"] = st.rotation;
             d["u"] = st.u;
             d["v"] = st.v;
             d["a"] = st.a;
             d["drift"] = st.drift;
             d["energy"] = energy_list(st.energy);
             d["initial"] = std::vector<Scalar>{st.initial.kinetic, st.initial.strain};
             d["force_normal"] = st.force_normal;
             d["forces"] = st.forces;
             d["friction"] = st.friction;
             const TangentPoint& p = st.factored;
             d["factored_scalars"] =
                 std::vector<Scalar>{p.step_size, p.load_time, p.tangent_scale, p.velocity_scale, p.mass_scale};
             d["factored_u"] = p.u;
             d["factored_v"] = p.v;
             d["factored_reaction_normal"] = p.contact.normal;
             std::vector<Scalar> drag;  // the friction iterates' drags, (X, Z) per contact point
             for (const Vec2& l : p.contact.drag) drag.insert(drag.end(), {l[0], l[1]});
             d["factored_drag"] = drag;
             std::vector<Scalar> field;  // the friction field's samples, (forward, backward, lateral) per contact point
             for (const FrictionCoefficients& c : p.contact.field_coefficients)
               field.insert(field.end(), {c.forward, c.backward, c.lateral});
             d["factored_friction_field"] = field;
             const StepStart& q = st.previous;  // empty before the first step
             d["previous_time"] = q.time;
             d["previous_u"] = q.u;
             d["previous_v"] = q.v;
             d["previous_friction"] = q.friction;
             d["previous_normal"] = q.normal;
             d["previous_energy"] = energy_list(q.energy);
             d["previous_rotation"] = q.rotation;
             return d;
           },
           "The checkpoint state (free-DOF vectors, time, step size, energy account, and where the "
           "tangent held factored was evaluated).")
      .def(
          "restore",
          [](Simulation& sim, const py::dict& d) {
            SimulationState st;
            st.time = d["time"].cast<Scalar>();
            st.step_size = d["step_size"].cast<Scalar>();
            if (d.contains("rotation")) st.rotation = d["rotation"].cast<Scalar>();
            st.u = d["u"].cast<VecX>();
            st.v = d["v"].cast<VecX>();
            st.a = d["a"].cast<VecX>();
            st.drift = d["drift"].cast<VecX>();
            st.energy = energies_from(d["energy"].cast<std::vector<Scalar>>(), "energy account");
            const auto i = d["initial"].cast<std::vector<Scalar>>();
            if (i.size() != 2) throw InputError("the checkpoint's energy account is malformed");
            st.initial.kinetic = i[0];
            st.initial.strain = i[1];
            if (d.contains("force_normal")) st.force_normal = d["force_normal"].cast<std::vector<Scalar>>();
            if (d.contains("forces")) st.forces = d["forces"].cast<VecX>();  // older checkpoints: evaluated afresh
            if (d.contains("friction")) st.friction = d["friction"].cast<VecX>();
            if (d.contains("factored_scalars")) {  // older checkpoints hold no factored tangent
              const auto f = d["factored_scalars"].cast<std::vector<Scalar>>();
              if (f.size() != 5) throw InputError("the checkpoint's factored tangent point is malformed");
              TangentPoint& p = st.factored;
              p.step_size = f[0];
              p.load_time = f[1];
              p.tangent_scale = f[2];
              p.velocity_scale = f[3];
              p.mass_scale = f[4];
              p.u = d["factored_u"].cast<VecX>();
              p.v = d["factored_v"].cast<VecX>();
              p.contact.normal = d["factored_reaction_normal"].cast<std::vector<Scalar>>();
              if (d.contains("factored_drag")) {
                const auto drag = d["factored_drag"].cast<std::vector<Scalar>>();
                if (drag.size() % 2) throw InputError("the checkpoint's friction iterates are malformed");
                for (std::size_t k = 0; k < drag.size(); k += 2) p.contact.drag.emplace_back(drag[k], drag[k + 1]);
              }
              if (d.contains("factored_friction_field")) {
                const auto field = d["factored_friction_field"].cast<std::vector<Scalar>>();
                if (field.size() % 3) throw InputError("the checkpoint's friction field samples are malformed");
                for (std::size_t k = 0; k < field.size(); k += 3)
                  p.contact.field_coefficients.push_back({field[k], field[k + 1], field[k + 2]});
              }
            }
            if (d.contains("previous_u")) {  // older checkpoints: no step start
              StepStart& q = st.previous;
              q.time = d["previous_time"].cast<Scalar>();
              q.u = d["previous_u"].cast<VecX>();
              q.v = d["previous_v"].cast<VecX>();
              q.friction = d["previous_friction"].cast<VecX>();
              q.normal = d["previous_normal"].cast<std::vector<Scalar>>();
              q.energy = energies_from(d["previous_energy"].cast<std::vector<Scalar>>(), "step start");
              q.rotation = d["previous_rotation"].cast<Scalar>();
            }
            sim.restore(st);
          },
          py::arg("state"))
      .def_property_readonly(
          "timings",
          [](const Simulation& sim) {
            const RunTimings& t = sim.timings();
            py::dict d;
            d["total_seconds"] = t.total_seconds;
            d["assembly_seconds"] = t.assembly_seconds;
            d["factorization_seconds"] = t.factorization_seconds;
            d["solve_seconds"] = t.solve_seconds;
            d["other_seconds"] = t.other_seconds();
            d["residual_evaluations"] = t.residual_evaluations;
            d["tangent_evaluations"] = t.tangent_evaluations;
            d["factorizations"] = t.factorizations;
            d["solves"] = t.solves;
            return d;
          },
          "Where the run's wall time went (over its advance() calls): seconds and counts.")
      .def_property_readonly("time", &Simulation::time)
      .def_property_readonly("step_size", &Simulation::step_size)
      .def_property_readonly("num_steps", [](const Simulation& sim) { return sim.steps().size(); })
      .def(
          "step_records",
          [](const Simulation& sim, std::size_t first) {
            const auto& steps = sim.steps();
            py::dict d;
            std::vector<Scalar> t, dt, error;
            std::vector<int> iterations, factorizations, rejections;
            for (std::size_t k = std::min(first, steps.size()); k < steps.size(); ++k) {
              t.push_back(steps[k].time);
              dt.push_back(steps[k].dt);
              iterations.push_back(steps[k].iterations);
              factorizations.push_back(steps[k].factorizations);
              error.push_back(steps[k].error);
              rejections.push_back(steps[k].rejections);
            }
            d["time"] = t;
            d["dt"] = dt;
            d["newton_iterations"] = iterations;
            d["factorizations"] = factorizations;
            d["error"] = error;
            d["rejections"] = rejections;
            return d;
          },
          py::arg("first") = 0,
          "Per accepted step from `first` on: time, dt, Newton iterations, factorizations, error estimate "
          "(relative to the allowed error) and the rejected attempts before it.")
      .def_property_readonly("contact_nodes",
                             [](const Simulation& sim) {
                               return sim.contact() ? sim.contact()->nodes() : std::vector<Index>{};
                             })
      .def_property_readonly("contact_areas", [](const Simulation& sim) {
        return sim.contact() ? sim.contact()->areas() : std::vector<Scalar>{};
      });
}

}  // namespace elastoslide::bindings
