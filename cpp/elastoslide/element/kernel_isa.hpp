#pragma once
/// @file kernel_isa.hpp
/// Which instruction set the hex8 kernels run with. The core is compiled for a baseline
/// ISA (x86-64-v3 by default, what wheels carry) and the kernels once more for each ISA
/// of the build (hex8_kernel_variant.cpp; x86-64-v3 and x86-64-v4, i.e. AVX2 and
/// AVX-512). The first use chooses, once for the process:
/// - the ISA named by the environment variable `ELASTOSLIDE_ISA`: `baseline` (the first
///   compiled) or one of compiled_kernel_isas(); InputError if it is not compiled or
///   this CPU lacks it;
/// - otherwise the last compiled ISA this CPU supports (the list goes from baseline to widest).
/// A build with ELASTOSLIDE_NATIVE=ON has one ISA, "native".

#include <string>
#include <vector>

#include "elastoslide/element/hex8_kernel_abi.hpp"

namespace elastoslide {

/// The ISAs the kernels are compiled for, the baseline first ("x86-64-v3", "x86-64-v4", or "native").
std::vector<std::string> compiled_kernel_isas();

/// Whether this CPU (and its OS) can run code compiled for `isa`, one of compiled_kernel_isas().
bool cpu_supports_isa(const std::string& isa);

/// The kernels compiled for `isa` ("baseline" names the first); InputError if that ISA is
/// not compiled in or this CPU cannot run it.
const ElastoslideHex8Kernels& hex8_kernels(const std::string& isa);

/// The kernels chosen for this process (see the file comment); the choice is made on the
/// first call. Its name: active_hex8_kernels().isa.
const ElastoslideHex8Kernels& active_hex8_kernels();

}  // namespace elastoslide
