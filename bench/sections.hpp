#pragma once
// The measured sections of the report, one file each beside the driver (bench.cpp), which
// runs those asked for in this order. Each writes its object(s) into `json`; `quick`: tiny
// sizes and short runs; `threads`: the OpenMP threads of the dynamic runs.

#include <string>
#include <vector>

#include "json.hpp"

namespace bench {

/// "kernel": single-thread throughput of the element kernels (kernel_section.cpp).
void kernel_section(Json& json, bool quick);

/// "assembly" and "cholmod": Model::evaluate and the linear solvers on the clamped beam's
/// tangents (assembly_section.cpp).
void assembly_and_cholmod_sections(Json& json, bool quick);

/// "B1" and, without `quick`, "B1_dt_check": the paper's scenario and its step's accuracy
/// (b1_section.cpp).
void b1_sections(Json& json, bool quick, int threads);

/// "B1_80x4x4": B1 on the 80 x 4 x 4 mesh (b1_refined_sections.cpp).
void b1_80x4x4_section(Json& json, int threads);

/// "scaling": B1's cost per step against the DOFs, refined along the length (scaling_section.cpp).
void scaling_section(Json& json, bool quick, int threads);

/// "B1_160x8x8" and "B1_320x8x8": B1 with the section refined (b1_refined_sections.cpp).
void section_refinement_section(Json& json, int threads);

/// "workloads": the motions users run, at most `t_end` [s] each (workloads_section.cpp).
void workloads_section(Json& json, bool quick, int threads, const std::vector<std::string>& names, double t_end);

/// "control": the cost of an exact gradient against the forward run (control_section.cpp).
void control_section(Json& json, bool quick, int threads);

}  // namespace bench
