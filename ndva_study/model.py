"""The paper's model, stated once: Eq. (1)–(11).

The primary (m1, k1, c1) stands on the ground; the absorber (m2) rides on it. Three
configurations are named:

``"none"``
    the primary alone (1 DOF);
``"linear"``
    the DVA: spring ``k2 x_rel`` and damper ``c2 ẋ_rel``, Eq. (4);
``"nonlinear"``
    the NDVA: polynomial spring Eq. (5) with the amplitude-dependent damper Eq. (6)–(8).

Every absorber is carried as :class:`Absorber` ``(m2, zeta2, a1, a3, a5)``: the DVA is the
NDVA with ``a1 = k2`` and ``a3 = a5 = 0``, for which Eq. (7) gives back ``c2`` of Eq. (4)
exactly. The state vector is ``y = (x1, ẋ1, x2, ẋ2)`` (m, m/s), ground frame.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from .errors import ScenarioError

if TYPE_CHECKING:  # a type only: the system stands beside the model, below the scenario
    from .system import System

__all__ = [
    "CONFIGURATIONS",
    "Absorber",
    "Configuration",
    "absorber_rows",
    "c_eff",
    "check_spring",
    "damping_force",
    "equations_of_motion",
    "excitation",
    "k_eff",
    "k_eff_minimum",
    "mechanical_energy",
    "power_balance",
    "spring_force",
    "spring_potential",
]

Configuration = Literal["none", "linear", "nonlinear"]
CONFIGURATIONS: tuple[str, ...] = ("none", "linear", "nonlinear")


@dataclass(frozen=True)
class Absorber:
    """An absorber attached to the primary.

    Parameters
    ----------
    m2 : float
        Absorber mass (kg).
    zeta2 : float
        Damping ratio ζ of Eq. (7) (-).
    a1, a3, a5 : float
        Spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵).
    """

    m2: float
    zeta2: float
    a1: float
    a3: float = 0.0
    a5: float = 0.0

    def __post_init__(self) -> None:
        for key in ("m2", "zeta2", "a1", "a3", "a5"):
            v = getattr(self, key)
            if isinstance(v, bool) or not isinstance(v, (int, float, np.number)) \
                    or not math.isfinite(v):
                raise ScenarioError(f"{key}: expected a finite number, got {v!r}")
        for key in ("m2", "a1"):
            v = getattr(self, key)
            if not (math.isfinite(v) and v > 0):
                raise ScenarioError(f"{key}: expected a positive finite value, got {v!r}")
        if not (math.isfinite(self.zeta2) and self.zeta2 >= 0):
            raise ScenarioError(f"zeta2: expected a non-negative value, got {self.zeta2!r}")
        if self.a5 < 0:  # 5 a5 x^4 would soften the spring without bound at large stroke
            raise ScenarioError(f"a5: expected a non-negative value, got {self.a5!r}")
        check_spring(self.a1, self.a3, self.a5)

    @classmethod
    def from_design_row(cls, X: ArrayLike, zeta2: float) -> Absorber:
        """The absorber of a design row ``X = (m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).

        The one way from the GA's rows (:mod:`ndva_study.design`) to an absorber; the way
        back is :attr:`design_row`.

        Parameters
        ----------
        X : array_like, shape (4,)
            Mass and spring coefficients of Eq. (5), in the GA's order.
        zeta2 : float
            Damping ratio ζ of Eq. (7) (-), which the design rows do not carry.

        Returns
        -------
        Absorber

        Raises
        ------
        ValueError
            Unless ``X`` holds four numbers.
        """
        row = np.asarray(X, dtype=float).ravel()
        if row.size != 4:
            raise ValueError(f"X: expected a design row (m2, a1, a3, a5) of 4 numbers, "
                             f"got {X!r}")
        m2, a1, a3, a5 = (float(v) for v in row)
        return cls(m2, zeta2, a1, a3, a5)

    @property
    def design_row(self) -> tuple[float, float, float, float]:
        """The design row ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵) of the GA, Eq. (5).

        The inverse of :meth:`from_design_row` given ``zeta2``, which the row leaves out.
        """
        return (self.m2, self.a1, self.a3, self.a5)

    @property
    def kernel_row(self) -> tuple[float, float, float, float, float]:
        """The row ``(m2, zeta2, a1, a3, a5)`` (kg, -, N/m, N/m³, N/m⁵) of the integrators.

        One row of the ``P`` that :func:`ndva_study.simulate.record_batch` and
        :func:`ndva_study.steady.steady_state_batch` take, Eq. (5)–(7).
        """
        return (self.m2, self.zeta2, self.a1, self.a3, self.a5)

    @property
    def is_linear(self) -> bool:
        """Whether the spring is linear (``a3 = a5 = 0``): the DVA of Eq. (4)."""
        return self.a3 == 0.0 and self.a5 == 0.0

    @property
    def k_eff_min(self) -> float:
        """Smallest tangent stiffness over all strokes (N/m), Eq. (8)."""
        return k_eff_minimum(self.a1, self.a3, self.a5)

    @property
    def omega(self) -> float:
        """Small-stroke natural frequency ``sqrt(a1/m2)`` (rad/s): Eq. (3) for the DVA."""
        return math.sqrt(self.a1 / self.m2)

    @property
    def c2(self) -> float:
        """Small-stroke damping coefficient ``2 zeta2 sqrt(a1 m2)`` (N s/m).

        ``c2`` of Eq. (4) for the DVA (``a1 = k2``); Eq. (7) at zero stroke for the NDVA.
        """
        return 2.0 * self.zeta2 * math.sqrt(self.a1 * self.m2)

    def k_eff(self, x_rel: ArrayLike) -> NDArray:
        """Tangent stiffness of the spring ``a1 + 3 a3 x² + 5 a5 x⁴`` (N/m), Eq. (8).

        Parameters
        ----------
        x_rel : array_like
            Stroke ``x2 - x1`` (m), Eq. (1), any shape.

        Returns
        -------
        numpy.ndarray
            The stiffness (N/m), the shape of ``x_rel``; :func:`k_eff` of this spring.

        Examples
        --------
        The Table 1 spring at rest, and at 3.15 mm, where it is softest (Eq. (8)):

        >>> ab = Absorber(m2=18.9, zeta2=0.005, a1=2.21e5, a3=-8.1e9, a5=2.45e14)
        >>> float(ab.k_eff(0.0)), round(float(ab.k_eff(3.1493e-3)) / ab.k_eff_min, 6)
        (221000.0, 1.0)
        """
        return k_eff(x_rel, self.a1, self.a3, self.a5)

    def c_eff(self, x_rel: ArrayLike) -> NDArray:
        """Amplitude-dependent damping ``2 ζ sqrt(m2 k_eff)`` (N s/m), Eq. (7).

        Parameters
        ----------
        x_rel : array_like
            Stroke ``x2 - x1`` (m), Eq. (1), any shape.

        Returns
        -------
        numpy.ndarray
            The damping coefficient (N s/m), the shape of ``x_rel``; :func:`c_eff` of this
            absorber, and :attr:`c2` at zero stroke.
        """
        return c_eff(x_rel, self.m2, self.zeta2, self.a1, self.a3, self.a5)


def absorber_rows(absorbers: Mapping[str, Absorber]) -> NDArray:
    """Rows ``(m2, zeta2, a1, a3, a5)`` of the batched simulators, one per absorber.

    Parameters
    ----------
    absorbers : mapping of str to Absorber
        In the order of the rows.
    """
    return np.array([a.kernel_row for a in absorbers.values()])


def k_eff_minimum(a1: float, a3: float, a5: float) -> float:
    """Minimum over x of ``k_eff(x) = a1 + 3 a3 x² + 5 a5 x⁴`` (N/m), Eq. (8).

    For ``a3 < 0 < a5`` the minimum sits at ``x² = -3 a3 / (10 a5)`` and equals
    ``a1 - 9 a3² / (20 a5)``; it is positive exactly when ``9 a3² < 20 a1 a5``.
    For ``a3 < 0`` and ``a5 = 0``, or any ``a5 < 0``, the spring softens without bound:
    ``-inf``.

    Parameters
    ----------
    a1, a3, a5 : float
        Spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵).

    Returns
    -------
    float
        The minimum (N/m), or ``-inf``.
    """
    if a5 < 0.0:  # 5 a5 x^4 wins at large stroke whatever a3 is
        return -math.inf
    if a3 >= 0.0:
        return a1
    if a5 <= 0.0:
        return -math.inf
    return a1 - 9.0 * a3 * a3 / (20.0 * a5)


def check_spring(a1: float, a3: float, a5: float) -> None:
    """Raise :class:`ScenarioError` unless ``k_eff`` (Eq. (8)) stays positive at every stroke.

    Parameters
    ----------
    a1, a3, a5 : float
        Spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵).

    Raises
    ------
    ScenarioError
        If :func:`k_eff_minimum` is not positive.
    """
    kmin = k_eff_minimum(a1, a3, a5)
    if not kmin > 0:
        raise ScenarioError(
            f"a3: k_eff = a1 + 3 a3 x^2 + 5 a5 x^4 (Eq. (8)) turns non-positive "
            f"(minimum {kmin:.4g} N/m) for a1={a1!r}, a3={a3!r}, a5={a5!r}; "
            f"expected 9 a3^2 < 20 a1 a5 when a3 < 0"
        )


def spring_force(x_rel: ArrayLike, a1: float, a3: float = 0.0, a5: float = 0.0) -> NDArray:
    """Absorber spring force ``F_s = a1 x + a3 x³ + a5 x⁵`` (N), Eq. (5) (Eq. (4) if linear).

    Parameters
    ----------
    x_rel : array_like
        Stroke ``x2 - x1`` (m), Eq. (1), any shape.
    a1, a3, a5 : float
        Spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵); ``a3 = a5 = 0`` for the DVA.

    Returns
    -------
    numpy.ndarray
        The force (N), the shape of ``x_rel``.
    """
    x = np.asarray(x_rel, dtype=float)
    x2 = x * x
    return x * (a1 + x2 * (a3 + a5 * x2))


def k_eff(x_rel: ArrayLike, a1: float, a3: float = 0.0, a5: float = 0.0) -> NDArray:
    """Tangent stiffness ``k_eff = dF_s/dx = a1 + 3 a3 x² + 5 a5 x⁴`` (N/m), Eq. (8).

    Parameters
    ----------
    x_rel : array_like
        Stroke ``x2 - x1`` (m), Eq. (1), any shape.
    a1, a3, a5 : float
        Spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵); ``a3 = a5 = 0`` for the DVA.

    Returns
    -------
    numpy.ndarray
        The stiffness (N/m), the shape of ``x_rel``.
    """
    # The arithmetic of the kernels' k_eff (ndva_study._kernels), so the two agree to the bit.
    x = np.asarray(x_rel, dtype=float)
    x2 = x * x
    return a1 + x2 * (3.0 * a3 + 5.0 * a5 * x2)


def spring_potential(x_rel: ArrayLike, a1: float, a3: float = 0.0, a5: float = 0.0) -> NDArray:
    """Energy stored in the spring ``a1 x²/2 + a3 x⁴/4 + a5 x⁶/6`` (J), the integral of Eq. (5).

    Parameters
    ----------
    x_rel : array_like
        Stroke ``x2 - x1`` (m), Eq. (1), any shape.
    a1, a3, a5 : float
        Spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵); ``a3 = a5 = 0`` for the DVA.

    Returns
    -------
    numpy.ndarray
        The energy (J), the shape of ``x_rel``.
    """
    x2 = np.asarray(x_rel, dtype=float) ** 2
    return x2 * (a1 / 2.0 + x2 * (a3 / 4.0 + a5 * x2 / 6.0))


def c_eff(x_rel: ArrayLike, m2: float, zeta2: float, a1: float, a3: float = 0.0,
          a5: float = 0.0) -> NDArray:
    """Amplitude-dependent damping ``c_eff = 2 ζ sqrt(m2 k_eff)`` (N s/m), Eq. (7).

    For ``a3 = a5 = 0`` this is the constant ``c2`` of Eq. (4).

    Parameters
    ----------
    x_rel : array_like
        Stroke ``x2 - x1`` (m), Eq. (1), any shape.
    m2 : float
        Absorber mass (kg).
    zeta2 : float
        Damping ratio ζ of Eq. (7) (-).
    a1, a3, a5 : float
        Spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵), which set ``k_eff``, Eq. (8).

    Returns
    -------
    numpy.ndarray
        The damping coefficient (N s/m), the shape of ``x_rel``; NaN where ``k_eff < 0``.
    """
    return 2.0 * zeta2 * np.sqrt(m2 * k_eff(x_rel, a1, a3, a5))


def damping_force(x_rel: ArrayLike, v_rel: ArrayLike, m2: float, zeta2: float, a1: float,
                  a3: float = 0.0, a5: float = 0.0) -> NDArray:
    """Absorber damper force ``F_d = c_eff ẋ_rel`` (N), Eq. (6) (Eq. (4) if linear).

    Parameters
    ----------
    x_rel : array_like
        Stroke ``x2 - x1`` (m), Eq. (1), any shape.
    v_rel : array_like
        Stroke velocity ``ẋ2 - ẋ1`` (m/s), broadcast against ``x_rel``.
    m2 : float
        Absorber mass (kg).
    zeta2 : float
        Damping ratio ζ of Eq. (7) (-).
    a1, a3, a5 : float
        Spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵), which set ``k_eff``, Eq. (8).

    Returns
    -------
    numpy.ndarray
        The force (N), the broadcast shape of ``x_rel`` and ``v_rel``.
    """
    return c_eff(x_rel, m2, zeta2, a1, a3, a5) * np.asarray(v_rel, dtype=float)


def excitation(t: ArrayLike, f: ArrayLike, F0: ArrayLike) -> NDArray:
    """Rotor excitation ``F(t) = Σ F0_i cos(2π f_i t)`` (N), Eq. (9).

    Parameters
    ----------
    t : array_like
        Time (s), any shape.
    f, F0 : array_like
        Frequencies (Hz) and amplitudes (N), equal lengths.
    """
    t = np.asarray(t, dtype=float)
    phase = 2.0 * np.pi * np.multiply.outer(t, np.asarray(f, dtype=float))
    return np.cos(phase) @ np.asarray(F0, dtype=float)


def equations_of_motion(system: System, absorber: Absorber | None):
    """Right-hand side ``dy/dt = g(t, y)`` of Eq. (10)–(11) for ``solve_ivp``.

    Parameters
    ----------
    system : System
        The primary (m1, k1, c1) and the excitation harmonics, Eq. (9).
    absorber : Absorber or None
        The absorber on the primary; None for the primary alone.

    Returns
    -------
    callable
        A function of ``(t, y)`` (s; m, m/s) returning ``dy/dt``; ``y = (x1, ẋ1)`` without
        an absorber and ``(x1, ẋ1, x2, ẋ2)`` with one. Where ``k_eff <= 0`` the absorber's
        accelerations are NaN.
    """
    m1, k1, c1 = system.m1, system.k1, system.c1
    w = 2.0 * np.pi * system.f
    F0 = system.F0

    if absorber is None:
        def rhs_primary(t: float, y: NDArray) -> NDArray:
            F = F0 @ np.cos(w * t)
            return np.array([y[1], (F - c1 * y[1] - k1 * y[0]) / m1])
        return rhs_primary

    m2, z, a1, a3, a5 = absorber.kernel_row

    def rhs(t: float, y: NDArray) -> NDArray:
        x1, v1, x2, v2 = y
        xr, vr = x2 - x1, v2 - v1
        Fs = spring_force(xr, a1, a3, a5)
        Fd = c_eff(xr, m2, z, a1, a3, a5) * vr if k_eff(xr, a1, a3, a5) > 0 else math.nan
        F = F0 @ np.cos(w * t)
        return np.array([v1, (F - c1 * v1 - k1 * x1 + Fd + Fs) / m1, v2, -(Fd + Fs) / m2])

    return rhs


def mechanical_energy(system: System, absorber: Absorber | None, y: NDArray) -> NDArray:
    """Kinetic plus potential energy of the system (J).

    Parameters
    ----------
    system : System
        The primary (m1, k1).
    absorber : Absorber or None
        The absorber on the primary; None for the primary alone.
    y : numpy.ndarray, shape (..., 2) or (..., 4)
        States ``(x1, ẋ1)`` or ``(x1, ẋ1, x2, ẋ2)`` (m, m/s), ground frame.

    Returns
    -------
    numpy.ndarray, shape (...)
        The energy (J) of each state.
    """
    y = np.asarray(y, dtype=float)
    E = 0.5 * system.m1 * y[..., 1] ** 2 + 0.5 * system.k1 * y[..., 0] ** 2
    if absorber is not None:
        xr = y[..., 2] - y[..., 0]
        E = E + 0.5 * absorber.m2 * y[..., 3] ** 2 + spring_potential(
            xr, absorber.a1, absorber.a3, absorber.a5
        )
    return E


def power_balance(system: System, absorber: Absorber | None, t: NDArray,
                  y: NDArray) -> tuple[NDArray, NDArray]:
    """Input power ``F ẋ1`` and dissipated power ``c1 ẋ1² + c_eff ẋ_rel²`` (W).

    Along any solution ``dE/dt = P_in - P_diss``, which tests use as an invariant.

    Parameters
    ----------
    system : System
        The primary (m1, k1, c1) and, for the input power, the excitation.
    absorber : Absorber or None
        The absorber on the primary; None for the primary alone.
    t : numpy.ndarray, shape (...)
        Times of the states (s).
    y : numpy.ndarray, shape (..., 2) or (..., 4)
        States ``(x1, ẋ1)`` or ``(x1, ẋ1, x2, ẋ2)`` (m, m/s), ground frame.

    Returns
    -------
    P_in, P_diss : numpy.ndarray, shape (...)
        Input and dissipated power (W) at each state.
    """
    y = np.asarray(y, dtype=float)
    P_in = excitation(t, system.f, system.F0) * y[..., 1]
    P_diss = system.c1 * y[..., 1] ** 2
    if absorber is not None:
        xr, vr = y[..., 2] - y[..., 0], y[..., 3] - y[..., 1]
        ce = c_eff(xr, *absorber.kernel_row)
        P_diss = P_diss + ce * vr**2
    return P_in, P_diss
