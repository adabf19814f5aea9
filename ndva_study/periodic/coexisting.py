"""Coexisting periodic steady states: Newton from many random starting states.

Unlike time integration from rest, which finds one attractor, Newton on the one-period
map (:func:`ndva_study.periodic.shooting.solve_periodic`) converges to unstable solutions
as readily as to stable ones; started from many states it finds the periodic responses
that coexist at one rotor speed and force level (the jumps and hysteresis of a softening
spring).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..checks import check_count
from ..model import Absorber
from ..scenario import Scenario
from ._system import build_system, checked_steps, same_state, settle, shooting_absorber
from .shooting import PeriodicSolution, linear_guess, solve_periodic

__all__ = ["Coexisting", "find_coexisting"]


@dataclass(frozen=True, kw_only=True)
class Coexisting:
    """Distinct periodic solutions found from many starting states.

    Attributes
    ----------
    solutions : tuple of PeriodicSolution
        Converged, distinct solutions, by increasing stroke.
    hits : tuple of int
        How many starts Newton carried to each solution. This measures Newton's basins,
        not the basins of attraction of the dynamics (Newton also finds unstable
        solutions), though it hints at which solutions are easy to reach.
    n_starts : int
    n_failed : int
        Starts from which Newton did not converge even after a short time integration.
    """

    solutions: tuple[PeriodicSolution, ...]
    hits: tuple[int, ...]
    n_starts: int
    n_failed: int


def find_coexisting(scenario: Scenario, absorber: str | Absorber | None = "nonlinear",
                    n_starts: int = 32, seed: int = 0, *, spread: float = 3.0,
                    steps_per_period: int | None = None, tol: float = 1e-10,
                    max_iter: int = 40, same_rtol: float = 1e-5) -> Coexisting:
    """Distinct T-periodic solutions reached by Newton from random starting states.

    Starts are the linearised response (:func:`linear_guess`) plus a random stroke
    ``x_rel(0) = r cos φ``, ``ẋ_rel(0) = -r ω_BPF sin φ`` with ``r`` uniform in
    ``[0, spread X]`` and φ uniform, ``X`` the larger of the linearised stroke and the
    stroke of the spring's softest point ``sqrt(-3 a3 / (10 a5))`` (Eq. (8)); the primary
    state is also scaled by a factor uniform in [0, 2]. A start from which Newton fails is
    given a second chance after 20 periods of time integration. Solutions whose scaled
    ``y0`` agree to ``same_rtol`` count as one.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation and the rotor frequency.
    absorber : {"linear", "nonlinear"} or Absorber
        Configuration of :func:`ndva_study.model.absorber_for`; ``"none"`` is refused.
    n_starts : int
        Number of random starting states.
    seed : int
        Seed of the :class:`numpy.random.Generator`.
    spread : float
        Largest random stroke in units of ``X`` (-).
    steps_per_period : int, optional
        RK4 steps per period (default ``scenario.settings.steps_per_period``), at least
        :func:`~ndva_study.scenario.min_steps_per_period`.
    tol, max_iter
        As for :func:`solve_periodic`.
    same_rtol : float
        Largest scaled difference of ``y0`` (-) between two solutions that count as one.

    Returns
    -------
    Coexisting

    Raises
    ------
    ValueError
        For an absorber of ``"none"``, a bad ``n_starts``, ``spread`` or
        ``steps_per_period``.
    """
    ab = shooting_absorber(scenario, absorber)
    check_count(n_starts, "n_starts")
    if not (math.isfinite(spread) and spread > 0):
        raise ValueError(f"spread: expected a positive number, got {spread!r}")
    rng = np.random.default_rng(seed)
    N = checked_steps(scenario, steps_per_period)
    sys = build_system(scenario, ab, N)
    base = linear_guess(scenario, ab)
    X = abs(base[2] - base[0])
    if ab.a3 < 0 < ab.a5:
        X = max(X, math.sqrt(-3.0 * ab.a3 / (10.0 * ab.a5)))
    w = 2.0 * np.pi * scenario.system.BPF
    found: list[PeriodicSolution] = []
    hits: list[int] = []
    failed = 0
    for _ in range(n_starts):
        r = rng.uniform(0.0, spread * X)
        phi = rng.uniform(0.0, 2.0 * np.pi)
        g = rng.uniform(0.0, 2.0)
        y = np.array([g * base[0], g * base[1], 0.0, 0.0])
        y[2] = y[0] + r * math.cos(phi)
        y[3] = y[1] - r * w * math.sin(phi)
        sol = solve_periodic(scenario, ab, y, steps_per_period=N, tol=tol, max_iter=max_iter)
        if not sol.converged:
            sol = solve_periodic(scenario, ab, settle(scenario, sys, y, 20),
                                 steps_per_period=N, tol=tol, max_iter=max_iter)
        if not sol.converged:
            failed += 1
            continue
        for i, other in enumerate(found):
            if same_state(sol.y0, other.y0, same_rtol):
                hits[i] += 1
                break
        else:
            found.append(sol)
            hits.append(1)
    order = np.argsort([s.stroke for s in found], kind="stable")
    return Coexisting(solutions=tuple(found[i] for i in order),
                      hits=tuple(hits[i] for i in order), n_starts=int(n_starts),
                      n_failed=failed)
