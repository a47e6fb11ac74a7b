"""What produced a file: the package's version and the core's build (compiler, build
type, instruction sets; ``_core.build_info``). Every results file (HDF5 attributes
``elastoslide_version`` and ``build``) and every ``summary.json`` (key ``elastoslide``)
records it."""

from __future__ import annotations

from .._core import __version__, build_info


def provenance() -> dict:
    """``{"version": str, "build": dict}``: :data:`elastoslide.__version__` and
    :func:`elastoslide.build_info` (the ISA the kernels ran with in this process included)."""
    return {"version": __version__, "build": build_info()}
