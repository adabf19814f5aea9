"""Tests of ndva_study.pipeline.warm: every kernel family is called, and a later process
finds the batched kernel compiled."""

from __future__ import annotations

import subprocess
import sys

from ndva_study.pipeline import warm

_PROBE = """
import numpy as np, ndva_study as nd
from ndva_study import _kernels as K, portable
s = nd.load_scenario(nd.reference_scenario_path())
nd.steady_state_batch(s, np.array([[s.ndva.m2, s.ndva.zeta2, 2e5, -1e9, 1e14]]))
portable.power(np.array([3.0, 7.0]), np.array([0.3, 1.7]))
kernels = [K.steady_batch] + [f for f in vars(portable).values() if hasattr(f, "stats")]
print(sum(sum(f.stats.cache_misses.values()) for f in kernels),
      sum(sum(f.stats.cache_hits.values()) for f in kernels))
"""


def test_after_a_warm_up_a_new_process_compiles_nothing():
    # The warm-up writes the cache (or finds it current); a fresh process's first steady
    # state then loads the batched kernel, and the GA's correctly rounded powers theirs:
    # cache hits, no miss (a miss is a compile).
    seconds = warm.warm_up()
    assert set(seconds) == {"steady_state_batch", "simulate", "solve_periodic", "portable"}
    out = subprocess.run([sys.executable, "-c", _PROBE], check=True, capture_output=True,
                         text=True).stdout.split()
    misses, hits = int(out[0]), int(out[1])
    assert (misses, hits >= 1) == (0, True)
