"""Print the bytes of a short GA, a rotor-speed sweep and the readings' Eq. (12), as JSON.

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
        X = [[r.m2, r.k2, 0.0, 0.0], [r.m2, r.a1, r.a3, r.a5]]  # the DVA, the Table 1 NDVA
        eq12.append(fitness(X, r))
    out["readings_eq12"] = _digest(*eq12)
    json.dump(out, sys.stdout, indent=1, sort_keys=True)


if __name__ == "__main__":
    main()
