"""The GA's genes: four dimensionless numbers for one absorber, and their box.

The GA does not search ``X = (m2, a1, a3, a5)`` itself but four genes
(``data/ga_bounds.toml`` gives the ranges and their reasons):

* ``mu = m2 / m1``;
* ``r = sqrt(a1 / m2) / (2π BPF)``, the small-amplitude tuning ratio;
* ``log_x3 = log10(x3 / x_ref)`` with ``x3 = sqrt(a1 / |a3|)``, the stroke at which the cubic
  force equals the linear one;
* ``log_x5 = log10(x5 / x_ref)`` with ``x5 = (a1 / a5)^(1/4)``, the same for the quintic;

where ``x_ref = F0_BPF / a1`` is the stroke at which the linear spring force equals the BPF
force amplitude. The box then follows the scenario (rotor speed, forces, masses), and the
positivity of the tangent stiffness Eq. (8), ``9 a3² < 20 a1 a5`` when ``a3 < 0``, becomes
``x5 / x3 < (20/9)^(1/4)``: the pymoo inequality constraint ``G0`` of
:func:`ndva_study.design.objective.k_eff_constraint`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_choice
from ..errors import BoundsError
from ..io import read_toml
from ..paths import BOUNDS, repo_relative
from ..portable import exp10, log10, power
from ..scenario import Scenario
from .objective import as_design

__all__ = [
    "ACTIVE_BOUND_FRACTION",
    "GENES",
    "A3Sign",
    "GABounds",
    "design_to_genes",
    "genes_to_design",
    "load_bounds",
    "with_fixed_mass_ratio",
]


GENES = ("mu", "r", "log_x3", "log_x5")


#: A gene within this fraction of its range from a bound sits on the bound.
ACTIVE_BOUND_FRACTION = 0.01


#: The sign of the cubic coefficient a3 that the gene box searches.
A3Sign = Literal["negative", "positive"]


@dataclass(frozen=True)
class GABounds:
    """Box of the GA genes ``(mu, r, log_x3, log_x5)`` and the sign of a3.

    Parameters
    ----------
    mu : (float, float)
        Mass ratio ``m2 / m1`` (-).
    r : (float, float)
        Tuning ratio ``sqrt(a1 / m2) / (2π BPF)`` (-).
    log_x3, log_x5 : (float, float)
        ``log10`` of the strokes ``sqrt(a1/|a3|)`` and ``(a1/a5)^(1/4)`` over
        ``x_ref = F0_BPF / a1`` (-).
    a3_sign : {"negative", "positive"}
        Sign of a3 in the whole search.
    k_eff_margin : float
        Required ``min_x k_eff / a1`` (Eq. (8)), in [0, 1).
    reasons : dict
        Why each range, as read from the file.
    source : str
        Where the bounds came from.
    """

    mu: tuple[float, float] = (0.02, 0.10)
    r: tuple[float, float] = (0.7, 1.3)
    log_x3: tuple[float, float] = (-1.0, 1.0)
    log_x5: tuple[float, float] = (-1.0, 1.0)
    a3_sign: A3Sign = "negative"
    k_eff_margin: float = 0.0
    reasons: Mapping[str, str] = field(default_factory=dict, compare=False, repr=False)
    source: str = "<code>"

    def __post_init__(self) -> None:
        for name in GENES:
            lo_hi = getattr(self, name)
            try:
                lo, hi = (float(v) for v in lo_hi)
            except (TypeError, ValueError):
                raise BoundsError(
                    f"{name}: expected a pair (lower, upper) of numbers, got {lo_hi!r}"
                ) from None
            if not (math.isfinite(lo) and math.isfinite(hi) and lo < hi):
                raise BoundsError(
                    f"{name}: expected finite bounds with lower < upper, got ({lo!r}, {hi!r})"
                )
            object.__setattr__(self, name, (lo, hi))
        if not self.mu[0] > 0:
            raise BoundsError(f"mu: expected a positive lower bound, got {self.mu[0]!r}")
        if not self.r[0] > 0:
            raise BoundsError(f"r: expected a positive lower bound, got {self.r[0]!r}")
        try:
            check_choice(self.a3_sign, "a3_sign", A3Sign)
        except ValueError as e:
            raise BoundsError(str(e)) from None
        if not (isinstance(self.k_eff_margin, (int, float)) and 0 <= self.k_eff_margin < 1):
            raise BoundsError(f"k_eff_margin: expected a number in [0, 1), got "
                              f"{self.k_eff_margin!r}")

    @property
    def xl(self) -> NDArray:
        """Lower bounds of the genes, in :data:`GENES` order."""
        return np.array([getattr(self, g)[0] for g in GENES])

    @property
    def xu(self) -> NDArray:
        """Upper bounds of the genes, in :data:`GENES` order."""
        return np.array([getattr(self, g)[1] for g in GENES])

    def contains(self, genes: ArrayLike) -> NDArray:
        """Whether each gene row lies inside the box (bounds included).

        Parameters
        ----------
        genes : array_like, shape (n, 4) or (4,)
            Gene rows ``(mu, r, log_x3, log_x5)``.

        Returns
        -------
        numpy.ndarray of bool, shape (n,)
        """
        g = np.atleast_2d(np.asarray(genes, dtype=float))
        return np.all((g >= self.xl) & (g <= self.xu), axis=1)

    def active(self, genes: ArrayLike, rel: float = ACTIVE_BOUND_FRACTION) -> list[str]:
        """The bounds a gene row sits on: ``"mu = upper"``, ``"r = lower"``, ...

        A gene within ``rel`` of its range from a bound counts as on it: an optimum there
        is limited by the box, not interior, and says more about the bounds than about the
        absorber.

        Parameters
        ----------
        genes : array_like, shape (4,)
            One gene row ``(mu, r, log_x3, log_x5)``.
        rel : float
            Distance from a bound, as a fraction of the gene's range (-), within which the
            gene counts as on it.

        Returns
        -------
        list of str
            One entry per gene on a bound, with the bound's value, e.g.
            ``"mu = upper (0.1)"``; empty for an interior row.
        """
        g = np.asarray(genes, dtype=float).ravel()
        tol = rel * (self.xu - self.xl)
        out = []
        for name, v, lo, hi, t in zip(GENES, g, self.xl, self.xu, tol, strict=True):
            if v <= lo + t:
                out.append(f"{name} = lower ({lo:g})")
            elif v >= hi - t:
                out.append(f"{name} = upper ({hi:g})")
        return out

    def as_dict(self) -> dict[str, Any]:
        """Plain dictionary for result files."""
        out: dict[str, Any] = {g: list(getattr(self, g)) for g in GENES}
        out.update(a3_sign=self.a3_sign, k_eff_margin=self.k_eff_margin, source=self.source)
        return out

    def physical_ranges(self, scenario: Scenario) -> dict[str, tuple[float, float]]:
        """Extreme values of ``(m2, a1, |a3|, a5)`` over the box, in SI units.

        Parameters
        ----------
        scenario : Scenario
            Supplies m1, the BPF and its force amplitude, which scale the genes.

        Returns
        -------
        dict of str to (float, float)
            ``(lower, upper)`` of ``"m2"`` (kg), ``"a1"`` (N/m), ``"|a3|"`` (N/m³) and
            ``"a5"`` (N/m⁵).
        """
        sy = scenario.system
        m1, w, F = sy.m1, 2 * math.pi * sy.BPF, sy.F0[sy.bpf_index]
        m2 = (self.mu[0] * m1, self.mu[1] * m1)
        a1 = (m2[0] * (self.r[0] * w) * (self.r[0] * w),
              m2[1] * (self.r[1] * w) * (self.r[1] * w))
        # |a3| = a1^3 / (F^2 10^(2 g)),  a5 = a1^5 / (F^4 10^(4 g)); portable powers
        a3 = (float(power(a1[0], 3) / (power(F, 2) * exp10(2 * self.log_x3[1]))),
              float(power(a1[1], 3) / (power(F, 2) * exp10(2 * self.log_x3[0]))))
        a5 = (float(power(a1[0], 5) / (power(F, 4) * exp10(4 * self.log_x5[1]))),
              float(power(a1[1], 5) / (power(F, 4) * exp10(4 * self.log_x5[0]))))
        return {"m2": m2, "a1": a1, "|a3|": a3, "a5": a5}


def load_bounds(path: str | Path | None = None) -> GABounds:
    """Read GA bounds from a TOML file (default ``data/ga_bounds.toml``).

    Each gene is a table with ``lower``, ``upper`` and a non-empty ``reason``;
    ``a3_sign`` and ``k_eff_margin`` are tables with ``value`` and ``reason``.

    Parameters
    ----------
    path : str or pathlib.Path, optional
        The file; default :data:`ndva_study.paths.BOUNDS`.

    Returns
    -------
    GABounds
        With the file's reasons and its repository-relative path as ``source``.

    Raises
    ------
    BoundsError
        On a missing file, invalid TOML, a missing key or reason, or bad values.
    """
    path = BOUNDS if path is None else Path(path)
    doc = read_toml(path, BoundsError, "bounds file")
    kwargs: dict[str, Any] = {}
    reasons: dict[str, str] = {}
    for key in (*GENES, "a3_sign", "k_eff_margin"):
        rec = doc.get(key)
        if not isinstance(rec, dict):
            raise BoundsError(f"{path}: missing table [{key}]")
        need = ("lower", "upper") if key in GENES else ("value",)
        for sub in need:
            if sub not in rec:
                raise BoundsError(f"{path}: [{key}] needs {sub!r}")
        if not str(rec.get("reason", "")).strip():
            raise BoundsError(f"{path}: [{key}] needs a non-empty 'reason'")
        reasons[key] = str(rec["reason"])
        kwargs[key] = (rec["lower"], rec["upper"]) if key in GENES else rec["value"]
    unknown = sorted(set(doc) - set(kwargs))
    if unknown:
        raise BoundsError(f"{path}: unknown table [{unknown[0]}]; expected "
                          f"{[*GENES, 'a3_sign', 'k_eff_margin']}")
    return GABounds(**kwargs, reasons=reasons, source=repo_relative(path))


def _bpf_terms(scenario: Scenario) -> tuple[float, float, float]:
    sy = scenario.system
    return sy.m1, 2.0 * math.pi * sy.BPF, float(sy.F0[sy.bpf_index])


def genes_to_design(genes: ArrayLike, scenario: Scenario,
                    a3_sign: A3Sign = "negative") -> NDArray:
    """Physical rows ``(m2, a1, a3, a5)`` from gene rows ``(mu, r, log_x3, log_x5)``.

    ``m2 = mu m1``, ``a1 = m2 (2π BPF r)²``, ``a3 = ∓a1 / x3²``, ``a5 = a1 / x5⁴`` with
    ``x3, x5 = 10^log_x · F0_BPF / a1`` (see the module docstring).

    Parameters
    ----------
    genes : array_like, shape (n, 4) or (4,)
        Gene rows ``(mu, r, log_x3, log_x5)`` (-).
    scenario : Scenario
        Supplies m1, the BPF and its force amplitude ``F0_BPF``.
    a3_sign : {"negative", "positive"}
        Sign of a3.

    Returns
    -------
    numpy.ndarray, shape (n, 4)
        Designs ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).

    Raises
    ------
    ValueError
        For an unknown ``a3_sign`` or gene rows that are not four numbers.
    """
    check_choice(a3_sign, "a3_sign", A3Sign)
    g = np.atleast_2d(np.asarray(genes, dtype=float))
    if g.ndim != 2 or g.shape[1] != 4:
        raise ValueError(f"genes: expected shape (n, 4) in the order {GENES}, got {g.shape}")
    m1, w, F = _bpf_terms(scenario)
    m2 = g[:, 0] * m1
    a1 = m2 * (g[:, 1] * w) ** 2
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        x_ref = F / a1
        # Correctly rounded powers and plain products: libm's pow (and NumPy's SIMD
        # power) round differently on different CPUs, and the GA amplifies a last bit.
        x3 = exp10(g[:, 2]) * x_ref
        x5 = exp10(g[:, 3]) * x_ref
        sign = -1.0 if a3_sign == "negative" else 1.0
        x5_2 = x5 * x5
        return np.column_stack([m2, a1, sign * a1 / (x3 * x3), a1 / (x5_2 * x5_2)])


def design_to_genes(X: ArrayLike, scenario: Scenario) -> NDArray:
    """Gene rows ``(mu, r, log_x3, log_x5)`` of physical rows ``(m2, a1, a3, a5)``.

    The inverse of :func:`genes_to_design` (the sign of a3 is dropped); ``log_x3`` is
    ``+inf`` for ``a3 = 0`` and ``log_x5`` for ``a5 = 0`` (a linear spring).

    Parameters
    ----------
    X : array_like, shape (n, 4) or (4,)
        Designs ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
    scenario : Scenario
        Supplies m1, the BPF and its force amplitude ``F0_BPF``.

    Returns
    -------
    numpy.ndarray, shape (n, 4)
        Gene rows ``(mu, r, log_x3, log_x5)`` (-).

    Raises
    ------
    ValueError
        If ``X`` is not rows of four numbers.
    """
    X = as_design(X)
    m1, w, F = _bpf_terms(scenario)
    m2, a1, a3, a5 = X.T
    with np.errstate(divide="ignore", invalid="ignore"):
        x_ref = F / a1
        return np.column_stack([
            m2 / m1,
            np.sqrt(a1 / m2) / w,
            log10(np.sqrt(a1 / np.abs(a3)) / x_ref),
            log10(np.sqrt(np.sqrt(a1 / a5)) / x_ref),
        ])


def with_fixed_mass_ratio(bounds: GABounds, mu: float, rel_width: float = 1e-6) -> GABounds:
    """The same bounds with the mass ratio pinned to ``mu`` (to within ``rel_width`` below).

    For studies at a given absorber mass (the equal-mass GA, the mass-ratio sweep): the GA
    then optimises the spring ``(a1, a3, a5)`` only. pymoo needs lower < upper, hence a
    band, and it lies below ``mu`` so that no design is heavier than the absorber it is
    compared with (Eq. (12) rewards mass, so the GA sits at the band's top).

    Parameters
    ----------
    bounds : GABounds
        The bounds to copy; every other gene keeps its range.
    mu : float
        Mass ratio ``m2 / m1`` (-).
    rel_width : float
        Width of the band below ``mu``, relative to ``mu`` (-), in (0, 1).

    Returns
    -------
    GABounds
        ``mu`` in ``(mu (1 - rel_width), mu)``.

    Raises
    ------
    BoundsError
        For a ``mu`` that is not positive and finite, or a ``rel_width`` outside (0, 1).
    """
    if not (math.isfinite(mu) and mu > 0):
        raise BoundsError(f"mu: expected a positive mass ratio, got {mu!r}")
    if not 0.0 < rel_width < 1.0:
        raise BoundsError(f"rel_width: expected a number in (0, 1), got {rel_width!r}")
    return dataclasses.replace(bounds, mu=(mu * (1 - rel_width), mu))
