"""Design studies and populations on Dask: a study (:mod:`~elastoslide.studies.study`) and its
file (:mod:`~elastoslide.studies.study_file`), derived quantities of a run
(:mod:`~elastoslide.studies.derived`), one run as a task (:mod:`~elastoslide.studies.study_task`),
a study run into a directory (:mod:`~elastoslide.studies.sweep`) with its figures
(:mod:`~elastoslide.studies.study_plots`), optimizer populations
(:mod:`~elastoslide.studies.population`), and the Dask client and task map both run through
(:mod:`~elastoslide.studies.distributed`)."""
