"""Following periodic solutions in the rotor speed: natural-parameter and arclength.

:func:`natural_continuation` is natural-parameter continuation: it steps the rotor-speed
factor and restarts Newton from the previous solution, as a slow physical run-up and
run-down would, and reports the jumps where a branch ends (:func:`hysteresis` compares
the two directions). :func:`arclength_branch` is pseudo-arclength continuation (Keller):
it follows one branch through its folds onto the unstable segments, so every solution
of the branch is found and the folds that bound a hysteresis are located.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from .._kernels import OMEGA_DT_LIMIT
from ..checks import check_choice
from ..model import Absorber
from ..portable import solve
from ..scenario import Scenario
from ._system import (
    Shot,
    System,
    build_system,
    checked_state,
    checked_steps,
    omega_dt,
    same_state,
    settle,
    shoot,
    shooting_absorber,
)
from .shooting import PeriodicSolution, solve_periodic

__all__ = [
    "Branch",
    "Direction",
    "Hysteresis",
    "SweepDirection",
    "arclength_branch",
    "hysteresis",
    "natural_continuation",
]

_SUSPECT_ITERATIONS = 8

#: Which way a branch first moves in the rotor speed.
Direction = Literal["up", "down"]
#: Which sweeps a natural continuation makes: run-up, run-down, or both in turn.
SweepDirection = Literal["up", "down", "both"]


def _row(s: Scenario, sol: PeriodicSolution) -> dict:
    row = {
        "f_rot": s.system.f_rot, "amp_bpf": sol.amplitudes[s.system.bpf_index],
        "fitness": sol.fitness,
        "stroke": sol.stroke, "max_floquet": sol.max_multiplier, "stable": sol.stable,
        "instability": sol.instability if sol.converged else "unknown",
        "converged": sol.converged, "iterations": sol.iterations, "residual": sol.residual,
    }
    for h, a in zip(s.system.harmonics, sol.amplitudes, strict=True):
        row[f"A_{h}"] = a
    return row


def _sweep_order(factors: ArrayLike, direction: SweepDirection) -> list[tuple[float, str]]:
    f = np.asarray(factors, dtype=float).ravel()
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise ValueError(f"factors: expected positive rotor-speed factors, got {f.tolist()!r}")
    check_choice(direction, "direction", SweepDirection)
    up = np.unique(f)
    if direction == "up":
        return [(x, "up") for x in up]
    if direction == "down":
        return [(x, "down") for x in up[::-1]]
    return [(x, "up") for x in up] + [(x, "down") for x in up[::-1]]


class Hysteresis(NamedTuple):
    """Where a run-up and a run-down of :func:`natural_continuation` disagree.

    Attributes
    ----------
    lo, hi : float
        The smallest and largest rotor-speed factors (-) at which the BPF amplitudes of
        the two directions differ by more than ``rtol`` (NaN if nowhere).
    max_ratio : float
        The largest ratio between them (-), at least 1.
    factors : tuple of float
        Every such factor (-).
    """

    lo: float
    hi: float
    max_ratio: float
    factors: tuple[float, ...]


def hysteresis(cont: pd.DataFrame, rtol: float = 0.05) -> Hysteresis:
    """Compare the run-up and run-down of a ``natural_continuation(..., direction="both")`` table.

    Two directions agree at a factor when their BPF amplitudes differ by at most ``rtol``
    relative; disagreement marks coexisting attractors, the system's memory of the way
    the rotor speed went.

    Parameters
    ----------
    cont : pandas.DataFrame
        A table of :func:`natural_continuation` with rows of both directions.
    rtol : float
        Relative tolerance (-) on the BPF amplitudes; positive.

    Returns
    -------
    Hysteresis
        Over the factors solved in both directions.

    Raises
    ------
    ValueError
        For a non-positive ``rtol`` or a table without both directions.
    """
    if not (isinstance(rtol, (int, float)) and rtol > 0):
        raise ValueError(f"rtol: expected a positive relative tolerance, got {rtol!r}")
    if not {"up", "down"} <= set(cont["direction"]):
        raise ValueError("cont: expected a continuation with direction='both' (rows 'up' "
                         f"and 'down'), got directions {sorted(set(cont['direction']))}")
    up = cont[cont.direction == "up"].groupby("factor").amp_bpf.first()
    down = cont[cont.direction == "down"].groupby("factor").amp_bpf.first()
    both = pd.concat({"up": up, "down": down}, axis=1).dropna()
    ratio = np.maximum(both.up / both.down, both.down / both.up)
    off = ratio[ratio > 1.0 + rtol]
    if off.empty:
        return Hysteresis(lo=math.nan, hi=math.nan, max_ratio=float(ratio.max()), factors=())
    return Hysteresis(lo=float(off.index.min()), hi=float(off.index.max()),
                      max_ratio=float(off.max()), factors=tuple(float(f) for f in off.index))


def natural_continuation(scenario: Scenario, absorber: str | Absorber | None = "nonlinear",
                 factors: ArrayLike = (0.9, 1.1), direction: SweepDirection = "both", *,
                 steps_per_period: int | None = None, tol: float = 1e-10,
                 max_iter: int = 40) -> pd.DataFrame:
    """Follow the periodic response as the rotor speed is swept, as a run-up/run-down would.

    At each rotor-speed factor (:meth:`Scenario.with_rotor_speed`, all ``f_i`` scaled, the
    absorber kept) Newton starts from the previous solution's ``y0`` (the state at t = 0 in
    the phase of Eq. (9), a fair predictor while the period changes slowly). When Newton
    fails, lands on an unstable solution or needs many iterations, the branch followed has
    ended (a fold) or lost stability: the previous state is then integrated in time through
    the transient and Newton restarts from there, which finds the attractor the system
    jumps to; rows where that gave a different solution have ``jump`` True. The first
    factor starts from rest (``guess="rest"``).

    Parameters
    ----------
    scenario : Scenario
        The scenario at factor 1; every point is ``scenario.with_rotor_speed(factor)``.
    absorber : {"linear", "nonlinear"} or Absorber
        Configuration of :func:`ndva_study.model.absorber_for`; ``"none"`` is refused.
    factors : array_like
        Rotor-speed factors (-); sorted and deduplicated.
    direction : {"up", "down", "both"}
        Increasing factors, decreasing, or up then down (the down sweep continues from the
        end of the up sweep; the top factor is solved in both).
    steps_per_period, tol, max_iter
        As for :func:`~ndva_study.periodic.shooting.solve_periodic`, at every factor.

    Returns
    -------
    pandas.DataFrame
        One row per solve: ``factor``, ``direction``, ``f_rot`` (Hz), ``amp_bpf`` (x1 at
        the BPF, m), ``fitness`` (Eq. (12)–(13), mean x1 amplitude, m), ``stroke`` (m),
        ``max_floquet`` (``max |λ|``), ``stable``, ``instability``, ``converged``, ``jump``,
        ``iterations``, ``residual``, and ``A_<h>`` (x1 amplitude, m, at harmonic order h).

    Raises
    ------
    ValueError
        For an absorber of ``"none"``, factors that are not positive and finite, an
        unknown ``direction``, or a bad ``steps_per_period``, ``tol`` or ``max_iter``.
    """
    ab = shooting_absorber(scenario, absorber)
    order = _sweep_order(factors, direction)
    rows = []
    y: NDArray | None = None
    for factor, d in order:
        s = scenario.with_rotor_speed(factor)
        jump = False
        if y is None:
            sol = solve_periodic(s, ab, guess="rest", steps_per_period=steps_per_period,
                                 tol=tol, max_iter=max_iter)
        else:
            sol = solve_periodic(s, ab, y, steps_per_period=steps_per_period, tol=tol,
                                 max_iter=max_iter)
            # Past a fold Newton either fails, lands on the unstable branch, or wanders far
            # (many iterations); the physical answer is where the old state is carried.
            if not sol.stable or sol.iterations > _SUSPECT_ITERATIONS:
                sys = build_system(s, ab, sol.steps_per_period)
                retry = solve_periodic(s, ab, settle(s, sys, y), steps_per_period=
                                       sol.steps_per_period, tol=tol, max_iter=max_iter)
                if retry.converged and (retry.stable or not sol.converged):
                    jump = not same_state(retry.y0, sol.y0, 1e-5) if sol.converged else True
                    sol = retry
        if sol.converged:
            y = sol.y0
        row = {"factor": factor, "direction": d, **_row(s, sol), "jump": jump}
        rows.append(row)
    return pd.DataFrame(rows)


@dataclass(frozen=True, kw_only=True)
class Branch:
    """A branch of periodic solutions traced through its folds by pseudo-arclength.

    Attributes
    ----------
    points : pandas.DataFrame
        One row per point along the branch, in arclength order: ``factor``, ``f_rot`` (Hz),
        ``amp_bpf``, ``fitness``, ``stroke``, ``max_floquet``, ``stable``, ``instability``,
        ``converged``, ``iterations``, ``residual``, ``A_<h>`` as in :func:`natural_continuation`,
        plus ``dfactor_ds`` (the rotor-speed component of the unit tangent; it changes
        sign at a fold) and ``fold`` (True on the first point past a turning point).
    folds : tuple of float
        Rotor-speed factors of the folds (turning points), each interpolated linearly in
        ``dfactor_ds`` between the two points that bracket it.
    message : str
        Why the trace stopped.
    """

    points: pd.DataFrame
    folds: tuple[float, ...]
    message: str


def _branch_shot(scenario: Scenario, ab: Absorber, N: int, y: NDArray, p: float):
    s = scenario.with_rotor_speed(p)
    sys = build_system(s, ab, N)
    return s, sys, shoot(sys, y)


def arclength_branch(scenario: Scenario, absorber: str | Absorber | None = "nonlinear",
           factor_range: tuple[float, float] = (0.9, 1.1), start: PeriodicSolution |
           ArrayLike | None = None, *, start_factor: float | None = None,
           direction: Direction = "up", ds: float = 0.05, ds_min: float = 1e-4,
           ds_max: float = 0.2, max_points: int = 2000, factor_scale: float = 0.02,
           steps_per_period: int | None = None, tol: float = 1e-10) -> Branch:
    """Trace the branch of T-periodic solutions in the rotor speed, folds included.

    Pseudo-arclength continuation (Keller) of ``y(T; y0) - y0 = 0`` in the unknowns
    ``(y0, factor)``: a tangent predictor, then Newton on the shooting residual augmented
    by the arclength condition. The rotor speed enters only through the period (in
    ``τ = t/T`` Eq. (9) does not depend on it), so the extra Jacobian column ``∂y(T)/∂T``
    comes from the variational equations like the monodromy matrix. Unlike the
    natural-parameter sweep of :func:`natural_continuation`, the trace goes round folds onto the
    unstable (saddle) segments, so every solution of the branch is found, and the folds
    that bound the hysteresis are located.

    Parameters
    ----------
    scenario : Scenario
        The scenario at factor 1; every point is ``scenario.with_rotor_speed(factor)``.
    absorber : {"linear", "nonlinear"} or Absorber
        Configuration of :func:`ndva_study.model.absorber_for`; ``"none"`` is refused.
    factor_range : (float, float)
        The trace stops when the rotor-speed factor leaves this range.
    start : PeriodicSolution or array_like (4,), optional
        The starting solution (or state) at ``start_factor``; default: the attractor
        reached from rest there (:func:`solve_periodic` with ``guess="rest"``).
    start_factor : float, optional
        Where the trace starts; default the end of ``factor_range`` it moves away from.
    direction : {"up", "down"}
        The initial direction in the rotor speed.
    ds, ds_min, ds_max : float
        First, smallest and largest arclength step in scaled units: states in units of
        ``X`` (m) and ``X ω_BPF`` (m/s), ``X`` the larger of the starting stroke and the
        stroke of the spring's softest point, and the factor in units of ``factor_scale``.
    max_points : int
        Safety stop (an isola would be traced for ever).
    factor_scale : float
        Unit of the rotor-speed factor in the arclength norm (-).
    steps_per_period : int, optional
        RK4 steps per period of every shot (default ``scenario.settings.steps_per_period``; the
        starting solve may refine it).
    tol : float
        Tolerance on the scaled shooting residual of each point.

    Returns
    -------
    Branch
        Empty, with the reason in ``message``, when no starting solution converges.

    Raises
    ------
    ValueError
        For an absorber of ``"none"``, a ``factor_range`` not ``0 < low < high``, steps
        not ``0 < ds_min <= ds <= ds_max``, an unknown ``direction``, a ``start_factor``
        outside ``factor_range``, or a malformed ``start``.
    """
    ab = shooting_absorber(scenario, absorber)
    lo, hi = (float(v) for v in factor_range)
    if not (0 < lo < hi and math.isfinite(hi)):
        raise ValueError(f"factor_range: expected 0 < low < high, got {factor_range!r}")
    if not (0 < ds_min <= ds <= ds_max):
        raise ValueError(
            f"ds: expected 0 < ds_min <= ds <= ds_max, got {ds_min!r}, {ds!r}, {ds_max!r}")
    check_choice(direction, "direction", Direction)
    p0 = (lo if direction == "up" else hi) if start_factor is None else float(start_factor)
    if not lo <= p0 <= hi:
        raise ValueError(f"start_factor: expected a value in {factor_range!r}, got {p0!r}")
    N = checked_steps(scenario, steps_per_period)
    s0 = scenario.with_rotor_speed(p0)
    if start is None:
        first = solve_periodic(s0, ab, guess="rest", steps_per_period=N, tol=tol)
    elif isinstance(start, PeriodicSolution):
        first = solve_periodic(s0, ab, start.y0, steps_per_period=N, tol=tol)
    else:
        first = solve_periodic(s0, ab, checked_state(start, "start"), steps_per_period=N, tol=tol)
    if not first.converged:
        return Branch(points=pd.DataFrame(), folds=(),
                      message=f"no starting solution at factor {p0}: {first.message}")
    N = first.steps_per_period
    X = first.stroke
    if ab.a3 < 0 < ab.a5:
        X = max(X, math.sqrt(-3.0 * ab.a3 / (10.0 * ab.a5)))
    D = np.array([X, X * 2 * np.pi * scenario.system.BPF, X, X * 2 * np.pi * scenario.system.BPF])

    def residual(u):
        y, p = u[:4] * D, p0 + u[4] * factor_scale
        s, sys, shot = _branch_shot(scenario, ab, N, y, p)
        if not shot.ok:
            return None
        G = (shot.yT - y) / D
        Gz = (shot.monodromy - np.eye(4)) * D[None, :] / D[:, None]
        T = 1.0 / s.system.f_rot
        Gq = shot.sensitivity[:, 4] * (-T / p) * factor_scale / D
        return _Evaluated(G, np.column_stack([Gz, Gq]), s, sys, shot)

    def tangent(jac, t_prev):
        A = np.vstack([jac, t_prev])
        # portable.solve and a plain sum, not LAPACK and BLAS, whose bits follow the CPU.
        t = solve(A, np.r_[np.zeros(4), 1.0])
        return t / math.sqrt(float(np.sum(t * t)))

    u = np.r_[first.y0 / D, 0.0]
    ev = residual(u)
    t = tangent(ev.jacobian, np.r_[np.zeros(4), 1.0 if direction == "up" else -1.0])
    rows = [_branch_row(p0, ev.scenario, ev.system, ev.shot, u[:4] * D, first.residual,
                        first.iterations, t[4])]
    message = f"max_points={max_points} reached"
    h = ds
    while len(rows) < max_points:
        u_new, its, ev_new = _corrector(residual, u + h * t, t, tol)
        if u_new is None:
            h *= 0.5
            if h < ds_min:
                message = (f"step size fell below ds_min={ds_min} at factor "
                           f"{p0 + u[4] * factor_scale:.6g}: the corrector did not converge")
                break
            continue
        G, jac, s, sys, shot = ev_new
        t = tangent(jac, t)
        u = u_new
        p = p0 + u[4] * factor_scale
        wdt = omega_dt(sys, shot.ke_max)
        if wdt > OMEGA_DT_LIMIT:
            message = (f"under-resolved at factor {p:.6g}: omega*dt = {wdt:.3g} > "
                       f"{OMEGA_DT_LIMIT} at {N} steps per period (stroke {shot.stroke:.3g} m)")
            break
        rows.append(_branch_row(p, s, sys, shot, u[:4] * D, float(np.max(np.abs(G))), its,
                                t[4]))
        if not lo <= p <= hi:
            message = f"left factor_range at factor {p:.6g}"
            break
        h = min(h * 1.5, ds_max) if its <= 3 else (h * 0.7 if its > 5 else h)
    df = pd.DataFrame(rows)
    sign = np.sign(df["dfactor_ds"].to_numpy())
    fold = np.r_[False, sign[1:] * sign[:-1] < 0]
    df["fold"] = fold
    folds = []
    for i in np.flatnonzero(fold):
        a, b = df["dfactor_ds"].iloc[i - 1], df["dfactor_ds"].iloc[i]
        w = a / (a - b)
        folds.append(float((1 - w) * df["factor"].iloc[i - 1] + w * df["factor"].iloc[i]))
    return Branch(points=df, folds=tuple(folds), message=message)


class _Evaluated(NamedTuple):
    """The augmented shooting residual at one point of the arclength trace."""

    residual: NDArray
    jacobian: NDArray
    scenario: Scenario
    system: System
    shot: Shot


def _corrector(residual, u_pred: NDArray, t: NDArray, tol: float, max_iter: int = 8):
    """Newton on (G(u) = 0, t·(u - u_pred) = 0); returns (u, iterations, evaluation)."""
    u = u_pred.copy()
    for it in range(1, max_iter + 1):
        ev = residual(u)
        if ev is None:
            return None, it, None
        G, jac = ev.residual, ev.jacobian
        F = np.r_[G, np.sum(t * (u - u_pred))]
        if np.max(np.abs(G)) <= tol and it > 1:
            return u, it - 1, ev
        try:
            du = solve(np.vstack([jac, t]), -F)
        except np.linalg.LinAlgError:
            return None, it, None
        u = u + du
        if not np.all(np.isfinite(u)):
            return None, it, None
    ev = residual(u)
    if ev is not None and np.max(np.abs(ev.residual)) <= tol:
        return u, max_iter, ev
    return None, max_iter, None


def _branch_row(p: float, s: Scenario, sys: System, shot, y: NDArray, res: float, its: int,
                dfactor: float) -> dict:
    sol = PeriodicSolution.from_shot(sys, y, shot, res, its, "converged", True)
    return {"factor": float(p), **_row(s, sol), "dfactor_ds": float(dfactor)}
