"""``python -m ndva_study.design``: one GA per seed, result files and a Table 1 comparison."""

from __future__ import annotations

import argparse
import csv
import io
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, get_args

import pandas as pd

from ..checks import check_count
from ..errors import BoundsError, ScenarioError
from ..io import write_json_atomic, write_text_atomic
from ..paths import GAFile, ga_result
from ..scenario import Scenario, load_scenario
from ..spectrum import Measurement
from .comparison import evaluate_table1
from .ga import GA_MAX_WINDOWS, run_ga, write_ga_result, write_ga_summary
from .genes import GABounds, load_bounds, with_fixed_mass_ratio
from .objective import Policy, validate_weights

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
        ga_result("reading", a.variant, GAFile.SUMMARY)
    except ValueError as exc:
        raise _Refused(str(exc).replace("variant: ", "--variant: ", 1)) from None
    try:
        scenario = load_scenario(a.scenario)
    except ScenarioError as exc:
        raise _Refused(f"--scenario: {exc}") from None
    try:
        bounds = load_bounds(a.bounds)
    except BoundsError as exc:
        raise _Refused(f"--bounds: {exc}") from None
    if a.variant == "equal":
        # The paper's comparison: the NDVA has the DVA's mass (notebook 03's equal-mass GA).
        bounds = with_fixed_mass_ratio(bounds, scenario.mu)
    if a.weights is not None:
        try:
            validate_weights(a.weights, scenario)
        except ValueError as exc:
            raise _Refused(f"--weights: {str(exc).removeprefix('weights: ')}") from None
    return scenario, bounds


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.design``: one GA per seed, result files and a summary.

    For each seed :func:`~ndva_study.design.ga.run_ga` runs and its result is written to
    ``<out>/ga_<scenario><tag>_seed<seed>.json``; then the best seed's result (the lowest
    feasible Eq. (12)) and the spread over seeds go to ``..._best.json`` and
    ``..._summary.json`` (:func:`~ndva_study.design.ga.write_ga_summary`), one row per
    seed to ``..._runs.csv``, and the Table 1 comparison of the best design to
    ``..._comparison.json`` and ``..._table1.csv`` (its attenuation, %). The names are
    :func:`ndva_study.paths.ga_result`'s (``<tag>`` is empty for ``--variant equal``,
    ``_<variant>`` otherwise). Progress and the comparison are printed to stderr.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments without the program name (``--scenario``, ``--seeds``,
        ``--pop-size``, ``--n-gen``, ``--bounds``, ``--measurement``, ``--not-converged``,
        ``--weights``, ``--variant``, ``--out``, ``--max-windows``, ``--quiet``; see
        ``--help``); None reads ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0, or 2 when an argument is refused before anything runs (a count
        that is not a whole number in range, weights that are not one finite non-negative
        number per harmonic, a variant that is not a lowercase name, a scenario or bounds
        file that cannot be read or is invalid); the reason is printed to stderr as one
        line.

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
    p.add_argument("--measurement", choices=get_args(Measurement), default="steady")
    p.add_argument("--not-converged", choices=get_args(Policy), default="reject")
    p.add_argument("--weights", type=float, nargs="+", default=None,
                   help="w_i of Eq. (12), one per harmonic (default 1/n, Eq. (13))")
    p.add_argument("--variant", default="equal",
                   help="the GA variant in file names: ga_<scenario>_seed<n>.json for "
                        "'equal' (the mass ratio pinned to the scenario's m2/m1, as the "
                        "paper compares), ga_<scenario>_<variant>_seed<n>.json otherwise "
                        "(the mass free within --bounds)")
    p.add_argument("--out", default="data/results/")
    p.add_argument("--max-windows", type=int, default=GA_MAX_WINDOWS,
                   help="steady-state windows before a candidate counts as not periodic")
    p.add_argument("--quiet", action="store_true", help="no per-generation progress")
    a = p.parse_args(argv)

    try:
        scenario, bounds = _checked(a)
    except _Refused as exc:
        print(f"error: {' '.join(str(exc).split())}", file=sys.stderr)
        return _EXIT_ARGUMENTS
    out = Path(a.out)
    results = []
    for seed in a.seeds:
        r = run_ga(scenario, seed, a.pop_size, a.n_gen, bounds=bounds, weights=a.weights,
                   measurement=a.measurement, not_converged=a.not_converged,
                   verbose=not a.quiet, scenario_path=a.scenario,
                   max_windows=a.max_windows)
        path = write_ga_result(r, ga_result(scenario.name, a.variant, seed, out))
        results.append(r)
        print(f"seed {seed}: I = {r.best_fitness:.6g} m, X = {r.best}, "
              f"status {r.best_status.label}, {r.n_evals} evaluations in {r.wall_time:.1f} s "
              f"-> {path}", file=sys.stderr)
    summary = write_ga_summary(results, a.variant, out)
    best = next(r for r in results if r.seed == summary["best_seed"])
    comp = evaluate_table1(scenario, best.best_X, a.weights, a.measurement)
    write_json_atomic(ga_result(scenario.name, a.variant, GAFile.COMPARISON, out), {
        "best_seed": best.seed,
        "attenuation_percent": comp.attenuation.reset_index().to_dict(orient="list"),
        "summary": comp.summary.reset_index().to_dict(orient="list"),
        "fitness_none": comp.summary.attrs["fitness_none"],
    })
    write_text_atomic(ga_result(scenario.name, a.variant, GAFile.RUNS, out),
                      _rows_csv(summary["runs"]))
    write_text_atomic(ga_result(scenario.name, a.variant, GAFile.TABLE1, out),
                      comp.attenuation.to_csv(float_format="%.4f"))
    with pd.option_context("display.width", 160, "display.max_columns", 20):
        print(comp.attenuation.round(2), file=sys.stderr)
        print(comp.summary, file=sys.stderr)
    return 0
