#pragma once
// The paper's beam and data, as the assembly, CHOLMOD and B1 sections set them up.

#include <string>

#include "elastoslide/material/material.hpp"

namespace bench {

using namespace elastoslide;

inline const ElasticConstants paper(1.7e8, 0.48, 1.7e3);  // the paper's E [Pa], ν, ρ [kg/m³]
constexpr Scalar beam_length = 0.1, beam_width = 0.005, beam_height = 0.005;  // [m]
constexpr Scalar gravity = 9.81;

struct Divisions {
  Index nz, nx, ny;  // along Z, X, Y
  std::string name() const { return std::to_string(nz) + "x" + std::to_string(nx) + "x" + std::to_string(ny); }
};

constexpr double sample_interval = 0.01;  // [s] CoM sampling (as output_interval = 0.01 would)

}  // namespace bench
