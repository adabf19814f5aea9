"""Running the study: its notebooks in order, and sweeps of them.

* :mod:`~ndva_study.pipeline.notebooks` — ``make figures``: papermill, atomic, stripped;
* :mod:`~ndva_study.pipeline.sweep_spec` — a sweep as data, checked against its notebook;
* :mod:`~ndva_study.pipeline.sweep` — ``make sweep``: local processes or a Dask cluster,
  resumable.
"""
