"""The one-period RK4 map that shooting, continuation and harmonic balance share.

Private to :mod:`ndva_study.periodic`: :class:`System` holds what the compiled flows of
:mod:`ndva_study.periodic._kernels` need for one scenario, absorber and step count,
:func:`shoot` runs one period of the map with its sensitivities (:class:`Shot`), and
the rest are the checks and measures the public solvers share.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .._kernels import OMEGA_DT_LIMIT
from ..model import Absorber
from ..portable import cos_sin_2pi
from ..scenario import Scenario, absorber_for, min_steps_per_period
from ..simulate import divergence_limit, force_table
from ..steady import settle_periods
from ._kernels import flow as kernel_flow
from ._kernels import shoot as kernel_shoot


@dataclass(frozen=True)
class System:
    """Everything the kernels need for one scenario, absorber and step count.

    Attributes
    ----------
    m1, c1, k1 : float
        The primary: mass (kg), damping (N s/m), stiffness (N/m).
    ab : Absorber
        The absorber.
    Fh : ndarray, shape (2 N,)
        Eq. (9) on the half-step grid (N), :func:`ndva_study.simulate.force_table`.
    N : int
        RK4 steps per rotor period.
    dt : float
        The step T / N (s).
    harm : ndarray of int
        The harmonic orders.
    xmax : float
        The divergence limit (m), :func:`ndva_study.simulate.divergence_limit`.
    period : float
        The rotor period T (s).
    cos_t, sin_t : ndarray, shape (N,)
        ``cos(2π k / N)``, ``sin(2π k / N)`` for the one-period DFT.
    """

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
        """The leading arguments of every flow of :mod:`ndva_study.periodic._kernels`."""
        return (self.m1, self.c1, self.k1, *self.ab.kernel_row, self.Fh, self.N, self.dt)


def shooting_absorber(scenario: Scenario, absorber: str | Absorber | None) -> Absorber:
    """The absorber of a configuration; ``"none"`` is refused (no absorber state to shoot)."""
    ab = absorber_for(scenario, absorber)
    if ab is None:
        raise ValueError(
            "absorber: 'none' has no absorber state to shoot on; the primary alone is linear, "
            "use ndva_study.frf.linear_amplitudes; expected 'linear', 'nonlinear' or an Absorber"
        )
    return ab


def build_system(scenario: Scenario, ab: Absorber, N: int) -> System:
    """The :class:`System` of ``scenario`` and ``ab`` at N steps per rotor period."""
    period = 1.0 / scenario.system.f_rot
    circle = cos_sin_2pi(N)
    return System(m1=scenario.system.m1, c1=scenario.system.c1, k1=scenario.system.k1, ab=ab,
                  Fh=force_table(scenario, N), N=N, dt=period / N,
                  harm=np.ascontiguousarray(scenario.system.harmonics),
                  xmax=divergence_limit(scenario), period=period, cos_t=circle.cos,
                  sin_t=circle.sin)


def checked_steps(scenario: Scenario, steps_per_period: int | None) -> int:
    """Steps per period: the scenario's by default, else a whole number that resolves it."""
    if steps_per_period is None:
        return scenario.settings.steps_per_period
    need = min_steps_per_period(scenario)
    if (isinstance(steps_per_period, bool) or not isinstance(steps_per_period, int | np.integer)
            or steps_per_period < need):
        raise ValueError(
            f"steps_per_period: expected a whole number >= {need} (omega*dt <= "
            f"{OMEGA_DT_LIMIT} on the highest harmonic and the linear modes), got "
            f"{steps_per_period!r}"
        )
    return int(steps_per_period)


def checked_state(y0: ArrayLike, name: str = "y0") -> NDArray:
    """A state ``(x1, ẋ1, x2, ẋ2)`` as 4 contiguous finite floats; else ValueError naming it."""
    y = np.asarray(y0, dtype=float)
    if y.shape != (4,) or not np.all(np.isfinite(y)):
        raise ValueError(
            f"{name}: expected 4 finite numbers (x1 m, dx1/dt m/s, x2 m, dx2/dt m/s), got "
            f"{np.asarray(y0).tolist()!r}"
        )
    return np.ascontiguousarray(y)


class Shot(NamedTuple):
    """One period of the RK4 map from a state, with its sensitivities
    (:func:`ndva_study.periodic._kernels.shoot`).

    Attributes
    ----------
    yT : ndarray, shape (4,)
        The state ``(x1, ẋ1, x2, ẋ2)`` after one period (m, m/s).
    sensitivity : ndarray, shape (4, 5)
        The monodromy matrix ``∂y(T)/∂y0`` (-) in columns 0–3 and ``∂y(T)/∂T`` in
        column 4.
    X1, XR : ndarray of complex
        One-period DFT sums of x1 and of the stroke ``x2 - x1`` at the harmonics (m); the
        amplitude is ``2|X|/N``, N the steps per period.
    ymax : ndarray, shape (4,)
        The largest ``|x1|, |ẋ1|, |x2|, |ẋ2|`` over the period (m, m/s).
    stroke : float
        The largest ``|x2 - x1|`` (m).
    ke_max : float
        The largest tangent stiffness met, Eq. (8) (N/m).
    ok : bool
        False when the orbit left every bounded response.
    """

    yT: NDArray
    sensitivity: NDArray
    X1: NDArray
    XR: NDArray
    ymax: NDArray
    stroke: float
    ke_max: float
    ok: bool

    @property
    def monodromy(self) -> NDArray:
        """The monodromy matrix ``∂y(T)/∂y0`` (4, 4)."""
        return self.sensitivity[:, :4]


def shoot(system: System, y0: NDArray) -> Shot:
    """One period of the RK4 map from ``y0`` (m, m/s), with its sensitivities."""
    return Shot(*kernel_shoot(*system.args(), y0, system.harm, system.cos_t, system.sin_t,
                          system.xmax))


def omega_dt(system: System, ke_max: float) -> float:
    """Largest linearised angular frequency times dt (bound, as in the fast integrator)."""
    ab = system.ab
    w2 = ke_max * (1.0 / system.m1 + 1.0 / ab.m2) + system.k1 / system.m1
    return math.sqrt(w2) * system.dt


def settle(scenario: Scenario, system: System, y: NDArray, n_periods: int | None = None
           ) -> NDArray:
    """Integrate the transient away from ``y`` (whole periods), returning the end state.

    ``n_periods`` defaults to the settling of :func:`ndva_study.steady.settle_periods`;
    a run that diverges returns ``y`` itself.
    """
    if n_periods is None:
        P = np.array([system.ab.kernel_row])
        n_periods = int(settle_periods(scenario, P, True)[0])
    yT, ok = kernel_flow(*system.args(), np.ascontiguousarray(y), int(n_periods), system.xmax)
    return yT if ok else y


def same_state(a: NDArray, b: NDArray, rtol: float) -> bool:
    """Whether two states ``(x1, ẋ1, x2, ẋ2)`` agree within ``rtol`` of their larger size.

    Positions are compared on the larger position, velocities on the larger velocity:
    two starts of the same periodic solution.
    """
    scale = np.maximum(np.abs(a), np.abs(b))
    sx = max(scale[0], scale[2])
    sv = max(scale[1], scale[3])
    d = np.abs(a - b) / np.array([sx, sv, sx, sv])
    return bool(np.all(d <= rtol))
