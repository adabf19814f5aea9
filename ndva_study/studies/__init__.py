"""The study's questions, one module each.

* :mod:`~ndva_study.studies.replication` — the paper's three percentages measured our way,
  what moves them, and the data of Figs. 5–7;
* :mod:`~ndva_study.studies.verdicts` — a verdict on each of the paper's statements, one
  small function per claim of ``data/claims.toml``;
* :mod:`~ndva_study.studies.consistency` — the reading most consistent with the paper,
  found by differential evolution;
* :mod:`~ndva_study.studies.across_readings` — the whole chain in every reading, and
  which verdicts survive them all: a reading's GA runs (:mod:`~ndva_study.studies.reading_ga`),
  its best design (:mod:`~ndva_study.studies.best_design`) and its saved, tabulated result
  (:mod:`~ndva_study.studies.reading_result`); :mod:`~ndva_study.studies.readings_report` its tables
  and prose; :mod:`~ndva_study.studies.ensemble` the probability of each verdict over
  the readings, weighted by their plausibility; :mod:`~ndva_study.studies.sampled_verdicts`
  the verdicts over readings sampled from the prior of :mod:`~ndva_study.studies.prior`;
* :mod:`~ndva_study.studies.linear_baseline` — the best linear absorber of each reading,
  the bar an NDVA has to clear;
* :mod:`~ndva_study.studies.polish` — a GA optimum polished by a bounded Nelder-Mead on
  the GA's own Eq. (12); :mod:`~ndva_study.studies.seed_convergence` the GA's seeds
  doubled until the best stops improving, and its polished best;
* :mod:`~ndva_study.studies.robustness` — rotor-speed drift and excitation level;
* :mod:`~ndva_study.studies.pareto` — the trade-off as an NSGA-II front;
* :mod:`~ndva_study.studies.optimisers` — the GA against differential evolution and CMA-ES.
"""
