"""Periodic steady states of Eq. (10)–(11) by shooting, with their Floquet stability.

Under the harmonic forcing of Eq. (9) every ``f_i`` is a whole multiple of the rotor
frequency, so a periodic steady state repeats after one fundamental period
``T = 1 / f_rot``. :func:`solve_periodic` finds it directly: Newton's method on the
initial state ``y0 = (x1, ẋ1, x2, ẋ2)(0)`` such that the one-period flow returns to it,
``y(T; y0) = y0``. The flow is the same compiled fixed-step RK4 as the fast time
integrator (:mod:`ndva_study._kernels`), advanced together with its 4×4 variational
equations (:mod:`ndva_study.periodic._kernels`), so each Newton step costs one period of
integration and the Jacobian ``Φ(T) - I`` is exact for the discrete map.

``Φ(T)`` is the monodromy matrix: its eigenvalues are the Floquet multipliers, and the
periodic solution is asymptotically stable when all lie inside the unit circle. A real
multiplier leaving through +1 marks a fold (turning point: jump, hysteresis), through -1 a
period doubling, a complex pair a Neimark–Sacker (quasi-periodic) bifurcation.

Unlike time integration, Newton converges to unstable solutions as readily as to stable
ones, which is what :func:`ndva_study.periodic.coexisting.find_coexisting` uses.
:func:`diagnose` gathers the evidence on one design's periodicity.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._kernels import OMEGA_DT_LIMIT
from ..checks import check_choice, check_count
from ..frf import receptance_2dof
from ..model import Absorber
from ..portable import solve
from ..scenario import Scenario
from ..status import Status
from ._kernels import orbit as kernel_orbit
from ._system import (
    Shot,
    System,
    build_system,
    checked_state,
    checked_steps,
    omega_dt,
    settle,
    shoot,
    shooting_absorber,
)

__all__ = [
    "Diagnosis",
    "Guess",
    "PeriodicSolution",
    "diagnose",
    "linear_guess",
    "monodromy",
    "periodic_orbit",
    "solve_periodic",
]

_MAX_REFINEMENT = 16  # largest step count, in units of the scenario's

#: Where Newton starts without a ``y0``: ``"rest"`` the state reached from rest by the
#: steady-state settling, ``"linear"`` the linear system's exact orbit (:func:`linear_guess`).
Guess = Literal["rest", "linear"]


_LINE_SEARCH_HALVINGS = 12


@dataclass(frozen=True, kw_only=True)
class PeriodicSolution:
    """A T-periodic response of Eq. (10)–(11), T = 1 / f_rot.

    Attributes
    ----------
    y0 : ndarray, shape (4,)
        State ``(x1, ẋ1, x2, ẋ2)`` at ``t = 0`` (m, m/s), in the phase of Eq. (9).
    amplitudes : ndarray
        x1 amplitude (m) at each excitation frequency ``f_i``.
    stroke : float
        Largest ``|x2 - x1|`` (m) over the period (as :class:`~ndva_study.SteadyState`).
    stroke_amplitudes : ndarray
        ``x2 - x1`` amplitude (m) at each ``f_i``.
    floquet : ndarray of complex, shape (4,)
        Floquet multipliers (eigenvalues of the monodromy matrix), largest modulus first.
    stable : bool
        Converged and every ``|λ| < 1``.
    residual : float
        ``|y(T; y0) - y0|``, positions and velocities each scaled by their largest value
        over the orbit (-).
    iterations : int
        Newton iterations used (summed over step refinements).
    converged : bool
        Whether ``residual`` reached the tolerance.
    period : float
        T (s).
    steps_per_period : int
        RK4 steps per period of the final solve.
    message : str
        How the solve ended, in words.

    Notes
    -----
    From :func:`solve_harmonic_balance`, ``residual`` is the largest force-balance
    residual relative to the largest ``F0``, ``iterations`` counts residual evaluations,
    and ``steps_per_period`` is the RK4 step count of the shot that gives the multipliers.
    """

    y0: NDArray
    amplitudes: NDArray
    stroke: float
    stroke_amplitudes: NDArray
    floquet: NDArray
    stable: bool
    residual: float
    iterations: int
    converged: bool
    period: float
    steps_per_period: int
    message: str

    @property
    def max_multiplier(self) -> float:
        """Largest Floquet multiplier modulus ``max |λ|`` (-)."""
        return float(np.max(np.abs(self.floquet)))

    @property
    def fitness(self) -> float:
        """Eq. (12)–(13) with equal weights: the mean x1 amplitude over the ``f_i`` (m)."""
        return float(np.mean(self.amplitudes))

    @property
    def instability(self) -> str:
        """How the leading multiplier leaves the unit circle.

        ``"none"`` (stable), ``"fold"`` (real, > 1: a saddle, as on the middle segment
        of an S-shaped branch past a fold), ``"flip"`` (real, < -1: period doubling),
        ``"Neimark-Sacker"`` (complex pair: quasi-periodic motion), or ``"unknown"`` (no
        finite multipliers).
        """
        if not np.all(np.isfinite(self.floquet)):
            return "unknown"
        lam = self.floquet[np.argmax(np.abs(self.floquet))]
        if abs(lam) < 1.0:
            return "none"
        if abs(lam.imag) > 1e-9 * abs(lam):
            return "Neimark-Sacker"
        return "fold" if lam.real > 0 else "flip"

    @classmethod
    def from_shot(cls, system: System, y0: NDArray, shot: Shot, residual: float,
                  iterations: int, message: str, converged: bool) -> PeriodicSolution:
        """The solution that starts at ``y0``, measured on its last shot.

        Parameters
        ----------
        system : ndva_study.periodic._system.System
            The map the shot ran on (its steps per period, harmonics and period).
        y0 : ndarray, shape (4,)
            State ``(x1, ẋ1, x2, ẋ2)`` at ``t = 0`` (m, m/s).
        shot : Shot
            One period from ``y0``: the multipliers, amplitudes and stroke are read here.
        residual : float
            The scaled residual reached (-).
        iterations : int
            Newton iterations (or residual evaluations) used.
        message : str
            How the solve ended.
        converged : bool
            Whether the solve converged; false as well when the shot left every bounded
            response.

        Returns
        -------
        PeriodicSolution
        """
        Phi, X1, XR, stroke, ok = shot.monodromy, shot.X1, shot.XR, shot.stroke, shot.ok
        N = system.N
        converged = bool(ok and converged)
        if ok and np.all(np.isfinite(Phi)):
            lam = np.linalg.eigvals(Phi)
            lam = lam[np.argsort(-np.abs(lam), kind="stable")]
        else:
            lam = np.full(4, np.nan + 0j)
        amps = 2.0 * np.abs(X1) / N if ok else np.full(system.harm.size, np.nan)
        samps = 2.0 * np.abs(XR) / N if ok else np.full(system.harm.size, np.nan)
        stable = bool(converged and np.all(np.abs(lam) < 1.0))
        return cls(y0=y0.copy(), amplitudes=amps, stroke=float(stroke) if ok else math.nan,
                   stroke_amplitudes=samps, floquet=lam, stable=stable,
                   residual=float(residual), iterations=int(iterations), converged=converged,
                   period=system.period, steps_per_period=N, message=message)


def linear_guess(scenario: Scenario, absorber: str | Absorber | None = "nonlinear") -> NDArray:
    """State at ``t = 0`` of the exact periodic response of the linearised system.

    The absorber spring is replaced by its small-stroke stiffness ``a1`` and damper
    ``2 ζ sqrt(m2 a1)`` (Eq. (7) at x_rel = 0); each harmonic of Eq. (9) then has the
    complex 2-DOF response of :func:`ndva_study.frf.receptance_2dof`, and
    ``x_j(t) = Re Σ F0_i X_j(ω_i) e^{i ω_i t}``. For the linear DVA this is the exact
    periodic solution; for the NDVA a starting guess.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation and the rotor frequency.
    absorber : {"linear", "nonlinear"} or Absorber
        Configuration of :func:`ndva_study.model.absorber_for`; ``"none"`` is refused.

    Returns
    -------
    ndarray, shape (4,)
        ``(x1, ẋ1, x2, ẋ2)`` at ``t = 0`` (m, m/s).

    Raises
    ------
    ValueError
        For an absorber of ``"none"``.
    """
    ab = shooting_absorber(scenario, absorber)
    s = scenario
    w = 2.0 * np.pi * s.system.f
    c2 = 2.0 * ab.zeta2 * math.sqrt(ab.m2 * ab.a1)
    X1 = s.system.F0 * receptance_2dof(w, s.system.m1, s.system.k1, s.system.c1, ab.m2, ab.a1, c2)
    z2 = ab.a1 + 1j * c2 * w
    X2 = X1 * z2 / (z2 - ab.m2 * w**2)
    return np.array([X1.real.sum(), (1j * w * X1).real.sum(), X2.real.sum(),
                     (1j * w * X2).real.sum()])


def _scaled_residual(r: NDArray, ymax: NDArray) -> float:
    sx = max(ymax[0], ymax[2], 1e-300)
    sv = max(ymax[1], ymax[3], 1e-300)
    return float(max(abs(r[0]) / sx, abs(r[2]) / sx, abs(r[1]) / sv, abs(r[3]) / sv))


def _newton(sys: System, y: NDArray, tol: float, max_iter: int):
    """Damped Newton on ``y(T; y0) - y0 = 0``; returns (y0, shot, residual, its, message)."""
    shot = shoot(sys, y)
    if not shot.ok:
        return y, shot, math.inf, 0, (
            f"the orbit from the starting state left |x| < {sys.xmax:.3g} m within one period")
    res = _scaled_residual(shot.yT - y, shot.ymax)
    for it in range(1, max_iter + 1):
        if res <= tol:
            return y, shot, res, it - 1, "converged"
        yT, Phi = shot.yT, shot.monodromy
        A = Phi - np.eye(4)
        try:
            step = solve(A, y - yT)  # not LAPACK: its last bits follow the CPU
        except np.linalg.LinAlgError:
            step = np.linalg.lstsq(A, y - yT, rcond=None)[0]
        alpha = 1.0
        for _ in range(_LINE_SEARCH_HALVINGS):
            trial = y + alpha * step
            s = shoot(sys, trial)
            if s.ok:
                r = _scaled_residual(s.yT - trial, s.ymax)
                if r < (1.0 - 1e-4 * alpha) * res or r <= tol:
                    y, shot, res = trial, s, r
                    break
            alpha *= 0.5
        else:
            return y, shot, res, it, (
                f"line search failed at iteration {it} (residual {res:.3g}): no step along "
                f"the Newton direction reduces the residual")
    if res <= tol:
        return y, shot, res, max_iter, "converged"
    return y, shot, res, max_iter, (
        f"not converged after max_iter={max_iter} iterations (residual {res:.3g} > tol "
        f"{tol:.3g})")


@dataclass(frozen=True, kw_only=True)
class Diagnosis:
    """Why a design's response from rest is, or is not, a T-periodic steady state.

    Attributes
    ----------
    status : Status
        Status of the fast steady state (:func:`ndva_study.steady.steady_state`).
    return_residual, growth : float
        Its return residual and twin-run growth (-), as in
        :class:`~ndva_study.steady.SteadyState`.
    multiplier : complex
        Leading Floquet multiplier (-) of the T-periodic orbit Newton finds from the state
        reached from rest (:func:`solve_periodic`); NaN if Newton fails.
    instability : str
        Its kind (:attr:`PeriodicSolution.instability`); ``"unknown"`` if Newton fails.
    line_per_rev : float
        Order (per rev) of the largest x1 line between the rotor harmonics
        (:func:`ndva_study.spectrum.subharmonic_amplitudes`, half-integer orders).
    line_x1 : float
        Its x1 amplitude (m).
    line_stroke : float
        The stroke amplitude (m) at that order.
    """

    status: Status
    return_residual: float
    growth: float
    multiplier: complex
    instability: str
    line_per_rev: float
    line_x1: float
    line_stroke: float


def diagnose(scenario: Scenario, absorber: str | Absorber, *, periods: int = 64) -> Diagnosis:
    """The evidence on one design's periodicity, in one call (see :class:`Diagnosis`).

    Parameters
    ----------
    scenario : Scenario
    absorber : {"linear", "nonlinear"} or Absorber
    periods : int
        Rotor periods after the transient over which the lines between the harmonics are
        measured (even).
    """
    import warnings

    from ..errors import SteadyStateWarning
    from ..spectrum import subharmonic_amplitudes
    from ..steady import steady_state

    ab = shooting_absorber(scenario, absorber)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SteadyStateWarning)
        st = steady_state(scenario, ab)
    sol = solve_periodic(scenario, ab)
    lam = complex(sol.floquet[0]) if sol.converged else complex(np.nan)
    lines = subharmonic_amplitudes(scenario, ab, order=2, periods=periods)
    top = lines.loc[lines.x1.idxmax()]
    return Diagnosis(status=st.status, return_residual=st.return_residual, growth=st.growth,
                     multiplier=lam,
                     instability=sol.instability if sol.converged else "unknown",
                     line_per_rev=float(top.per_rev), line_x1=float(top.x1),
                     line_stroke=float(top.stroke))


def solve_periodic(scenario: Scenario, absorber: str | Absorber | None = "nonlinear",
                   y0: ArrayLike | None = None, *, guess: Guess = "rest",
                   steps_per_period: int | None = None, tol: float = 1e-10,
                   max_iter: int = 40) -> PeriodicSolution:
    """The T-periodic response of Eq. (10)–(11) under Eq. (9), by shooting.

    Newton's method on ``y0`` for ``y(T; y0) = y0`` with the exact Jacobian
    ``Φ(T) - I`` from the variational equations, and a backtracking line search. When the
    stiffest linearised mode met on the converged orbit is under-resolved (``ω dt > 0.35``,
    the limit of the fast time integrator) the step count is multiplied by a power of two
    and Newton resumes, up to 16 times ``scenario.settings.steps_per_period``; beyond that the
    solution is reported as not converged (RK4 with too large a step has spurious
    periodic orbits).

    Parameters
    ----------
    scenario : Scenario
    absorber : {"linear", "nonlinear"} or Absorber
    y0 : array_like, shape (4,), optional
        Starting state ``(x1, ẋ1, x2, ẋ2)`` at ``t = 0`` (m, m/s). Default from ``guess``.
    guess : {"rest", "linear"}
        Without ``y0``: ``"rest"`` integrates from rest through the transient of
        :func:`ndva_study.steady.settle_periods`, as :func:`ndva_study.steady_state`
        does, so Newton finishes on the attractor the time integration reaches (where
        several coexist, that one); ``"linear"`` starts from the exact periodic response
        of the linearised system (:func:`linear_guess`): no transient to integrate, but
        for a strongly nonlinear response Newton may converge elsewhere or not at all.
    steps_per_period : int, optional
        RK4 steps per period (default ``scenario.settings.steps_per_period``).
    tol : float
        Tolerance on the scaled residual (see :attr:`PeriodicSolution.residual`).
    max_iter : int
        Newton iterations per step count.

    Returns
    -------
    PeriodicSolution
        ``converged`` False (with ``message`` saying why) when Newton fails; no exception
        is raised for a non-converging solve.

    Raises
    ------
    ValueError
        For an absorber of ``"none"``, a malformed ``y0``, ``tol``, ``max_iter``,
        ``steps_per_period`` or ``guess``.
    """
    ab = shooting_absorber(scenario, absorber)
    N = checked_steps(scenario, steps_per_period)
    if not (isinstance(tol, float | int) and math.isfinite(tol) and tol > 0):
        raise ValueError(f"tol: expected a positive number, got {tol!r}")
    check_count(max_iter, "max_iter")
    check_choice(guess, "guess", Guess)
    sys = build_system(scenario, ab, N)
    if y0 is not None:
        y = checked_state(y0)
    elif guess == "linear":
        y = linear_guess(scenario, ab)
    else:
        y = settle(scenario, sys, np.zeros(4))
    total = 0
    resolved = True
    while True:
        y, shot, res, its, msg = _newton(sys, y, tol, max_iter)
        total += its
        if res > tol or not shot.ok:
            break
        wdt = omega_dt(sys, shot.ke_max)
        if wdt <= OMEGA_DT_LIMIT:
            break
        # RK4 admits spurious periodic orbits when the stiffest mode is under-resolved
        # (the x^5 term stiffens without bound), so refine or reject, never accept.
        grow = 2 ** math.ceil(math.log2(wdt / OMEGA_DT_LIMIT))
        if sys.N * grow > _MAX_REFINEMENT * N:
            msg = (f"under-resolved: omega*dt = {wdt:.3g} > {OMEGA_DT_LIMIT} at {sys.N} steps "
                   f"per period (stroke {shot.stroke:.3g} m, k_eff up to {shot.ke_max:.3g} N/m); "
                   f"more than {_MAX_REFINEMENT * N} steps would be needed")
            resolved = False
            break
        sys = build_system(scenario, ab, sys.N * grow)
    return PeriodicSolution.from_shot(sys, y, shot, res, total, msg,
                                      resolved and res <= tol)


def monodromy(scenario: Scenario, absorber: str | Absorber | None, y0: ArrayLike, *,
              steps_per_period: int | None = None) -> tuple[NDArray, NDArray]:
    """One period from ``y0``: the end state ``y(T)`` and the monodromy matrix ``∂y(T)/∂y0``.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation and the rotor frequency.
    absorber : {"linear", "nonlinear"} or Absorber
        Configuration of :func:`ndva_study.model.absorber_for`; ``"none"`` is refused.
    y0 : array_like, shape (4,)
        State ``(x1, ẋ1, x2, ẋ2)`` at ``t = 0`` (m, m/s).
    steps_per_period : int, optional
        RK4 steps per period (default ``scenario.settings.steps_per_period``), at least
        :func:`~ndva_study.scenario.min_steps_per_period`.

    Returns
    -------
    yT : ndarray, shape (4,)
        The state after one period (m, m/s).
    Phi : ndarray, shape (4, 4)
        The monodromy matrix of the RK4 map.

    Raises
    ------
    ValueError
        For an absorber of ``"none"``, a malformed ``y0`` or a bad ``steps_per_period``.
    """
    ab = shooting_absorber(scenario, absorber)
    sys = build_system(scenario, ab, checked_steps(scenario, steps_per_period))
    shot = shoot(sys, checked_state(y0))
    return shot.yT, np.ascontiguousarray(shot.monodromy)


def periodic_orbit(scenario: Scenario, absorber: str | Absorber | None,
                   solution: PeriodicSolution | ArrayLike, *,
                   steps_per_period: int | None = None) -> tuple[NDArray, NDArray]:
    """One period of the orbit from a solution (or a state): ``t`` (N+1,) and ``y`` (N+1, 4).

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation and the rotor frequency.
    absorber : {"linear", "nonlinear"} or Absorber
        Configuration of :func:`ndva_study.model.absorber_for`; ``"none"`` is refused.
    solution : PeriodicSolution or array_like, shape (4,)
        A solution, whose ``y0`` and step count are used, or a state ``(x1, ẋ1, x2, ẋ2)``
        at ``t = 0`` (m, m/s).
    steps_per_period : int, optional
        RK4 steps per period for a state (default ``scenario.settings.steps_per_period``); ignored
        for a :class:`PeriodicSolution`.

    Returns
    -------
    t : ndarray, shape (N + 1,)
        Times over one period (s), from 0 to T.
    y : ndarray, shape (N + 1, 4)
        States ``(x1, ẋ1, x2, ẋ2)`` (m, m/s).

    Raises
    ------
    ValueError
        For an absorber of ``"none"``, a malformed state or a bad ``steps_per_period``.
    """
    ab = shooting_absorber(scenario, absorber)
    if isinstance(solution, PeriodicSolution):
        y0, N = solution.y0, solution.steps_per_period
    else:
        y0, N = checked_state(solution, "solution"), checked_steps(scenario, steps_per_period)
    sys = build_system(scenario, ab, N)
    Y = kernel_orbit(*sys.args(), np.ascontiguousarray(y0))
    return np.arange(N + 1) * sys.dt, Y
