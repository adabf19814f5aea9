"""Speed of the NDVA genetic algorithm (paper Sec. 3) on the reference scenario.

``run(quick)`` times

* one GA run, population 50 over 50 generations (2500 evaluations of Eq. (12) on the
  fast steady-state path), against the issue's target of 2 minutes on 2 cores (aim 30 s);
  ``quick`` runs population 16 over 5 generations instead;
* Eq. (12) for a batch of 50 random feasible candidates drawn in the gene box, in
  milliseconds per candidate, and for the Table 1 NDVA alone.

The cost of a candidate is its simulated time: a settling transient scaled with its
slowest decay, then windows until two agree; responses that never become periodic use
every window. Timings on a shared machine are noisy: read them with the load average.
"""

from __future__ import annotations

import json
import os
import time

import numpy as np

from ndva_study import load_scenario, reference_scenario_path
from ndva_study.design import fitness, genes_to_design, k_eff_constraint, load_bounds, run_ga
from ndva_study.paper import TABLE1

TARGET_S = 120.0
AIM_S = 30.0


def _random_feasible(scenario, n: int, seed: int) -> np.ndarray:
    b = load_bounds()
    rng = np.random.default_rng(seed)
    out = []
    while sum(len(x) for x in out) < n:
        X = genes_to_design(b.xl + rng.random((n, 4)) * (b.xu - b.xl), scenario, b.a3_sign)
        out.append(X[k_eff_constraint(X, b.k_eff_margin) <= 0])
    return np.vstack(out)[:n]


def run(quick: bool = False) -> dict:
    """Time the GA and the batched Eq. (12); see the module docstring.

    Returns
    -------
    dict
        ``ga_wall_s``, ``ga_n_evals``, ``ga_evals_per_s``, ``ga_meets_target`` (wall time
        under 2 minutes), ``ga_cpu_s`` and ``ga_cpu_per_wall`` (how many cores it got),
        ``fitness_ms_per_candidate`` (batch of 50), ``fitness_table1_ms``,
        the GA settings and status counts, and the machine's load.
    """
    s = load_scenario(reference_scenario_path())
    pop, n_gen = (16, 5) if quick else (50, 50)
    fitness([[s.ndva.m2, TABLE1["a1"], TABLE1["a3"], TABLE1["a5"]]], s)  # warm-up: numba caches

    X = _random_feasible(s, 50, seed=0)
    t0 = time.perf_counter()
    fitness(X, s)
    t_batch = time.perf_counter() - t0
    t0 = time.perf_counter()
    fitness([[s.ndva.m2, TABLE1["a1"], TABLE1["a3"], TABLE1["a5"]]], s)
    t_one = time.perf_counter() - t0

    load_before = os.getloadavg()[0]
    cpu0 = time.process_time()
    r = run_ga(s, seed=0, pop_size=pop, n_gen=n_gen, verbose=False)
    cpu = time.process_time() - cpu0
    return {
        "scenario": s.name,
        "ga_pop_size": pop,
        "ga_n_gen": n_gen,
        "ga_wall_s": round(r.wall_time, 3),
        "ga_n_evals": r.n_evals,
        "ga_evals_per_s": round(r.n_evals / r.wall_time, 1),
        "ga_ms_per_eval": round(1e3 * r.wall_time / r.n_evals, 3),
        # CPU seconds over all threads: cpu / wall near the core count means the cores
        # were ours; near 1 means other work shared them.
        "ga_cpu_s": round(cpu, 3),
        "ga_cpu_per_wall": round(cpu / r.wall_time, 2),
        "ga_best_fitness_m": r.best_fitness,
        "ga_status_counts": r.status_counts,
        "ga_target_s": TARGET_S,
        "ga_aim_s": AIM_S,
        "ga_meets_target": bool(r.wall_time < TARGET_S) if not quick else None,
        "fitness_ms_per_candidate": round(1e3 * t_batch / len(X), 3),
        "fitness_table1_ms": round(1e3 * t_one, 3),
        "cpu_count": os.cpu_count(),
        "numba_threads": int(os.environ.get("NUMBA_NUM_THREADS", os.cpu_count() or 1)),
        "load_average_1min": [round(load_before, 2), round(os.getloadavg()[0], 2)],
    }


if __name__ == "__main__":
    import sys

    print(json.dumps(run(quick="--quick" in sys.argv), indent=2))
