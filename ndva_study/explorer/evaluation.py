"""The steady state behind the explorer's page: a reading, its settings and one absorber.

:class:`Settings` say what the page changes in a reading (:func:`configure`); :func:`compute`
runs the periodic steady state on the fast path,
:func:`ndva_study.steady.steady_state_batch`, with the absorber and of the primary alone,
and gives a frozen :class:`ExplorerResult`: Fig. 7's attenuation per harmonic, Eq. (12)
with the equal weights of Eq. (13), the absorber's stroke, and its
:class:`ndva_study.status.Status`.

The absorbers are hardware: a rotor-speed factor detunes them, it does not retune them.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from ..design import equal_weights
from ..model import Absorber
from ..scenario import Scenario
from ..spectrum import attenuation_ratio
from ..status import Status
from ..steady import steady_state_batch

__all__ = [
    "ExplorerResult",
    "Settings",
    "compute",
    "configure",
    "reading_values",
    "twice_bpf_index",
]


def _positive(name: str, value: Any) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    if isinstance(value, bool) or not (math.isfinite(v) and v > 0):
        raise ValueError(f"{name}: expected a positive finite number, got {value!r}")
    return v


def _optional(name: str, value: Any, low: float, high: float) -> float | None:
    if value is None:
        return None
    try:
        v = float(value)
    except (TypeError, ValueError):
        v = math.nan
    if isinstance(value, bool) or not (math.isfinite(v) and low <= v < high):
        raise ValueError(f"{name}: expected a number in [{low:g}, {high:g}) or None (the "
                         f"reading's own value), got {value!r}")
    return v


@dataclass(frozen=True)
class Settings:
    """What the explorer changes in a reading.

    Parameters
    ----------
    rotor_speed_factor : float
        Scales every excitation frequency (the absorbers are kept).
    force_scale : float
        Scales every force amplitude, after ``F_bpf`` and ``F_8rev`` are set.
    F_bpf, F_8rev : float or None
        Force amplitude (N) at the BPF and at twice the BPF (8/rev for 4 blades); None
        keeps the reading's.
    zeta1 : float or None
        Damping ratio of the primary (-); None keeps the reading's.
    """

    rotor_speed_factor: float = 1.0
    force_scale: float = 1.0
    F_bpf: float | None = None
    F_8rev: float | None = None
    zeta1: float | None = None

    def __post_init__(self) -> None:
        for name in ("rotor_speed_factor", "force_scale"):
            object.__setattr__(self, name, _positive(name, getattr(self, name)))
        for name in ("F_bpf", "F_8rev"):
            object.__setattr__(self, name, _optional(name, getattr(self, name), 0.0, math.inf))
        object.__setattr__(self, "zeta1", _optional("zeta1", self.zeta1, 0.0, 1.0))


def twice_bpf_index(scenario: Scenario) -> int | None:
    """Index of the harmonic at twice the BPF (8/rev for 4 blades) in ``scenario``.

    Parameters
    ----------
    scenario : Scenario
        The reading.

    Returns
    -------
    int or None
        Its index in ``scenario.system.f`` and ``scenario.system.F0``; None if the reading has no
        excitation there.
    """
    idx = np.flatnonzero(scenario.system.harmonics == 2 * scenario.system.n_blades)
    return int(idx[0]) if idx.size else None


def reading_values(scenario: Scenario) -> dict[str, float]:
    """The reading's own values of the settings' fields: ``F_bpf``, ``F_8rev``, ``zeta1``.

    Parameters
    ----------
    scenario : Scenario
        The reading.

    Returns
    -------
    dict of str to float
        Force amplitudes (N) at the BPF and at twice the BPF (0 where the reading has no
        excitation) and ζ1 (-), by the names of :class:`Settings` and
        :data:`ndva_study.explorer.FIELDS`.
    """
    i8 = twice_bpf_index(scenario)
    return {"F_bpf": float(scenario.system.F0[scenario.system.bpf_index]),
            "F_8rev": float(scenario.system.F0[i8]) if i8 is not None else 0.0,
            "zeta1": scenario.system.zeta1}


def configure(scenario: Scenario, settings: Settings) -> Scenario:
    """``scenario`` with ``settings`` applied: ζ1, forces at BPF and 2 BPF, scale, speed.

    Parameters
    ----------
    scenario : Scenario
        The reading.
    settings : Settings
        What to change in it.

    Raises
    ------
    ValueError
        If ``F_8rev`` is set but the reading has no excitation at twice the BPF.
    """
    changes: dict[str, Any] = {}
    if settings.zeta1 is not None:
        changes["zeta1"] = settings.zeta1
    if settings.F_bpf is not None or settings.F_8rev is not None:
        F0 = scenario.system.F0.copy()
        if settings.F_bpf is not None:
            F0[scenario.system.bpf_index] = settings.F_bpf
        if settings.F_8rev is not None:
            i = twice_bpf_index(scenario)
            if i is None:
                raise ValueError(f"F_8rev: the reading {scenario.name!r} has no excitation "
                                 f"at {2 * scenario.system.n_blades}/rev; expected None")
            F0[i] = settings.F_8rev
        changes["F0"] = F0
    s = scenario.with_values(**changes) if changes else scenario
    return s.with_force_scale(settings.force_scale).with_rotor_speed(
        settings.rotor_speed_factor)


@dataclass(frozen=True, eq=False, kw_only=True)
class ExplorerResult:
    """The periodic steady state of one absorber in one configured reading.

    Attributes
    ----------
    scenario : Scenario
        The reading with the settings applied.
    label : str
        The absorber's name in the menu.
    absorber : Absorber
    attenuation : ndarray, shape (n_harmonics,)
        Fig. 7's ``100 (1 - A / A_alone)`` (%) per harmonic; NaN without a measurement.
    amplitudes, amplitudes_alone : ndarray, shape (n_harmonics,)
        x1 amplitude (m) with the absorber and of the primary alone.
    fitness : float
        Eq. (12) with Eq. (13)'s equal weights (m); NaN without a measurement.
    stroke : float
        Largest absorber stroke ``|x2 - x1|`` (m) in the last steady-state window.
    status : Status
        The fast path's outcome: only :attr:`Status.OK <ndva_study.status.Status.OK>` is
        periodic.
    seconds : float
        Wall time of the computation (s).
    """

    scenario: Scenario
    label: str
    absorber: Absorber
    attenuation: NDArray
    amplitudes: NDArray
    amplitudes_alone: NDArray
    fitness: float
    stroke: float
    status: Status
    seconds: float

    @property
    def periodic(self) -> bool:
        """Whether the response settled to a periodic steady state."""
        return self.status is Status.OK

    @property
    def verdict(self) -> str:
        """The status as the text and the figures say it: ``"NOT periodic (diverged)"``."""
        return "periodic" if self.periodic else f"NOT periodic ({self.status.label})"

    @property
    def bpf_attenuation(self) -> float:
        """Attenuation (%) at the blade-passing frequency."""
        return float(self.attenuation[self.scenario.system.bpf_index])


def compute(scenario: Scenario, absorber: Absorber, settings: Settings = Settings(),
            label: str = "absorber") -> ExplorerResult:
    """Steady state of ``absorber`` in ``scenario`` under ``settings``, on the fast path.

    The primary alone is run the same way, so the attenuation compares like with like.
    A response that is not a steady state keeps its last period's amplitudes and says so
    in its status (:attr:`~ndva_study.status.Status.NOT_PERIODIC`,
    :attr:`~ndva_study.status.Status.SENSITIVE`,
    :attr:`~ndva_study.status.Status.NOT_CONVERGED`); a diverged or unresolved one has
    none (NaN).

    Parameters
    ----------
    scenario : Scenario
        The reading.
    absorber : Absorber
        The absorber (:func:`ndva_study.explorer.absorber_of`).
    settings : Settings
        What to change in the reading (:func:`configure`).
    label : str
        The absorber's name in the result and its figure.
    """
    t0 = time.perf_counter()
    s = configure(scenario, settings)
    row = np.array([absorber.kernel_row])
    with_absorber = steady_state_batch(s, row)
    alone = steady_state_batch(s, row, has_absorber=False)
    A, A0 = with_absorber.amplitudes[0], alone.amplitudes[0]
    att = attenuation_ratio(A, A0)
    fit = float(np.sum(A * equal_weights(s))) if np.all(np.isfinite(A)) else math.nan
    return ExplorerResult(
        scenario=s, label=label, absorber=absorber, attenuation=att, amplitudes=A,
        amplitudes_alone=A0, fitness=fit, stroke=float(with_absorber.stroke[0]),
        status=Status(int(with_absorber.status[0])), seconds=time.perf_counter() - t0)
