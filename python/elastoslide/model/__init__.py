"""The model and its runs: the body (:mod:`~elastoslide.model.mesh`), the floor
(:mod:`~elastoslide.model.floor`), loads and time programs (:mod:`~elastoslide.model.loads`,
:mod:`~elastoslide.model.programs`), dynamic runs (:mod:`~elastoslide.model.simulation`, with the
specification a run file stores, :mod:`~elastoslide.model.specification`) and statics
(:mod:`~elastoslide.model.statics`); :mod:`~elastoslide.model.arguments` checks their plain
arguments. The materials are the core's (``es.StVenantKirchhoff``, ``es.NeoHookean``)."""
