"""A local polish of a GA optimum: bounded Nelder-Mead on the GA's own Eq. (12).

The GA (:func:`ndva_study.design.ga.run_ga`) ends where its last generation was; a seed's
best design need not be the bottom of its basin. :func:`polish` runs scipy's bounded
Nelder-Mead from it, in the GA's own gene space ``(mu, r, log_x3, log_x5)``
(:mod:`ndva_study.design.genes`) and inside the same box, on the same objective: Eq. (12)
with the weights of Eq. (13), measured on the fast steady-state path in the optimiser's
scenario (:func:`ndva_study.design.ga.optimiser_scenario`). A candidate whose status is not
:attr:`~ndva_study.status.Status.OK` (infeasible, not T-periodic, sensitive, not
converged, ...) is worth ``+inf``, so the polished design is feasible and T-periodic by
construction.

The simplex works on each free gene scaled to its range, ``u = (g - lower) / (upper -
lower)`` in [0, 1]. A gene whose box is a pinned band (:data:`PINNED_WIDTH`, as
:func:`~ndva_study.design.genes.with_fixed_mass_ratio` makes for the equal-mass GA) is held
at the start's value: the equal-mass variant keeps its mass. The polish is deterministic
(a fixed initial simplex, :data:`SIMPLEX_STEP` of each range along each gene, inward
from a bound) and bounded (:data:`MAX_EVALS` objective calls; tolerances
:data:`XATOL` in ``u`` and :data:`FATOL` in Eq. (12) relative to the start), and never
returns a design worse than its start: without a gain, the start itself.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import minimize

from ..design.ga import GA_MAX_WINDOWS, GA_SENSITIVITY_MARGIN, optimiser_scenario
from ..design.genes import GENES, GABounds, design_to_genes, genes_to_design
from ..design.objective import as_design, evaluate, validate_weights
from ..scenario import Scenario
from ..status import Status

__all__ = ["FATOL", "MAX_EVALS", "PINNED_WIDTH", "SIMPLEX_STEP", "XATOL", "PolishResult",
           "pinned_genes", "polish"]

#: Objective calls the Nelder-Mead may make (one steady state each, some 35 ms).
MAX_EVALS = 300
#: Simplex size at which it stops, in each free gene's range (-): 1e-4 of the r range
#: (0.6) is a tuning ratio to 6e-5, far below what separates two basins.
XATOL = 1e-4
#: Spread of Eq. (12) over the simplex at which it stops, relative to the start's (-).
FATOL = 1e-6
#: Edge of the initial simplex along each free gene, in its range (-).
SIMPLEX_STEP = 0.05
#: A gene whose box is narrower than this, relative to its upper bound, is pinned (-):
#: :func:`~ndva_study.design.genes.with_fixed_mass_ratio` leaves a band of 1e-6.
PINNED_WIDTH = 1e-5


@dataclass(frozen=True, kw_only=True)
class PolishResult:
    """A polished GA design.

    Attributes
    ----------
    start_X : tuple of float
        The start ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
    start_fitness : float
        Its Eq. (12) (m), as the GA measures it.
    X : tuple of float
        The polished design ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵); ``start_X`` when
        the polish found nothing better.
    fitness : float
        Its Eq. (12) (m), at most ``start_fitness``.
    genes : tuple of float
        Its genes ``(mu, r, log_x3, log_x5)`` (-).
    status : Status
        Its measurement status (always :attr:`Status.OK`).
    n_evals : int
        Steady states computed (the Nelder-Mead's calls less the repeated points).
    gain : float
        ``1 - fitness / start_fitness`` (-), 0 without a gain.
    active_bounds : tuple of str
        The box bounds the polished design sits on (:meth:`GABounds.active`), the fixed
        genes' left out.
    fixed : tuple of str
        The genes held at the start's value.
    converged : bool
        The simplex met :data:`XATOL` and :data:`FATOL` within the budget.
    """

    start_X: tuple[float, ...]
    start_fitness: float
    X: tuple[float, ...]
    fitness: float
    genes: tuple[float, ...]
    status: Status
    n_evals: int
    gain: float
    active_bounds: tuple[str, ...]
    fixed: tuple[str, ...]
    converged: bool


def pinned_genes(bounds: GABounds, width: float = PINNED_WIDTH) -> tuple[str, ...]:
    """The genes whose box is a pinned band, narrower than ``width`` of its upper bound.

    Parameters
    ----------
    bounds : GABounds
        The gene box.
    width : float
        Relative width (-) below which a gene counts as pinned.

    Returns
    -------
    tuple of str
        Gene names, in :data:`~ndva_study.design.genes.GENES` order.
    """
    return tuple(g for g, lo, hi in zip(GENES, bounds.xl, bounds.xu, strict=True)
                 if hi - lo <= width * max(abs(hi), abs(lo)))


def polish(X: ArrayLike, scenario: Scenario, bounds: GABounds, *,
           weights: ArrayLike | None = None, fixed: Iterable[str] | None = None,
           max_evals: int = MAX_EVALS, xatol: float = XATOL, fatol: float = FATOL,
           step: float = SIMPLEX_STEP, max_windows: int | None = GA_MAX_WINDOWS,
           sensitivity_margin: float = GA_SENSITIVITY_MARGIN) -> PolishResult:
    """Bounded Nelder-Mead on Eq. (12) from a GA design, in the GA's gene box.

    Parameters
    ----------
    X : array_like, shape (4,) or (1, 4)
        The start ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵), a GA optimum: inside
        ``bounds``, with a3 of their sign and a valid Eq. (12).
    scenario : Scenario
        The scenario the GA ran on (the equal-mass variant's, for it).
    bounds : GABounds
        The GA's gene box and sign of a3.
    weights : array_like, optional
        ``w_i`` of Eq. (12); default Eq. (13)'s ``1/n``.
    fixed : iterable of str, optional
        Genes held at the start's value; default :func:`pinned_genes`.
    max_evals : int
        Objective calls allowed.
    xatol : float
        Stop when the simplex is this small in ``u`` (each gene over its range, -).
    fatol : float
        ... and Eq. (12) over it spreads less than this, relative to the start (-).
    step : float
        Edge of the initial simplex in ``u`` (-), in (0, 1).
    max_windows : int or None
        Steady-state windows per candidate, as for the GA.
    sensitivity_margin : float
        The optimiser's margin on the sensitivity limit (-), as for the GA.

    Returns
    -------
    PolishResult

    Raises
    ------
    ValueError
        For a start that is not one design, whose a3 has not the box's sign, whose genes
        lie outside the box, or whose Eq. (12) is not valid; for a gene name not in
        :data:`~ndva_study.design.genes.GENES`; for a budget or tolerance that is not
        positive.
    """
    X0 = as_design(X)
    if X0.shape[0] != 1:
        raise ValueError(f"X: expected one design (m2, a1, a3, a5), got {X0.shape[0]} rows")
    if int(max_evals) != max_evals or max_evals < 1:
        raise ValueError(f"max_evals: expected a positive whole number, got {max_evals!r}")
    for name, v in (("xatol", xatol), ("fatol", fatol)):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"{name}: expected a positive number, got {v!r}")
    if not 0.0 < step < 1.0:
        raise ValueError(f"step: expected a number in (0, 1), got {step!r}")
    fixed = pinned_genes(bounds) if fixed is None else tuple(fixed)
    unknown = [g for g in fixed if g not in GENES]
    if unknown:
        raise ValueError(f"fixed: expected gene names from {GENES}, got {unknown[0]!r}")
    a3 = float(X0[0, 2])
    if a3 != 0.0 and (a3 < 0) != (bounds.a3_sign == "negative"):
        raise ValueError(f"X: a3 = {a3!r} has not the box's sign ({bounds.a3_sign})")
    w = validate_weights(weights, scenario)
    opt = optimiser_scenario(scenario, max_windows, sensitivity_margin)
    margin = bounds.k_eff_margin

    ev0 = evaluate(X0, opt, w, k_eff_margin=margin)
    if ev0.status[0] != Status.OK or not ev0.valid[0]:
        raise ValueError(f"X: expected a design with a valid Eq. (12) (status ok), got "
                         f"{Status(int(ev0.status[0])).label!r} for {X0[0].tolist()}")
    f0 = float(ev0.fitness[0])
    lo, hi = bounds.xl, bounds.xu
    span = hi - lo
    g0 = design_to_genes(X0, scenario)[0]
    # The gene of a design the GA wrote back may differ from its box's bound by a last bit.
    outside = (g0 < lo - 1e-9 * span) | (g0 > hi + 1e-9 * span)
    if np.any(outside):
        j = int(np.flatnonzero(outside)[0])
        raise ValueError(f"X: gene {GENES[j]} = {g0[j]!r} lies outside the box "
                         f"[{lo[j]!r}, {hi[j]!r}]")
    g0 = np.clip(g0, lo, hi)
    free = np.array([g not in fixed for g in GENES])

    seen: dict[bytes, float] = {}
    best = {"f": f0, "genes": g0, "X": X0[0]}

    def genes_of(u: NDArray) -> NDArray:
        g = g0.copy()
        g[free] = lo[free] + np.clip(u, 0.0, 1.0) * span[free]
        return g

    def objective(u: NDArray) -> float:
        key = np.asarray(u, dtype=float).tobytes()
        if key not in seen:
            g = genes_of(u)
            Xc = genes_to_design(g, scenario, bounds.a3_sign)
            ev = evaluate(Xc, opt, w, k_eff_margin=margin)
            ok = ev.status[0] == Status.OK and ev.valid[0]
            f = float(ev.fitness[0]) if ok else math.inf
            seen[key] = f / f0
            if f < best["f"]:
                best.update(f=f, genes=g, X=Xc[0])
        return seen[key]

    converged = True
    k = int(free.sum())
    if k:
        u0 = (g0[free] - lo[free]) / span[free]
        # Inward from a bound: a GA optimum often sits on one (r = 1.3, log_x3 = 1).
        steps = np.where(u0 + step <= 1.0, step, -step)
        simplex = np.vstack([u0, u0 + np.diag(steps)])
        res = minimize(objective, u0, method="Nelder-Mead", bounds=[(0.0, 1.0)] * k,
                       options={"maxfev": int(max_evals), "xatol": float(xatol),
                                "fatol": float(fatol), "initial_simplex": simplex})
        converged = bool(res.success)
    genes = np.asarray(best["genes"], dtype=float)
    Xb = X0[0] if best["f"] >= f0 else np.asarray(best["X"], dtype=float)
    fb = min(best["f"], f0)
    return PolishResult(
        start_X=tuple(map(float, X0[0])), start_fitness=f0, X=tuple(map(float, Xb)),
        fitness=float(fb), genes=tuple(map(float, genes)), status=Status.OK,
        n_evals=len(seen), gain=float(1.0 - fb / f0),
        # A pinned gene sits on its band by construction; the box limits only the others.
        active_bounds=tuple(a for a in bounds.active(genes)
                            if not a.startswith(tuple(f"{g} = " for g in fixed))),
        fixed=fixed, converged=converged)
