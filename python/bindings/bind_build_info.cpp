// Bindings of cpp/elastoslide/build_info.hpp: the core's version and build.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "elastoslide/build_info.hpp"
#include "elastoslide/element/kernel_isa.hpp"

namespace py = pybind11;

namespace elastoslide::bindings {

void define_build_info(py::module_& m) {
  m.attr("__version__") = build_info().version;
  m.def(
      "build_info",
      [] {
        const BuildInfo b = build_info();
        py::dict d;
        d["version"] = b.version;
        d["compiler"] = b.compiler;
        d["build_type"] = b.build_type;
        d["isa_baseline"] = b.isa_baseline;
        d["kernel_isas"] = b.kernel_isas;
        d["kernel_isa"] = active_hex8_kernels().isa;  // chosen on the first call
        d["eigen"] = b.eigen;
        return d;
      },
      "The core's build: ``version``, ``compiler``, ``build_type``, ``isa_baseline`` (the ISA the core is "
      "compiled for), ``kernel_isas`` (those the hex8 kernels are compiled for), ``kernel_isa`` (the one this "
      "process runs them with: the widest the CPU supports, or ``ELASTOSLIDE_ISA``; ValueError if that names "
      "an ISA not compiled in or not supported here) and ``eigen`` (dict of str, ``kernel_isas`` a list).");
}

}  // namespace elastoslide::bindings
