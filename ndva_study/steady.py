"""The periodic steady state of Eq. (10)–(11): one rule, a fast and a reference path.

Every run starts from rest, discards the transient of :func:`settle_periods` (scaled with
the slowest decay of the system at hand, Eq. (8)), then integrates windows of
``window_periods`` whole rotor periods until the window rule decides: every harmonic of
x1 has converged, the state returns after one rotor period, and a twin run from a
perturbed start did not separate from it.

* :func:`steady_state_batch` — the fast path: compiled fixed-step RK4
  (:mod:`ndva_study._kernels`) on many absorbers at once, with the result
  :class:`BatchSteadyState`;
* :func:`steady_state` — one configuration, on the fast path or on the reference path
  (:func:`ndva_study.simulate.solve_reference`, ``solve_ivp``) that checks it, with the
  result :class:`SteadyState`; :func:`steady_state_amplitudes` is its amplitudes;
* the window rule's Python face — :func:`window_change` and :func:`return_residual` on
  the reference path's arrays, beside the compiled rule the fast path runs
  (``_kernels.window_change``, ``return_residual``, ``window_status``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numba
import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._kernels import MERGED, steady_batch, window_status
from ._kernels import return_residual as kernel_return_residual
from ._kernels import window_change as kernel_window_change
from .checks import check_choice, check_count
from .errors import SimulationError, SteadyStateWarning
from .model import Absorber, k_eff_minimum
from .portable import cos_sin_2pi, slowest_decay
from .scenario import Scenario, absorber_for
from .simulate import (
    MAX_REFINEMENTS,
    IntegrationMethod,
    absorber_rows,
    check_rows,
    divergence_limit,
    failure_message,
    force_table,
    solve_reference,
)
from .status import MEASURED, Status

__all__ = [
    "BatchSteadyState",
    "SteadyState",
    "return_residual",
    "settle_periods",
    "settling_decay_rate",
    "steady_state",
    "steady_state_amplitudes",
    "steady_state_batch",
    "window_change",
]

# Most rotor periods a run settles before its windows: a rotor fast against the slowest
# decay, or an undamped mode, asks for more (see _settling_capped).
_MAX_SETTLE_PERIODS = 4000


def settling_decay_rate(scenario: Scenario, P: NDArray, has_abs: bool = True) -> NDArray:
    """Smallest modal decay rate (1/s) of each row's system linearised at its softest stiffness.

    The primary with the absorber spring at the minimum of its tangent stiffness k_eff
    (Eq. (8)), floored at ``1e-12 a1``, and the damper of Eq. (7) at that stiffness: the
    slowest transient a run from rest must outlast (:func:`settle_periods`).

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary (``m1``, ``c1``, ``k1``).
    P : numpy.ndarray, shape (n, 5)
        Absorber rows ``(m2, zeta2, a1, a3, a5)`` (see
        :func:`ndva_study.simulate.candidate_params`).
    has_abs : bool
        False takes the decay ``c1 / (2 m1)`` of the primary alone for every row.

    Returns
    -------
    numpy.ndarray, shape (n,)
        The rates (1/s); about zero (of either sign) for an undamped mode.
    """
    m1, k1, c1 = scenario.system.m1, scenario.system.k1, scenario.system.c1
    if not has_abs:
        return np.full(P.shape[0], c1 / (2.0 * m1))
    m2, z2 = P[:, 0], P[:, 1]
    # Floor at a tiny positive stiffness: a row with a1 <= 0 fails at its first step
    # (NEGATIVE_STIFFNESS), and must not turn the decay rate into NaN on the way.
    ks = np.array([max(k_eff_minimum(a1, a3, a5), 1e-12 * abs(a1)) for _, _, a1, a3, a5 in P])
    c2 = 2.0 * z2 * np.sqrt(m2 * ks)
    # Not LAPACK's eigenvalues: the settling periods are a ceiling of this rate, and a
    # last-bit difference between CPUs must not move them (portable.slowest_decay).
    return slowest_decay(m1, c1, k1, m2, c2, ks)


def _settle_demand(scenario: Scenario, P: NDArray, has_abs: bool) -> NDArray:
    """Periods of settling that ``settle_time_constants`` asks for, before any cap (float;
    ``inf`` for an undamped mode)."""
    # Undamped modes have decay rates of +-roundoff: a negative one must not read as fast.
    sigma = np.maximum(settling_decay_rate(scenario, P, has_abs), 0.0)
    with np.errstate(divide="ignore"):
        return scenario.settings.settle_time_constants / sigma * scenario.system.f_rot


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
    hit = capped & np.isin(status, (Status.NOT_CONVERGED, Status.NOT_PERIODIC))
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
        Absorber rows ``(m2, zeta2, a1, a3, a5)`` (see
        :func:`ndva_study.simulate.candidate_params`).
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


def window_change(X: ArrayLike, X_prev: ArrayLike, rtol: float, atol: float) -> float:
    """Largest change of a harmonic of x1 between two windows, in units of its tolerance (-).

    ``max_h |X_h - X'_h| / (rtol |X_h| + atol)`` (the compiled rule's
    ``_kernels.window_change``): at most 1 when every harmonic changed by less than its
    tolerance, ``inf`` when ``X_prev`` is NaN (no previous window).

    Parameters
    ----------
    X, X_prev : array_like of complex, shape (n_harmonics,)
        Complex x1 coefficients (m) of one rotor period at each harmonic, in the phase of
        Eq. (9), at the ends of this window and of the one before.
    rtol : float
        Relative tolerance (-), ``scenario.settings.steady_rtol``.
    atol : float
        Absolute tolerance (m), ``scenario.settings.steady_atol``.

    Returns
    -------
    float
        The change (-).
    """
    X = np.asarray(X, dtype=complex)
    prev = np.asarray(X_prev, dtype=complex)
    return kernel_window_change(np.ascontiguousarray(X.real), np.ascontiguousarray(X.imag),
                           np.ascontiguousarray(prev.real), np.ascontiguousarray(prev.imag),
                           rtol, atol)


def return_residual(Y: ArrayLike) -> float:
    """How far the state misses its own value one rotor period later (-).

    ``Y`` holds the states over one rotor period, both ends included; positions are
    scaled by the larger range of ``|x1|, |x2|`` over the period, velocities by that of
    ``|ẋ1|, |ẋ2|`` (the compiled rule's ``_kernels.return_residual``). 0 for a T-periodic
    response; a period-doubled one misses by the size of its subharmonic.

    Parameters
    ----------
    Y : array_like, shape (4, n + 1)
        ``(x1, ẋ1, x2, ẋ2)`` (m, m/s) at n + 1 instants from the start to the end of one
        period; the primary alone has rows of zeros for x2 and ẋ2.

    Returns
    -------
    float
        The residual (-).

    Raises
    ------
    ValueError
        If ``Y`` does not have four rows and at least two columns.
    """
    Y = np.asarray(Y, dtype=float)
    if Y.ndim != 2 or Y.shape[0] != 4 or Y.shape[1] < 2:
        raise ValueError(f"Y: expected shape (4, n + 1) with n >= 1, rows (x1, dx1/dt, x2, "
                         f"dx2/dt), got {Y.shape}")
    ymax = np.ascontiguousarray(np.max(np.abs(Y[:, :-1]), axis=1))
    return kernel_return_residual(np.ascontiguousarray(Y[:, 0]), np.ascontiguousarray(Y[:, -1]),
                             ymax)


@dataclass(frozen=True, kw_only=True)
class SteadyState:
    """The periodic steady state of one configuration.

    Attributes
    ----------
    amplitudes : ndarray
        x1 amplitude (m) at each ``f_i``, over the last period analysed.
    converged : bool
        Whether the response is a T-periodic steady state (``Status.OK``; see
        :func:`steady_state_batch` for what that guarantees).
    status : Status
        :attr:`~ndva_study.status.Status.OK`, ``NOT_CONVERGED``, ``NOT_PERIODIC``,
        ``SENSITIVE``, ``SETTLING_CAPPED`` (the measured outcomes).
    t_settle : float
        Transient discarded (s).
    windows : int
        Windows of ``scenario.settings.window_periods`` periods analysed.
    stroke : float
        Largest ``|x2 - x1|`` (m) in the last window (NaN without absorber).
    return_residual : float
        How far the state missed its value one rotor period later, scaled by its range
        (-); at most ``scenario.settings.periodic_tol`` when converged.
    change : float
        Change of the harmonics between the last two windows in units of their
        tolerance (-).
    growth : float
        Largest separation of the twin run (started with the absorber displaced by
        ``scenario.settings.start_perturbation``) from the main one, in units of that displacement
        (-); above ``scenario.settings.sensitivity_limit`` for ``Status.SENSITIVE``.
    """

    amplitudes: NDArray
    converged: bool
    status: Status
    t_settle: float
    windows: int
    stroke: float
    return_residual: float = float("nan")
    change: float = float("nan")
    growth: float = float("nan")


@dataclass(frozen=True, kw_only=True)
class BatchSteadyState:
    """Steady-state results for a batch of absorbers (rows).

    Attributes
    ----------
    amplitudes : ndarray, shape (n, n_harmonics)
        x1 amplitude (m) at each excitation frequency ``f_i``, over the last period of
        the last window; NaN where no measurement exists (``DIVERGED``,
        ``NEGATIVE_STIFFNESS``, ``UNDER_RESOLVED``).
    status : ndarray of int, shape (n,)
        :class:`~ndva_study.status.Status` codes: ``OK`` (a T-periodic steady state),
        ``NOT_CONVERGED``, ``DIVERGED``, ``NEGATIVE_STIFFNESS`` (k_eff <= 0),
        ``UNDER_RESOLVED``, ``NOT_PERIODIC``, ``SENSITIVE`` (a chaotic start-up transient:
        no reproducible steady state), ``SETTLING_CAPPED`` (the settling reached its cap of
        4000 periods and the windows found no steady state).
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
        period, scaled by its range (-); at most ``scenario.settings.periodic_tol`` for ``OK``.
    change : ndarray
        Change of the harmonics between the last two windows in units of their
        tolerance (-); at most 1 for ``OK``.
    growth : ndarray
        Largest separation of the twin run from the main one, in units of
        ``scenario.settings.start_perturbation`` (-); above
        ``scenario.settings.sensitivity_limit`` for ``SENSITIVE``, 1 where no twin ran (a
        linear system).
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
        """Rows with a T-periodic steady state (``Status.OK``)."""
        return self.status == Status.OK

    @property
    def valid(self) -> NDArray:
        """Rows whose amplitudes are a measurement: ok, not converged, not periodic,
        sensitive or settling capped.

        Only ``Status.OK`` is a reproducible steady state; the others are the last period's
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

    What ``Status.OK`` ("ok") guarantees: the response is T-periodic, T the rotor period —
    its state returns after one period within ``periodic_tol`` of its range —, its
    harmonics have converged, each to ``steady_rtol |X_i| + steady_atol``, with the
    geometric tail estimated from the last three windows within the same bound, and it is
    reproducible: a twin run started with the absorber displaced by
    ``start_perturbation`` never separated from it by more than ``sensitivity_limit``
    times that. A response whose harmonics settle but whose state does not return (a
    period doubling), or that never settles and never returns (quasi-periodic, chaotic),
    is ``NOT_PERIODIC`` ("not periodic"); a T-periodic one whose twin separated is
    ``SENSITIVE`` ("sensitive": a chaotic start-up transient, so which state a machine
    started from rest reaches is not predictable); one still approaching at
    ``max_windows`` is ``NOT_CONVERGED`` ("not converged").

    Both of those verdicts take the transient to have decayed during the settling. The
    settling is capped at 4000 rotor periods (:func:`settle_periods`): a row whose slowest
    decay asks for more (an undamped mode, or a rotor period short against the decay time)
    and whose windows then find it not converged or not periodic is ``SETTLING_CAPPED``
    ("settling capped") instead: its transient may still be there, and no steady state is
    established.

    A row whose fastest linearised mode is under-resolved by the time step, or whose run
    diverged (for a passive spring with k_eff > 0 that can only be the explicit
    integrator's instability), is rerun with twice the steps per period, up to twice.

    Parameters
    ----------
    scenario : Scenario
    P : array_like, shape (n, 5)
        Absorber rows ``(m2, zeta2, a1, a3, a5)`` (see
        :func:`ndva_study.simulate.candidate_params`).
    has_absorber : bool
        False simulates the primary alone (P is then ignored except for its length).
    chunk : int
        Rows per compiled call, which bounds memory whatever n is.
    stop_sensitive : bool
        Stop a row as soon as its twin separates (``SENSITIVE`` then says nothing of
        the attractor it would reach): for callers that reject everything but ``OK``,
        such as the optimisers.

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
    P = check_rows(P, has_absorber)
    n = P.shape[0]
    nh = scenario.system.f.size
    settle = settle_periods(scenario, P, has_absorber)
    capped = _settle_capped(scenario, P, has_absorber)
    amps = np.full((n, nh), np.nan)
    status = np.full(n, Status.DIVERGED, dtype=np.int64)
    windows = np.zeros(n, dtype=np.int64)
    stroke = np.full(n, np.nan)
    residual = np.full(n, np.nan)
    change = np.full(n, np.nan)
    growth = np.full(n, np.nan)
    spp = np.zeros(n, dtype=np.int64)
    todo = np.arange(n)
    N = scenario.settings.steps_per_period
    for attempt in range(MAX_REFINEMENTS + 1):
        for start in range(0, todo.size, chunk):
            rows = todo[start:start + chunk]
            a, s, w, st, _, r, c, g = _steady_kernel(scenario, P[rows], settle[rows],
                                                     has_absorber, N, stop_sensitive,
                                                     numba.get_num_threads())
            amps[rows], status[rows], windows[rows], stroke[rows] = a, s, w, st
            residual[rows], change[rows], growth[rows] = r, c, g
            spp[rows] = N
        todo = np.flatnonzero((status == Status.UNDER_RESOLVED) | (status == Status.DIVERGED))
        if todo.size == 0 or attempt == MAX_REFINEMENTS:
            break
        N *= 2
    status = _settling_capped(status, capped)
    amps[~np.isin(status, MEASURED)] = np.nan
    return BatchSteadyState(amplitudes=amps, status=status, windows=windows,
                            settle_periods=settle, stroke=stroke, steps_per_period=spp,
                            return_residual=residual, change=change, growth=growth)


def _steady_kernel(scenario: Scenario, P: NDArray, settle: NDArray, has_absorber: bool,
                   N: int, stop_sensitive: bool, n_pools: int,
                   work: NDArray | None = None) -> tuple[NDArray, ...]:
    """One call of the compiled kernel :func:`ndva_study._kernels.steady_batch`.

    Rows P (checked) with their settling periods, at N steps per rotor period, split into
    ``n_pools`` pools; returns the kernel's arrays as they are, before any rerun. ``work``
    (int64, shape (n_pools, 5)) receives the kernel's counts of lane-steps and periods.
    """
    sy, st = scenario.system, scenario.settings
    return steady_batch(
        sy.m1, sy.c1, sy.k1, np.ascontiguousarray(P), has_absorber,
        force_table(scenario, N), *cos_sin_2pi(N), N, 1.0 / (sy.f_rot * N),
        np.ascontiguousarray(settle), st.window_periods, st.max_windows,
        st.steady_rtol, st.steady_atol, st.periodic_tol,
        st.start_perturbation, st.sensitivity_limit, bool(stop_sensitive),
        np.ascontiguousarray(sy.harmonics), divergence_limit(scenario), n_pools,
        np.zeros((n_pools, 5), dtype=np.int64) if work is None else work)


def steady_state(scenario: Scenario, absorber: str | Absorber | None, *,
                 method: IntegrationMethod = "fast",
                 solver: str = "RK45", rtol: float = 1e-9, atol: float = 1e-13) -> SteadyState:
    """Periodic steady state of x1 for one configuration (see module docstring).

    Both methods run the same procedure: the transient of
    :func:`settle_periods` is discarded, then windows of
    ``scenario.settings.window_periods`` rotor periods are integrated until the shared rule of
    :func:`ndva_study._kernels.window_status` decides. "ok" guarantees a T-periodic
    response (its state returns after one rotor period within ``periodic_tol``) whose
    harmonics have converged per harmonic to ``steady_rtol |X_i| + steady_atol``, and a
    twin run from a perturbed start did not separate from it (not "sensitive").

    Parameters
    ----------
    scenario : Scenario
    absorber : {"none", "linear", "nonlinear"} or Absorber
    method : {"fast", "reference"}
        Compiled RK4 (:func:`steady_state_batch`), or ``solve_ivp``
        with ``solver``/``rtol``/``atol``.
    solver, rtol, atol
        Of the reference path's ``solve_ivp``.

    Warns
    -----
    SteadyStateWarning
        When the response is "not periodic" (its state does not return after one rotor
        period: subharmonic, quasi-periodic or chaotic), "sensitive" (T-periodic in this
        run, but reached through a chaotic start-up transient), "not converged" within
        ``scenario.settings.max_windows``, or "settling capped" (the settling stopped at its cap of
        4000 rotor periods before the time constants it asked for, and the windows found
        no steady state: the warning names the cap, not a subharmonic).

    Raises
    ------
    SimulationError
        When the run diverged, met a non-positive stiffness or stayed under-resolved.
    """
    check_choice(method, "method", IntegrationMethod)
    ab = absorber_for(scenario, absorber)
    P, has = absorber_rows(ab)
    if method == "fast":
        b = steady_state_batch(scenario, P, has_absorber=has)
        code = int(b.status[0])
        res = SteadyState(amplitudes=b.amplitudes[0], converged=code == Status.OK,
                          status=Status(code),
                          t_settle=int(b.settle_periods[0]) / scenario.system.f_rot,
                          windows=int(b.windows[0]),
                          stroke=float(b.stroke[0]) if has else float("nan"),
                          return_residual=float(b.return_residual[0]),
                          change=float(b.change[0]), growth=float(b.growth[0]))
        if code not in MEASURED:
            raise SimulationError(failure_message(scenario, ab, Status(code).label))
    else:
        res = _steady_reference(scenario, ab, int(settle_periods(scenario, P, has)[0]),
                                bool(_settle_capped(scenario, P, has)[0]), solver, rtol, atol)
    st = scenario.settings
    if res.status is Status.SENSITIVE:
        warnings.warn(
            f"steady state of scenario {scenario.name!r} sensitive: a twin run started with "
            f"the absorber displaced by {st.start_perturbation:g} m separated "
            f"{res.growth:.3g} times from it (sensitivity_limit "
            f"{st.sensitivity_limit:g}): a chaotic start-up transient, whose end state "
            f"is not reproducible; the amplitudes are this run's last period's",
            SteadyStateWarning, stacklevel=2,
        )
    elif res.status is Status.SETTLING_CAPPED:
        demand = float(_settle_demand(scenario, P, has)[0])
        asked = (f"{demand:.0f} rotor periods ({demand / scenario.system.f_rot:.3g} s) for "
                 f"settle_time_constants = {st.settle_time_constants:g} time constants "
                 f"of the slowest decay" if np.isfinite(demand) else
                 "endless settling (a mode that does not decay)")
        warnings.warn(
            f"steady state of scenario {scenario.name!r} settling capped: the transient asks "
            f"for {asked}, but the settling stops at its cap of {_MAX_SETTLE_PERIODS} rotor "
            f"periods ({res.t_settle:.3g} s); the {res.windows} windows of "
            f"{st.window_periods} periods that followed found no steady state (last "
            f"change of the harmonics {res.change:.3g} times their tolerance, return residual "
            f"{res.return_residual:.3g} against periodic_tol {st.periodic_tol:g}), as "
            f"a transient that has not decayed would, whatever response it leads to: no "
            f"steady state is established, and the amplitudes are the last period's",
            SteadyStateWarning, stacklevel=2,
        )
    elif res.status is Status.NOT_PERIODIC:
        warnings.warn(
            f"steady state of scenario {scenario.name!r} not periodic: after {res.windows} "
            f"windows of {st.window_periods} periods the state misses its value one "
            f"rotor period later by {res.return_residual:.3g} of its range (periodic_tol "
            f"{st.periodic_tol:g}): a subharmonic, quasi-periodic or chaotic response; "
            f"the amplitudes are the last period's",
            SteadyStateWarning, stacklevel=2,
        )
    elif not res.converged:
        warnings.warn(
            f"steady state of scenario {scenario.name!r} not converged after {res.windows} "
            f"windows of {st.window_periods} periods ({res.status.label}); the amplitudes "
            f"are the last period's",
            SteadyStateWarning, stacklevel=2,
        )
    return res


def _steady_reference(scenario: Scenario, ab: Absorber | None, n_settle: int, capped: bool,
                      solver: str, rtol: float, atol: float) -> SteadyState:
    """The procedure of the fast path on ``solve_ivp``, window by window, with its twin;
    ``capped`` says that ``n_settle`` is the cap of :func:`settle_periods`."""
    s = scenario
    T = 1.0 / s.system.f_rot
    N, M = s.settings.steps_per_period, s.settings.window_periods
    harm = s.system.harmonics
    twin = ab is not None and not ab.is_linear
    y = np.zeros(2 if ab is None else 4)
    yt = np.array([0.0, 0.0, s.settings.start_perturbation, 0.0])
    growth = 1.0

    def follow_twin(t_periods: NDArray, main: NDArray) -> None:
        """Advance the twin over the period boundaries ``t_periods`` beside ``main``."""
        nonlocal twin, yt, growth
        if not twin:
            return
        Yt = solve_reference(s, ab, t_periods, yt, solver, rtol, atol)
        yt = Yt[:, -1]
        for k in range(1, t_periods.size):
            sep = max(abs(main[0, k] - Yt[0, k]), abs(main[2, k] - Yt[2, k]))
            sep /= s.settings.start_perturbation
            growth = max(growth, sep)
            if sep > s.settings.sensitivity_limit or sep < MERGED:
                twin = False
                return

    t_settle = np.arange(n_settle + 1) * T
    Y = solve_reference(s, ab, t_settle, y, solver, rtol, atol)
    y = Y[:, -1]
    follow_twin(t_settle, Y)
    t0 = n_settle * T
    prev = np.full(harm.size, np.nan + 0j)
    change = change_prev = residual_first = np.inf
    for w in range(s.settings.max_windows):
        t = t0 + np.arange(M * N + 1) * (T / N)
        Y = solve_reference(s, ab, t, y, solver, rtol, atol)
        stroke = float(np.max(np.abs(Y[2] - Y[0]))) if ab is not None else float("nan")
        follow_twin(t[::N], Y[:, ::N])
        last = Y[:, (M - 1) * N:]
        X = np.fft.rfft(last[0, :-1])[harm] * (2.0 / N)
        # The shared rule reads four state variables; the primary alone has x2 = ẋ2 = 0.
        Y4 = last if ab is not None else np.vstack([last, np.zeros_like(last)])
        residual = return_residual(Y4)
        change_prev = change
        change = window_change(X, prev, s.settings.steady_rtol, s.settings.steady_atol)
        if w == 0:
            residual_first = residual
        prev = X
        verdict = window_status(w, change, change_prev, residual, residual_first,
                                  s.settings.periodic_tol, s.settings.max_windows)
        if verdict >= 0:
            if verdict == Status.OK and growth > s.settings.sensitivity_limit:
                verdict = Status.SENSITIVE
            verdict = _settling_capped(np.array([verdict]), np.array([capped]))[0]
            return SteadyState(amplitudes=np.abs(X), converged=verdict == Status.OK,
                               status=Status(int(verdict)), t_settle=n_settle * T,
                               windows=w + 1, stroke=stroke,
                               return_residual=float(residual), change=float(change),
                               growth=growth)
        y, t0 = Y[:, -1], t[-1]
    raise AssertionError("window_status decides at the last window")  # pragma: no cover


def steady_state_amplitudes(scenario: Scenario, absorber: str | Absorber | None, *,
                            method: IntegrationMethod = "fast", **kwargs) -> NDArray:
    """Amplitude of x1 (m) at each ``f_i`` in the periodic steady state.

    Shorthand for ``steady_state(scenario, absorber, method=method, **kwargs).amplitudes``;
    it warns (:class:`SteadyStateWarning`) when the steady state did not converge.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation and the steady-state settings.
    absorber : {"none", "linear", "nonlinear"} or Absorber or None
        Configuration of :func:`ndva_study.model.absorber_for`.
    method : {"fast", "reference"}
        As for :func:`steady_state`.
    **kwargs
        ``solver``, ``rtol`` and ``atol`` of :func:`steady_state`'s reference path.

    Returns
    -------
    numpy.ndarray, shape (n_harmonics,)
        The amplitudes (m).

    Raises
    ------
    SimulationError
        When the run diverged, met a non-positive stiffness or stayed under-resolved.

    Examples
    --------
    The BPF-tuned DVA's steady state is the exact frequency response
    (:func:`ndva_study.frf.linear_amplitudes`) at every harmonic, to 0.1 %:

    >>> import numpy as np
    >>> from ndva_study import linear_amplitudes, load_scenario, reference_scenario_path
    >>> s = load_scenario(reference_scenario_path())
    >>> A = steady_state_amplitudes(s, "linear")
    >>> bool(np.allclose(A, linear_amplitudes(s, "linear"), rtol=1e-3, atol=0.0))
    True
    """
    return steady_state(scenario, absorber, method=method, **kwargs).amplitudes


