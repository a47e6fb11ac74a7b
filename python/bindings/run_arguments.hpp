#pragma once
// The arguments of a dynamic run as the bindings receive them (bind_simulation.cpp,
// bind_control.cpp): options as the user named them, loads as lists.
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "conversion.hpp"
#include "elastoslide/model/simulation.hpp"

namespace elastoslide::bindings {

/// SimulationOptions with the integrator and linear solver as the user named them.
struct RunOptions {
  SimulationOptions options;
  std::string integrator = "bossak";
  Scalar alpha = -0.1;  ///< HHT's α, used with integrator "hht"
  Scalar rho_infinity = default_rho_infinity;
  std::string linear_solver = "auto";
};

inline DynamicLoads make_dynamic_loads(std::vector<SectionCouple> couples,
                                       const std::vector<std::shared_ptr<TimeProgram>>& couple_programs,
                                       const std::vector<std::pair<std::vector<Index>, Vec3>>& nodal_loads,
                                       const std::vector<std::shared_ptr<TimeProgram>>& nodal_programs,
                                       std::vector<ActiveMoment> active_moments, Scalar gravity,
                                       const std::vector<std::pair<Index, int>>& clamped) {
  DynamicLoads loads;
  loads.couples = std::move(couples);
  for (auto& p : couple_programs) loads.couple_programs.push_back(p);
  for (const auto& [nodes, force] : nodal_loads) {
    for (int i = 0; i < 3; ++i) to_finite(force[i], "nodal force");
    loads.nodal_loads.push_back(NodalLoad{nodes, force});
  }
  for (auto& p : nodal_programs) loads.nodal_programs.push_back(p);
  loads.active_moments = std::move(active_moments);
  loads.gravity = to_finite(gravity, "gravity");
  loads.clamped = clamped;
  return loads;
}

inline std::optional<FloorSpec> make_floor(const std::optional<RoughPlane>& plane, const std::string& contact_set) {
  if (!plane) return std::nullopt;
  return FloorSpec{*plane, contact_set};
}

}  // namespace elastoslide::bindings
