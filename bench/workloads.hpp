#pragma once
// The workloads users run (issue "fast and robust by default"), built as the bench runs
// them: the paper's geometry 0.1 x 0.005 x 0.005 m, mu = 1, eps = 1e-4 m/s ("weight"),
// g = 9.81, and the core's default SimulationOptions unless a reference run tightens them.
// W3 and W4 mirror the presets examples/paper_program_I.toml and serpenoid_gait.toml
// (tests/python/test_bench.py checks the parameters reported here against those files).

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "elastoslide/contact/peg.hpp"
#include "elastoslide/loads/moment_field.hpp"
#include "elastoslide/material/material.hpp"
#include "elastoslide/mesh/box_mesh.hpp"
#include "elastoslide/model/simulation.hpp"

namespace workloads {

using namespace elastoslide;

constexpr double length = 0.1, width = 0.005, height = 0.005, g = 9.81, rho = 1.7e3;

struct Workload {
  std::string name, what;
  HexMesh mesh;
  Material material;
  DynamicLoads loads;
  double t_end;
  std::vector<std::pair<std::string, double>> parameters;  // reported (W3, W4, W7: the preset's values)
  RoughPlane floor{1.0, 1e-4, NormalPressure::weight};     // the paper's plane, but W7's
  std::vector<ObstacleSpec> obstacles;                      // W10's pegs
  // A workload whose CoM history hangs on round-off (W10: a billiard of impacts on the pegs
  // on a near-frictionless floor) is held to its mean CoM speed along Z from this time on
  // (after the ramp-in) instead; `perturbed_obstacles` (its pegs moved by 1e-9 of their X)
  // measures how far round-off alone moves the history. Negative: the history criterion.
  double mean_speed_from = -1;
  std::vector<ObstacleSpec> perturbed_obstacles;
};

inline Program sine(double amplitude, double period) { return std::make_shared<Sine>(amplitude, period, 0.0); }

inline Program ramp(double duration) {
  return std::make_shared<PiecewiseLinear>(std::vector<Scalar>{0, duration}, std::vector<Scalar>{0, 1});
}

/// End couples at the tail and head with the given programs.
inline DynamicLoads end_couples(const HexMesh& mesh, Program tail, Program head) {
  DynamicLoads loads;
  loads.gravity = g;
  loads.couples = {SectionCouple(mesh, mesh.face_set("tail")), SectionCouple(mesh, mesh.face_set("head"))};
  loads.couple_programs = {std::move(tail), std::move(head)};
  return loads;
}

/// A travelling muscle wave of amplitude A [N m], period 0.5 s, wavelength λ [m] (> 0: tail to
/// head), ramped in over 0.25 s.
inline DynamicLoads muscle_wave(const HexMesh& mesh, double amplitude, double wavelength = 0.1) {
  DynamicLoads loads;
  loads.gravity = g;
  loads.active_moments.emplace_back(mesh, std::make_shared<TravellingWave>(amplitude, 0.5, wavelength, 0.0, ramp(0.25)));
  return loads;
}

/// The snake presets' in-plane muscle wave (examples/snake_anisotropic.toml): 2e-3 N m from
/// head to tail, period 0.5 s, ramped in over 0.25 s; with `lift`, snake_lifting.toml's lift
/// wave too: 2e-4 N m about X, a quarter period ahead.
inline DynamicLoads snake_waves(const HexMesh& mesh, bool lift) {
  DynamicLoads loads = muscle_wave(mesh, 2e-3, -0.1);
  if (lift)
    loads.active_moments.emplace_back(
        mesh, std::make_shared<TravellingWave>(2e-4, 0.5, -0.1, 1.5708, ramp(0.25)), BendingAxis::X);
  return loads;
}

/// The peg array preset's gates (examples/peg_array.toml): a peg of radius 3 mm on each side
/// of the straight body, 0.75 mm clear of it, at Z = 0.0125 + 0.025 k, k = 0..9; their X
/// times x_scale.
inline std::vector<ObstacleSpec> peg_gates(double x_scale = 1) {
  std::vector<ObstacleSpec> pegs;
  for (int k = 0; k < 10; ++k)
    for (const double side : {1.0, -1.0}) {
      ObstacleSpec peg;  // the defaults: frictionless, the whole body surface
      peg.obstacle = std::make_shared<Peg>(side * 0.00625 * x_scale, 0.0125 + 0.025 * k, 0.003);
      pegs.push_back(peg);
    }
  return pegs;
}

/// W1 ... W10 by name; `quick`: a 10 x 1 x 1 mesh (W6: 20 x 2 x 2) for 0.02 s, to check the report.
inline Workload make(const std::string& name, bool quick) {
  const bool fine = name == "W6";
  const HexMesh mesh = quick ? make_beam_mesh(length, width, height, fine ? 20 : 10, fine ? 2 : 1, fine ? 2 : 1)
                             : make_beam_mesh(length, width, height, fine ? 160 : 40, fine ? 8 : 2, fine ? 8 : 2);
  const StVenantKirchhoff stiff(ElasticConstants(1.7e8, 0.48, rho));
  const double second_moment = std::pow(width, 4) / 12;
  Workload w{name, "", mesh, stiff, DynamicLoads{}, 0, {}};
  if (name == "W1" || name == "W6") {
    w.what = "B1: SVK E = 1.7e8, end couples -/+ 2e-3 sin(2 pi t / 0.5) N m";
    w.loads = end_couples(mesh, sine(-2e-3, 0.5), sine(2e-3, 0.5));
    w.t_end = fine ? 0.05 : 2.0;
  } else if (name == "W2") {
    const double threshold = 1.0 * rho * length * width * height * g * length / 4;  // mu m g l / 4
    w.what = "spin: SVK E = 1.7e8, equal end couples M1 = M2 = 2 Tc sin(2 pi t / 0.5), Tc = mu m g l / 4";
    w.loads = end_couples(mesh, sine(2 * threshold, 0.5), sine(2 * threshold, 0.5));
    w.t_end = 2.0;
    w.parameters = {{"Tc", threshold}};
  } else if (name == "W3") {
    w.what = "Program I preset: trapezoid pulses 1.2e-3 N m at the tail (0-0.3 s), -1.2e-3 at the head (0.3-0.6 s)";
    w.loads = end_couples(mesh, std::make_shared<Trapezoid>(0.05, 0.2, 0.05, 0.0, 1.2e-3),
                          std::make_shared<Trapezoid>(0.05, 0.2, 0.05, 0.3, -1.2e-3));
    w.t_end = 0.8;
    w.parameters = {{"young", 1.7e8}, {"tail_amplitude", 1.2e-3}, {"head_amplitude", -1.2e-3}, {"rise", 0.05},
                    {"hold", 0.2}, {"fall", 0.05}, {"head_start", 0.3}, {"t_end_preset", 0.8}};
  } else if (name == "W4") {
    w.what = "serpenoid gait preset: Neo-Hookean E = 1.7e6, muscle wave 2e-3 N m";
    w.material = NeoHookean(ElasticConstants(1.7e6, 0.48, rho));
    w.loads = muscle_wave(mesh, 2e-3);
    w.t_end = 2.0;
    w.parameters = {{"young", 1.7e6}, {"amplitude", 2e-3}, {"period", 0.5}, {"wavelength", 0.1}, {"t_end_preset", 2.0}};
  } else if (name == "W5") {
    const double young = 1e5;
    const double amplitude = 0.5 * 2 * M_PI * young * second_moment / length;
    w.what = "soft gait: Neo-Hookean E = 1e5 (silicone), muscle wave 0.5 x 2 pi E I / l";
    w.material = NeoHookean(ElasticConstants(young, 0.48, rho));
    w.loads = muscle_wave(mesh, amplitude);
    w.t_end = 1.0;
    w.parameters = {{"young", young}, {"amplitude", amplitude}};
  } else if (name == "W7") {
    const FrictionCoefficients snake{1.0, 1.5, 2.0};
    w.what = "anisotropic snake preset: Neo-Hookean E = 1.7e6, muscle wave 2e-3 N m from head to tail, "
             "friction forward : backward : lateral = 1 : 1.5 : 2";
    w.material = NeoHookean(ElasticConstants(1.7e6, 0.48, rho));
    w.loads = muscle_wave(mesh, 2e-3, -0.1);
    w.floor = RoughPlane(snake, 1e-4, NormalPressure::weight, FrictionLaw::paper, AnisotropicForm::direction);
    w.t_end = 2.0;
    w.parameters = {{"young", 1.7e6}, {"amplitude", 2e-3},      {"period", 0.5},  {"wavelength", -0.1},
                    {"forward", 1.0}, {"backward", 1.5},        {"lateral", 2.0}, {"t_end_preset", 2.0}};
  } else if (name == "W8") {
    w.what = "sidewinding preset: Neo-Hookean E = 1.7e6, in-plane muscle wave 2e-3 N m head to tail with a lift "
             "wave 2e-4 N m about X a quarter period ahead, unilateral contact, friction 0.1 : 0.15 : 0.2";
    w.material = NeoHookean(ElasticConstants(1.7e6, 0.48, rho));
    w.loads = snake_waves(mesh, true);
    w.floor = RoughPlane(FrictionCoefficients{0.1, 0.15, 0.2}, 1e-4, NormalPressure::weight, FrictionLaw::paper,
                         AnisotropicForm::direction, ContactKind::unilateral);
    w.t_end = 2.0;
    w.parameters = {{"young", 1.7e6}, {"amplitude", 2e-3}, {"lift_amplitude", 2e-4}, {"period", 0.5},
                    {"wavelength", -0.1}, {"forward", 0.1}, {"backward", 0.15}, {"lateral", 0.2},
                    {"t_end_preset", 2.0}};
  } else if (name == "W9") {
    const FrictionCoefficients snake{1.0, 1.5, 2.0};
    w.what = "tipping floor: the anisotropic snake preset (W7) on unilateral contact, where mu_lat = 2 > B / (2 H) "
             "tips the sections onto their edges";
    w.material = NeoHookean(ElasticConstants(1.7e6, 0.48, rho));
    w.loads = snake_waves(mesh, false);
    w.floor = RoughPlane(snake, 1e-4, NormalPressure::weight, FrictionLaw::paper, AnisotropicForm::direction,
                         ContactKind::unilateral);
    w.t_end = 0.5;
    w.parameters = {{"young", 1.7e6}, {"amplitude", 2e-3}, {"wavelength", -0.1}, {"forward", 1.0},
                    {"backward", 1.5}, {"lateral", 2.0}};
  } else if (name == "W10") {
    w.what = "peg array preset: Neo-Hookean E = 1.7e6, muscle wave 4e-3 N m head to tail of wavelength l/2 on a "
             "floor of mu = 0.05, through 10 gates of pegs (20 pegs of radius 3 mm, 0.75 mm clear of the body)";
    w.material = NeoHookean(ElasticConstants(1.7e6, 0.48, rho));
    w.loads = muscle_wave(mesh, 4e-3, -0.05);
    w.floor = RoughPlane(0.05, 1e-4, NormalPressure::weight);
    w.obstacles = peg_gates();
    w.perturbed_obstacles = peg_gates(1 + 1e-9);
    w.mean_speed_from = 0.25;
    w.t_end = 1.5;
    w.parameters = {{"young", 1.7e6},      {"amplitude", 4e-3},    {"period", 0.5},      {"wavelength", -0.05},
                    {"mu", 0.05},          {"pegs", 20},           {"peg_radius", 0.003}, {"peg_x", 0.00625},
                    {"first_gate", 0.0125}, {"gate_spacing", 0.025}, {"t_end_preset", 1.5}};
  } else {
    throw std::invalid_argument("unknown workload " + name);
  }
  if (quick) w.t_end = 0.02;
  return w;
}

inline const std::vector<std::string> names{"W1", "W2", "W3", "W4", "W5", "W6", "W7", "W8", "W9", "W10"};

}  // namespace workloads
