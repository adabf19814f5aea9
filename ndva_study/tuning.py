"""Linear absorber tuning: the paper's BPF notch and the classic optima, for comparison.

The paper tunes its linear DVA to the blade-passing frequency (Sec. 1, Sec. 4):
``k2 = m2 (2π BPF)²`` with the NDVA's ``m2`` and ``zeta2`` (Table 1). The classic designs
target the primary's own resonance instead; they are written here as functions of the
mass ratio ``mu = m2/m1`` and return

* ``f = ω_a/ω_n``, the absorber's natural frequency Eq. (3) over the primary's Eq. (2);
* ``zeta2 = c2 / (2 sqrt(k2 m2)) = c2 / (2 m2 ω_a)``, the scenario's damping ratio
  (Eq. (4), Eq. (7)).

Every source's own damping convention is stated in its docstring and converted to
``zeta2``. All optima minimise a norm of the dimensionless receptance ``k1 X1/F`` of the
primary under a force on it, as a function of ``Ω = ω/ω_n`` (:func:`magnification`).

Which function to call
----------------------
* :func:`tuned_absorber` — the tuned DVA as an :class:`~ndva_study.model.Absorber`, to pass
  as the configuration to the simulation and FRF functions. Use it whenever the NDVA of
  the same scenario is compared with the DVA: the scenario (and its NDVA) is untouched.
* :func:`tuned_scenario` — a Scenario whose ``k2`` and ``zeta2`` (and ``m2`` if ``mu`` is
  given) are those of the tuned DVA, for notebooks and sweeps that carry one Scenario.
  ``zeta2`` and ``m2`` are shared with the NDVA (Eq. (7)), so an optimum other than
  ``"bpf"`` also changes the NDVA's damping, and ``mu`` changes its mass.
* :func:`tuning_table` — every method side by side, for notebook 02.

The module is longer than the others (about 640 lines) because it holds the five tuning
rules, their numerical counterparts and the tables that set them side by side: one
concept, the linear absorber's tuning, which readers look up as a whole.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from typing import Literal, NamedTuple, get_args

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from scipy.linalg import solve_continuous_lyapunov
from scipy.optimize import minimize

from .checks import check_choice
from .frf import receptance, receptance_2dof
from .model import Absorber
from .scenario import Scenario
from .spectrum import attenuation_ratio

__all__ = [
    "METHODS",
    "DVAParameters",
    "Tuning",
    "TuningMethod",
    "attenuation_table",
    "bpf_tuning",
    "den_hartog",
    "dva_parameters",
    "h2_norm",
    "h2_numerical",
    "h2_warburton",
    "hinf_nishihara_asami",
    "hinf_numerical",
    "magnification",
    "peak_magnification",
    "tuned_absorber",
    "tuned_scenario",
    "tuning_table",
]

#: How a linear DVA is tuned (:func:`dva_parameters`).
TuningMethod = Literal["bpf", "den_hartog", "hinf", "h2", "hinf_numerical", "h2_numerical"]
#: The tuning methods, in the order of :func:`tuning_table`.
METHODS: tuple[str, ...] = get_args(TuningMethod)
_METHOD_LABELS = {
    "bpf": "BPF notch (paper)",
    "den_hartog": "Den Hartog fixed points",
    "hinf": "exact H-inf (Nishihara & Asami)",
    "h2": "H2 white noise (Warburton)",
    "hinf_numerical": "numerical H-inf, damped primary",
    "h2_numerical": "numerical H2, damped primary",
}


class Tuning(NamedTuple):
    """A dimensionless absorber tuning.

    Attributes
    ----------
    f : float
        Frequency ratio ``ω_a/ω_n = sqrt(k2/m2) / sqrt(k1/m1)`` (-), Eq. (2)–(3).
    zeta2 : float
        Absorber damping ratio ``c2 / (2 sqrt(k2 m2))`` (-), the scenario's convention.
    """

    f: float
    zeta2: float


class DVAParameters(NamedTuple):
    """Physical parameters of a linear DVA, Eq. (3)–(4).

    Attributes
    ----------
    k2 : float
        Spring stiffness (N/m).
    m2 : float
        Mass (kg).
    zeta2 : float
        Damping ratio ``c2 / (2 sqrt(k2 m2))`` (-).
    """

    k2: float
    m2: float
    zeta2: float

    @property
    def c2(self) -> float:
        """Damping coefficient ``2 zeta2 sqrt(k2 m2)`` (N s/m), Eq. (4)."""
        return 2.0 * self.zeta2 * math.sqrt(self.k2 * self.m2)

    @property
    def omega_dva(self) -> float:
        """Natural frequency ``sqrt(k2/m2)`` (rad/s), Eq. (3)."""
        return math.sqrt(self.k2 / self.m2)


# -- checks -----------------------------------------------------------------------

def _check_mu(mu: float) -> float:
    if isinstance(mu, bool) or not isinstance(mu, (int, float, np.floating, np.integer)):
        raise ValueError(f"mu: expected a positive mass ratio m2/m1, got {mu!r}")
    mu = float(mu)
    if not (math.isfinite(mu) and mu > 0):
        raise ValueError(f"mu: expected a positive finite mass ratio m2/m1, got {mu!r}")
    return mu


def _check_zeta1(zeta1: float) -> float:
    zeta1 = float(zeta1)
    if not (math.isfinite(zeta1) and zeta1 >= 0):
        raise ValueError(f"zeta1: expected a non-negative finite damping ratio, got {zeta1!r}")
    return zeta1


# -- closed forms (undamped primary) ----------------------------------------------

def den_hartog(mu: float) -> Tuning:
    """Den Hartog's fixed-point tuning (Ormondroyd & Den Hartog 1928; Brock 1946).

    ``f = 1/(1+μ)`` puts the two fixed points P, Q of ``|k1 X1/F|`` (where every damping
    gives the same height ``sqrt(1 + 2/μ)``) at equal height; the damping is Brock's
    average of the two values that make P and Q maxima. The source states it against
    the critical damping of the absorber mass at the *primary's* frequency,
    ``c_c = 2 m2 ω_n``: ``c2/c_c = sqrt(3μ / (8 (1+μ)³))`` (0.13253 for μ = 0.055).
    With ``ω_a = f ω_n`` the scenario's ratio is that value over ``f``:

    ``zeta2 = sqrt(3μ / (8 (1+μ)))`` (0.13982 for μ = 0.055).

    Parameters
    ----------
    mu : float
        Mass ratio ``m2/m1`` (-), Table 1.

    Returns
    -------
    Tuning
        ``(f, zeta2)``.
    """
    mu = _check_mu(mu)
    return Tuning(1.0 / (1.0 + mu), math.sqrt(3.0 * mu / (8.0 * (1.0 + mu))))


def hinf_nishihara_asami(mu: float) -> Tuning:
    """Exact H∞ optimum of the undamped primary (Nishihara & Asami, J. Vib. Acoust. 124:576,
    2002).

    Minimises ``max_Ω |k1 X1/F|`` exactly (the fixed-point method only approximately):

    ``f = 2/(1+μ) sqrt(2 (16 + 23μ + 9μ² + 2(2+μ) sqrt(4+3μ)) / (3 (64 + 80μ + 27μ²)))``,
    ``zeta2 = ¼ sqrt((8 + 9μ − 4 sqrt(4+3μ)) / (1+μ))``.

    The damping is in the absorber's own convention ``c2 / (2 m2 ω_a)``, the scenario's
    ``zeta2`` (checked against a brute-force optimum in the tests). For μ = 0.055:
    f = 0.94786, zeta2 = 0.14017.

    Parameters
    ----------
    mu : float
        Mass ratio ``m2/m1`` (-).

    Returns
    -------
    Tuning
    """
    mu = _check_mu(mu)
    s = math.sqrt(4.0 + 3.0 * mu)
    f = (2.0 / (1.0 + mu)) * math.sqrt(
        2.0 * (16.0 + 23.0 * mu + 9.0 * mu**2 + 2.0 * (2.0 + mu) * s)
        / (3.0 * (64.0 + 80.0 * mu + 27.0 * mu**2))
    )
    zeta2 = 0.25 * math.sqrt((8.0 + 9.0 * mu - 4.0 * s) / (1.0 + mu))
    return Tuning(f, zeta2)


def h2_warburton(mu: float) -> Tuning:
    """H2 optimum for a white-noise force on the undamped primary (Warburton, Earthquake
    Eng. Struct. Dyn. 10:381, 1982).

    Minimises the mean-square displacement of the primary, ``∫ |k1 X1/F|² dΩ``:

    ``f = sqrt(1 + μ/2) / (1+μ)``,
    ``zeta2 = sqrt(μ (1 + 3μ/4) / (4 (1+μ) (1 + μ/2)))``,

    the damping in the absorber's own convention ``c2 / (2 m2 ω_a)``, the scenario's
    ``zeta2`` (checked against a brute-force optimum in the tests). For μ = 0.055:
    f = 0.96081, zeta2 = 0.11492.

    Parameters
    ----------
    mu : float
        Mass ratio ``m2/m1`` (-).

    Returns
    -------
    Tuning
    """
    mu = _check_mu(mu)
    return Tuning(
        math.sqrt(1.0 + mu / 2.0) / (1.0 + mu),
        math.sqrt(mu * (1.0 + 0.75 * mu) / (4.0 * (1.0 + mu) * (1.0 + mu / 2.0))),
    )


# -- dimensionless response and its norms -----------------------------------------

def magnification(Omega: ArrayLike, mu: float, f: float, zeta2: float,
                  zeta1: float = 0.0) -> NDArray:
    """Dimensionless complex receptance ``k1 X1/F`` of the primary with a linear DVA.

    :func:`ndva_study.frf.receptance_2dof` with ``m1 = k1 = 1``: ``c1 = 2 zeta1``,
    ``m2 = μ``, ``k2 = μ f²``, ``c2 = 2 zeta2 μ f``; Eq. (4), (10)–(11).

    Parameters
    ----------
    Omega : array_like
        Frequency ratio ``ω/ω_n`` (-).
    mu, f, zeta2, zeta1 : float
        Mass ratio, tuning ratio ``ω_a/ω_n``, absorber and primary damping ratios (-).
        ``f`` and ``zeta2`` may be arrays that broadcast against ``Omega``.
    """
    f = np.asarray(f, dtype=float)
    zeta2 = np.asarray(zeta2, dtype=float)
    return receptance_2dof(Omega, 1.0, 1.0, 2.0 * zeta1, mu, mu * f * f, 2.0 * zeta2 * mu * f)


def _undamped_modes(mu: float, f: float) -> tuple[float, float]:
    """Natural frequency ratios Ω1 < Ω2 of the undamped 2-DOF system."""
    b = 1.0 + (1.0 + mu) * f * f
    d = math.sqrt(max(b * b - 4.0 * f * f, 0.0))
    return math.sqrt((b - d) / 2.0), math.sqrt((b + d) / 2.0)


def peak_magnification(mu: float, f: float, zeta2: float,
                       zeta1: float = 0.0) -> tuple[float, float]:
    """H∞ norm of the primary: ``max_Ω |k1 X1/F|`` and the ``Ω`` where it occurs.

    A grid over ``0 ≤ Ω ≤ 2 Ω2``, dense around both undamped natural frequencies, brackets
    every local maximum, which zooming grids then refine.

    Parameters
    ----------
    mu, f, zeta2, zeta1 : float
        Mass ratio, tuning ratio ``ω_a/ω_n``, absorber and primary damping ratios (-).

    Returns
    -------
    peak : float
        Largest dynamic magnification (-); ``inf`` for an undamped system.
    Omega : float
        Its frequency ratio ``ω/ω_n`` (-).
    """
    if zeta1 == 0.0 and zeta2 == 0.0:
        return math.inf, _undamped_modes(mu, f)[0]
    om1, om2 = _undamped_modes(mu, f)
    grid = np.unique(np.concatenate([
        np.linspace(0.0, 2.0 * om2, 2001),
        np.linspace(0.8 * om1, 1.2 * om1, 1001),
        np.linspace(0.8 * om2, 1.2 * om2, 1001),
    ]))
    # Near-duplicate points from the merged grids would make rounding ties look like maxima.
    grid = grid[np.concatenate([[True], np.diff(grid) > 1e-7 * om2])]
    a = np.abs(magnification(grid, mu, f, zeta2, zeta1))
    i_best = int(np.argmax(a))
    best, where = float(a[i_best]), float(grid[i_best])
    interior = np.flatnonzero((a[1:-1] >= a[:-2]) & (a[1:-1] >= a[2:])) + 1
    for i in interior:
        # Zooming grids shrink the bracket 20-fold per round, all points at once: the
        # maximum of a smooth peak is then known to far below 1e-12 relative.
        lo, hi = grid[i - 1], grid[i + 1]
        for _ in range(6):
            w = np.linspace(lo, hi, 41)
            aw = np.abs(magnification(w, mu, f, zeta2, zeta1))
            j = int(np.argmax(aw))
            if aw[j] > best:
                best, where = float(aw[j]), float(w[j])
            lo, hi = w[max(j - 1, 0)], w[min(j + 1, w.size - 1)]
    return best, where


def h2_norm(mu: float, f: float, zeta2: float, zeta1: float = 0.0) -> float:
    """Squared H2 norm of the primary, ``∫_0^∞ |k1 X1/F|² dΩ`` (-).

    From the state covariance of Eq. (10)–(11) under a unit white-noise force: with
    ``A P + P Aᵀ + B Bᵀ = 0``, ``∫_{-∞}^{∞} |H|² dω = 2π P[x1, x1]``. For the primary
    alone this is ``π / (4 zeta1)``.

    Parameters
    ----------
    mu, f, zeta2, zeta1 : float
        Mass ratio, tuning ratio ``ω_a/ω_n``, absorber and primary damping ratios (-).

    Returns
    -------
    float
        The squared norm (-); ``inf`` when the system is not asymptotically stable.
    """
    k2, c2, c1 = mu * f * f, 2.0 * zeta2 * mu * f, 2.0 * zeta1
    Minv = np.diag([1.0, 1.0 / mu])
    K = np.array([[1.0 + k2, -k2], [-k2, k2]])
    C = np.array([[c1 + c2, -c2], [-c2, c2]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])
    if not np.all(np.linalg.eigvals(A).real < 0):
        return math.inf
    B = np.array([[0.0], [0.0], [1.0], [0.0]])
    P = solve_continuous_lyapunov(A, -B @ B.T)
    return float(math.pi * P[0, 0])


# -- numerical optima (damped primary) --------------------------------------------

def _nelder_mead(objective, start: Tuning) -> Tuning:
    # Scaled by its starting value so that the tolerance is relative whatever mu.
    scale = objective(*start)

    def obj(x: NDArray) -> float:
        if x[0] <= 0 or x[1] <= 0:
            return math.inf
        return objective(float(x[0]), float(x[1])) / scale

    res = minimize(obj, np.array(start), method="Nelder-Mead",
                   options={"xatol": 1e-10, "fatol": 1e-12, "maxiter": 4000})
    if not res.success:
        raise RuntimeError(f"tuning optimum not converged: {res.message}")
    return Tuning(float(res.x[0]), float(res.x[1]))


@functools.lru_cache(maxsize=256)
def hinf_numerical(mu: float, zeta1: float = 0.0) -> Tuning:
    """Numerical H∞ optimum for a damped primary: ``min_(f, zeta2) max_Ω |k1 X1/F|``.

    Nelder–Mead over ``(f, zeta2)`` on :func:`peak_magnification`, started from Den
    Hartog's tuning. For ``zeta1 = 0`` it reproduces :func:`hinf_nishihara_asami`; for
    ``zeta1 > 0`` it is the optimum the closed forms only approximate (cf. Asami,
    Nishihara & Baz, J. Vib. Acoust. 124:284, 2002).

    Parameters
    ----------
    mu : float
        Mass ratio ``m2/m1`` (-).
    zeta1 : float
        Primary damping ratio (-), Table 1.

    Returns
    -------
    Tuning
    """
    mu, zeta1 = _check_mu(mu), _check_zeta1(zeta1)
    return _nelder_mead(lambda f, z: peak_magnification(mu, f, z, zeta1)[0], den_hartog(mu))


@functools.lru_cache(maxsize=256)
def h2_numerical(mu: float, zeta1: float = 0.0) -> Tuning:
    """Numerical H2 optimum for a damped primary: ``min_(f, zeta2) ∫ |k1 X1/F|² dΩ``.

    Nelder–Mead on :func:`h2_norm`, started from :func:`h2_warburton`, which it
    reproduces for ``zeta1 = 0``.
    """
    mu, zeta1 = _check_mu(mu), _check_zeta1(zeta1)
    return _nelder_mead(lambda f, z: h2_norm(mu, f, z, zeta1), h2_warburton(mu))


# -- scenario level ----------------------------------------------------------------

def bpf_tuning(scenario: Scenario, mu: float | None = None) -> DVAParameters:
    """The paper's DVA: tuned to the blade-passing frequency (Sec. 1, Sec. 4).

    ``k2 = m2 (2π BPF)²`` so that ``ω_DVA`` (Eq. (3)) equals ``2π BPF`` and, for a
    lightly damped absorber, the primary has an anti-resonance at the BPF; ``m2`` and
    ``zeta2`` are the scenario's (the NDVA's, Table 1), or ``m2 = mu m1`` if ``mu`` is given.

    Parameters
    ----------
    scenario : Scenario
        Gives the BPF, m1, zeta2 and, unless ``mu`` is given, m2.
    mu : float, optional
        Mass ratio ``m2/m1`` (-). Default: the scenario's.

    Returns
    -------
    DVAParameters

    Raises
    ------
    ValueError
        For a ``mu`` that is not a positive finite number.
    """
    m2 = scenario.ndva.m2 if mu is None else _check_mu(mu) * scenario.system.m1
    return DVAParameters(m2 * (2.0 * math.pi * scenario.system.BPF) ** 2, m2, scenario.ndva.zeta2)


def _dimensionless(method: str, mu: float, zeta1: float) -> Tuning:
    if method == "den_hartog":
        return den_hartog(mu)
    if method == "hinf":
        return hinf_nishihara_asami(mu)
    if method == "h2":
        return h2_warburton(mu)
    if method == "hinf_numerical":
        return hinf_numerical(mu, zeta1)
    return h2_numerical(mu, zeta1)


def dva_parameters(scenario: Scenario, method: TuningMethod = "bpf",
                   mu: float | None = None) -> DVAParameters:
    """``(k2, m2, zeta2)`` of the linear DVA tuned by ``method`` on ``scenario``'s primary.

    Parameters
    ----------
    scenario : Scenario
        Gives m1, k1 (``ω_n``, Eq. (2)), zeta1, the BPF and, unless ``mu`` is given, m2.
    method : {"bpf", "den_hartog", "hinf", "h2", "hinf_numerical", "h2_numerical"}
        ``"bpf"``: :func:`bpf_tuning` (the paper's; keeps the scenario's ``zeta2``).
        ``"den_hartog"``, ``"hinf"``, ``"h2"``: the closed forms for an undamped primary
        (:func:`den_hartog`, :func:`hinf_nishihara_asami`, :func:`h2_warburton`).
        ``"hinf_numerical"``, ``"h2_numerical"``: the optima for the scenario's ``zeta1``.
    mu : float, optional
        Mass ratio ``m2/m1``; the absorber mass becomes ``mu m1``. Default: the scenario's.

    Returns
    -------
    DVAParameters
        ``k2 = m2 (f ω_n)²`` and the method's ``zeta2`` for the classic optima.

    Raises
    ------
    ValueError
        For an unknown ``method`` (the message lists the options) or a bad ``mu``.
    """
    check_choice(method, "method", TuningMethod)
    if method == "bpf":
        return bpf_tuning(scenario, mu)
    m2 = scenario.ndva.m2 if mu is None else _check_mu(mu) * scenario.system.m1
    t = _dimensionless(method, m2 / scenario.system.m1, scenario.system.zeta1)
    return DVAParameters(m2 * (t.f * scenario.system.omega_n) ** 2, m2, t.zeta2)


def tuned_absorber(scenario: Scenario, method: TuningMethod = "bpf",
                   mu: float | None = None) -> Absorber:
    """The tuned linear DVA as an :class:`~ndva_study.model.Absorber` ``(m2, zeta2, a1=k2)``.

    Pass it as the configuration to ``simulate``, ``steady_state``, ``attenuation`` or
    ``frf.receptance``. Prefer it to :func:`tuned_scenario` whenever the NDVA of the same
    scenario is also evaluated: the scenario, and with it the NDVA's ``m2`` and Eq. (7)
    ``zeta2``, is left as it is.

    Parameters
    ----------
    scenario : Scenario
        Gives the primary, the BPF, zeta2 and, unless ``mu`` is given, m2.
    method : {"bpf", "den_hartog", "hinf", "h2", "hinf_numerical", "h2_numerical"}
        One of :data:`METHODS`, as for :func:`dva_parameters`.
    mu : float, optional
        Mass ratio ``m2/m1`` (-). Default: the scenario's.

    Returns
    -------
    Absorber
        A linear absorber (``a3 = a5 = 0``).

    Raises
    ------
    ValueError
        For an unknown ``method`` or a bad ``mu``.

    Examples
    --------
    Tuned to the BPF, Eq. (4): ``sqrt(k2/m2) / 2π`` is the BPF (Hz).

    >>> import math
    >>> from ndva_study import load_scenario, reference_scenario_path, tuned_absorber
    >>> s = load_scenario(reference_scenario_path())
    >>> dva = tuned_absorber(s, "bpf")
    >>> round(math.sqrt(dva.a1 / dva.m2) / (2 * math.pi), 9), dva.a3, dva.a5
    (17.2, 0.0, 0.0)
    """
    p = dva_parameters(scenario, method, mu)
    return Absorber(m2=p.m2, zeta2=p.zeta2, a1=p.k2)


def tuned_scenario(scenario: Scenario, method: TuningMethod = "bpf",
                   mu: float | None = None) -> Scenario:
    """``scenario`` with its linear DVA retuned: ``k2``, ``zeta2`` and, if ``mu``, ``m2``.

    Returns ``scenario.with_values(k2=..., zeta2=..., m2=mu m1)``, so that
    ``"linear"`` names the tuned DVA everywhere. Caution: ``m2`` and ``zeta2`` are shared by
    the DVA and the NDVA (Eq. (7), Table 1). The classic optima carry ``zeta2 ≈ 0.1``, which
    then also damps the NDVA twenty times more than the paper's 0.005, and ``mu`` moves
    the NDVA's frequency ``sqrt(a1/m2)``. To compare a tuned DVA with the scenario's NDVA
    use :func:`tuned_absorber`; ``tuned_scenario(s, "bpf", mu)`` is the safe use in sweeps
    (the paper's same-mass, same-damping DVA). Provenance records of the changed keys, if
    the scenario has them, say how they were derived.

    Parameters
    ----------
    scenario : Scenario
        The scenario to retune; it is not modified.
    method : {"bpf", "den_hartog", "hinf", "h2", "hinf_numerical", "h2_numerical"}
        One of :data:`METHODS`, as for :func:`dva_parameters`.
    mu : float, optional
        Mass ratio ``m2/m1`` (-); given, it also sets the scenario's ``m2``. Default: the
        scenario's, with ``m2`` unchanged.

    Returns
    -------
    Scenario

    Raises
    ------
    ValueError
        For an unknown ``method`` or a bad ``mu``.
    """
    p = dva_parameters(scenario, method, mu)
    changes: dict[str, float] = {"k2": p.k2, "zeta2": p.zeta2}
    if mu is not None:
        changes["m2"] = p.m2
    label = _METHOD_LABELS[method]
    formulas = {
        "k2": f"m2 (f omega_n)^2 by tuning.dva_parameters(method={method!r}): {label}"
              if method != "bpf" else "m2 (2 pi BPF)^2: DVA tuned to the blade-passing frequency",
        "zeta2": f"tuning.dva_parameters(method={method!r}): {label}",
        "m2": f"mu m1 with mu = {mu!r} (tuning.tuned_scenario)",
    }
    prov = dict(scenario.provenance)
    for key, value in changes.items():
        if key in prov and not (key == "zeta2" and value == scenario.ndva.zeta2):
            prov[key] = {"unit": prov[key]["unit"], "provenance": "derived",
                         "formula": formulas[key]}
    return dataclasses.replace(scenario.with_values(**changes), provenance=prov)


def tuning_table(scenario: Scenario, methods: tuple[str, ...] = METHODS,
                 mu: float | None = None) -> pd.DataFrame:
    """Every tuning method side by side on ``scenario``'s primary (notebook 02).

    Parameters
    ----------
    scenario : Scenario
        Gives the primary, the BPF, zeta2 and, unless ``mu`` is given, m2.
    methods : tuple of str
        Methods of :data:`METHODS`, one row each, in this order.
    mu : float, optional
        Mass ratio ``m2/m1`` (-) of every DVA. Default: the scenario's.

    Returns
    -------
    pandas.DataFrame
        One row per method, with columns

        * ``method``, ``label``: method key and a readable name;
        * ``f``: ``ω_a/ω_n`` (-); ``zeta2``: ``c2 / (2 sqrt(k2 m2))`` (-);
        * ``f_dva``: ``ω_a / 2π`` (Hz); ``k2`` (N/m); ``c2`` (N s/m);
        * ``peak``: ``max_ω |k1 X1/F|`` on the damped primary (scenario's ``zeta1``) (-);
        * ``attenuation_bpf``: ``100 (1 - |X1 with DVA| / |X1 alone|)`` at the BPF (%),
          the steady state from the exact FRF (:func:`ndva_study.frf.receptance`).

    Raises
    ------
    ValueError
        For an unknown method or a bad ``mu``.
    """
    w_bpf = 2.0 * math.pi * scenario.system.BPF
    x_alone = abs(complex(receptance(scenario, None, w_bpf)))
    rows = []
    for method in methods:
        p = dva_parameters(scenario, method, mu)
        absorber = Absorber(m2=p.m2, zeta2=p.zeta2, a1=p.k2)
        x_dva = abs(complex(receptance(scenario, absorber, w_bpf)))
        f = p.omega_dva / scenario.system.omega_n
        rows.append({
            "method": method,
            "label": _METHOD_LABELS[method],
            "f": f,
            "zeta2": p.zeta2,
            "f_dva": p.omega_dva / (2.0 * math.pi),
            "k2": p.k2,
            "c2": p.c2,
            "peak": peak_magnification(p.m2 / scenario.system.m1, f, p.zeta2,
                                       scenario.system.zeta1)[0],
            "attenuation_bpf": float(attenuation_ratio(x_dva, x_alone)),
        })
    return pd.DataFrame(rows)


def attenuation_table(scenario: Scenario, methods: tuple[str, ...] = METHODS,
                      mu: float | None = None) -> pd.DataFrame:
    """Steady-state attenuation (%) per harmonic of each tuned DVA, exact from the FRF.

    One row per harmonic (index: harmonic order per rev), one column per method, plus the
    Eq. (12) fitness with equal weights (Eq. (13)) in the row ``"Eq. (12) (um)"``, and the
    primary alone's in the column ``"none"``.

    Parameters
    ----------
    scenario : Scenario
        Gives the primary, the excitation harmonics, zeta2 and, unless ``mu`` is given, m2.
    methods : tuple of str
        Methods of :data:`METHODS`, one column each, in this order.
    mu : float, optional
        Mass ratio ``m2/m1`` (-) of every DVA. Default: the scenario's.

    Returns
    -------
    pandas.DataFrame
        Attenuation (%) per harmonic, and the fitness (µm) in the last row.

    Raises
    ------
    ValueError
        For an unknown method or a bad ``mu``.
    """
    from .frf import linear_amplitudes

    A0 = linear_amplitudes(scenario, None)
    cols = {"none": np.full(A0.size, 0.0)}
    fit = {"none": float(np.mean(A0)) * 1e6}
    for method in methods:
        A = linear_amplitudes(scenario, tuned_absorber(scenario, method, mu))
        cols[method] = attenuation_ratio(A, A0)
        fit[method] = float(np.mean(A)) * 1e6
    table = pd.DataFrame(cols, index=pd.Index(scenario.system.harmonics, name="harmonic"))
    table.loc["Eq. (12) (um)"] = fit
    return table
