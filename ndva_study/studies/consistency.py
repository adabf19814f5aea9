"""The reading most consistent with the paper, found by search.

What the paper leaves out — the force profile, the damping convention, the record length,
Table 1's frequency ratio within its rounding and the blade count — is searched for the
values under which

(a) the Table 1 NDVA is a local optimum of the paper's own objective, Eq. (12) with the
    equal weights of Eq. (13), within the GA's kind of bounds: no design one step away in
    any gene scores better (:func:`optimality_gap`); and
(b) the paper's three percentages (the DVA's 67.1 % and the NDVA's 55.4 % at the BPF,
    the NDVA's 67 % next to it), measured the paper's way from a record started at rest,
    come closest (:func:`paper_residual`).

The search is scipy's differential evolution over the continuous unknowns, with the
discrete ones (blade count, damping convention) as integer variables, run
from several seeds (:func:`search`); whether they agree tells whether the best reading is
unique. The result becomes the ``paper_consistent`` reading of ``data/readings.toml``.
"""

from __future__ import annotations

import argparse
import contextlib
import math
import multiprocessing
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import differential_evolution

from ..design.ga import optimiser_scenario
from ..design.genes import GENES, GABounds, design_to_genes, genes_to_design, load_bounds
from ..design.objective import evaluate
from ..paper import REPORTED, TABLE1, table1_absorber
from ..portable import exp10
from ..readings import Change, Reading, scenario_document
from ..scenario import Scenario, scenario_from_dict
from .replication import paper_measures

__all__ = [
    "BLADES",
    "CONVENTIONS",
    "SPRING_GENES",
    "UNKNOWNS",
    "ConsistencyResult",
    "agreement",
    "optimality_gap",
    "paper_residual",
    "reading_of",
    "search",
]

#: The continuous unknowns and their ranges: log10 of the BPF force (N), the force at twice
#: the BPF over it (-), log10 of the force at every other harmonic over it (-), the record
#: length (s), and Table 1's frequency ratio within its printed rounding (-).
UNKNOWNS = MappingProxyType({
    "log10_F_bpf": (math.log10(50.0), math.log10(5000.0)),
    "r_2bpf": (0.0, 1.5),
    "log10_r_other": (-3.0, 0.0),
    "t_end": (2.0, 40.0),
    "frequency_ratio": (0.45, 0.55),
})
#: The discrete unknowns.
BLADES = (3, 4, 5)
CONVENTIONS = ("ratio", "primary", "loss_factor")
#: The blade-passing frequency every candidate keeps (Hz): it fixes the absorber mass that
#: Table 1's a1 implies.
_BPF = 17.2
#: The search's default budget: seeds, generations after the first, population per unknown.
SEEDS = (0, 1, 2)
MAXITER = 20
POPSIZE = 8
#: A gene step of this fraction of its range defines the neighbours of the Table 1 NDVA.
_STEP = 0.02


def reading_of(x: Sequence[float]) -> Reading:
    """The reading of one point of the search space.

    Parameters
    ----------
    x : sequence of float
        The :data:`UNKNOWNS` in order, then indices into :data:`BLADES` and
        :data:`CONVENTIONS`.

    Returns
    -------
    Reading
        The reading ``paper_consistent`` with these values.
    """
    logF, r2, logro, t_end, r, ib, ic = (float(v) for v in x)
    n = BLADES[int(round(ib))]
    h = np.arange(1, 12)
    F_bpf, r_other = float(exp10(logF)), float(exp10(logro))  # libm's pow follows the CPU
    F0 = np.full(h.size, r_other * F_bpf)
    F0[h == n] = F_bpf
    F0[h == 2 * n] = r2 * F_bpf
    why = "found by the consistency search (ndva_study.studies.consistency)"
    changes = {
        "n_blades": Change(n, f"{n} blades, {why}"),
        "f_rot": Change(_BPF / n, f"BPF {_BPF:g} Hz kept on {n} blades, {why}"),
        "frequency_ratio": Change(r, f"Table 1's 0.5 read as {r:.4f}, {why}"),
        "damping_convention": Change(CONVENTIONS[int(round(ic))],
                                     f"damping convention '{CONVENTIONS[int(round(ic))]}', "
                                     f"{why}"),
        "F0": Change([float(v) for v in F0],
                     f"{F_bpf:.4g} N at the BPF, {r2:.3g} of it at twice the BPF, "
                     f"{r_other:.3g} of it elsewhere, {why}"),
        "t_end": Change(t_end, f"record length {t_end:.3g} s, {why}"),
    }
    statement = ("The unreported quantities chosen so that the Table 1 NDVA is a local "
                 "optimum of Eq. (12) and the paper's three percentages, measured its way, "
                 "come closest.")
    return Reading("paper_consistent", statement, MappingProxyType(changes))


def _scenario(reading: Reading) -> Scenario:
    return scenario_from_dict(scenario_document(reading), origin=reading.name)


def paper_residual(scenario: Scenario) -> tuple[float, dict[str, float]]:
    """RMS difference (percentage points) of the paper's three percentages from ours.

    Ours are measured the paper's way: the FFT of x1 over the whole record from rest
    (``scenario.settings.t_end``), no window
    (:func:`ndva_study.studies.replication.paper_measures`).

    Parameters
    ----------
    scenario : Scenario
        The reading's scenario.

    Returns
    -------
    (float, dict)
        The residual, and the three measured percentages (%).
    """
    m = paper_measures(scenario, table1_absorber(scenario))
    diff = np.array([m[k] - REPORTED[k] for k in ("dva_bpf", "ndva_bpf", "ndva_neighbour")])
    res = float(np.sqrt(np.mean(diff**2)))
    return (res if math.isfinite(res) else 1e3), m


#: The genes of the spring (``r, log_x3, log_x5``): the ones the paper's GA optimised.
SPRING_GENES = tuple(j for j, g in enumerate(GENES) if g != "mu")


def optimality_gap(scenario: Scenario, bounds: GABounds | None = None,
                   step: float = _STEP) -> float:
    """How much a spring one gene step from the Table 1 NDVA's improves on it (-).

    ``max(0, (I_T1 - min I_neighbour) / I_T1)`` with ``I`` Eq. (12) at equal weights and
    the neighbours the six designs ``step`` of each spring gene's range away, up and down
    (``r, log_x3, log_x5`` of :mod:`ndva_study.design.genes`). The mass stays the paper's,
    as in its GA: Eq. (12) has no mass penalty, so a heavier neighbour would always win and
    say nothing about the spring. Zero means the Table 1 NDVA is a local optimum at that
    resolution; a Table 1 NDVA without a steady state gives 1.

    Parameters
    ----------
    scenario : Scenario
        The reading's scenario.
    bounds : GABounds, optional
        The gene box whose ranges set the step; default ``data/ga_bounds.toml``.
    step : float
        The step as a fraction of each gene's range.
    """
    bounds = load_bounds() if bounds is None else bounds
    t1 = [scenario.ndva.m2, TABLE1["a1"], TABLE1["a3"], TABLE1["a5"]]
    g0 = design_to_genes([t1], scenario)[0]
    span = bounds.xu - bounds.xl
    G = np.vstack([g0] + [g0 + sign * step * span[j] * np.eye(4)[j]
                          for j in SPRING_GENES for sign in (1.0, -1.0)])
    X = np.vstack([t1, genes_to_design(G[1:], scenario, bounds.a3_sign)])
    # Neighbours are judged as the GA judges its candidates (run_ga).
    I = evaluate(X, optimiser_scenario(scenario), k_eff_margin=bounds.k_eff_margin).fitness
    if not math.isfinite(I[0]):
        return 1.0
    return float(max(0.0, (I[0] - np.min(I[1:])) / I[0]))


def _objective(x: NDArray, weight: float) -> float:
    s = _scenario(reading_of(x))
    res, _ = paper_residual(s)
    return res + weight * 100.0 * optimality_gap(s)


@dataclass(frozen=True, kw_only=True)
class ConsistencyResult:
    """The best reading the search found, per seed, and whether the seeds agree.

    Attributes
    ----------
    best : dict
        ``x`` (the point, as :func:`reading_of` reads it), ``residual`` (percentage
        points), ``gap`` (-), ``measures`` (the three percentages, %), ``objective``.
    runs : list of dict
        The same for the best point of each seed, with its ``seed`` and ``n_evals``.
    unique : bool
        Whether every seed found the same blade count and convention, and
        continuous unknowns within 10 % of their ranges of the best.
    on_bounds : list of str
        The continuous unknowns at which the best point sits within 1 % of a range end.
    settings : dict
        ``weight``, ``maxiter``, ``popsize``, ``seeds``, the ranges.
    """

    best: dict[str, Any]
    runs: list[dict[str, Any]]
    unique: bool
    on_bounds: list[str]
    settings: dict[str, Any] = field(default_factory=dict)

    def reading(self) -> Reading:
        """The best point as the ``paper_consistent`` reading."""
        return reading_of(self.best["x"])


def search(seeds: Sequence[int] = SEEDS, maxiter: int = MAXITER, popsize: int = POPSIZE,
           weight: float = 1.0, workers: int = 1, progress: bool = False
           ) -> ConsistencyResult:
    """Differential evolution for the most paper-consistent reading (module docstring).

    The objective is the residual (percentage points) plus ``weight`` points for every
    per cent by which a neighbour of the Table 1 NDVA beats it on Eq. (12).

    Parameters
    ----------
    seeds : sequence of int
        One search per seed.
    maxiter : int
        Generations of each search after the first.
    popsize : int
        Population of each search, per unknown (scipy's multiplier).
    weight : float
        Points of residual one per cent of optimality gap is worth.
    workers : int
        Processes evaluating each generation (scipy's ``workers``, with deferred updating
        so that the result does not depend on their number).
    progress : bool
        Print each seed's best as it finishes.

    Returns
    -------
    ConsistencyResult
    """
    ranges = [*UNKNOWNS.values(), (0, len(BLADES) - 1), (0, len(CONVENTIONS) - 1)]
    integrality = [False] * len(UNKNOWNS) + [True] * 2
    runs = []
    for seed in seeds:
        with multiprocessing.get_context("spawn").Pool(int(workers)) if workers > 1 \
                else contextlib.nullcontext() as pool:
            res = differential_evolution(_objective, ranges, args=(weight,), seed=int(seed),
                                         maxiter=int(maxiter), popsize=int(popsize), tol=0.0,
                                         polish=False, integrality=integrality,
                                         init="latinhypercube", updating="deferred",
                                         workers=pool.map if pool is not None else 1)
        s = _scenario(reading_of(res.x))
        residual, measures = paper_residual(s)
        gap = optimality_gap(s)
        runs.append({"seed": int(seed), "x": [float(v) for v in res.x], "residual": residual,
                     "gap": gap, "measures": measures,
                     "objective": float(res.fun), "n_evals": int(res.nfev)})
        if progress:
            print(f"seed {seed}: residual {residual:.2f} points, gap {100 * gap:.2f} %, "
                  f"{int(res.nfev)} evaluations", flush=True)
    best = min(runs, key=lambda r: r["objective"])
    span = np.array([hi - lo for lo, hi in ranges])
    lo = np.array([r[0] for r in ranges])
    hi = np.array([r[1] for r in ranges])
    xb = np.array(best["x"])
    unique = all(
        np.all(np.round(np.array(r["x"][5:])) == np.round(xb[5:]))
        and np.all(np.abs(np.array(r["x"][:5]) - xb[:5]) <= 0.1 * span[:5]) for r in runs)
    names = list(UNKNOWNS)
    on_bounds = [names[j] for j in range(5)
                 if xb[j] <= lo[j] + 0.01 * span[j] or xb[j] >= hi[j] - 0.01 * span[j]]
    settings = {"weight": weight, "maxiter": maxiter, "popsize": popsize,
                "seeds": list(seeds), "ranges": {k: list(v) for k, v in UNKNOWNS.items()},
                "blades": list(BLADES), "conventions": list(CONVENTIONS),
                "bpf_Hz": _BPF, "gene_step": _STEP}
    return ConsistencyResult(best=best, runs=runs, unique=bool(unique), on_bounds=on_bounds,
                             settings=settings)


def agreement(doc: Mapping[str, Any], rel: float = 0.1) -> dict[str, bool]:
    """Per unknown, whether every seed's best point agrees with the best one.

    Continuous unknowns agree within ``rel`` of their range, discrete ones exactly.

    Parameters
    ----------
    doc : mapping
        A document of :func:`result_document` (its ``runs``, ``best`` and ``settings``).
    rel : float
        Tolerance, as a fraction of each continuous unknown's range (-).

    Returns
    -------
    dict of str to bool
        By unknown: the names of :data:`UNKNOWNS`, then ``"n_blades"`` and
        ``"damping_convention"``.
    """
    ranges = doc["settings"]["ranges"]
    names = list(UNKNOWNS)   # the order of x (a JSON file may have sorted the ranges' keys)
    xb = doc["best"]["x"]
    out = {}
    for j, name in enumerate(names):
        lo, hi = ranges[name]
        out[name] = all(abs(r["x"][j] - xb[j]) <= rel * (hi - lo) for r in doc["runs"])
    for j, name in enumerate(("n_blades", "damping_convention"), start=len(names)):
        out[name] = all(round(r["x"][j]) == round(xb[j]) for r in doc["runs"])
    return out


def result_document(result: ConsistencyResult) -> dict[str, Any]:
    """The search's result as the JSON document ``data/results/paper_consistent.json``.

    Besides the result's fields it holds ``statement`` and ``changes`` (each with ``value``
    and ``reason``), which :func:`ndva_study.readings.load_readings` reads as the
    ``paper_consistent`` reading.

    Parameters
    ----------
    result : ConsistencyResult
        From :func:`search`.

    Notes
    -----
    No wall time: a rerun must give the same file.
    """
    reading = result.reading()
    return {
        "statement": reading.statement,
        "changes": {k: {"value": c.value, "reason": c.reason}
                    for k, c in reading.changes.items()},
        "best": result.best, "runs": result.runs, "unique": result.unique,
        "on_bounds": result.on_bounds, "settings": result.settings,
    }


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.studies.consistency [--out PATH]``: run the search, save it.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0.
    """
    from ..io import write_json_atomic
    from ..paths import RESULTS

    p = argparse.ArgumentParser(prog="python -m ndva_study.studies.consistency",
                                description="Search the reading most consistent with the "
                                            "paper and write it as JSON.")
    p.add_argument("--out", default=str(RESULTS / "paper_consistent.json"))
    p.add_argument("--seeds", type=int, nargs="+", default=list(SEEDS))
    p.add_argument("--maxiter", type=int, default=MAXITER)
    p.add_argument("--popsize", type=int, default=POPSIZE)
    p.add_argument("--workers", type=int, default=2)
    a = p.parse_args(argv)
    t0 = time.perf_counter()
    result = search(a.seeds, a.maxiter, a.popsize, workers=a.workers, progress=True)
    wall = time.perf_counter() - t0
    doc = result_document(result)
    write_json_atomic(a.out, doc)
    b = result.best
    print(f"best: residual {b['residual']:.2f} points, gap {100 * b['gap']:.2f} %, "
          f"unique {result.unique}, on bounds {result.on_bounds or 'none'}, in {wall:.0f} s; "
          f"wrote {a.out}",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
