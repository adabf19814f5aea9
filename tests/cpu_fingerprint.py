"""Print the bytes of a short GA and NSGA-II, a rotor-speed sweep and the readings' Eq. (12).

Run by ``tests/test_portable.py`` once per emulated CPU feature level, each in a fresh
process (NumPy reads ``NPY_DISABLE_CPU_FEATURES``, numba ``NUMBA_CPU_NAME``, glibc
``GLIBC_TUNABLES`` and OpenBLAS ``OPENBLAS_CORETYPE`` when they load): every level must
print the same digests. """

from __future__ import annotations

import hashlib
import json
import sys

import numpy as np


def _digest(*arrays: object) -> str:
    h = hashlib.sha256()
    for a in arrays:
        h.update(np.ascontiguousarray(np.asarray(a, dtype=float)).tobytes())
    return h.hexdigest()


def main() -> None:
    from ndva_study.design.comparison import reference_absorbers
    from ndva_study.design.ga import run_ga
    from ndva_study.design.objective import fitness
    from ndva_study.paths import SCENARIOS
    from ndva_study.scenario import load_scenario, reference_scenario_path
    from ndva_study.studies.pareto import pareto_front
    from ndva_study.studies.robustness import rotor_speed_robustness

    s = load_scenario(reference_scenario_path())
    out: dict[str, str] = {}
    ga = run_ga(s, seed=3, pop_size=16, n_gen=6, verbose=False)
    out["ga"] = _digest(ga.best_genes, [ga.best_fitness], ga.history["best"],
                        ga.history["mean"])
    sweep = rotor_speed_robustness(s, reference_absorbers(s), factors=np.linspace(0.9, 1.1, 9))
    out["rotor_speed"] = _digest(sweep[["att_bpf", "att_mean", "fitness"]].to_numpy(float))
    eq12 = []
    for path in sorted(SCENARIOS.glob("*.toml")):
        r = load_scenario(path)
        X = [r.dva.design_row, r.ndva.design_row]  # the DVA, the Table 1 NDVA
        eq12.append(fitness(X, r))
    out["readings_eq12"] = _digest(*eq12)
    # NSGA-II: ties among infeasible candidates and in crowding distance, every generation.
    front = pareto_front(s, pop_size=40, n_gen=3, seed=0)
    out["pareto"] = _digest(front.evaluated[["att_bpf", "att_mean_other"]].to_numpy(float),
                            front.front[["att_bpf", "att_mean_other"]].to_numpy(float))
    out.update(_building_blocks(s))
    json.dump(out, sys.stdout, indent=1, sort_keys=True)


def _building_blocks(s) -> dict[str, str]:
    """Each portable fix on a workload large enough that a CPU-dependent last bit shows.

    A short GA meets a CPU-dependent power or cosine only by chance; these run the same
    code paths over thousands of values.
    """

    from pymoo.core.problem import Problem

    from ndva_study.design.ga import variation
    from ndva_study.design.genes import design_to_genes, genes_to_design
    from ndva_study.simulate import random_candidates
    from ndva_study.steady import settling_decay_rate, steady_state_batch

    rng = np.random.default_rng(7)
    n = 20000
    genes = np.column_stack([rng.uniform(0.02, 0.1, n), rng.uniform(0.7, 1.3, n),
                             rng.uniform(-1.5, 1.5, n), rng.uniform(-1.5, 1.5, n)])
    X = genes_to_design(genes, s)
    out = {"genes": _digest(X, design_to_genes(X, s))}

    class Box(Problem):
        def __init__(self):
            super().__init__(n_var=4, n_obj=1, xl=genes.min(0), xu=genes.max(0))

    ops, box = variation(), Box()
    parents = genes[: 2 * 4000].reshape(2, 4000, 4)
    kids = ops["crossover"]._do(box, parents, random_state=np.random.default_rng(1))
    mutants = ops["mutation"]._do(box, genes[:8000], random_state=np.random.default_rng(2))
    out["operators"] = _digest(kids, mutants)
    P = random_candidates(s, 4000, seed=5)
    out["settling"] = _digest(settling_decay_rate(s, P, True))
    fine = s.with_values(steps_per_period=4096)
    b = steady_state_batch(fine, random_candidates(fine, 6, seed=1))
    out["fine_grid"] = _digest(b.amplitudes, b.status)
    out["cmaes"] = _cmaes(s)
    return out


def _cmaes(s) -> str:
    """The portable CMA-ES: 300 evaluations on a 4-D ellipsoid in [0, 1], 40 of Eq. (12).

    Every candidate shows the products ``B D z``, the eigendecomposition of ``C`` and
    the step size's ``exp``, and the normal draws are checked on their own (a million,
    a few hundred of them in the ziggurat's tail).
    """
    from ndva_study.design import cmaes
    from ndva_study.studies.optimisers import run_optimiser

    scale = np.array([1.0, 10.0, 100.0, 1000.0])
    asked = []

    def ellipsoid(X):
        asked.append(X)
        D = X - 0.3
        return np.sum(scale * D * D, axis=1)

    rng = np.random.default_rng(0)
    res = cmaes.minimize(ellipsoid, rng.uniform(0.0, 1.0, 4), 0.3, rng, 300, popsize=10,
                         bounds=(0.0, 1.0))
    run = run_optimiser("CMA-ES", s, seed=0, budget=40, cma_popsize=10)
    normals = np.random.default_rng(1).standard_normal(1_000_000)
    return _digest(*asked, res.mean, [res.sigma], run.trace, run.best_genes, normals)


if __name__ == "__main__":
    main()
