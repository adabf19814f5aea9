"""The trade-off the paper names: attenuation at the BPF against attenuation elsewhere.

NSGA-II (:func:`pareto_front`) over the GA's genes and box maximises both objectives;
:func:`place_designs` and :func:`linear_family` put named designs and linear absorbers
on the same plane, :func:`pareto_gap` measures how far each lies from the front, and
:func:`dominates` tells whether one placed design is as good as another on both
objectives.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem
from pymoo.optimize import minimize

from ..checks import check_count, positive_grid
from ..design.ga import GA_MAX_WINDOWS, operator_settings, optimiser_scenario, variation
from ..design.genes import GENES, GABounds, design_to_genes, genes_to_design, load_bounds
from ..design.objective import Policy, evaluate
from ..design.operators import PortableRankAndCrowding
from ..scenario import Scenario, as_absorbers
from ..spectrum import attenuation_ratio
from ..status import Status
from ..steady import steady_state_batch

__all__ = [
    "DEFAULT_TUNING_RATIOS",
    "ParetoResult",
    "TradeOffProblem",
    "dominates",
    "linear_family",
    "pareto_front",
    "pareto_gap",
    "place_designs",
]

#: Tuning ratios of the linear-absorber family on the Pareto plot (the GA box of r).
DEFAULT_TUNING_RATIOS = np.linspace(0.7, 1.3, 61)


def _primary_alone(scenario: Scenario) -> NDArray:
    return steady_state_batch(scenario, np.ones((1, 5)), has_absorber=False).amplitudes[0]


def _design_table(scenario: Scenario, X: NDArray, A0: NDArray, bounds: GABounds | None,
                  not_converged: Policy = "reject") -> pd.DataFrame:
    """Objectives of design rows X: attenuation at the BPF and over the other harmonics."""
    k_margin = 0.0 if bounds is None else bounds.k_eff_margin
    ev = evaluate(X, scenario, not_converged=not_converged, not_periodic=not_converged,
                  k_eff_margin=k_margin)
    att = attenuation_ratio(ev.amplitudes, A0)
    b = scenario.system.bpf_index
    genes = design_to_genes(X, scenario)
    df = pd.DataFrame({
        **{g: genes[:, j] for j, g in enumerate(GENES)},
        **{v: X[:, j] for j, v in enumerate(("m2", "a1", "a3", "a5"))},
        "att_bpf": att[:, b], "att_mean_other": np.mean(np.delete(att, b, axis=1), axis=1),
        "att_mean": np.mean(att, axis=1),
        "fitness": np.where(ev.valid, ev.fitness, np.nan),
        "status": [Status(int(s)).label for s in ev.status], "valid": ev.valid,
        "feasible": ev.valid & (ev.k_eff_g <= 0), "stroke": ev.stroke,
    })
    return df


class TradeOffProblem(Problem):
    """pymoo problem: maximise attenuation at the BPF and mean attenuation elsewhere.

    Genes, box and constraints as :class:`ndva_study.design.ga.NDVAProblem`: ``G0`` the
    positive tangent stiffness of Eq. (8), ``G1`` a valid (periodic) steady state. The
    objectives are ``-att_bpf`` and ``-att_mean_other`` (%), where ``att_mean_other`` is
    the mean attenuation over every harmonic but the BPF; an invalid candidate gets the
    finite penalty 1e6 on both. Every evaluated candidate is kept in :attr:`archive`.

    Parameters
    ----------
    scenario : Scenario
        Primary, excitation and ``zeta2`` (the ζ of Eq. (7)).
    bounds : GABounds
        The gene box, the sign of a3 and the ``k_eff`` margin.
    A0 : ndarray, shape (n_harmonics,)
        Primary alone's x1 amplitudes (m), the attenuation reference.
    """

    penalty = 1e6

    def __init__(self, scenario: Scenario, bounds: GABounds, A0: NDArray) -> None:
        super().__init__(n_var=4, n_obj=2, n_ieq_constr=2, xl=bounds.xl, xu=bounds.xu)
        self.scenario, self.ga_bounds, self.A0 = scenario, bounds, A0
        self.archive: list[pd.DataFrame] = []

    def _evaluate(self, x, out, *args, **kwargs):
        X = genes_to_design(x, self.scenario, self.ga_bounds.a3_sign)
        ev = evaluate(X, self.scenario, k_eff_margin=self.ga_bounds.k_eff_margin)
        att = attenuation_ratio(ev.amplitudes, self.A0)
        b = self.scenario.system.bpf_index
        F = np.column_stack([-att[:, b], -np.mean(np.delete(att, b, axis=1), axis=1)])
        ok = ev.valid & np.all(np.isfinite(F), axis=1)
        out["F"] = np.where(ok[:, None], F, self.penalty)
        g0 = np.where(np.isfinite(ev.k_eff_g), ev.k_eff_g, 1e6)
        out["G"] = np.column_stack([g0, np.where(ok, 0.0, 1.0)])
        self.archive.append(pd.DataFrame({
            **{g: x[:, j] for j, g in enumerate(GENES)},
            "att_bpf": -F[:, 0], "att_mean_other": -F[:, 1],
            "feasible": ok & (g0 <= 0),
            "status": [Status(int(s)).label for s in ev.status]}))


@dataclass(frozen=True, eq=False, kw_only=True)
class ParetoResult:
    """The NSGA-II front of attenuation at the BPF against attenuation elsewhere.

    Attributes
    ----------
    front : pandas.DataFrame
        The non-dominated feasible designs of the final population, by increasing
        ``att_bpf``: genes ``mu, r, log_x3, log_x5``; ``m2, a1, a3, a5`` (kg, N/m, N/m³,
        N/m⁵); ``att_bpf``, ``att_mean_other``, ``att_mean`` (%); ``fitness`` (Eq. (12)
        with equal weights, m); ``status``; ``stroke`` (m).
    evaluated : pandas.DataFrame
        Every candidate evaluated: genes, ``att_bpf``, ``att_mean_other``, ``feasible``,
        ``status`` (a cloud for the plot).
    A0 : ndarray
        Primary alone's x1 amplitudes (m), the attenuation reference.
    n_evals : int
    wall_time : float
        Seconds.
    settings : dict
    scenario : Scenario
        The scenario the objectives were evaluated in (``max_windows`` applied).
    """

    front: pd.DataFrame
    evaluated: pd.DataFrame
    A0: NDArray
    n_evals: int
    wall_time: float
    settings: dict[str, Any] = field(default_factory=dict)
    scenario: Scenario | None = None


def pareto_front(scenario: Scenario, *, pop_size: int = 40, n_gen: int = 30, seed: int = 0,
                 bounds: GABounds | None = None, max_windows: int | None = GA_MAX_WINDOWS,
                 verbose: bool = False) -> ParetoResult:
    """NSGA-II of attenuation at the BPF against mean attenuation elsewhere (issue item 4).

    Both objectives are maximised (pymoo minimises their negatives) over the GA's genes
    and box (:func:`ndva_study.design.genes.load_bounds`) with its constraints: positive
    tangent stiffness, Eq. (8), and a periodic steady state (not-converged or failed
    candidates are infeasible, as in the GA). pymoo's NSGA-II with the GA's operators
    (SBX crossover, eta 15, prob 0.9; polynomial mutation, eta 20; duplicates
    eliminated). Budget ``pop_size × n_gen`` evaluations (default 40 × 30 = 1200, a few
    seconds on 2 cores). Deterministic for a given seed.

    Parameters
    ----------
    scenario : Scenario
        Primary, excitation and ``zeta2`` (the ζ of Eq. (7)).
    pop_size : int
        Population size, at least 2.
    n_gen : int
        Number of generations, at least 1.
    seed : int
        Seed of pymoo's random generator, non-negative.
    bounds : GABounds, optional
        The gene box; default :func:`ndva_study.design.genes.load_bounds`.
    max_windows : int or None
        Steady-state windows before a candidate counts as not periodic (default 6, as
        :func:`ndva_study.design.ga.run_ga`); None keeps the scenario's.
    verbose : bool
        Print pymoo's per-generation progress table.

    Returns
    -------
    ParetoResult

    Raises
    ------
    ValueError
        For a ``pop_size``, ``n_gen`` or ``seed`` that is not a whole number of at least
        2, 1 and 0.
    """
    pop_size = check_count(pop_size, "pop_size", 2)
    n_gen = check_count(n_gen, "n_gen")
    seed = check_count(seed, "seed", 0)
    bounds = load_bounds() if bounds is None else bounds
    s = optimiser_scenario(scenario, max_windows)
    A0 = _primary_alone(s)
    problem = TradeOffProblem(s, bounds, A0)
    algorithm = NSGA2(pop_size=pop_size, survival=PortableRankAndCrowding(), **variation())
    t0 = time.perf_counter()
    res = minimize(problem, algorithm, ("n_gen", n_gen), seed=seed, verbose=verbose)
    wall = time.perf_counter() - t0
    evaluated = pd.concat(problem.archive, ignore_index=True)
    if res.X is None:
        front = _design_table(s, np.empty((0, 4)), A0, bounds)
    else:
        genes = np.atleast_2d(np.asarray(res.X, dtype=float))
        front = _design_table(s, genes_to_design(genes, s, bounds.a3_sign), A0, bounds)
        front = front.sort_values("att_bpf", kind="stable").reset_index(drop=True)
    settings = {"algorithm": "pymoo NSGA2", "pop_size": pop_size, "n_gen": n_gen,
                "seed": seed, **operator_settings(),
                "objectives": ["-att_bpf", "-att_mean_other"], "bounds": bounds.as_dict(),
                "max_windows": s.settings.max_windows}
    return ParetoResult(front=front, evaluated=evaluated, A0=A0,
                        n_evals=int(res.algorithm.evaluator.n_eval), wall_time=wall,
                        settings=settings, scenario=s)


def place_designs(pareto: ParetoResult, absorbers: Mapping[str, Any]) -> pd.DataFrame:
    """The two objectives of named absorbers in the front's scenario, to place on it.

    Designs need not lie in the GA box (the linear DVA has ``a3 = a5 = 0``); they are
    evaluated like the front (periodic steady state from rest, same primary-alone
    reference). Columns as :attr:`ParetoResult.front`, plus ``design`` and ``gap``
    (:func:`pareto_gap`).

    Parameters
    ----------
    pareto : ParetoResult
        The front, its scenario and its primary-alone reference.
    absorbers : mapping of str to Absorber, str or array_like
        Named absorbers, as for :func:`ndva_study.model.as_absorbers`.

    Returns
    -------
    pandas.DataFrame
        One row per absorber, in the order given. Not-converged and not-periodic
        responses keep their last period's amplitudes (flagged in ``status``).

    Raises
    ------
    ValueError
        For an empty ``absorbers`` or an entry that is not an absorber.
    """
    s = pareto.scenario
    abs_ = as_absorbers(s, absorbers)
    X = np.array([a.design_row for a in abs_.values()])
    df = _design_table(s, X, pareto.A0, None, not_converged="keep")
    df.insert(0, "design", list(abs_))
    df["gap"] = pareto_gap(pareto.front, df)
    return df


def linear_family(pareto: ParetoResult, r: ArrayLike = DEFAULT_TUNING_RATIOS,
                  mu: ArrayLike | None = None) -> pd.DataFrame:
    """Linear absorbers (``a3 = a5 = 0``) over a tuning-ratio sweep, for the front's plot.

    ``a1 = m2 (2π BPF r)²`` with ``m2 = mu m1``; ``mu`` defaults to the scenario's mass
    ratio and the largest mass ratio on the front (the front's designs tend to use the
    heaviest absorber the box allows, and a fair comparison uses the same mass).

    Parameters
    ----------
    pareto : ParetoResult
        The front, its scenario and its primary-alone reference.
    r : array_like
        Tuning ratios ``sqrt(a1 / m2) / (2π BPF)`` (-); sorted and deduplicated.
    mu : array_like, optional
        Mass ratios ``m2 / m1`` (-), one family each.

    Returns
    -------
    pandas.DataFrame
        Columns of :attr:`ParetoResult.front` with ``mu`` and ``r`` set, plus ``gap``.

    Raises
    ------
    ValueError
        For an empty or non-positive ``r`` or ``mu``.
    """
    s = pareto.scenario
    rr = positive_grid(r, "r", np.array([1.0]))
    if mu is None:
        mus = [s.mu] + ([float(pareto.front["mu"].max())] if len(pareto.front) else [])
    else:
        mus = list(positive_grid(mu, "mu", np.array([s.mu])))
    frames = []
    w = 2.0 * math.pi * s.system.BPF
    for m in dict.fromkeys(round(v, 12) for v in mus):
        m2 = m * s.system.m1
        X = np.column_stack([np.full(rr.size, m2), m2 * (rr * w) ** 2, np.zeros(rr.size),
                             np.zeros(rr.size)])
        df = _design_table(s, X, pareto.A0, None, not_converged="keep")
        df["mu"], df["r"] = m, rr
        frames.append(df)
    out = pd.concat(frames, ignore_index=True)
    out["gap"] = pareto_gap(pareto.front, out)
    return out


def pareto_gap(front: pd.DataFrame, points: pd.DataFrame) -> NDArray:
    """Additive ε-indicator of each point against the front (percentage points).

    ``gap = max_q min(q_bpf - p_bpf, q_other - p_other)`` over the front's points q: the
    smallest attenuation that, added to both of the point's objectives, leaves no front
    point dominating it. Positive: the point is dominated by that many percentage points
    in both objectives; zero or negative: it lies on or beyond the front.

    Parameters
    ----------
    front : pandas.DataFrame
        The front's points, with columns ``att_bpf`` and ``att_mean_other`` (%).
    points : pandas.DataFrame
        The points to measure, with the same columns.

    Returns
    -------
    numpy.ndarray, shape (len(points),)
        The gap (percentage points); NaN for every point when the front is empty.
    """
    if len(front) == 0:
        return np.full(len(points), math.nan)
    q = front[["att_bpf", "att_mean_other"]].to_numpy(dtype=float)
    p = points[["att_bpf", "att_mean_other"]].to_numpy(dtype=float)
    diff = q[None, :, :] - p[:, None, :]
    return np.max(np.min(diff, axis=2), axis=1)


def dominates(designs: pd.DataFrame, a: str, b: str) -> bool:
    """Whether design ``a`` is at least as good as design ``b`` on both objectives.

    The objectives are those of the front, both maximised: attenuation at the BPF
    (``att_bpf``, %) and mean attenuation over the other harmonics (``att_mean_other``,
    %). ``a`` dominates ``b`` (weakly) when ``a``'s value is at least ``b``'s on each: then
    ``b`` offers nothing on the trade-off that ``a`` does not. A missing value (a design
    without a measurement) dominates nothing and is dominated by nothing.

    Parameters
    ----------
    designs : pandas.DataFrame
        Placed designs, from :func:`place_designs` (a ``design`` column, or designs as
        the index).
    a, b : str
        Names of two designs.

    Returns
    -------
    bool

    Raises
    ------
    ValueError
        For a name that is not a design of the table.
    """
    table = designs.set_index("design") if "design" in designs.columns else designs
    for arg, name in (("a", a), ("b", b)):
        if name not in table.index:
            raise ValueError(f"{arg}: expected one of the designs {list(table.index)}, got "
                             f"{name!r}")
    pa, pb = table.loc[a], table.loc[b]
    return bool(all(pa[k] >= pb[k] for k in ("att_bpf", "att_mean_other")))
