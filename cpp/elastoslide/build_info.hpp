#pragma once
/// @file build_info.hpp
/// What the core says about itself: its version (CMakeLists.txt's project version, the one
/// source of the package's version) and how it was compiled. Results files record it.

#include <string>
#include <vector>

namespace elastoslide {

struct BuildInfo {
  std::string version;                   ///< e.g. "0.1.0"
  std::string compiler;                  ///< e.g. "GCC 12.2.0"
  std::string build_type;                ///< CMake's, e.g. "Release"
  std::string isa_baseline;              ///< the core's ISA: "x86-64-v3", ... or "native"
  std::vector<std::string> kernel_isas;  ///< the ISAs the hex8 kernels are compiled for (kernel_isa.hpp)
  std::string eigen;                     ///< Eigen's version, e.g. "3.4.0"
};

/// The build of this core. The ISA the kernels run with is active_hex8_kernels().isa.
BuildInfo build_info();

}  // namespace elastoslide
