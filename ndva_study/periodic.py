"""True periodic steady states of Eq. (10)–(11) by shooting, with Floquet stability.

Under the 11-harmonic forcing of Eq. (9) every ``f_i`` is a whole multiple of the rotor
frequency, so a periodic steady state repeats after one fundamental period
``T = 1 / f_rot``. :func:`solve_periodic` finds it directly: Newton's method on the
initial state ``y0 = (x1, ẋ1, x2, ẋ2)(0)`` such that the one-period flow returns to it,
``y(T; y0) = y0``. The flow is the same compiled fixed-step RK4 as the fast time
integrator (:mod:`ndva_study._kernels`), advanced together with its 4×4 variational
equations, so each Newton step costs one period of integration and the Jacobian
``Φ(T) - I`` is exact for the discrete map (no finite differences).

``Φ(T)`` is the monodromy matrix: its eigenvalues are the Floquet multipliers, and the
periodic solution is asymptotically stable when all lie inside the unit circle. A real
multiplier leaving through +1 marks a fold (turning point: jump, hysteresis), through -1 a
period doubling, a complex pair a Neimark–Sacker (quasi-periodic) bifurcation.

Unlike time integration, Newton converges to unstable solutions as readily as to stable
ones, which is what :func:`find_coexisting` uses; :func:`continuation` sweeps the rotor
speed up and down as a physical run-up and run-down would, reporting jumps;
:func:`branch` traces a whole branch through its folds (pseudo-arclength), unstable
segments included. :func:`solve_harmonic_balance` is an independent frequency-domain route
(harmonic balance with alternating frequency–time), with no time stepping at all.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal, NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import root

from . import _periodic_kernels as PK
from ._kernels import OMEGA_DT_LIMIT
from .frf import receptance_2dof
from .model import Absorber, absorber_for
from .scenario import Scenario, min_steps_per_period
from .simulate import _force_table, divergence_limit, settle_periods

__all__ = [
    "Branch",
    "Coexisting",
    "Diagnosis",
    "PeriodicSolution",
    "branch",
    "continuation",
    "diagnose",
    "find_coexisting",
    "hysteresis",
    "linear_guess",
    "monodromy",
    "periodic_orbit",
    "solve_harmonic_balance",
    "solve_periodic",
]

_MAX_REFINEMENT = 16  # largest step count, in units of the scenario's
_LINE_SEARCH_HALVINGS = 12
_SUSPECT_ITERATIONS = 8


@dataclass(frozen=True)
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


@dataclass(frozen=True)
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


@dataclass(frozen=True)
class _System:
    """Everything the kernels need for one scenario, absorber and step count."""

    m1: float
    c1: float
    k1: float
    ab: Absorber
    Fh: NDArray
    N: int
    dt: float
    harm: NDArray
    xmax: float
    period: float
    cos_t: NDArray
    sin_t: NDArray

    def args(self) -> tuple:
        a = self.ab
        return (self.m1, self.c1, self.k1, a.m2, a.zeta2, a.a1, a.a3, a.a5, self.Fh, self.N,
                self.dt)


def _absorber(scenario: Scenario, absorber: str | Absorber | None) -> Absorber:
    ab = absorber_for(scenario, absorber)
    if ab is None:
        raise ValueError(
            "absorber: 'none' has no absorber state to shoot on; the primary alone is linear, "
            "use ndva_study.frf.linear_amplitudes; expected 'linear', 'nonlinear' or an Absorber"
        )
    return ab


def _system(scenario: Scenario, ab: Absorber, N: int) -> _System:
    period = 1.0 / scenario.f_rot
    phase = 2.0 * np.pi * np.arange(N) / N
    return _System(scenario.m1, scenario.c1, scenario.k1, ab, _force_table(scenario, N), N,
                   period / N, np.ascontiguousarray(scenario.harmonics),
                   divergence_limit(scenario), period, np.cos(phase), np.sin(phase))


def _steps(scenario: Scenario, steps_per_period: int | None) -> int:
    if steps_per_period is None:
        return scenario.steps_per_period
    need = min_steps_per_period(scenario)
    if (isinstance(steps_per_period, bool) or not isinstance(steps_per_period, int | np.integer)
            or steps_per_period < need):
        raise ValueError(
            f"steps_per_period: expected a whole number >= {need} (omega*dt <= "
            f"{OMEGA_DT_LIMIT} on the highest harmonic and the linear modes), got "
            f"{steps_per_period!r}"
        )
    return int(steps_per_period)


def _state(y0: ArrayLike, name: str = "y0") -> NDArray:
    y = np.asarray(y0, dtype=float)
    if y.shape != (4,) or not np.all(np.isfinite(y)):
        raise ValueError(
            f"{name}: expected 4 finite numbers (x1 m, dx1/dt m/s, x2 m, dx2/dt m/s), got "
            f"{np.asarray(y0).tolist()!r}"
        )
    return np.ascontiguousarray(y)


def linear_guess(scenario: Scenario, absorber: str | Absorber | None = "nonlinear") -> NDArray:
    """State at ``t = 0`` of the exact periodic response of the linearised system.

    The absorber spring is replaced by its small-stroke stiffness ``a1`` and damper
    ``2 ζ sqrt(m2 a1)`` (Eq. (7) at x_rel = 0); each harmonic of Eq. (9) then has the
    complex 2-DOF response of :func:`ndva_study.frf.receptance_2dof`, and
    ``x_j(t) = Re Σ F0_i X_j(ω_i) e^{i ω_i t}``. For the linear DVA this is the exact
    periodic solution; for the NDVA a starting guess.

    Returns
    -------
    ndarray, shape (4,)
        ``(x1, ẋ1, x2, ẋ2)`` at ``t = 0`` (m, m/s).
    """
    ab = _absorber(scenario, absorber)
    s = scenario
    w = 2.0 * np.pi * s.f
    c2 = 2.0 * ab.zeta2 * math.sqrt(ab.m2 * ab.a1)
    X1 = s.F0 * receptance_2dof(w, s.m1, s.k1, s.c1, ab.m2, ab.a1, c2)
    z2 = ab.a1 + 1j * c2 * w
    X2 = X1 * z2 / (z2 - ab.m2 * w**2)
    return np.array([X1.real.sum(), (1j * w * X1).real.sum(), X2.real.sum(),
                     (1j * w * X2).real.sum()])


def _shoot(sys: _System, y0: NDArray):
    return PK.shoot(*sys.args(), y0, sys.harm, sys.cos_t, sys.sin_t, sys.xmax)


def _scaled_residual(r: NDArray, ymax: NDArray) -> float:
    sx = max(ymax[0], ymax[2], 1e-300)
    sv = max(ymax[1], ymax[3], 1e-300)
    return float(max(abs(r[0]) / sx, abs(r[2]) / sx, abs(r[1]) / sv, abs(r[3]) / sv))


def _newton(sys: _System, y: NDArray, tol: float, max_iter: int):
    """Damped Newton on ``y(T; y0) - y0 = 0``; returns (y0, shot, residual, its, message)."""
    shot = _shoot(sys, y)
    if not shot[-1]:
        return y, shot, math.inf, 0, (
            f"the orbit from the starting state left |x| < {sys.xmax:.3g} m within one period")
    res = _scaled_residual(shot[0] - y, shot[4])
    for it in range(1, max_iter + 1):
        if res <= tol:
            return y, shot, res, it - 1, "converged"
        yT, Phi = shot[0], shot[1][:, :4]
        A = Phi - np.eye(4)
        try:
            step = np.linalg.solve(A, y - yT)
        except np.linalg.LinAlgError:
            step = np.linalg.lstsq(A, y - yT, rcond=None)[0]
        alpha = 1.0
        for _ in range(_LINE_SEARCH_HALVINGS):
            trial = y + alpha * step
            s = _shoot(sys, trial)
            if s[-1]:
                r = _scaled_residual(s[0] - trial, s[4])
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


def _omega_dt(sys: _System, ke_max: float) -> float:
    """Largest linearised angular frequency times dt (bound, as in the fast integrator)."""
    ab = sys.ab
    w2 = ke_max * (1.0 / sys.m1 + 1.0 / ab.m2) + sys.k1 / sys.m1
    return math.sqrt(w2) * sys.dt


class Diagnosis(NamedTuple):
    """Why a design's response from rest is, or is not, a T-periodic steady state.

    ``status``, ``return_residual`` and ``growth`` come from the fast steady state
    (:func:`ndva_study.steady_state`); ``multiplier`` is the leading Floquet multiplier of
    the T-periodic orbit Newton finds from the state reached from rest
    (:func:`solve_periodic`; NaN if Newton fails) and ``instability`` its kind;
    ``line_per_rev`` and ``line_x1`` (m) the largest x1 line between the rotor harmonics
    (:func:`ndva_study.spectrum.subharmonic_amplitudes`, half-integer orders) and
    ``line_stroke`` (m) the stroke at that order.
    """

    status: str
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

    from .spectrum import SteadyStateWarning, steady_state, subharmonic_amplitudes

    ab = _absorber(scenario, absorber)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", SteadyStateWarning)
        st = steady_state(scenario, ab)
    sol = solve_periodic(scenario, ab)
    lam = complex(sol.floquet[0]) if sol.converged else complex(np.nan)
    lines = subharmonic_amplitudes(scenario, ab, order=2, periods=periods)
    top = lines.loc[lines.x1.idxmax()]
    return Diagnosis(st.status, st.return_residual, st.growth, lam,
                     sol.instability if sol.converged else "unknown", float(top.per_rev),
                     float(top.x1), float(top.stroke))


def _solution(sys: _System, y: NDArray, shot, res: float, its: int, message: str,
              converged: bool) -> PeriodicSolution:
    _, Phi, X1, XR, _, stroke, _, ok = shot
    Phi = Phi[:, :4]
    N = sys.N
    converged = bool(ok and converged)
    if ok and np.all(np.isfinite(Phi)):
        lam = np.linalg.eigvals(Phi)
        lam = lam[np.argsort(-np.abs(lam), kind="stable")]
    else:
        lam = np.full(4, np.nan + 0j)
    amps = 2.0 * np.abs(X1) / N if ok else np.full(sys.harm.size, np.nan)
    samps = 2.0 * np.abs(XR) / N if ok else np.full(sys.harm.size, np.nan)
    stable = bool(converged and np.all(np.abs(lam) < 1.0))
    return PeriodicSolution(y.copy(), amps, float(stroke) if ok else math.nan, samps, lam,
                            stable, float(res), int(its), converged, sys.period, N, message)


def solve_periodic(scenario: Scenario, absorber: str | Absorber | None = "nonlinear",
                   y0: ArrayLike | None = None, *, guess: Literal["rest", "linear"] = "rest",
                   steps_per_period: int | None = None, tol: float = 1e-10,
                   max_iter: int = 40) -> PeriodicSolution:
    """The T-periodic response of Eq. (10)–(11) under Eq. (9), by shooting.

    Newton's method on ``y0`` for ``y(T; y0) = y0`` with the exact Jacobian
    ``Φ(T) - I`` from the variational equations, and a backtracking line search. When the
    stiffest linearised mode met on the converged orbit is under-resolved (``ω dt > 0.35``,
    the limit of the fast time integrator) the step count is multiplied by a power of two
    and Newton resumes, up to 16 times ``scenario.steps_per_period``; beyond that the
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
        :func:`ndva_study.simulate.settle_periods`, as :func:`ndva_study.steady_state`
        does, so Newton finishes on the attractor the time integration reaches (where
        several coexist, that one); ``"linear"`` starts from the exact periodic response
        of the linearised system (:func:`linear_guess`): no transient to integrate, but
        for a strongly nonlinear response Newton may converge elsewhere or not at all.
    steps_per_period : int, optional
        RK4 steps per period (default ``scenario.steps_per_period``).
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
    ab = _absorber(scenario, absorber)
    N = _steps(scenario, steps_per_period)
    if not (isinstance(tol, float | int) and math.isfinite(tol) and tol > 0):
        raise ValueError(f"tol: expected a positive number, got {tol!r}")
    if isinstance(max_iter, bool) or not isinstance(max_iter, int | np.integer) or max_iter < 1:
        raise ValueError(f"max_iter: expected a positive whole number, got {max_iter!r}")
    if guess not in ("rest", "linear"):
        raise ValueError(f"guess: expected 'rest' or 'linear', got {guess!r}")
    sys = _system(scenario, ab, N)
    if y0 is not None:
        y = _state(y0)
    elif guess == "linear":
        y = linear_guess(scenario, ab)
    else:
        y = _settle(scenario, sys, np.zeros(4))
    total = 0
    resolved = True
    while True:
        y, shot, res, its, msg = _newton(sys, y, tol, max_iter)
        total += its
        if res > tol or not shot[-1]:
            break
        wdt = _omega_dt(sys, shot[6])
        if wdt <= OMEGA_DT_LIMIT:
            break
        # RK4 admits spurious periodic orbits when the stiffest mode is under-resolved
        # (the x^5 term stiffens without bound), so refine or reject, never accept.
        grow = 2 ** math.ceil(math.log2(wdt / OMEGA_DT_LIMIT))
        if sys.N * grow > _MAX_REFINEMENT * N:
            msg = (f"under-resolved: omega*dt = {wdt:.3g} > {OMEGA_DT_LIMIT} at {sys.N} steps "
                   f"per period (stroke {shot[5]:.3g} m, k_eff up to {shot[6]:.3g} N/m); "
                   f"more than {_MAX_REFINEMENT * N} steps would be needed")
            resolved = False
            break
        sys = _system(scenario, ab, sys.N * grow)
    return _solution(sys, y, shot, res, total, msg, resolved and res <= tol)


def _settle(scenario: Scenario, sys: _System, y: NDArray, n_periods: int | None = None
            ) -> NDArray:
    """Integrate the transient away from ``y`` (whole periods), returning the end state."""
    if n_periods is None:
        ab = sys.ab
        P = np.array([[ab.m2, ab.zeta2, ab.a1, ab.a3, ab.a5]])
        n_periods = int(settle_periods(scenario, P, True)[0])
    yT, ok = PK.flow(*sys.args(), np.ascontiguousarray(y), int(n_periods), sys.xmax)
    return yT if ok else y


def monodromy(scenario: Scenario, absorber: str | Absorber | None, y0: ArrayLike, *,
              steps_per_period: int | None = None) -> tuple[NDArray, NDArray]:
    """One period from ``y0``: the end state ``y(T)`` and the monodromy matrix ``∂y(T)/∂y0``.

    Returns
    -------
    yT : ndarray, shape (4,)
    Phi : ndarray, shape (4, 4)
    """
    ab = _absorber(scenario, absorber)
    sys = _system(scenario, ab, _steps(scenario, steps_per_period))
    shot = _shoot(sys, _state(y0))
    return shot[0], np.ascontiguousarray(shot[1][:, :4])


def periodic_orbit(scenario: Scenario, absorber: str | Absorber | None,
                   solution: PeriodicSolution | ArrayLike, *,
                   steps_per_period: int | None = None) -> tuple[NDArray, NDArray]:
    """One period of the orbit from a solution (or a state): ``t`` (N+1,) and ``y`` (N+1, 4)."""
    ab = _absorber(scenario, absorber)
    if isinstance(solution, PeriodicSolution):
        y0, N = solution.y0, solution.steps_per_period
    else:
        y0, N = _state(solution, "solution"), _steps(scenario, steps_per_period)
    sys = _system(scenario, ab, N)
    Y = PK.orbit(*sys.args(), np.ascontiguousarray(y0))
    return np.arange(N + 1) * sys.dt, Y


def _same(a: PeriodicSolution, b: PeriodicSolution, rtol: float) -> bool:
    scale = np.maximum(np.abs(a.y0), np.abs(b.y0))
    sx = max(scale[0], scale[2])
    sv = max(scale[1], scale[3])
    d = np.abs(a.y0 - b.y0) / np.array([sx, sv, sx, sv])
    return bool(np.all(d <= rtol))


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
    n_starts : int
    seed : int
        Seed of the :class:`numpy.random.Generator`.
    spread : float
        Largest random stroke in units of ``X``.

    Returns
    -------
    Coexisting
    """
    ab = _absorber(scenario, absorber)
    if isinstance(n_starts, bool) or not isinstance(n_starts, int | np.integer) or n_starts < 1:
        raise ValueError(f"n_starts: expected a positive whole number, got {n_starts!r}")
    if not (math.isfinite(spread) and spread > 0):
        raise ValueError(f"spread: expected a positive number, got {spread!r}")
    rng = np.random.default_rng(seed)
    N = _steps(scenario, steps_per_period)
    sys = _system(scenario, ab, N)
    base = linear_guess(scenario, ab)
    X = abs(base[2] - base[0])
    if ab.a3 < 0 < ab.a5:
        X = max(X, math.sqrt(-3.0 * ab.a3 / (10.0 * ab.a5)))
    w = 2.0 * np.pi * scenario.BPF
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
            sol = solve_periodic(scenario, ab, _settle(scenario, sys, y, 20),
                                 steps_per_period=N, tol=tol, max_iter=max_iter)
        if not sol.converged:
            failed += 1
            continue
        for i, other in enumerate(found):
            if _same(sol, other, same_rtol):
                hits[i] += 1
                break
        else:
            found.append(sol)
            hits.append(1)
    order = np.argsort([s.stroke for s in found], kind="stable")
    return Coexisting(tuple(found[i] for i in order), tuple(hits[i] for i in order),
                      int(n_starts), failed)


def _row(s: Scenario, sol: PeriodicSolution) -> dict:
    row = {
        "f_rot": s.f_rot, "amp_bpf": sol.amplitudes[s.bpf_index], "fitness": sol.fitness,
        "stroke": sol.stroke, "max_floquet": sol.max_multiplier, "stable": sol.stable,
        "instability": sol.instability if sol.converged else "unknown",
        "converged": sol.converged, "iterations": sol.iterations, "residual": sol.residual,
    }
    for h, a in zip(s.harmonics, sol.amplitudes, strict=True):
        row[f"A_{h}"] = a
    return row


def _sweep_order(factors: ArrayLike, direction: str) -> list[tuple[float, str]]:
    f = np.asarray(factors, dtype=float).ravel()
    if f.size == 0 or not np.all(np.isfinite(f)) or np.any(f <= 0):
        raise ValueError(f"factors: expected positive rotor-speed factors, got {f.tolist()!r}")
    up = np.unique(f)
    if direction == "up":
        return [(x, "up") for x in up]
    if direction == "down":
        return [(x, "down") for x in up[::-1]]
    if direction == "both":
        return [(x, "up") for x in up] + [(x, "down") for x in up[::-1]]
    raise ValueError(f"direction: expected 'up', 'down' or 'both', got {direction!r}")


class Hysteresis(NamedTuple):
    """Where a run-up and a run-down of :func:`continuation` disagree.

    ``lo``, ``hi``: the smallest and largest rotor-speed factors at which the BPF
    amplitudes of the two directions differ by more than ``rtol`` (NaN if nowhere);
    ``max_ratio``: the largest ratio between them (≥ 1); ``factors``: every such factor.
    """

    lo: float
    hi: float
    max_ratio: float
    factors: tuple[float, ...]


def hysteresis(cont: pd.DataFrame, rtol: float = 0.05) -> Hysteresis:
    """Compare the run-up and run-down of a ``continuation(..., direction="both")`` table.

    Two directions agree at a factor when their BPF amplitudes differ by at most ``rtol``
    relative; disagreement marks coexisting attractors, the system's memory of the way
    the rotor speed went.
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
        return Hysteresis(math.nan, math.nan, float(ratio.max()), ())
    return Hysteresis(float(off.index.min()), float(off.index.max()), float(off.max()),
                      tuple(float(f) for f in off.index))


def continuation(scenario: Scenario, absorber: str | Absorber | None = "nonlinear",
                 factors: ArrayLike = (0.9, 1.1), direction: str = "both", *,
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
    factors : array_like
        Rotor-speed factors; sorted and deduplicated.
    direction : {"up", "down", "both"}
        Increasing factors, decreasing, or up then down (the down sweep continues from the
        end of the up sweep; the top factor is solved in both).

    Returns
    -------
    pandas.DataFrame
        One row per solve: ``factor``, ``direction``, ``f_rot`` (Hz), ``amp_bpf`` (x1 at
        the BPF, m), ``fitness`` (Eq. (12)–(13), mean x1 amplitude, m), ``stroke`` (m),
        ``max_floquet`` (``max |λ|``), ``stable``, ``instability``, ``converged``, ``jump``,
        ``iterations``, ``residual``, and ``A_<h>`` (x1 amplitude, m, at harmonic order h).
    """
    ab = _absorber(scenario, absorber)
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
                sys = _system(s, ab, sol.steps_per_period)
                retry = solve_periodic(s, ab, _settle(s, sys, y), steps_per_period=
                                       sol.steps_per_period, tol=tol, max_iter=max_iter)
                if retry.converged and (retry.stable or not sol.converged):
                    jump = not _same(retry, sol, 1e-5) if sol.converged else True
                    sol = retry
        if sol.converged:
            y = sol.y0
        row = {"factor": factor, "direction": d, **_row(s, sol), "jump": jump}
        rows.append(row)
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class Branch:
    """A branch of periodic solutions traced through its folds by pseudo-arclength.

    Attributes
    ----------
    points : pandas.DataFrame
        One row per point along the branch, in arclength order: ``factor``, ``f_rot`` (Hz),
        ``amp_bpf``, ``fitness``, ``stroke``, ``max_floquet``, ``stable``, ``instability``,
        ``converged``, ``iterations``, ``residual``, ``A_<h>`` as in :func:`continuation`,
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
    sys = _system(s, ab, N)
    return s, sys, _shoot(sys, y)


def branch(scenario: Scenario, absorber: str | Absorber | None = "nonlinear",
           factor_range: tuple[float, float] = (0.9, 1.1), start: PeriodicSolution |
           ArrayLike | None = None, *, start_factor: float | None = None,
           direction: Literal["up", "down"] = "up", ds: float = 0.05, ds_min: float = 1e-4,
           ds_max: float = 0.2, max_points: int = 2000, factor_scale: float = 0.02,
           steps_per_period: int | None = None, tol: float = 1e-10) -> Branch:
    """Trace the branch of T-periodic solutions in the rotor speed, folds included.

    Pseudo-arclength continuation (Keller) of ``y(T; y0) - y0 = 0`` in the unknowns
    ``(y0, factor)``: a tangent predictor, then Newton on the shooting residual augmented
    by the arclength condition. The rotor speed enters only through the period (in
    ``τ = t/T`` Eq. (9) does not depend on it), so the extra Jacobian column ``∂y(T)/∂T``
    comes from the variational equations like the monodromy matrix. Unlike the
    natural-parameter sweep of :func:`continuation`, the trace goes round folds onto the
    unstable (saddle) segments, so every solution of the branch is found, and the folds
    that bound the hysteresis are located.

    Parameters
    ----------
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

    Returns
    -------
    Branch
    """
    ab = _absorber(scenario, absorber)
    lo, hi = (float(v) for v in factor_range)
    if not (0 < lo < hi and math.isfinite(hi)):
        raise ValueError(f"factor_range: expected 0 < low < high, got {factor_range!r}")
    if not (0 < ds_min <= ds <= ds_max):
        raise ValueError(
            f"ds: expected 0 < ds_min <= ds <= ds_max, got {ds_min!r}, {ds!r}, {ds_max!r}")
    if direction not in ("up", "down"):
        raise ValueError(f"direction: expected 'up' or 'down', got {direction!r}")
    p0 = (lo if direction == "up" else hi) if start_factor is None else float(start_factor)
    if not lo <= p0 <= hi:
        raise ValueError(f"start_factor: expected a value in {factor_range!r}, got {p0!r}")
    N = _steps(scenario, steps_per_period)
    s0 = scenario.with_rotor_speed(p0)
    if start is None:
        first = solve_periodic(s0, ab, guess="rest", steps_per_period=N, tol=tol)
    elif isinstance(start, PeriodicSolution):
        first = solve_periodic(s0, ab, start.y0, steps_per_period=N, tol=tol)
    else:
        first = solve_periodic(s0, ab, _state(start, "start"), steps_per_period=N, tol=tol)
    if not first.converged:
        return Branch(pd.DataFrame(), (), f"no starting solution at factor {p0}: "
                      f"{first.message}")
    N = first.steps_per_period
    X = first.stroke
    if ab.a3 < 0 < ab.a5:
        X = max(X, math.sqrt(-3.0 * ab.a3 / (10.0 * ab.a5)))
    D = np.array([X, X * 2 * np.pi * scenario.BPF, X, X * 2 * np.pi * scenario.BPF])

    def residual(u):
        y, p = u[:4] * D, p0 + u[4] * factor_scale
        s, sys, shot = _branch_shot(scenario, ab, N, y, p)
        if not shot[-1]:
            return None
        G = (shot[0] - y) / D
        Gz = (shot[1][:, :4] - np.eye(4)) * D[None, :] / D[:, None]
        T = 1.0 / s.f_rot
        Gq = shot[1][:, 4] * (-T / p) * factor_scale / D
        return G, np.column_stack([Gz, Gq]), s, sys, shot

    def tangent(jac, t_prev):
        A = np.vstack([jac, t_prev])
        t = np.linalg.solve(A, np.r_[np.zeros(4), 1.0])
        return t / np.linalg.norm(t)

    u = np.r_[first.y0 / D, 0.0]
    ev = residual(u)
    t = tangent(ev[1], np.r_[np.zeros(4), 1.0 if direction == "up" else -1.0])
    rows = [_branch_row(p0, ev[2], ev[3], ev[4], u[:4] * D, first.residual,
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
        wdt = _omega_dt(sys, shot[6])
        if wdt > OMEGA_DT_LIMIT:
            message = (f"under-resolved at factor {p:.6g}: omega*dt = {wdt:.3g} > "
                       f"{OMEGA_DT_LIMIT} at {N} steps per period (stroke {shot[5]:.3g} m)")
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
    return Branch(df, tuple(folds), message)


def _corrector(residual, u_pred: NDArray, t: NDArray, tol: float, max_iter: int = 8):
    """Newton on (G(u) = 0, t·(u - u_pred) = 0); returns (u, iterations, evaluation)."""
    u = u_pred.copy()
    for it in range(1, max_iter + 1):
        ev = residual(u)
        if ev is None:
            return None, it, None
        G, jac = ev[0], ev[1]
        F = np.r_[G, t @ (u - u_pred)]
        if np.max(np.abs(G)) <= tol and it > 1:
            return u, it - 1, ev
        try:
            du = np.linalg.solve(np.vstack([jac, t]), -F)
        except np.linalg.LinAlgError:
            return None, it, None
        u = u + du
        if not np.all(np.isfinite(u)):
            return None, it, None
    ev = residual(u)
    if ev is not None and np.max(np.abs(ev[0])) <= tol:
        return u, max_iter, ev
    return None, max_iter, None


def _branch_row(p: float, s: Scenario, sys: _System, shot, y: NDArray, res: float, its: int,
                dfactor: float) -> dict:
    sol = _solution(sys, y, shot, res, its, "converged", True)
    return {"factor": float(p), **_row(s, sol), "dfactor_ds": float(dfactor)}


def _hb_matrices(H: int, M: int, Omega: float) -> tuple[NDArray, NDArray, NDArray]:
    """Real Fourier basis ``[1, cos kΩt, sin kΩt]`` on M samples: E (M, 2H+1), P = E⁺, D."""
    tau = 2.0 * np.pi * np.arange(M) / M
    k = np.arange(1, H + 1)
    E = np.hstack([np.ones((M, 1)), np.cos(np.outer(tau, k)), np.sin(np.outer(tau, k))])
    P = E.T * (2.0 / M)
    P[0] *= 0.5
    D = np.zeros((2 * H + 1, 2 * H + 1))
    D[k, H + k] = k * Omega
    D[H + k, k] = -k * Omega
    return E, P, D


def solve_harmonic_balance(scenario: Scenario, absorber: str | Absorber | None = "nonlinear",
                           start: PeriodicSolution | None = None, *, H: int | None = None,
                           n_samples: int | None = None, tol: float = 1e-9,
                           steps_per_period: int | None = None) -> PeriodicSolution:
    """The T-periodic response by harmonic balance with alternating frequency–time (AFT).

    An independent route to the solution of :func:`solve_periodic`, with no time stepping:
    x1 and the stroke ``x_rel = x2 - x1`` (Eq. (1)) are truncated Fourier series of H
    harmonics of the rotor frequency. The linear terms of Eq. (10)–(11) are exact in the
    frequency domain; the spring and damper force ``F_s + F_d`` of Eq. (5)–(8) is evaluated
    on ``n_samples`` time samples of one period and projected back (AFT), and its Jacobian
    likewise. The 2(2H+1) real equations are solved by :func:`scipy.optimize.root`
    (MINPACK ``hybrj``) with that analytic Jacobian.

    Parameters
    ----------
    start : PeriodicSolution, optional
        Initial guess (its orbit is projected on the basis); default the exact response of
        the linearised system (:func:`linear_guess`), which may converge elsewhere for a
        strongly nonlinear response.
    H : int, optional
        Harmonics retained; default ``3 × max(harmonic order)`` (33 for Eq. (9)), which
        holds the products the x⁵ term makes of the forced harmonics.
    n_samples : int, optional
        Time samples per period; default the power of two at or above ``2 (6H + 1)``:
        ``6H + 1`` avoids aliasing for x⁵, and the twice as many cover the damper's
        ``sqrt(k_eff)`` (not a polynomial).
    tol : float
        Tolerance on the largest equation residual relative to the largest force ``F0``.
    steps_per_period : int, optional
        RK4 steps of the one-period shot from the harmonic-balance state that gives the
        Floquet multipliers (the monodromy matrix); default ``scenario.steps_per_period``.

    Returns
    -------
    PeriodicSolution
        ``iterations`` counts residual evaluations; ``residual`` is the relative force
        residual; ``floquet`` and ``stable`` come from the monodromy matrix at ``y0``.
    """
    ab = _absorber(scenario, absorber)
    hmax = int(scenario.harmonics.max())
    H = 3 * hmax if H is None else H
    if isinstance(H, bool) or not isinstance(H, int | np.integer) or hmax > H:
        raise ValueError(f"H: expected a whole number >= {hmax} (the highest forced "
                         f"harmonic), got {H!r}")
    need = 6 * H + 1
    M = 2 ** math.ceil(math.log2(2 * need)) if n_samples is None else n_samples
    if isinstance(M, bool) or not isinstance(M, int | np.integer) or need > M:
        raise ValueError(f"n_samples: expected a whole number >= 6H+1 = {need}, got {M!r}")
    N = _steps(scenario, steps_per_period)
    s = scenario
    Om = 2.0 * np.pi * s.f_rot
    E, P, D = _hb_matrices(H, int(M), Om)
    n = 2 * H + 1
    D2 = D @ D
    L1 = s.k1 * np.eye(n) + s.c1 * D + s.m1 * D2
    L2 = ab.m2 * D2
    f = np.zeros(n)
    f[s.harmonics] = s.F0
    cz = 2.0 * ab.zeta2 * math.sqrt(ab.m2)
    ED = E @ D

    def forces(cr):
        xr, vr = E @ cr, ED @ cr
        xr2 = xr * xr
        ke = ab.a1 + xr2 * (3.0 * ab.a3 + 5.0 * ab.a5 * xr2)
        sk = np.sqrt(np.maximum(ke, 0.0))
        G = xr * (ab.a1 + xr2 * (ab.a3 + ab.a5 * xr2)) + cz * sk * vr
        dke = xr * (6.0 * ab.a3 + 20.0 * ab.a5 * xr2)
        gx = ke + np.divide(cz * vr * dke, 2.0 * sk, out=np.zeros_like(sk), where=sk > 0)
        gv = cz * sk
        return G, gx, gv, xr

    X = max(abs(linear_guess(s, ab)[2] - linear_guess(s, ab)[0]), 1e-12)
    Fs = float(np.max(s.F0))

    def fun(u):
        c1, cr = u[:n] * X, u[n:] * X
        G, gx, gv, _ = forces(cr)
        PG = P @ G
        R = np.r_[L1 @ c1 - PG - f, L2 @ (c1 + cr) + PG] / Fs
        dPG = P @ (gx[:, None] * E + gv[:, None] * ED)
        J = np.block([[L1, -dPG], [L2, L2 + dPG]]) * (X / Fs)
        return R, J

    if start is None:
        w = 2.0 * np.pi * s.f
        c2 = 2.0 * ab.zeta2 * math.sqrt(ab.m2 * ab.a1)
        X1 = s.F0 * receptance_2dof(w, s.m1, s.k1, s.c1, ab.m2, ab.a1, c2)
        z2 = ab.a1 + 1j * c2 * w
        XR = X1 * z2 / (z2 - ab.m2 * w**2) - X1
        u0 = np.zeros(2 * n)
        h = s.harmonics
        u0[h], u0[H + h] = X1.real / X, -X1.imag / X
        u0[n + h], u0[n + H + h] = XR.real / X, -XR.imag / X
    else:
        _, Y = periodic_orbit(s, ab, start)
        idx = np.rint(np.arange(M) / M * start.steps_per_period).astype(int)
        u0 = np.r_[P @ Y[idx, 0], P @ (Y[idx, 2] - Y[idx, 0])] / X
    sol = root(fun, u0, jac=True, method="hybr", options={"xtol": 1e-13})
    R, _ = fun(sol.x)
    res = float(np.max(np.abs(R)))
    c1, cr = sol.x[:n] * X, sol.x[n:] * X
    _, _, _, xr = forces(cr)
    v1 = D @ c1
    y0 = np.array([E[0] @ c1, E[0] @ v1, E[0] @ (c1 + cr), E[0] @ (v1 + D @ cr)])
    h = s.harmonics
    amps = np.hypot(c1[h], c1[H + h])
    samps = np.hypot(cr[h], cr[H + h])
    converged = bool(res <= tol and np.all(np.isfinite(sol.x)))
    if np.all(np.isfinite(y0)):
        sysN = _system(s, ab, N)
        shot = _shoot(sysN, np.ascontiguousarray(y0))
        lam = np.linalg.eigvals(shot[1][:, :4]) if shot[-1] else np.full(4, np.nan + 0j)
    else:
        lam = np.full(4, np.nan + 0j)
    lam = lam[np.argsort(-np.abs(lam), kind="stable")]
    why = " ".join(sol.message.split())
    msg = "converged" if converged else (
        f"harmonic balance not converged: {why} (residual {res:.3g} > tol {tol:.3g})")
    return PeriodicSolution(y0, amps, float(np.max(np.abs(xr))), samps, lam,
                            bool(converged and np.all(np.abs(lam) < 1.0)), res, int(sol.nfev),
                            converged, 1.0 / s.f_rot, N, msg)
