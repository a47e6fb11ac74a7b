// The "control" section: the cost of an exact gradient (forward sensitivities) against the
// forward run.
#include <omp.h>

#include <memory>
#include <vector>

#include "elastoslide/control/bspline_basis.hpp"
#include "elastoslide/control/control_problem.hpp"
#include "elastoslide/mesh/box_mesh.hpp"
#include "sections.hpp"
#include "timing.hpp"

namespace bench {

using namespace elastoslide;

namespace {

/// The paper's control problem (examples/control_lateral.toml) on `floor`: two end torques,
/// cubic B-splines of 8 coefficients each on [0, T], |M| <= 1.2e-3 N m, the largest lateral
/// CoM displacement less an effort penalty; evaluated at a dynamic program (coefficients
/// alternating at the bounds) on the step sequence of its adaptive run with steps <= 2 ms.
void control_case(Json& json, bool quick, const char* floor_name, const RoughPlane& floor) {
  const double t_end = quick ? 0.05 : 1.0;
  const HexMesh mesh = make_beam_mesh(0.1, 0.005, 0.005, 40, 2, 2);
  DynamicLoads loads;
  loads.couples = {SectionCouple(mesh, mesh.face_set("tail")), SectionCouple(mesh, mesh.face_set("head"))};
  loads.couple_programs = {std::make_shared<ConstantProgram>(0.0), std::make_shared<ConstantProgram>(0.0)};
  loads.gravity = 9.81;
  std::vector<Scalar> breakpoints;
  for (int k = 0; k <= 5; ++k) breakpoints.push_back(t_end * k / 5);
  const Basis spline = std::make_shared<BSplineBasis>(breakpoints);
  SimulationOptions options;
  options.steps.dt_max = 2e-3;
  const ControlProblem problem(mesh, StVenantKirchhoff(ElasticConstants(1.7e8, 0.48, 1.7e3)),
                               ElementTechnology::stabilized, FloorSpec{floor}, loads,
                               ControlledLoads({{0, spline}, {1, spline}}, {}),
                               Objective({{ObjectiveKind::com_displacement, -1, Vec2(1, 0)},
                                          {ObjectiveKind::effort, 1, Vec2::Zero()}}),
                               t_end, options);
  VecX theta(problem.size());
  for (Index j = 0; j < theta.size(); ++j) theta[j] = (j % 2 ? -1.2e-3 : 1.2e-3) * (j < 8 ? 1 : -1);
  const std::vector<Scalar> steps = problem.evaluate(theta, false).step_times;
  const int trials = quick ? 1 : 3;
  std::vector<double> forward, gradient;
  ControlEvaluation with;
  for (int k = 0; k < trials; ++k) {
    auto start = Clock::now();
    const ControlEvaluation value = problem.evaluate(theta, false, steps);
    forward.push_back(seconds_since(start));
    escape(value);
    start = Clock::now();
    with = problem.evaluate(theta, true, steps);
    gradient.push_back(seconds_since(start));
  }
  json.begin_object();
  json.field("floor", floor_name);
  json.field("parameters", problem.size()).field("t_end", t_end).field("steps", static_cast<double>(steps.size()));
  json.field("forward_seconds", median(forward)).field("gradient_seconds", median(gradient));
  json.field("gradient_over_forward", median(gradient) / median(forward));
  json.field("value", with.value).field("gradient_norm", with.gradient.norm());
  json.end_object();
}

}  // namespace

void control_section(Json& json, bool quick, int threads) {
  omp_set_num_threads(threads);
  json.begin_object("control");
  json.field("what", "the paper's control problem (examples/control_lateral.toml, run in C++): 40 x 2 x 2 paper "
                     "beam, two end couples as cubic B-splines of 8 coefficients (16 parameters), objective "
                     "-CoM_x + effort; theta alternating at +-1.2e-3 N m; both evaluations on the step sequence of "
                     "its adaptive run (dt <= 2 ms); median of 3 trials (1 with --quick); on the paper's floor and "
                     "on the snake floor (body-frame friction, whose step Jacobian the sensitivities factor by LU)");
  json.field("target", "gradient_over_forward <= 3");
  json.begin_array("cases");
  control_case(json, quick, "paper: isotropic mu = 1", RoughPlane(1.0, 1e-4, NormalPressure::weight));
  control_case(json, quick, "snake: body-frame 1 : 1.5 : 2 (forward : backward : lateral), direction form",
               RoughPlane(FrictionCoefficients{1.0, 1.5, 2.0}, 1e-4, NormalPressure::weight, FrictionLaw::paper,
                          AnisotropicForm::direction));
  json.end_array().end_object();
}

}  // namespace bench
