# The NDVA study. Quick start: `make figures` (the main job) and `make test`.
SHELL := /bin/bash
PYTHON ?= python3.11
VENV := .venv
PY := $(VENV)/bin/python
STAMP := $(VENV)/.installed
export SOURCE_DATE_EPOCH := 0
export PYDEVD_DISABLE_FILE_VALIDATION := 1
NOTEBOOKS := $(sort $(wildcard notebooks/[0-9][0-9]_*.ipynb)) notebooks/reading_chain.ipynb
SWEEP ?= rotor_speed
# Notebooks run at once by make figures (each after those its metadata names).
JOBS ?= $(shell nproc 2>/dev/null || echo 1)

.PHONY: env figures readings convergence ensemble test unit nbval lint bench sweep lab explore report browser clean

env: $(STAMP)

# pip byte-compiles the environment's 10 900 modules one after another (a minute of a fresh
# clone's set-up); compileall does it on every core (36 s on 2), beside numba's warm-up.
# Compiled here, not at first import: a fresh clone's first JupyterLab or explorer page
# would otherwise wait for it.
PURELIB = "$$($(PY) -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
$(STAMP): environment.txt pyproject.toml etc/ipython_kernel_config.py
	@command -v $(PYTHON) >/dev/null || { echo "need $(PYTHON) on PATH" >&2; exit 1; }
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PY) -m pip install --quiet --disable-pip-version-check --no-compile -r environment.txt
	$(PY) -m pip install --quiet --disable-pip-version-check --no-deps --no-build-isolation --config-settings editable_mode=compat -e .
	$(PY) -m ipykernel install --sys-prefix --name python3 >/dev/null
	install -D -m 644 etc/ipython_kernel_config.py $(VENV)/etc/ipython/ipython_kernel_config.py
	$(PY) -m compileall -q -j 0 $(PURELIB) >/dev/null & compiling=$$!; \
	  $(PY) -m ndva_study.pipeline.warm && wait $$compiling
	touch $(STAMP)

# Everything the study computes: the readings (from scratch), their GA seeds doubled until
# the best converges (from scratch too: the saved runs are the readings' GA's), every
# reading judged again on its best design after the doubling, the best linear absorber of
# each, the claims' probabilities over the readings (which notebook 07 and the README
# show), then every notebook (two at a time on two cores, each after the notebooks whose
# results it reads), then the README's findings table from the results.
figures: $(STAMP)
	rm -rf build/sweeps/readings build/sweeps/readings_ga build/seed_convergence
	$(MAKE) --no-print-directory readings
	$(MAKE) --no-print-directory convergence
	$(PY) -m ndva_study.studies.across_readings --rejudge
	$(PY) -m ndva_study.studies.linear_baseline
	$(MAKE) --no-print-directory ensemble
	$(PY) -m ndva_study.pipeline.notebooks --jobs $(JOBS) $(NOTEBOOKS)
	$(PY) -m ndva_study.studies.readings_report --update-readme

# The paper-consistent reading (a search), every reading's scenario file, the GA runs of
# every reading (a sweep of 150 tasks, reading x variant x seed), and the whole chain per
# reading from those runs (a sweep of 15). Both resumable: rerun after an interruption;
# SWEEP_ARGS passes e.g. --scheduler tcp://host:8786 for a Dask cluster. The search on
# every core, one numba thread per process (its result does not depend on the count).
readings: $(STAMP)
	NUMBA_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE $(PY) -m ndva_study.studies.consistency \
	  --workers $$(nproc)
	$(PY) -m ndva_study.readings
	$(PY) -m ndva_study.pipeline.sweep data/sweeps/readings_ga.toml $(SWEEP_ARGS)
	$(PY) -m ndva_study.pipeline.sweep data/sweeps/readings.toml $(SWEEP_ARGS)

# Per reading and GA variant, seeds doubled from the readings' five until one doubling
# improves the best Eq. (12) by less than 0.5 % (at most 40), and the best polished:
# data/results/seed_convergence.csv. The extra GA runs are a sweep of reading x variant x
# seed 5-39 (data/sweeps/seed_convergence.toml, 1050 tasks; one not asked for by the rule
# returns at once), into build/seed_convergence/; then the join (the rule on the saved
# runs, the polishes). Both resumable. The sweep's own files go into that folder too, so
# that `make figures`, which removes it, reruns every task. Measured from scratch in
# `make figures` on a fresh clone (25 December 2026, 2 quiet cores): the 1050 tasks in
# 398 s on 2 processes, 191 of them running a GA; the join 30 s, running nothing, the
# table byte-identical to the committed one.
convergence: $(STAMP)
	$(PY) -m ndva_study.pipeline.sweep data/sweeps/seed_convergence.toml \
	  --out build/seed_convergence/sweep $(SWEEP_ARGS)
	NUMBA_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE $(PY) -m ndva_study.studies.seed_convergence

# The probability of each claim over the readings, weighted by their plausibility
# (data/readings.toml), from the saved results: data/results/claim_probability.csv; and
# of the claims that need no GA over 2000 plausible readings sampled from data/prior.toml
# (judged on every core, one numba thread each; resumable from build/ensemble/ after an
# interruption):
# data/results/verdict_probability.csv. Then the GA claims over the first 100 of those
# readings, their rows after those: the equal-mass GA runs as a sweep of reading x seed
# (data/sweeps/ensemble_ga.toml; SWEEP_ARGS passes e.g. --scheduler tcp://host:8786 for a
# Dask cluster; resumable from build/sweeps/ensemble_ga/), seeds doubled from 5 until the
# best Eq. (12) gains < 0.5 % (at most 20), then the join (the rule, the polish, the
# verdicts; resumable from build/ensemble/ga_verdicts.csv). Measured from scratch in
# `make figures` on a fresh clone (25 December 2026, 2 quiet cores): the 2000 sampled
# readings 56 s on 2 processes; the sweep 1599 s on 2 processes for the 1030 GA runs (97
# readings converged at 10 seeds, 3 at 20); the join 115 s. (On a loopback Dask cluster
# of 2 one-thread workers, with other jobs keeping the machine at a load of 2 to 6, the
# sweep took 83 min.)
ensemble: $(STAMP)
	$(PY) -m ndva_study.studies.ensemble
	NUMBA_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE $(PY) -m ndva_study.studies.ensemble --sampled \
	  --workers $$(nproc)
	$(PY) -m ndva_study.pipeline.sweep data/sweeps/ensemble_ga.toml $(SWEEP_ARGS)
	NUMBA_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE $(PY) -m ndva_study.studies.ga_ensemble

test: unit nbval lint browser

# One worker more than the 2 cores: a fifth of the suite waits on kernels, servers and
# subprocesses (sweeps, Dask, papermill, the emulated CPU levels), and the third worker
# computes meanwhile. Work stealing: no worker idles behind a long test at the end.
unit: $(STAMP)
	$(PY) -m pytest -q -n 3 --dist worksteal tests --ignore=tests/browser --doctest-modules ndva_study/paths.py ndva_study/model.py ndva_study/scenario.py ndva_study/system.py ndva_study/tuning.py ndva_study/frf.py ndva_study/steady.py ndva_study/design/objective.py

# Two notebooks at a time, each whole on one worker (loadscope keeps a notebook's cells in
# order), each kernel on one numba thread: results do not depend on the thread count.
# The longest first (the GA runs of 03, the reading chain, 06's studies), so that the two
# workers finish together.
NBVAL_ORDER := notebooks/03_ga_optimisation.ipynb notebooks/reading_chain.ipynb \
  notebooks/06_beyond.ipynb $(filter-out notebooks/03_ga_optimisation.ipynb \
  notebooks/reading_chain.ipynb notebooks/06_beyond.ipynb,$(NOTEBOOKS))
nbval: $(STAMP)
	NUMBA_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE $(PY) -m pytest -q -n 2 --dist loadscope \
	  -p no:cacheprovider -p tests.nbval.ipc_kernels --nbval \
	  --nbval-current-env --nbval-sanitize-with tests/nbval/sanitize.cfg $(NBVAL_ORDER)

lint: $(STAMP)
	$(VENV)/bin/ruff check ndva_study tests benchmarks notebooks docs/conf.py

# Speed against solve_ivp. Writes only to build/: the run (build/bench.json) and the
# README table it would give (build/bench.md); the checkout stays clean. Publishing a run
# is an explicit step: `$(PY) -m benchmarks.readme --record build/bench.json --update-readme`
# keeps it as benchmarks/measured.json and rewrites the README's table from that record.
bench: $(STAMP)
	$(PY) -m benchmarks.run
	$(PY) -m benchmarks.readme --record build/bench.json

sweep: $(STAMP)
	$(PY) -m ndva_study.pipeline.sweep data/sweeps/$(SWEEP).toml $(SWEEP_ARGS)

# JupyterLab on notebooks/ and the live explorer (Voila): 127.0.0.1, a token in the URL
# they print. LAB_ARGS / EXPLORE_ARGS pass more server options, e.g. --no-browser.
lab: $(STAMP)
	$(PY) -m ndva_study.pipeline.serve lab $(LAB_ARGS)

explore: $(STAMP)
	$(PY) -m ndva_study.pipeline.serve explore $(EXPLORE_ARGS)

# The static report of the whole study: README, every notebook with its stored outputs,
# verdicts, licence, citation. Rebuilt from scratch, so a rebuild gives the same files.
report: $(STAMP)
	rm -rf build/report build/.report-doctrees
	$(VENV)/bin/sphinx-build -q -W --keep-going -b html -d build/.report-doctrees docs build/report
	@echo "report written: open build/report/index.html in a browser"

# Headless Chromium on the report, JupyterLab and the explorer (see tests/browser/).
browser: report
	$(PY) -m pytest -q -p no:cacheprovider tests/browser

clean:
	rm -rf build docs/notebooks .pytest_cache .ruff_cache
