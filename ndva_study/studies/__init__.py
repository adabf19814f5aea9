"""The study's questions, one module each.

* :mod:`~ndva_study.studies.replication` — the paper's three percentages measured our way,
  what moves them, and the calibration of what the paper leaves out;
* :mod:`~ndva_study.studies.verdicts` — a verdict on each of the paper's statements;
* :mod:`~ndva_study.studies.robustness` — rotor-speed drift and excitation level;
* :mod:`~ndva_study.studies.pareto` — the trade-off as an NSGA-II front;
* :mod:`~ndva_study.studies.optimisers` — the GA against differential evolution and CMA-ES.
"""
