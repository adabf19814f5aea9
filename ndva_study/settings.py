"""Solver settings: how a response is computed and when a steady state counts as found.

None of these is physics: each is a choice of the numerical method or of the measurement
(the record length), and the study shows how much its conclusions depend on them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .errors import ScenarioError

__all__ = ["START_PERTURBATION_RANGE", "SolverSettings"]

#: Admissible start_perturbation (m): well above round-off (about 1e-19 m at millimetre
#: strokes), well below the smallest strokes (0.1 mm).
START_PERTURBATION_RANGE = (1e-15, 1e-6)

_UNITS = {
    "t_end": "s", "steps_per_period": "-", "settle_time_constants": "-",
    "window_periods": "-", "max_windows": "-", "steady_rtol": "-", "steady_atol": "m",
    "periodic_tol": "-", "start_perturbation": "m", "sensitivity_limit": "-",
}
_INT_FIELDS = ("steps_per_period", "window_periods", "max_windows")


@dataclass(frozen=True, kw_only=True)
class SolverSettings:
    """The fixed-step integrator, the steady-state test and the measured record.

    Parameters
    ----------
    t_end : float
        Simulated duration (s) of a record started from rest (the paper's measurement): at
        least one rotor period, since the FFT bins of a shorter record are more than
        ``f_rot`` apart (checked by :class:`ndva_study.scenario.Scenario`, which knows
        ``f_rot``).
    steps_per_period : int
        Fixed time steps per rotor period for the fast integrator and the sampling of
        every record (``dt = 1 / (f_rot * steps_per_period)``).
    settle_time_constants : float
        Transient discarded before a steady-state window, in slowest-decay time constants.
    window_periods : int
        Rotor periods in one steady-state analysis window.
    max_windows : int
        Windows tried before a steady state is declared not converged (at least 3: the
        convergence test needs two successive changes).
    steady_rtol, steady_atol : float
        Per-harmonic convergence tolerances (-, m): two successive windows agree when the
        complex x1 coefficient of every harmonic changes by at most
        ``steady_rtol |X_i| + steady_atol``, and the geometric tail estimated from three
        windows is within the same bound. ``0 < steady_rtol < 1``: at 1 a harmonic that
        changes by its own size would count as converged.
    periodic_tol : float
        A converged response is T-periodic when its state returns after one rotor period
        within this fraction of its range (positions and velocities scaled separately);
        otherwise it is "not periodic" (subharmonic, quasi-periodic or chaotic).
        ``0 < periodic_tol < 1``: at 1 a state that misses its return by its whole range
        would count as T-periodic.
    start_perturbation : float
        Displacement of the absorber (m) at the start of the twin run that goes alongside
        every nonlinear absorber's run from rest; from 1e-15 m (ten thousand times the
        round-off of a millimetre stroke) to 1e-6 m (a thousandth of the smallest strokes,
        0.1 mm), so that it probes the transient without changing it.
    sensitivity_limit : float
        A run whose twin's separation grows beyond this factor of ``start_perturbation``
        has a chaotic start-up transient: the state it reaches is "sensitive" to its start
        and not a reproducible steady state. Finite and above 1: the separation starts at
        1 times ``start_perturbation``, so at 1 or less any twin that does not contract at
        once would mark its run sensitive.

    Raises
    ------
    ScenarioError
        Naming the field, for any value outside the ranges above.
    """

    t_end: float = 10.0
    steps_per_period: int = 512
    settle_time_constants: float = 12.0
    window_periods: int = 8
    max_windows: int = 20
    steady_rtol: float = 1e-4
    steady_atol: float = 1e-10
    periodic_tol: float = 1e-3
    start_perturbation: float = 1e-10
    sensitivity_limit: float = 1e3

    def __post_init__(self) -> None:
        for key, unit in _UNITS.items():
            v = getattr(self, key)
            if key in _INT_FIELDS:
                if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                    raise ScenarioError(f"{key}: expected a positive whole number, got {v!r}")
                continue
            if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
                raise ScenarioError(f"{key}: expected a number ({unit}), got {v!r}")
            if not math.isfinite(v):
                raise ScenarioError(f"{key}: expected a finite number, got {v!r}")
            if not v > 0:
                raise ScenarioError(f"{key}: expected a positive value ({unit}), got {v!r}")
        _validate_tolerances(self)

    @staticmethod
    def unit(key: str) -> str:
        """The SI unit of the setting ``key`` as a scenario file writes it.

        Parameters
        ----------
        key : str
            One of the fields above.

        Returns
        -------
        str
        """
        return _UNITS[key]


def _validate_tolerances(s: SolverSettings) -> None:
    """The steady-state tolerances within their meaningful ranges (see :class:`SolverSettings`)."""
    if not s.steady_rtol < 1.0:
        raise ScenarioError(
            f"steady_rtol: expected a relative tolerance below 1 (-), got {s.steady_rtol!r}: "
            f"at 1 or more a harmonic that changes by its own size between windows counts as "
            f"converged"
        )
    if not s.periodic_tol < 1.0:
        raise ScenarioError(
            f"periodic_tol: expected a fraction of the state's range below 1 (-), got "
            f"{s.periodic_tol!r}: at 1 or more a state that misses its return after one rotor "
            f"period by its whole range counts as T-periodic"
        )
    if not s.sensitivity_limit > 1.0:
        raise ScenarioError(
            f"sensitivity_limit: expected a finite growth factor above 1 (-), got "
            f"{s.sensitivity_limit!r}: the twin run starts 1 times start_perturbation away, "
            f"so at 1 or less any twin that does not contract at once marks its run sensitive"
        )
    lo, hi = START_PERTURBATION_RANGE
    if not lo <= s.start_perturbation <= hi:
        raise ScenarioError(
            f"start_perturbation: expected a displacement from {lo:g} m (well above the "
            f"round-off of a millimetre stroke) to {hi:g} m (well below the smallest strokes, "
            f"0.1 mm), got {s.start_perturbation!r}"
        )
    if s.max_windows < 3:
        raise ScenarioError(
            f"max_windows: expected at least 3 (the convergence test compares two successive "
            f"changes between windows), got {s.max_windows!r}"
        )
