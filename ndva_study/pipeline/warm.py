"""Fill numba's cache once, so that a reader's first steady state does not compile.

The compiled kernels are cached next to their sources (``cache=True``); a fresh clone has
no cache, and its first steady state would pay a 10–35 s compile in whatever the reader
opened first (a notebook, the explorer, a test worker). ``make env`` runs
``python -m ndva_study.pipeline.warm`` once after installing the package: every kernel is
called on the reference scenario, with the argument types the study uses, so that later
processes only load machine code.
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable, Sequence

import numpy as np

from .. import portable
from ..paper import table1_absorber
from ..periodic import solve_periodic
from ..scenario import load_scenario, reference_scenario_path
from ..simulate import simulate
from ..steady import steady_state_batch

__all__ = ["main", "warm_up"]


def warm_up() -> dict[str, float]:
    """Call each compiled kernel once on the reference scenario; seconds per kernel family.

    Returns
    -------
    dict of str to float
        Seconds taken by ``steady_state_batch`` (the batched steady state and the settling
        decay, with and without an absorber), ``simulate`` (the recorded time history)
        ``solve_periodic`` (shooting and its variational equations) and ``portable``
        (the correctly rounded ``exp10``, ``log10`` and ``power`` of the GA's genes).
        Compiles where the cache is cold, loads where it is warm.
    """
    s = load_scenario(reference_scenario_path())
    t1 = table1_absorber(s)
    rows = np.array([s.dva.kernel_row, t1.kernel_row])
    parts: dict[str, Callable[[], object]] = {
        "steady_state_batch": lambda: (steady_state_batch(s, rows),
                                       steady_state_batch(s, np.ones((1, 5)),
                                                          has_absorber=False)),
        "simulate": lambda: simulate(s, "linear", t_end=4.0 / s.system.f_rot),
        "solve_periodic": lambda: solve_periodic(s, t1, guess="linear"),
        "portable": lambda: (portable.exp10(np.array([0.5])), portable.log10(np.array([2.0])),
                             portable.power(np.array([2.0]), np.array([0.5]))),
    }
    seconds = {}
    for name, call in parts.items():
        t0 = time.perf_counter()
        call()
        seconds[name] = time.perf_counter() - t0
    return seconds


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.pipeline.warm``: fill the numba cache and say how long it took.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default ``sys.argv[1:]``; there are none).

    Returns
    -------
    int
        0.
    """
    argparse.ArgumentParser(prog="python -m ndva_study.pipeline.warm",
                            description=__doc__.splitlines()[0]).parse_args(argv)
    print("filling numba's cache (a fresh clone compiles once, 10-35 s) ...", flush=True)
    seconds = warm_up()
    print("numba cache ready: " + ", ".join(f"{k} {v:.1f} s" for k, v in seconds.items()))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
