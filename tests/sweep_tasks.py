"""Tiny functions for the sweeps of functions in tests/test_pipeline_sweep*.py.

The function counterparts of ``tests/data/sweep_square.ipynb`` and ``sweep_slow.ipynb``:
what each point must write is known in closed form. Imported by name
(``function = "sweep_tasks:square"``): pytest puts ``tests/`` on ``sys.path``, and the
sweep's spawned workers inherit it (Dask workers get it through ``PYTHONPATH``).
"""

from __future__ import annotations

import os
import time

from ndva_study.io import write_json_atomic


def square(x: float = 1.0, n: int = 2, label: str = "a", fail_at: float = -1.0,
           results_path: str = "") -> None:
    """Write ``x**2``, ``x**3``, ``n * x``, the worker's thread settings; raise at fail_at."""
    if x == fail_at:
        raise RuntimeError(f"failing on purpose at x = {x}")
    write_json_atomic(results_path, {
        "square_dva": x**2, "square_ndva": x**3, "n_times_x": n * x, "label": label,
        "numba_threads": os.environ.get("NUMBA_NUM_THREADS", ""),
        "omp_wait": os.environ.get("OMP_WAIT_POLICY", "")})


def slow(x: float = 0.0, delay: float = 1.0, counter_path: str = "",
         results_path: str = "") -> None:
    """Sleep ``delay`` s, write ``2 x``, and append ``x`` to ``counter_path`` once done."""
    time.sleep(delay)
    write_json_atomic(results_path, {"twice_x": 2 * x})
    if counter_path:
        with open(counter_path, "a", encoding="utf-8") as fh:
            fh.write(f"{x}\n")


def needs_x(x: float, n: int = 1, results_path: str = "") -> None:
    """A parameter without a default, which a sweep must give."""
    write_json_atomic(results_path, {"n_times_x": n * x})


def writes_nothing(x: float = 0.0, results_path: str = "") -> None:
    """Forgets its results."""


def claims_the_sweeps_key(x: float = 0.0, results_path: str = "") -> None:
    """Writes the key under which the sweep records the parameters."""
    write_json_atomic(results_path, {"sweep_parameters": x})


NOT_CALLABLE = 3
