"""Results, files and figures: a run's arrays and their HDF5 file
(:mod:`~elastoslide.output.results`), the run summary (:mod:`~elastoslide.output.summary`), what
produced a file (:mod:`~elastoslide.output.provenance`), ParaView series
(:mod:`~elastoslide.output.vtk`), the figures (:mod:`~elastoslide.output.plots`), the top-view
GIF (:mod:`~elastoslide.output.animation`) and the 3D views (:mod:`~elastoslide.output.view_3d`)."""
