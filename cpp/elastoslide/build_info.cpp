#include "elastoslide/build_info.hpp"

#include "elastoslide/element/kernel_isa.hpp"
#include "elastoslide/types.hpp"

namespace elastoslide {

BuildInfo build_info() {
  BuildInfo info;
  info.version = ELASTOSLIDE_VERSION;  // these three from CMakeLists.txt
  info.build_type = ELASTOSLIDE_BUILD_TYPE;
  info.isa_baseline = ELASTOSLIDE_ISA_BASELINE;
#if defined(__clang__)
  info.compiler = "Clang " __clang_version__;
#elif defined(__GNUC__)
  info.compiler = "GCC " __VERSION__;
#else
  info.compiler = "unknown";
#endif
  info.kernel_isas = compiled_kernel_isas();
  info.eigen = std::to_string(EIGEN_WORLD_VERSION) + "." + std::to_string(EIGEN_MAJOR_VERSION) + "." +
               std::to_string(EIGEN_MINOR_VERSION);
  return info;
}

}  // namespace elastoslide
