"""The system: the fuselage section (the primary) and the rotor's excitation of it.

The primary is the 1-DOF section of Eq. (2) and (10), ``m1 ẍ1 + c1 ẋ1 + k1 x1 = F(t) + ...``
with ``c1 = 2 ζ1 sqrt(k1 m1)``. The excitation is Eq. (9): harmonics of the rotor
frequency ``f_rot`` with amplitudes ``F0``, the blade-passing one at ``n_blades f_rot``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from .errors import ScenarioError

__all__ = ["System", "as_frequency_vector", "positive_factor", "rotor_frequency"]

#: Relative tolerance on ``f_i / f_rot`` being a whole number (-).
_WHOLE_TOL = 1e-9


@dataclass(frozen=True, kw_only=True, eq=False)
class System:
    """The primary and its rotor excitation, Eq. (2), (9) and (10).

    Parameters
    ----------
    m1, k1, zeta1 : float
        Primary (fuselage section) mass (kg), stiffness (N/m) and damping ratio (-);
        ``c1 = 2 zeta1 sqrt(k1 m1)``, Eq. (10).
    f_rot : float
        Rotor frequency (Hz), the fundamental of the excitation.
    f : array_like
        Frequencies (Hz) of the excitation harmonics, Eq. (9): each a whole multiple of
        ``f_rot``, each harmonic at most once (forces at one frequency would add, and
        Eq. (12) would count it twice). Kept as given rather than rebuilt as
        ``harmonics * f_rot``: the two differ by an ulp for some orders (3 × 4.3 is not
        12.9 in binary), and the study's committed results were computed on the values
        a scenario file lists.
    F0 : array_like
        Amplitudes (N) of the harmonics, ``F0 >= 0`` with at least one positive.
    n_blades : int
        Number of main-rotor blades; the blade-passing frequency ``n_blades * f_rot``
        must be one of ``f``.

    Raises
    ------
    ScenarioError
        Naming the field, for any value outside the ranges above.
    """

    m1: float
    k1: float
    zeta1: float
    f_rot: float
    f: np.ndarray
    F0: np.ndarray
    n_blades: int = 4

    def __post_init__(self) -> None:
        f = as_frequency_vector("f", self.f)
        F0 = as_frequency_vector("F0", self.F0)
        if f.shape != F0.shape:
            raise ScenarioError(
                f"f and F0 must have equal lengths: f has {f.size} values, F0 has {F0.size}"
            )
        object.__setattr__(self, "f", f)
        object.__setattr__(self, "F0", F0)
        _validate(self)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, System):
            return NotImplemented
        return all(np.array_equal(getattr(self, fl.name), getattr(other, fl.name))
                   for fl in dataclasses.fields(System))

    __hash__ = None  # type: ignore[assignment]

    @property
    def c1(self) -> float:
        """Primary damping coefficient ``2 zeta1 sqrt(k1 m1)`` (N s/m), Eq. (10)."""
        return 2.0 * self.zeta1 * math.sqrt(self.k1 * self.m1)

    @property
    def omega_n(self) -> float:
        """Natural frequency of the primary alone ``sqrt(k1/m1)`` (rad/s), Eq. (2)."""
        return math.sqrt(self.k1 / self.m1)

    @property
    def Omega(self) -> float:
        """Main rotor speed Ω = 2π f_rot (rad/s)."""
        return 2.0 * math.pi * self.f_rot

    @property
    def BPF(self) -> float:
        """Blade-passing frequency ``n_blades * f_rot`` (Hz)."""
        return self.n_blades * self.f_rot

    @property
    def harmonics(self) -> np.ndarray:
        """Integer harmonic order of each ``f[i]`` (``f = harmonics * f_rot``)."""
        return np.rint(self.f / self.f_rot).astype(np.int64)

    @property
    def bpf_index(self) -> int:
        """Index into ``f`` of the blade-passing frequency (validation ensures there is one)."""
        return int(np.flatnonzero(self.harmonics == self.n_blades)[0])

    def with_rotor_speed(self, factor: float) -> System:
        """The same system with the rotor frequency and every harmonic scaled by ``factor``.

        Parameters
        ----------
        factor : float
            Ratio of the new rotor speed to the present one (-).

        Returns
        -------
        System

        Raises
        ------
        ScenarioError
            Unless ``factor`` is a positive finite number.
        """
        k = positive_factor("factor", factor)
        return dataclasses.replace(self, f_rot=self.f_rot * k, f=self.f * k)

    def with_force_scale(self, factor: float) -> System:
        """The same system with every force amplitude ``F0`` scaled by ``factor``.

        Parameters
        ----------
        factor : float
            Ratio of the new force amplitudes to the present ones (-).

        Returns
        -------
        System

        Raises
        ------
        ScenarioError
            Unless ``factor`` is a positive finite number.
        """
        return dataclasses.replace(self, F0=self.F0 * positive_factor("factor", factor))


def positive_factor(key: str, value: object) -> float:
    """``value`` as a positive finite scale factor (-), or a :class:`ScenarioError` naming ``key``.

    Parameters
    ----------
    key : str
        The field's name, for the message.
    value : object
        What the caller gave.

    Returns
    -------
    float
    """
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        v = math.nan
    if not (math.isfinite(v) and v > 0):
        raise ScenarioError(f"{key}: expected a positive finite scale factor, got {value!r}")
    return v


def as_frequency_vector(key: str, value: Any) -> np.ndarray:
    """A read-only, non-empty, finite float vector, or a :class:`ScenarioError` naming ``key``.

    Parameters
    ----------
    key : str
        The field's name (``f`` or ``F0``), for the message.
    value : array_like
        What the caller gave.

    Returns
    -------
    numpy.ndarray
        A copy, marked read-only so that a frozen :class:`System` stays so.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ScenarioError(
            f"{key}: expected a list of numbers, got {value!r}"
        ) from None
    if arr.ndim != 1 or arr.size == 0:
        raise ScenarioError(f"{key}: expected a non-empty list of numbers, got {value!r}")
    if not np.all(np.isfinite(arr)):
        raise ScenarioError(f"{key}: expected finite numbers, got {arr.tolist()}")
    arr = arr.copy()
    arr.setflags(write=False)
    return arr


def rotor_frequency(f: ArrayLike) -> float:
    """The fundamental of the listed harmonic frequencies (Hz), their common divisor.

    How a scenario file's frequency list gives the rotor frequency: the ratios to the
    lowest frequency are read as fractions with denominators up to 64.

    Parameters
    ----------
    f : array_like
        Positive frequencies (Hz).

    Returns
    -------
    float
        ``f_rot`` with every ``f_i / f_rot`` a whole number to 1e-9.

    Raises
    ------
    ScenarioError
        If no such common frequency exists.

    Examples
    --------
    >>> rotor_frequency([8.6, 17.2, 25.8])
    8.6
    >>> rotor_frequency([12.9, 17.2])
    4.3
    """
    f = as_frequency_vector("f", f)
    if np.any(f <= 0):
        raise ScenarioError(f"f: expected positive frequencies (Hz), got {f.tolist()}")
    lo = float(f.min())
    ratios = [Fraction(float(x) / lo).limit_denominator(64) for x in f]
    den = math.lcm(*(r.denominator for r in ratios))
    num = math.gcd(*(int(r * den) for r in ratios))
    f0 = lo * num / den
    if not np.allclose(f / f0, np.rint(f / f0), rtol=0, atol=_WHOLE_TOL):
        raise ScenarioError(
            f"f: expected whole multiples of one rotor frequency, got {f.tolist()}"
        )
    return f0


def _validate(s: System) -> None:
    for key in ("m1", "k1", "zeta1", "f_rot"):
        v = getattr(s, key)
        if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
            unit = {"m1": "kg", "k1": "N/m", "zeta1": "-", "f_rot": "Hz"}[key]
            raise ScenarioError(f"{key}: expected a number ({unit}), got {v!r}")
        if not math.isfinite(v):
            raise ScenarioError(f"{key}: expected a finite number, got {v!r}")
    for key, unit in (("m1", "kg"), ("k1", "N/m"), ("f_rot", "Hz")):
        v = getattr(s, key)
        if not v > 0:
            raise ScenarioError(f"{key}: expected a positive value ({unit}), got {v!r}")
    if s.zeta1 < 0:
        raise ScenarioError(f"zeta1: expected a non-negative value, got {s.zeta1!r}")
    v = s.n_blades
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
        raise ScenarioError(f"n_blades: expected a positive whole number, got {v!r}")
    if np.any(s.f <= 0):
        raise ScenarioError(f"f: expected positive frequencies (Hz), got {s.f.tolist()}")
    if np.any(s.F0 < 0):
        raise ScenarioError(f"F0: expected non-negative amplitudes (N), got {s.F0.tolist()}")
    if not np.any(s.F0 > 0):
        raise ScenarioError(
            f"F0: expected at least one positive amplitude (N), got {s.F0.tolist()}: without "
            f"a force the response is zero and every attenuation ratio 0/0"
        )
    ratio = s.f / s.f_rot
    if not np.allclose(ratio, np.rint(ratio), rtol=0, atol=_WHOLE_TOL) or np.any(ratio < 0.5):
        raise ScenarioError(
            f"f: expected whole multiples of the rotor frequency f_rot = {s.f_rot:g} Hz, got "
            f"{s.f.tolist()}"
        )
    order, count = np.unique(s.harmonics, return_counts=True)
    if np.any(count > 1):
        h = int(order[np.argmax(count > 1)])
        raise ScenarioError(
            f"f: harmonic {h} (f_rot = {s.f_rot:g} Hz) appears {int(count[order == h][0])} "
            f"times in {s.f.tolist()}; expected each harmonic once (their forces would add, "
            f"and Eq. (12) would count it twice)"
        )
    if s.n_blades not in order:
        raise ScenarioError(
            f"n_blades: {s.n_blades!r} puts the BPF at {s.n_blades} x f_rot = {s.BPF:g} Hz, "
            f"which is not in f = {s.f.tolist()}; expected a blade count among the harmonic "
            f"orders {order.tolist()}"
        )
