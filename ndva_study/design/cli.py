"""``python -m ndva_study.design``: one GA per seed, result files and a Table 1 comparison."""

from __future__ import annotations

import argparse
import csv
import io
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from ..checks import check_count
from ..errors import BoundsError, ScenarioError
from ..io import write_json_atomic, write_text_atomic
from ..scenario import Scenario, load_scenario
from .comparison import evaluate_table1
from .ga import run_ga, summarise_results, write_ga_result
from .genes import GABounds, load_bounds
from .objective import MEASUREMENTS, POLICIES, validate_weights

__all__ = [
    "main",
]

_EXIT_ARGUMENTS = 2


def _rows_csv(rows: Sequence[Mapping[str, Any]]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    return buf.getvalue()


class _Refused(Exception):
    """An argument the CLI refuses before anything runs; the message names it."""


def _checked(a: argparse.Namespace) -> tuple[Scenario, GABounds]:
    """The scenario and bounds of the arguments, every argument checked.

    Everything a run needs is checked before the first GA starts, so that a bad argument
    costs nothing and reads as one line naming the option, the value and what was expected
    (:class:`_Refused`).
    """
    try:
        check_count(a.pop_size, "--pop-size")
        check_count(a.n_gen, "--n-gen")
        for seed in a.seeds:
            check_count(seed, "--seeds", minimum=0)
        check_count(a.max_windows, "--max-windows", minimum=3)
    except ValueError as exc:
        raise _Refused(str(exc)) from None
    try:
        scenario = load_scenario(a.scenario)
    except ScenarioError as exc:
        raise _Refused(f"--scenario: {exc}") from None
    try:
        bounds = load_bounds(a.bounds)
    except BoundsError as exc:
        raise _Refused(f"--bounds: {exc}") from None
    if a.weights is not None:
        try:
            validate_weights(a.weights, scenario)
        except ValueError as exc:
            raise _Refused(f"--weights: {str(exc).removeprefix('weights: ')}") from None
    return scenario, bounds


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.design``: one GA per seed, result files and a summary.

    For each seed :func:`~ndva_study.design.ga.run_ga` runs and its result is written to
    ``<out>/ga_<scenario><tag>_seed<seed>.json``; then the spread over seeds and the
    Table 1 comparison of the best seed's design (the lowest feasible Eq. (12)) go to
    ``..._summary.json``, ``..._summary.csv`` and ``..._table1.csv``. Progress and the
    comparison are printed to stderr.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments without the program name (``--scenario``, ``--seeds``,
        ``--pop-size``, ``--n-gen``, ``--bounds``, ``--measurement``, ``--not-converged``,
        ``--weights``, ``--tag``, ``--out``, ``--max-windows``, ``--quiet``; see
        ``--help``); None reads ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0, or 2 when an argument is refused before anything runs (a count
        that is not a whole number in range, weights that are not one finite non-negative
        number per harmonic, a scenario or bounds file that cannot be read or is
        invalid); the reason is printed to stderr as one line.

    Raises
    ------
    SystemExit
        On malformed arguments (status 2) or ``--help`` (status 0), from :mod:`argparse`.
    """
    p = argparse.ArgumentParser(prog="python -m ndva_study.design",
                                description="GA design of the NDVA (paper Sec. 3, Eq. (12)).")
    p.add_argument("--scenario", default="data/scenarios/reference.toml")
    p.add_argument("--seeds", type=int, nargs="+", default=[0])
    p.add_argument("--pop-size", type=int, default=50)
    p.add_argument("--n-gen", type=int, default=50)
    p.add_argument("--bounds", default=None, help="GA bounds TOML (default data/ga_bounds.toml)")
    p.add_argument("--measurement", choices=MEASUREMENTS, default="steady")
    p.add_argument("--not-converged", choices=POLICIES, default="reject")
    p.add_argument("--weights", type=float, nargs="+", default=None,
                   help="w_i of Eq. (12), one per harmonic (default 1/n, Eq. (13))")
    p.add_argument("--tag", default="", help="inserted in file names: ga_<scenario><tag>_...")
    p.add_argument("--out", default="data/results/")
    p.add_argument("--max-windows", type=int, default=6,
                   help="steady-state windows before a candidate counts as not periodic")
    p.add_argument("--quiet", action="store_true", help="no per-generation progress")
    a = p.parse_args(argv)

    try:
        scenario, bounds = _checked(a)
    except _Refused as exc:
        print(f"error: {' '.join(str(exc).split())}", file=sys.stderr)
        return _EXIT_ARGUMENTS
    out = Path(a.out)
    stem = f"ga_{scenario.name}{a.tag}"
    results = []
    for seed in a.seeds:
        r = run_ga(scenario, seed, a.pop_size, a.n_gen, bounds=bounds, weights=a.weights,
                   measurement=a.measurement, not_converged=a.not_converged,
                   verbose=not a.quiet, scenario_path=a.scenario,
                   max_windows=a.max_windows)
        path = write_ga_result(r, out / f"{stem}_seed{seed}.json")
        results.append(r)
        print(f"seed {seed}: I = {r.best_fitness:.6g} m, X = {r.best}, status {r.best_status}, "
              f"{r.n_evals} evaluations in {r.wall_time:.1f} s -> {path}", file=sys.stderr)
    summary = summarise_results(results)
    best = min(results, key=lambda r: r.best_fitness if r.best_feasible else math.inf)
    comp = evaluate_table1(scenario, best.best_X, a.weights, a.measurement)
    summary["comparison"] = {
        "attenuation_percent": comp.attenuation.reset_index().to_dict(orient="list"),
        "summary": comp.summary.reset_index().to_dict(orient="list"),
        "fitness_none": comp.summary.attrs["fitness_none"],
    }
    write_json_atomic(out / f"{stem}_summary.json", summary)
    write_text_atomic(out / f"{stem}_summary.csv", _rows_csv(summary["runs"]))
    write_text_atomic(out / f"{stem}_table1.csv", comp.attenuation.to_csv(float_format="%.4f"))
    with pd.option_context("display.width", 160, "display.max_columns", 20):
        print(comp.attenuation.round(2), file=sys.stderr)
        print(comp.summary, file=sys.stderr)
    return 0
