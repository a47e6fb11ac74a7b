#include "elastoslide/element/kernel_isa.hpp"

#include <cstdlib>

#include "elastoslide/element/hex8.hpp"
#include "elastoslide/error.hpp"
#include "elastoslide/types.hpp"

// The tables of hex8_kernel_variant.cpp; CMake defines ELASTOSLIDE_KERNELS_<id> for each
// ISA it compiles, here only.
extern "C" {
#ifdef ELASTOSLIDE_KERNELS_x86_64_v2
extern const ElastoslideHex8Kernels elastoslide_hex8_kernels_x86_64_v2;
#endif
#ifdef ELASTOSLIDE_KERNELS_x86_64_v3
extern const ElastoslideHex8Kernels elastoslide_hex8_kernels_x86_64_v3;
#endif
#ifdef ELASTOSLIDE_KERNELS_x86_64_v4
extern const ElastoslideHex8Kernels elastoslide_hex8_kernels_x86_64_v4;
#endif
#ifdef ELASTOSLIDE_KERNELS_native
extern const ElastoslideHex8Kernels elastoslide_hex8_kernels_native;
#endif
}

namespace elastoslide {

namespace {

// Baseline first, widest last.
const std::vector<const ElastoslideHex8Kernels*>& tables() {
  static const std::vector<const ElastoslideHex8Kernels*> all = {
#ifdef ELASTOSLIDE_KERNELS_x86_64_v2
      &elastoslide_hex8_kernels_x86_64_v2,
#endif
#ifdef ELASTOSLIDE_KERNELS_x86_64_v3
      &elastoslide_hex8_kernels_x86_64_v3,
#endif
#ifdef ELASTOSLIDE_KERNELS_x86_64_v4
      &elastoslide_hex8_kernels_x86_64_v4,
#endif
#ifdef ELASTOSLIDE_KERNELS_native
      &elastoslide_hex8_kernels_native,
#endif
  };
  return all;
}

std::string compiled_list() {
  std::string list;
  for (const std::string& isa : compiled_kernel_isas()) list += (list.empty() ? "" : ", ") + isa;
  return list;
}

const ElastoslideHex8Kernels& choose() {
  if (const char* forced = std::getenv("ELASTOSLIDE_ISA"); forced && *forced) return hex8_kernels(forced);
  const ElastoslideHex8Kernels* best = tables().front();
  for (const ElastoslideHex8Kernels* t : tables())
    if (cpu_supports_isa(t->isa)) best = t;
  return *best;
}

}  // namespace

std::vector<std::string> compiled_kernel_isas() {
  std::vector<std::string> names;
  for (const ElastoslideHex8Kernels* t : tables()) names.emplace_back(t->isa);
  return names;
}

bool cpu_supports_isa(const std::string& isa) {
  __builtin_cpu_init();
  if (isa == "x86-64-v2") return __builtin_cpu_supports("x86-64-v2");
  if (isa == "x86-64-v3") return __builtin_cpu_supports("x86-64-v3");
  if (isa == "x86-64-v4") return __builtin_cpu_supports("x86-64-v4");
  return isa == "native";  // the whole core is compiled for this machine then
}

const ElastoslideHex8Kernels& hex8_kernels(const std::string& isa) {
  const std::string name = isa == "baseline" ? tables().front()->isa : isa;
  for (const ElastoslideHex8Kernels* t : tables()) {
    if (name != t->isa) continue;
    if (!cpu_supports_isa(name))
      throw InputError("kernel ISA '" + name + "': this CPU cannot run it; choose baseline or one it supports");
    // A variant compiled with another layout of Eigen's types would read the arguments wrong.
    if (t->geometry_bytes != sizeof(hex8::Geometry) || t->tangent_align != alignof(Mat24))
      throw SolverError("the hex8 kernels for " + name + " were compiled with another memory layout than the core");
    return *t;
  }
  throw InputError("kernel ISA '" + isa + "' is not compiled in: choose baseline or one of " + compiled_list() +
                   " (the names ELASTOSLIDE_ISA takes)");
}

const ElastoslideHex8Kernels& active_hex8_kernels() {
  static const ElastoslideHex8Kernels& chosen = choose();
  return chosen;
}

}  // namespace elastoslide
