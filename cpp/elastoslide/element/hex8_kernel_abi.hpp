#pragma once
/// @file hex8_kernel_abi.hpp
/// The boundary between the core and its hex8 kernels compiled for one instruction set
/// (hex8_kernel_variant.cpp): plain C types only, because on the kernels' side Eigen and
/// elastoslide are renamed (their types are other types with the same layout). One table
/// of entry points per compiled ISA, `elastoslide_hex8_kernels_<isa id>`.

#include <cstddef>

extern "C" {

/// One element evaluation: the arguments of plain_element() / stabilized_element()
/// (hex8_kernel.hpp) as addresses. `law` and `stab` point to the material law (`stab`
/// only for the stabilized element), `geometry` to a hex8::Geometry, `u` to the Mat83
/// displacements; `energy`, `force` (Vec24) and, if not null, `tangent` (Mat24) are added
/// to; `fibre` is null or the 8 Gauss points' fibre stress.
struct ElastoslideHex8Call {
  const void* law;
  const void* stab;
  double phi;
  const void* geometry;
  const double* u;
  double* energy;
  double* force;
  double* tangent;
  const double* fibre;
};

using ElastoslideHex8Entry = bool (*)(const ElastoslideHex8Call*);

/// The kernels of one ISA. `geometry_bytes` and `tangent_align` are the layout the
/// variant was compiled with (checked against the core's: element/kernel_isa.cpp).
struct ElastoslideHex8Kernels {
  const char* isa;
  std::size_t geometry_bytes;
  std::size_t tangent_align;
  ElastoslideHex8Entry plain_st_venant_kirchhoff;
  ElastoslideHex8Entry plain_neo_hookean;
  ElastoslideHex8Entry stabilized_st_venant_kirchhoff;
  ElastoslideHex8Entry stabilized_neo_hookean;
};

}  // extern "C"
