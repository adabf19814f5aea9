"""Time integration of Eq. (10)–(11): a reference path and a fast batched path.

* ``method="reference"``: :func:`scipy.integrate.solve_ivp` (RK45 by default, the
  Dormand–Prince pair of MATLAB's ode45 that the paper used) on
  :func:`ndva_study.model.equations_of_motion`. Plain, adaptive, slow.
* ``method="fast"``: compiled fixed-step RK4 (numba) with ``dt = T / steps_per_period``,
  batched over many absorbers in one call and run in parallel over the cores.

Both start from rest, ``x1 = x2 = ẋ1 = ẋ2 = 0`` at ``t = 0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from . import _kernels as K
from .checks import check_count
from .errors import ScenarioError, SimulationError
from .model import Absorber, absorber_for, equations_of_motion
from .portable import cos_sin_2pi, harmonic_sum, slowest_decay
from .scenario import Scenario, k_eff_minimum
from .status import MEASURED, Status

__all__ = [
    "BatchSteadyState",
    "TimeHistory",
    "candidate_params",
    "divergence_limit",
    "random_candidates",
    "record_batch",
    "settle_periods",
    "simulate",
    "steady_state_batch",
]

# Most rotor periods a run settles before its windows: a rotor fast against the slowest
# decay, or an undamped mode, asks for more (see _settling_capped).
_MAX_SETTLE_PERIODS = 4000
_REFINEMENTS = 2


@dataclass(frozen=True)
class TimeHistory:
    """Displacements sampled at ``t`` (s): x1 of the primary, x2 of the absorber (m).

    Attributes
    ----------
    t : numpy.ndarray, shape (n_samples,)
        Sample times (s), from 0.
    x1 : numpy.ndarray, shape (n_samples,)
        Primary displacement (m), ground frame.
    x2 : numpy.ndarray, shape (n_samples,) or None
        Absorber displacement (m), ground frame; None for the primary alone.
    """

    t: NDArray
    x1: NDArray
    x2: NDArray | None

    def __iter__(self):
        """Unpack as ``t, x1, x2 = simulate(...)``."""
        return iter((self.t, self.x1, self.x2))


def divergence_limit(scenario: Scenario) -> float:
    """Displacement (m) beyond which a run counts as diverged.

    A thousand times the resonant response ``ΣF0 / (2 zeta1 k1)`` of the primary alone:
    no bounded solution of a stable system gets there.

    Parameters
    ----------
    scenario : Scenario
        Supplies ``F0``, ``k1`` and ``zeta1`` (floored at 1e-4 so that an undamped primary
        still gets a finite limit).

    Returns
    -------
    float
        The limit (m).
    """
    zeta = max(scenario.zeta1, 1e-4)
    return 1e3 * float(np.sum(scenario.F0)) / (2.0 * zeta * scenario.k1)


def candidate_params(X: ArrayLike, zeta2: float) -> NDArray:
    """Rows ``(m2, zeta2, a1, a3, a5)`` from GA candidates ``X = (m2, a1, a3, a5)``.

    Parameters
    ----------
    X : array_like, shape (n, 4) or (4,)
        Candidates: mass (kg) and spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵).
    zeta2 : float
        Damping ratio ζ of Eq. (7) (-), the same for every row.

    Returns
    -------
    numpy.ndarray, shape (n, 5)
        Absorber rows for :func:`steady_state_batch` and :func:`record_batch`.

    Raises
    ------
    ValueError
        If ``X`` does not have four columns.
    """
    X = np.atleast_2d(np.asarray(X, dtype=float))
    if X.ndim != 2 or X.shape[1] != 4:
        raise ValueError(f"X: expected shape (n, 4) in the order (m2, a1, a3, a5), got {X.shape}")
    P = np.empty((X.shape[0], 5))
    P[:, 0] = X[:, 0]
    P[:, 1] = zeta2
    P[:, 2:] = X[:, 1:]
    return P


_ROW_FIELDS = ("m2", "zeta2", "a1", "a3", "a5")


def _check_rows(P: ArrayLike, has_absorber: bool = True) -> NDArray:
    """Absorber rows as a contiguous (n, 5) array; malformed rows raise ValueError.

    A spring whose k_eff (Eq. (8)) turns non-positive is not malformed: its run reports
    status 3 when the stroke gets there. Without an absorber only the shape matters.
    """
    try:
        P = np.ascontiguousarray(np.atleast_2d(np.asarray(P, dtype=float)))
    except (TypeError, ValueError):
        raise ValueError(f"P: expected numbers in rows {_ROW_FIELDS}, got {P!r}") from None
    if P.ndim != 2 or P.shape[1] != 5:
        raise ValueError(f"P: expected shape (n, 5) in the order {_ROW_FIELDS}, got {P.shape}")
    if not has_absorber:
        return np.ascontiguousarray(np.broadcast_to([1.0, 0.0, 1.0, 0.0, 0.0], P.shape))
    bad = ~np.isfinite(P)
    bad[:, 0] |= ~(P[:, 0] > 0)
    bad[:, 1] |= ~(P[:, 1] >= 0)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        need = {0: "a positive finite mass (kg)", 1: "a non-negative finite damping ratio"}
        raise ValueError(f"P[{i}]: {_ROW_FIELDS[j]}={float(P[i, j])!r}; expected "
                         f"{need.get(j, 'a finite number')}")
    return P


def random_candidates(scenario: Scenario, n: int, seed: int) -> NDArray:
    """Random NDVA rows ``(m2, zeta2, a1, a3, a5)`` within physical bounds (seeded).

    Mass ratio m2/m1 in [0.02, 0.1]; small-amplitude frequency sqrt(a1/m2) within ±30 %
    of the BPF; ``a3 < 0 < a5`` with the softest stroke ``x* = sqrt(-3 a3 / (10 a5))``
    in [0.7, 3] mm (the strokes the reference forces produce) and the softest tangent
    stiffness ``k_eff(x*) = d a1``, d in [0.2, 0.9], so ``9 a3² < 20 a1 a5`` (Eq. (8)).
    For tests and benchmarks that need many plausible absorbers.

    Parameters
    ----------
    scenario : Scenario
        Supplies ``m1``, the BPF and ``zeta2`` (the same in every row).
    n : int
        Number of rows.
    seed : int
        Seed of :func:`numpy.random.default_rng`.

    Returns
    -------
    numpy.ndarray, shape (n, 5)
        Absorber rows (kg, -, N/m, N/m³, N/m⁵).
    """
    rng = np.random.default_rng(seed)
    m2 = rng.uniform(0.02, 0.1, n) * scenario.m1
    a1 = m2 * (2.0 * math.pi * scenario.BPF * rng.uniform(0.7, 1.3, n)) ** 2
    x_soft = rng.uniform(0.7e-3, 3e-3, n)
    depth = rng.uniform(0.2, 0.9, n)
    # k_eff(x*) = a1 + 1.5 a3 x*² once a5 puts the minimum at x*.
    a3 = -(1.0 - depth) * a1 / (1.5 * x_soft**2)
    a5 = -3.0 * a3 / (10.0 * x_soft**2)
    return np.column_stack([m2, np.full(n, scenario.zeta2), a1, a3, a5])


def _params_of(absorber: Absorber | None) -> tuple[NDArray, bool]:
    if absorber is None:
        return np.array([[1.0, 0.0, 1.0, 0.0, 0.0]]), False
    return np.array([[absorber.m2, absorber.zeta2, absorber.a1, absorber.a3, absorber.a5]]), True


def _slowest_decay(scenario: Scenario, P: NDArray, has_abs: bool) -> NDArray:
    """Smallest modal decay rate (1/s) of the system linearised at its softest stiffness."""
    m1, k1, c1 = scenario.m1, scenario.k1, scenario.c1
    if not has_abs:
        return np.full(P.shape[0], c1 / (2.0 * m1))
    m2, z2 = P[:, 0], P[:, 1]
    # Floor at a tiny positive stiffness: a row with a1 <= 0 fails at its first step
    # (status 3), and must not turn the decay rate into NaN on the way.
    ks = np.array([max(k_eff_minimum(a1, a3, a5), 1e-12 * abs(a1)) for _, _, a1, a3, a5 in P])
    c2 = 2.0 * z2 * np.sqrt(m2 * ks)
    # Not LAPACK's eigenvalues: the settling periods are a ceiling of this rate, and a
    # last-bit difference between CPUs must not move them (portable.slowest_decay).
    return slowest_decay(m1, c1, k1, m2, c2, ks)


def _settle_demand(scenario: Scenario, P: NDArray, has_abs: bool) -> NDArray:
    """Periods of settling that ``settle_time_constants`` asks for, before any cap (float;
    ``inf`` for an undamped mode)."""
    # Undamped modes have decay rates of +-roundoff: a negative one must not read as fast.
    sigma = np.maximum(_slowest_decay(scenario, P, has_abs), 0.0)
    with np.errstate(divide="ignore"):
        return scenario.settle_time_constants / sigma * scenario.f_rot


def _settle_capped(scenario: Scenario, P: NDArray, has_abs: bool) -> NDArray:
    """Rows whose settling :func:`settle_periods` cut at its cap (bool)."""
    return ~(_settle_demand(scenario, P, has_abs) <= _MAX_SETTLE_PERIODS)


def _settling_capped(status: NDArray, capped: NDArray) -> NDArray:
    """``status`` with ``SETTLING_CAPPED`` where a capped settling ended without a steady state.

    "Not converged" and "not periodic" read the windows as if the settling had let the
    transient decay; after a capped settling it may not have, and a slowly decaying
    transient looks like either (a rotor period short against the decay time even lets
    the harmonics agree while the state misses its return).
    """
    hit = capped & np.isin(status, (K.NOT_CONVERGED, K.NOT_PERIODIC))
    return np.where(hit, int(Status.SETTLING_CAPPED), status)


def settle_periods(scenario: Scenario, P: NDArray, has_abs: bool = True) -> NDArray:
    """Whole fundamental periods of transient to discard for each absorber row of P.

    ``settle_time_constants / sigma_min``, with ``sigma_min`` the slowest modal decay rate
    of the system linearised at the softest tangent stiffness of its spring (Eq. (8)), so
    that a softening NDVA gets the longer settling it needs. The settling is capped at 4000
    periods; a steady state whose settling the cap cut short and whose windows find no
    steady state is "settling capped" (see :func:`steady_state_batch`).

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, ``settle_time_constants`` and the rotor frequency.
    P : numpy.ndarray, shape (n, 5)
        Absorber rows ``(m2, zeta2, a1, a3, a5)`` (see :func:`candidate_params`).
    has_abs : bool
        False takes the decay of the primary alone for every row (P then gives only the
        number of rows).

    Returns
    -------
    numpy.ndarray of int, shape (n,)
        Periods to discard, between 1 and 4000 (the cap also stands in for an undamped
        mode).
    """
    periods = _settle_demand(scenario, P, has_abs)
    periods = np.where(np.isfinite(periods), periods, _MAX_SETTLE_PERIODS)
    return np.clip(np.ceil(periods), 1, _MAX_SETTLE_PERIODS).astype(np.int64)


def _force_table(scenario: Scenario, N: int) -> NDArray:
    """Eq. (9) on the half-step grid of one fundamental period: F(j dt / 2), j < 2N."""
    # Exact phases and a fixed order of summation: the same bits on every CPU (portable).
    return harmonic_sum(scenario.F0, scenario.harmonics, 2 * N)


@dataclass(frozen=True)
class BatchSteadyState:
    """Steady-state results for a batch of absorbers (rows).

    Attributes
    ----------
    amplitudes : ndarray, shape (n, n_harmonics)
        x1 amplitude (m) at each excitation frequency ``f_i``, over the last period of
        the last window; NaN where no measurement exists (status 2, 3, 4).
    status : ndarray of int, shape (n,)
        :class:`~ndva_study.status.Status` codes: 0 ok (a T-periodic steady state), 1 not converged,
        2 diverged, 3 k_eff <= 0, 4 under-resolved, 5 not periodic, 6 sensitive (a chaotic
        start-up transient: no reproducible steady state), 8 settling capped (the settling
        reached its cap of 4000 periods and the windows found no steady state).
    windows : ndarray of int
        Analysis windows integrated after the transient.
    settle_periods : ndarray of int
        Fundamental periods discarded as transient.
    stroke : ndarray
        Largest ``|x2 - x1|`` (m) in the last window.
    steps_per_period : ndarray of int
        Time steps per period used (refined where the first try was under-resolved).
    return_residual : ndarray
        How far the state missed its own value one rotor period later, over the last
        period, scaled by its range (-); at most ``scenario.periodic_tol`` for status 0.
    change : ndarray
        Change of the harmonics between the last two windows in units of their
        tolerance (-); at most 1 for status 0.
    growth : ndarray
        Largest separation of the twin run from the main one, in units of
        ``scenario.start_perturbation`` (-); above ``scenario.sensitivity_limit`` for
        status 6, 1 where no twin ran (a linear system).
    """

    amplitudes: NDArray
    status: NDArray
    windows: NDArray
    settle_periods: NDArray
    stroke: NDArray
    steps_per_period: NDArray
    return_residual: NDArray
    change: NDArray
    growth: NDArray

    @property
    def converged(self) -> NDArray:
        """Rows with a T-periodic steady state (status ok)."""
        return self.status == K.OK

    @property
    def valid(self) -> NDArray:
        """Rows whose amplitudes are a measurement: ok, not converged, not periodic,
        sensitive or settling capped.

        Only status ok is a reproducible steady state; the others are the last period's
        amplitudes of a response that is still changing, not T-periodic, reached through a
        chaotic transient, or not yet past its transient.
        """
        return np.isin(self.status, MEASURED)


def steady_state_batch(scenario: Scenario, P: ArrayLike, *, has_absorber: bool = True,
                       chunk: int = 1024, stop_sensitive: bool = False) -> BatchSteadyState:
    """Fast path: periodic steady-state x1 amplitudes for many absorbers at once.

    Each row is integrated from rest with fixed-step RK4, the transient of
    :func:`settle_periods` is discarded, then windows of ``window_periods`` whole
    fundamental periods follow until the rule of :func:`ndva_study._kernels.window_status`
    decides, or ``max_windows`` is reached. At the end of each window the complex x1
    coefficient of every harmonic is taken over its last period (every ``f_i`` on a DFT
    bin, no window function), with the state at both ends of that period.

    What status 0 ("ok") guarantees: the response is T-periodic, T the rotor period —
    its state returns after one period within ``periodic_tol`` of its range —, its
    harmonics have converged, each to ``steady_rtol |X_i| + steady_atol``, with the
    geometric tail estimated from the last three windows within the same bound, and it is
    reproducible: a twin run started with the absorber displaced by
    ``start_perturbation`` never separated from it by more than ``sensitivity_limit``
    times that. A response whose harmonics settle but whose state does not return (a
    period doubling), or that never settles and never returns (quasi-periodic, chaotic),
    is status 5 "not periodic"; a T-periodic one whose twin separated is status 6
    "sensitive" (a chaotic start-up transient: which state a machine started from rest
    reaches is not predictable); one still approaching at ``max_windows`` is status 1
    "not converged".

    Both of those verdicts take the transient to have decayed during the settling. The
    settling is capped at 4000 rotor periods (:func:`settle_periods`): a row whose slowest
    decay asks for more (an undamped mode, or a rotor period short against the decay time)
    and whose windows then find it not converged or not periodic is status 8 "settling
    capped" instead: its transient may still be there, and no steady state is established.

    A row whose fastest linearised mode is under-resolved by the time step, or whose run
    diverged (for a passive spring with k_eff > 0 that can only be the explicit
    integrator's instability), is rerun with twice the steps per period, up to twice.

    Parameters
    ----------
    scenario : Scenario
    P : array_like, shape (n, 5)
        Absorber rows ``(m2, zeta2, a1, a3, a5)`` (see :func:`candidate_params`).
    has_absorber : bool
        False simulates the primary alone (P is then ignored except for its length).
    chunk : int
        Rows per compiled call, which bounds memory whatever n is.
    stop_sensitive : bool
        Stop a row as soon as its twin separates (status 6 then says nothing of the
        attractor it would reach): for callers that reject everything but status 0, such
        as the optimisers.

    Returns
    -------
    BatchSteadyState

    Raises
    ------
    ValueError
        For malformed rows (wrong shape, non-finite, ``m2 <= 0`` or ``zeta2 < 0``) or a
        ``chunk`` that is not a positive whole number.
    """
    check_count(chunk, "chunk")
    P = _check_rows(P, has_absorber)
    n = P.shape[0]
    nh = scenario.f.size
    settle = settle_periods(scenario, P, has_absorber)
    capped = _settle_capped(scenario, P, has_absorber)
    amps = np.full((n, nh), np.nan)
    status = np.full(n, K.DIVERGED, dtype=np.int64)
    windows = np.zeros(n, dtype=np.int64)
    stroke = np.full(n, np.nan)
    residual = np.full(n, np.nan)
    change = np.full(n, np.nan)
    growth = np.full(n, np.nan)
    spp = np.zeros(n, dtype=np.int64)
    todo = np.arange(n)
    N = scenario.steps_per_period
    for attempt in range(_REFINEMENTS + 1):
        for start in range(0, todo.size, chunk):
            rows = todo[start:start + chunk]
            a, s, w, st, _, r, c, g = _steady_kernel(scenario, P[rows], settle[rows],
                                                     has_absorber, N, stop_sensitive,
                                                     numba.get_num_threads())
            amps[rows], status[rows], windows[rows], stroke[rows] = a, s, w, st
            residual[rows], change[rows], growth[rows] = r, c, g
            spp[rows] = N
        todo = np.flatnonzero((status == K.UNDER_RESOLVED) | (status == K.DIVERGED))
        if todo.size == 0 or attempt == _REFINEMENTS:
            break
        N *= 2
    status = _settling_capped(status, capped)
    amps[~np.isin(status, MEASURED)] = np.nan
    return BatchSteadyState(amps, status, windows, settle, stroke, spp, residual, change,
                            growth)


def _steady_kernel(scenario: Scenario, P: NDArray, settle: NDArray, has_absorber: bool,
                   N: int, stop_sensitive: bool, n_pools: int) -> tuple[NDArray, ...]:
    """One call of the compiled kernel :func:`ndva_study._kernels.steady_batch`.

    Rows P (checked) with their settling periods, at N steps per rotor period, split into
    ``n_pools`` pools; returns the kernel's arrays as they are, before any rerun.
    """
    return K.steady_batch(
        scenario.m1, scenario.c1, scenario.k1, np.ascontiguousarray(P), has_absorber,
        _force_table(scenario, N), *cos_sin_2pi(N), N, 1.0 / (scenario.f_rot * N),
        np.ascontiguousarray(settle), scenario.window_periods, scenario.max_windows,
        scenario.steady_rtol, scenario.steady_atol, scenario.periodic_tol,
        scenario.start_perturbation, scenario.sensitivity_limit, bool(stop_sensitive),
        np.ascontiguousarray(scenario.harmonics), divergence_limit(scenario), n_pools)


def record_batch(scenario: Scenario, P: ArrayLike, t_end: float | None = None, *,
                 has_absorber: bool = True) -> tuple[NDArray, NDArray, NDArray, NDArray]:
    """Fast path: time histories from rest over ``[0, t_end]`` for absorber rows P.

    A row whose stiffest stroke leaves its fastest linearised mode under-resolved by the
    step (ω dt above the kernel's limit), or that diverged, is rerun with twice the steps
    per period, up to twice, and sampled back onto the ``dt`` grid.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation and the step ``scenario.dt``.
    P : array_like, shape (n, 5)
        Absorber rows ``(m2, zeta2, a1, a3, a5)`` (see :func:`candidate_params`).
    t_end : float, optional
        Duration (s), rounded to whole steps; default ``scenario.t_end``.
    has_absorber : bool
        False simulates the primary alone (P is then ignored except for its length).

    Returns
    -------
    t : numpy.ndarray, shape (n_samples,)
        Sample times (s), every ``scenario.dt``.
    x1, x2 : numpy.ndarray, shape (n, n_samples)
        Primary and absorber displacements (m); the record of a diverged row is zero
        after the failure.
    status : numpy.ndarray of int, shape (n,)
        0 ok, 2 diverged, 3 k_eff <= 0, 4 still under-resolved after refinement.

    Raises
    ------
    ValueError
        For malformed rows (wrong shape, non-finite, ``m2 <= 0`` or ``zeta2 < 0``).
    """
    P = _check_rows(P, has_absorber)
    t_end = scenario.t_end if t_end is None else float(t_end)
    n_steps = round(t_end / scenario.dt)
    N0 = scenario.steps_per_period
    X1 = np.zeros((P.shape[0], n_steps + 1))
    X2 = np.zeros_like(X1)
    status = np.zeros(P.shape[0], dtype=np.int64)
    todo = np.arange(P.shape[0])
    for attempt in range(_REFINEMENTS + 1):
        k = 2**attempt
        N = N0 * k
        dt = scenario.dt / k
        x1, x2, st = K.record_batch(
            scenario.m1, scenario.c1, scenario.k1, np.ascontiguousarray(P[todo]),
            has_absorber, _force_table(scenario, N), N, dt, n_steps * k,
            divergence_limit(scenario),
        )
        X1[todo], X2[todo], status[todo] = x1[:, ::k], x2[:, ::k], st
        if not has_absorber:
            break
        coarse = (st == K.OK) & (_record_omega_dt(scenario, P[todo], x2 - x1, dt)
                                 > K.OMEGA_DT_LIMIT)
        if attempt == _REFINEMENTS:
            status[todo[coarse]] = K.UNDER_RESOLVED
            break
        again = (st == K.DIVERGED) | coarse
        if not again.any():
            break
        todo = todo[again]
    return np.arange(n_steps + 1) * scenario.dt, X1, X2, status


def _record_omega_dt(scenario: Scenario, P: NDArray, x_rel: NDArray, dt: float) -> NDArray:
    """Largest ω dt over a record: the fastest linearised mode at the stiffest stroke seen."""
    m2, a1, a3, a5 = P[:, 0:1], P[:, 2:3], P[:, 3:4], P[:, 4:5]
    x2 = x_rel * x_rel
    ke = np.max(a1 + x2 * (3.0 * a3 + 5.0 * a5 * x2), axis=1)
    w2 = np.maximum(ke, 0.0) * (1.0 / scenario.m1 + 1.0 / m2[:, 0]) + scenario.k1 / scenario.m1
    return np.sqrt(w2) * dt


def simulate(scenario: Scenario, absorber: str | Absorber | None = "nonlinear", *,
             t_end: float | None = None, method: str = "fast", solver: str = "RK45",
             rtol: float = 1e-8, atol: float = 1e-13) -> TimeHistory:
    """Time history of one configuration, from rest, sampled every ``scenario.dt``.

    Parameters
    ----------
    scenario : Scenario
    absorber : {"none", "linear", "nonlinear"} or Absorber
        Configuration of :func:`ndva_study.model.absorber_for`.
    t_end : float, optional
        Duration (s); default ``scenario.t_end``.
    method : {"fast", "reference"}
        Compiled fixed-step RK4, or ``solve_ivp`` with ``solver``, ``rtol``, ``atol``.
    solver : str
        ``solve_ivp`` method for ``method="reference"`` (RK45, the paper's ode45).
    rtol, atol : float
        ``solve_ivp`` relative (-) and absolute (m, m/s) tolerances for
        ``method="reference"``.

    Returns
    -------
    TimeHistory

    Raises
    ------
    SimulationError
        If the run diverges, the spring's tangent stiffness turns non-positive, or (fast
        path) the step is still too coarse after refinement.
    ScenarioError
        If ``t_end`` is not a positive finite duration.
    ValueError
        For an unknown ``method`` or configuration.
    """
    ab = absorber_for(scenario, absorber)
    t_end = scenario.t_end if t_end is None else float(t_end)
    if not (math.isfinite(t_end) and t_end > 0):
        raise ScenarioError(f"t_end: expected a positive duration (s), got {t_end!r}")
    if method == "fast":
        P, has = _params_of(ab)
        t, X1, X2, status = record_batch(scenario, P, t_end, has_absorber=has)
        if status[0] != K.OK:
            raise SimulationError(_failure(scenario, ab, Status(int(status[0])).label))
        return TimeHistory(t, X1[0], X2[0] if has else None)
    if method == "reference":
        n = round(t_end / scenario.dt)
        t = np.arange(n + 1) * scenario.dt
        y = _solve_reference(scenario, ab, t, None, solver, rtol, atol)
        return TimeHistory(t, y[0], y[2] if ab is not None else None)
    raise ValueError(f"method: expected 'fast' or 'reference', got {method!r}")


def _solve_reference(scenario: Scenario, absorber: Absorber | None, t_eval: NDArray,
                     y0: NDArray | None, solver: str, rtol: float, atol: float) -> NDArray:
    """``solve_ivp`` from ``t_eval[0]`` to ``t_eval[-1]``; returns the states at ``t_eval``."""
    ndof = 1 if absorber is None else 2
    y0 = np.zeros(2 * ndof) if y0 is None else y0
    sol = solve_ivp(equations_of_motion(scenario, absorber), (t_eval[0], t_eval[-1]), y0,
                    method=solver, t_eval=t_eval, rtol=rtol, atol=atol)
    y = sol.y
    limit = divergence_limit(scenario)
    if not sol.success or not np.all(np.isfinite(y)) or np.max(np.abs(y[::2])) > limit:
        raise SimulationError(_failure(scenario, absorber, sol.message))
    return y


def _failure(scenario: Scenario, absorber: Absorber | None, why: str) -> str:
    desc = "primary alone" if absorber is None else (
        f"m2={absorber.m2:.6g} kg, zeta2={absorber.zeta2:.6g}, a1={absorber.a1:.6g} N/m, "
        f"a3={absorber.a3:.6g} N/m^3, a5={absorber.a5:.6g} N/m^5"
    )
    return (f"simulation of scenario {scenario.name!r} ({desc}) failed: {why}; expected a "
            f"bounded response (|x| < {divergence_limit(scenario):.3g} m)")
