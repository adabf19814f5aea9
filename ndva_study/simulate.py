"""Time histories of Eq. (10)–(11): a reference path and a fast batched path.

* ``method="reference"``: :func:`scipy.integrate.solve_ivp` (RK45 by default, the
  Dormand–Prince pair of MATLAB's ode45 that the paper used) on
  :func:`ndva_study.model.equations_of_motion`. Plain, adaptive, slow.
* ``method="fast"``: compiled fixed-step RK4 (numba) with ``dt = T / steps_per_period``,
  batched over many absorbers in one call and run in parallel over the cores.

Both start from rest, ``x1 = x2 = ẋ1 = ẋ2 = 0`` at ``t = 0``. The periodic steady state
built on them is :mod:`ndva_study.steady`'s.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ._kernels import OMEGA_DT_LIMIT
from ._kernels import record_batch as kernel_record_batch
from .checks import check_choice
from .errors import ScenarioError, SimulationError
from .model import Absorber, equations_of_motion, k_eff
from .portable import harmonic_sum
from .scenario import Scenario, absorber_for
from .status import Status

__all__ = [
    "MAX_REFINEMENTS",
    "IntegrationMethod",
    "TimeHistory",
    "absorber_rows",
    "candidate_params",
    "check_rows",
    "divergence_limit",
    "failure_message",
    "force_table",
    "random_candidates",
    "record_batch",
    "simulate",
    "solve_reference",
]

#: Times a fast run that was under-resolved or diverged is rerun with twice the steps per
#: period (here and in :func:`ndva_study.steady.steady_state_batch`).
MAX_REFINEMENTS = 2

#: How a response is integrated: ``"fast"`` compiled fixed-step RK4, ``"reference"``
#: :func:`scipy.integrate.solve_ivp` (here and in :func:`ndva_study.steady.steady_state`).
IntegrationMethod = Literal["fast", "reference"]


@dataclass(frozen=True, kw_only=True)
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
    zeta = max(scenario.system.zeta1, 1e-4)
    return 1e3 * float(np.sum(scenario.system.F0)) / (2.0 * zeta * scenario.system.k1)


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
        Absorber rows for :func:`ndva_study.steady.steady_state_batch` and
        :func:`record_batch`.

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


def check_rows(P: ArrayLike, has_absorber: bool = True) -> NDArray:
    """Absorber rows as a contiguous (n, 5) array, for the compiled kernels.

    A spring whose k_eff (Eq. (8)) turns non-positive is not malformed: its run reports
    ``Status.NEGATIVE_STIFFNESS`` when the stroke gets there. Without an absorber only the
    shape matters.

    Parameters
    ----------
    P : array_like, shape (n, 5)
        Absorber rows ``(m2, zeta2, a1, a3, a5)`` in kg, -, N/m, N/m³, N/m⁵.
    has_absorber : bool
        False: the primary alone, and P only gives the number of rows (each becomes a
        placeholder row the kernels ignore).

    Returns
    -------
    numpy.ndarray, shape (n, 5)
        The rows, C-contiguous floats.

    Raises
    ------
    ValueError
        For a wrong shape, a non-number, a non-finite entry, ``m2 <= 0`` or ``zeta2 < 0``,
        naming the row, the field and the value.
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
    m2 = rng.uniform(0.02, 0.1, n) * scenario.system.m1
    a1 = m2 * (2.0 * math.pi * scenario.system.BPF * rng.uniform(0.7, 1.3, n)) ** 2
    x_soft = rng.uniform(0.7e-3, 3e-3, n)
    depth = rng.uniform(0.2, 0.9, n)
    # k_eff(x*) = a1 + 1.5 a3 x*² once a5 puts the minimum at x*.
    a3 = -(1.0 - depth) * a1 / (1.5 * x_soft**2)
    a5 = -3.0 * a3 / (10.0 * x_soft**2)
    return np.column_stack([m2, np.full(n, scenario.ndva.zeta2), a1, a3, a5])


def absorber_rows(absorber: Absorber | None) -> tuple[NDArray, bool]:
    """One absorber as the kernels' row ``(m2, zeta2, a1, a3, a5)``, and whether there is one.

    Parameters
    ----------
    absorber : Absorber or None
        The absorber; None for the primary alone.

    Returns
    -------
    P : numpy.ndarray, shape (1, 5)
        Its row (kg, -, N/m, N/m³, N/m⁵); a placeholder the kernels ignore for None.
    has_absorber : bool
        False for None.
    """
    if absorber is None:
        return np.array([[1.0, 0.0, 1.0, 0.0, 0.0]]), False
    return np.array([absorber.kernel_row]), True


def force_table(scenario: Scenario, N: int) -> NDArray:
    """Eq. (9) on the half-step grid of one fundamental period: F(j dt / 2), j < 2N.

    The RK4 of the kernels with ``dt = T / N`` samples the excitation only there, so one
    table serves every period.

    Parameters
    ----------
    scenario : Scenario
        Supplies the force amplitudes ``F0`` (N) and the harmonic orders.
    N : int
        Steps per rotor period.

    Returns
    -------
    numpy.ndarray, shape (2 N,)
        The force (N) at ``t = j T / (2 N)``.
    """
    # Exact phases and a fixed order of summation: the same bits on every CPU (portable).
    return harmonic_sum(scenario.system.F0, scenario.system.harmonics, 2 * N)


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
        Duration (s), rounded to whole steps; default ``scenario.settings.t_end``.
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
        :class:`~ndva_study.status.Status` codes: ``OK``, ``DIVERGED``,
        ``NEGATIVE_STIFFNESS`` (k_eff <= 0), ``UNDER_RESOLVED`` (still, after refinement).

    Raises
    ------
    ValueError
        For malformed rows (wrong shape, non-finite, ``m2 <= 0`` or ``zeta2 < 0``).
    """
    P = check_rows(P, has_absorber)
    sy = scenario.system
    t_end = scenario.settings.t_end if t_end is None else float(t_end)
    n_steps = round(t_end / scenario.dt)
    N0 = scenario.settings.steps_per_period
    X1 = np.zeros((P.shape[0], n_steps + 1))
    X2 = np.zeros_like(X1)
    status = np.zeros(P.shape[0], dtype=np.int64)
    todo = np.arange(P.shape[0])
    for attempt in range(MAX_REFINEMENTS + 1):
        k = 2**attempt
        N = N0 * k
        dt = scenario.dt / k
        x1, x2, st = kernel_record_batch(
            sy.m1, sy.c1, sy.k1, np.ascontiguousarray(P[todo]),
            has_absorber, force_table(scenario, N), N, dt, n_steps * k,
            divergence_limit(scenario),
        )
        X1[todo], X2[todo], status[todo] = x1[:, ::k], x2[:, ::k], st
        if not has_absorber:
            break
        coarse = (st == Status.OK) & (_record_omega_dt(scenario, P[todo], x2 - x1, dt)
                                 > OMEGA_DT_LIMIT)
        if attempt == MAX_REFINEMENTS:
            status[todo[coarse]] = Status.UNDER_RESOLVED
            break
        again = (st == Status.DIVERGED) | coarse
        if not again.any():
            break
        todo = todo[again]
    return np.arange(n_steps + 1) * scenario.dt, X1, X2, status


def _record_omega_dt(scenario: Scenario, P: NDArray, x_rel: NDArray, dt: float) -> NDArray:
    """Largest ω dt over a record: the fastest linearised mode at the stiffest stroke seen."""
    m2, a1, a3, a5 = P[:, 0:1], P[:, 2:3], P[:, 3:4], P[:, 4:5]
    ke = np.max(k_eff(x_rel, a1, a3, a5), axis=1)
    sy = scenario.system
    w2 = np.maximum(ke, 0.0) * (1.0 / sy.m1 + 1.0 / m2[:, 0]) + sy.k1 / sy.m1
    return np.sqrt(w2) * dt


def simulate(scenario: Scenario, absorber: str | Absorber | None = "nonlinear", *,
             t_end: float | None = None, method: IntegrationMethod = "fast",
             solver: str = "RK45",
             rtol: float = 1e-8, atol: float = 1e-13) -> TimeHistory:
    """Time history of one configuration, from rest, sampled every ``scenario.dt``.

    Parameters
    ----------
    scenario : Scenario
    absorber : {"none", "linear", "nonlinear"} or Absorber
        Configuration of :func:`ndva_study.model.absorber_for`.
    t_end : float, optional
        Duration (s); default ``scenario.settings.t_end``.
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
    check_choice(method, "method", IntegrationMethod)
    ab = absorber_for(scenario, absorber)
    t_end = scenario.settings.t_end if t_end is None else float(t_end)
    if not (math.isfinite(t_end) and t_end > 0):
        raise ScenarioError(f"t_end: expected a positive duration (s), got {t_end!r}")
    if method == "fast":
        P, has = absorber_rows(ab)
        t, X1, X2, status = record_batch(scenario, P, t_end, has_absorber=has)
        if status[0] != Status.OK:
            raise SimulationError(failure_message(scenario, ab, Status(int(status[0])).label))
        return TimeHistory(t=t, x1=X1[0], x2=X2[0] if has else None)
    n = round(t_end / scenario.dt)
    t = np.arange(n + 1) * scenario.dt
    y = solve_reference(scenario, ab, t, None, solver, rtol, atol)
    return TimeHistory(t=t, x1=y[0], x2=y[2] if ab is not None else None)


def solve_reference(scenario: Scenario, absorber: Absorber | None, t_eval: NDArray,
                    y0: NDArray | None, solver: str, rtol: float, atol: float) -> NDArray:
    """Reference path: ``solve_ivp`` of Eq. (10)–(11) from ``t_eval[0]`` to ``t_eval[-1]``.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary and the excitation.
    absorber : Absorber or None
        The absorber; None for the primary alone.
    t_eval : numpy.ndarray, shape (n,)
        Times (s) at which the states are returned, increasing.
    y0 : numpy.ndarray or None
        State at ``t_eval[0]``: ``(x1, ẋ1, x2, ẋ2)`` (m, m/s), or ``(x1, ẋ1)`` for the
        primary alone; None starts from rest.
    solver : str
        ``solve_ivp`` method (RK45, the paper's ode45; DOP853 for the tests).
    rtol, atol : float
        ``solve_ivp`` relative (-) and absolute (m, m/s) tolerances.

    Returns
    -------
    numpy.ndarray, shape (4, n) or (2, n)
        The states at ``t_eval`` (m, m/s).

    Raises
    ------
    SimulationError
        If ``solve_ivp`` fails, or the response leaves :func:`divergence_limit`.
    """
    # Imported here: the fast path, which most processes run alone, needs no scipy.integrate.
    from scipy.integrate import solve_ivp

    ndof = 1 if absorber is None else 2
    y0 = np.zeros(2 * ndof) if y0 is None else y0
    sol = solve_ivp(equations_of_motion(scenario.system, absorber), (t_eval[0], t_eval[-1]), y0,
                    method=solver, t_eval=t_eval, rtol=rtol, atol=atol)
    y = sol.y
    limit = divergence_limit(scenario)
    if not sol.success or not np.all(np.isfinite(y)) or np.max(np.abs(y[::2])) > limit:
        raise SimulationError(failure_message(scenario, absorber, sol.message))
    return y


def failure_message(scenario: Scenario, absorber: Absorber | None, why: str) -> str:
    """The message of a :class:`~ndva_study.errors.SimulationError`: what ran, why it failed.

    Parameters
    ----------
    scenario : Scenario
        The scenario run (its name and divergence limit are quoted).
    absorber : Absorber or None
        The absorber run (its parameters are quoted); None for the primary alone.
    why : str
        What went wrong, e.g. a status label.

    Returns
    -------
    str
        The message.
    """
    desc = "primary alone" if absorber is None else (
        f"m2={absorber.m2:.6g} kg, zeta2={absorber.zeta2:.6g}, a1={absorber.a1:.6g} N/m, "
        f"a3={absorber.a3:.6g} N/m^3, a5={absorber.a5:.6g} N/m^5"
    )
    return (f"simulation of scenario {scenario.name!r} ({desc}) failed: {why}; expected a "
            f"bounded response (|x| < {divergence_limit(scenario):.3g} m)")
