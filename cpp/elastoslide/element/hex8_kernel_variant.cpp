/// @file hex8_kernel_variant.cpp
/// The hex8 kernels (hex8_kernel_impl.hpp) compiled for one instruction set. CMake builds
/// this file once per entry of ELASTOSLIDE_KERNEL_ISAS, with -march=<isa>,
/// ELASTOSLIDE_KERNEL_ISA_ID (e.g. x86_64_v4) and ELASTOSLIDE_KERNEL_ISA_NAME ("x86-64-v4"),
/// into the table `elastoslide_hex8_kernels_<id>` that element/kernel_isa.cpp chooses from.
///
/// The namespaces Eigen and elastoslide are renamed here (elastoslide_eigen_<id>,
/// elastoslide_<id>): every inline function and template instantiation this file emits
/// then has a name of its own. Without that, the linker keeps one copy of each such
/// function for the whole library, and could hand this file's AVX-512 copy of an Eigen
/// product to baseline code running on a CPU without AVX-512. The ctest
/// KernelIsa.variant_symbols checks that every symbol the object exports is its own.

#include "elastoslide/element/hex8_kernel_abi.hpp"

#define ELASTOSLIDE_JOIN_(a, b) a##b
#define ELASTOSLIDE_JOIN(a, b) ELASTOSLIDE_JOIN_(a, b)
#define Eigen ELASTOSLIDE_JOIN(elastoslide_eigen_, ELASTOSLIDE_KERNEL_ISA_ID)
#define elastoslide ELASTOSLIDE_JOIN(elastoslide_, ELASTOSLIDE_KERNEL_ISA_ID)

#include "elastoslide/element/hex8_kernel_impl.hpp"
#include "elastoslide/material/neo_hookean.hpp"
#include "elastoslide/material/st_venant_kirchhoff.hpp"

namespace elastoslide {
namespace {

// The call's addresses as this file's types (the same layout: EIGEN_MAX_ALIGN_BYTES is one
// value for every ISA, see CMakeLists.txt).
const hex8::Geometry& geometry_of(const ElastoslideHex8Call* c) { return *static_cast<const hex8::Geometry*>(c->geometry); }
const Mat83& displacement_of(const ElastoslideHex8Call* c) { return *reinterpret_cast<const Mat83*>(c->u); }
ElementOutput output_of(const ElastoslideHex8Call* c) {
  return ElementOutput(*c->energy, *reinterpret_cast<Vec24*>(c->force), reinterpret_cast<Mat24*>(c->tangent));
}
const FibreStress* fibre_of(const ElastoslideHex8Call* c) { return reinterpret_cast<const FibreStress*>(c->fibre); }

template <class Law>
bool plain(const ElastoslideHex8Call* c) {
  return hex8_detail::plain(*static_cast<const Law*>(c->law), geometry_of(c), displacement_of(c), output_of(c),
                            fibre_of(c));
}

template <class Law>
bool stabilized(const ElastoslideHex8Call* c) {
  return hex8_detail::stabilized(*static_cast<const Law*>(c->law), *static_cast<const Law*>(c->stab), c->phi,
                                 geometry_of(c), displacement_of(c), output_of(c), fibre_of(c));
}

}  // namespace
}  // namespace elastoslide

extern "C" const ElastoslideHex8Kernels ELASTOSLIDE_JOIN(elastoslide_hex8_kernels_, ELASTOSLIDE_KERNEL_ISA_ID) = {
    ELASTOSLIDE_KERNEL_ISA_NAME,
    sizeof(elastoslide::hex8::Geometry),
    alignof(elastoslide::Mat24),
    elastoslide::plain<elastoslide::StVenantKirchhoff>,
    elastoslide::plain<elastoslide::NeoHookean>,
    elastoslide::stabilized<elastoslide::StVenantKirchhoff>,
    elastoslide::stabilized<elastoslide::NeoHookean>,
};
