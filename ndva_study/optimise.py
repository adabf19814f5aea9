"""The genetic-algorithm design of the NDVA (paper Sec. 3, Eq. (12)–(13)), on pymoo.

The design variables are the paper's ``X = (m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
:func:`fitness` evaluates Eq. (12), ``I = Σ w_i A(f_i)``, for a batch of such rows on the
fast batched steady-state path (or the paper's whole-record FFT); :class:`NDVAProblem`
hands whole populations to it from pymoo; :func:`run_ga` runs one seeded GA and returns a
:class:`GAResult` that :func:`write_ga_result` stores atomically.

The GA does not search ``X`` itself but four dimensionless genes (``data/ga_bounds.toml``
gives the ranges and their reasons):

* ``mu = m2 / m1``;
* ``r = sqrt(a1 / m2) / (2π BPF)``, the small-amplitude tuning ratio;
* ``log_x3 = log10(x3 / x_ref)`` with ``x3 = sqrt(a1 / |a3|)``, the stroke at which the cubic
  force equals the linear one;
* ``log_x5 = log10(x5 / x_ref)`` with ``x5 = (a1 / a5)^(1/4)``, the same for the quintic;

where ``x_ref = F0_BPF / a1`` is the stroke at which the linear spring force equals the BPF
force amplitude. The box then follows the scenario (rotor speed, forces, masses), and the
positivity of the tangent stiffness Eq. (8), ``9 a3² < 20 a1 a5`` when ``a3 < 0``, becomes
``x5 / x3 < (20/9)^(1/4)``: it is the pymoo inequality constraint ``G0`` (see
:func:`k_eff_constraint`).

A candidate without a valid Eq. (12) value — non-finite or non-physical parameters, a
non-positive tangent stiffness, a diverged or under-resolved run, a response that is not
T-periodic ("not periodic") or whose start-up transient is chaotic ("sensitive"), and by
default one that is still approaching ("not converged", see :func:`evaluate`) — gets
``inf`` from
:func:`fitness`, and in the GA a finite penalty objective with the violated constraint
``G1 = 1``, so it can neither crash the run (no NaN reaches pymoo) nor win it.
"""

from __future__ import annotations

import argparse
import csv
import dataclasses
import io
import math
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.core.callback import Callback
from pymoo.core.problem import Problem
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.optimize import minimize

from . import _kernels as K
from .results import package_versions, read_json, read_toml, write_json_atomic, write_text_atomic
from .scenario import Scenario, k_eff_minimum, load_scenario
from .simulate import STATUS, candidate_params, divergence_limit, steady_state_batch
from .spectrum import attenuation_ratio, record_amplitudes, record_amplitudes_batch

__all__ = [
    "DESIGN_VARIABLES",
    "EVAL_STATUS",
    "GENES",
    "INVALID",
    "TABLE1",
    "BoundsError",
    "DesignComparison",
    "Evaluation",
    "GABounds",
    "GAResult",
    "NDVAProblem",
    "compare_designs",
    "comparison_scalars",
    "default_bounds_path",
    "design_to_genes",
    "equal_weights",
    "evaluate",
    "evaluate_table1",
    "fitness",
    "genes_to_design",
    "k_eff_constraint",
    "load_bounds",
    "main",
    "normalised_weights",
    "read_ga_result",
    "read_rejected_designs",
    "rejected_designs_path",
    "run_ga",
    "summarise_results",
    "validate_weights",
    "with_fixed_mass_ratio",
    "write_ga_result",
]

DESIGN_VARIABLES = ("m2", "a1", "a3", "a5")
GENES = ("mu", "r", "log_x3", "log_x5")
_UNITS = {"m2": "kg", "a1": "N/m", "a3": "N/m^3", "a5": "N/m^5"}

#: Table 1's optimised NDVA spring coefficients (N/m, N/m³, N/m⁵); m2 is the scenario's.
TABLE1 = {"a1": 2.21e5, "a3": -8.1e9, "a5": 2.45e14}

#: Status of a candidate whose parameters are not a physical absorber (NaN, m2 <= 0, ...).
INVALID = 7
EVAL_STATUS = {**STATUS, INVALID: "invalid parameters"}

#: A gene within this fraction of its range from a bound sits on the bound.
ACTIVE_BOUND_FRACTION = 0.01

_MEASUREMENTS = ("steady", "record")
_POLICIES = ("reject", "keep")
_A3_SIGNS = ("negative", "positive")
_K_EFF_RATIO_LIMIT = 20.0 / 9.0  # (x5/x3)^4 below which k_eff > 0 for every stroke


class BoundsError(ValueError):
    """A GA bounds file or value is missing, malformed or inconsistent."""


# -- weights, Eq. (13) ---------------------------------------------------------------------

def equal_weights(scenario: Scenario) -> NDArray:
    """The equal weights of Eq. (13), ``w_i = 1/n`` for the n excitation harmonics."""
    n = scenario.f.size
    return np.full(n, 1.0 / n)


def validate_weights(weights: ArrayLike | None, scenario: Scenario) -> NDArray:
    """Weights ``w_i`` of Eq. (12): Eq. (13)'s ``1/n`` by default, else checked.

    Raises
    ------
    ValueError
        If the weights are not one finite, non-negative number per harmonic of the
        scenario with at least one positive.
    """
    if weights is None:
        return equal_weights(scenario)
    n = scenario.f.size
    try:
        w = np.asarray(weights, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"weights: expected {n} non-negative numbers (one per harmonic f_i), got "
            f"{weights!r}"
        ) from None
    if w.ndim != 1 or w.size != n:
        raise ValueError(
            f"weights: expected {n} values (one per harmonic f_i of scenario "
            f"{scenario.name!r}), got shape {w.shape}: {np.ravel(w).tolist()}"
        )
    if not np.all(np.isfinite(w)):
        raise ValueError(f"weights: expected finite values, got {w.tolist()}")
    if np.any(w < 0):
        raise ValueError(f"weights: expected non-negative values, got {w.tolist()}")
    if not np.any(w > 0):
        raise ValueError(f"weights: expected at least one positive value, got {w.tolist()}")
    return w


# -- bounds and the gene encoding ----------------------------------------------------------

def default_bounds_path() -> Path:
    """Path of ``data/ga_bounds.toml`` in the source tree."""
    return Path(__file__).resolve().parent.parent / "data" / "ga_bounds.toml"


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
    a3_sign: str = "negative"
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
        if self.a3_sign not in _A3_SIGNS:
            raise BoundsError(f"a3_sign: expected one of {list(_A3_SIGNS)}, got {self.a3_sign!r}")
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
        """Whether each gene row lies inside the box (bounds included)."""
        g = np.atleast_2d(np.asarray(genes, dtype=float))
        return np.all((g >= self.xl) & (g <= self.xu), axis=1)

    def active(self, genes: ArrayLike, rel: float = ACTIVE_BOUND_FRACTION) -> list[str]:
        """The bounds a gene row sits on: ``"mu = upper"``, ``"r = lower"``, ...

        A gene within ``rel`` of its range from a bound counts as on it: an optimum there
        is limited by the box, not interior, and says more about the bounds than about the
        absorber.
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
        """Extreme values of ``(m2, a1, |a3|, a5)`` over the box, in SI units."""
        m1, w, F = scenario.m1, 2 * math.pi * scenario.BPF, scenario.F0[scenario.bpf_index]
        m2 = (self.mu[0] * m1, self.mu[1] * m1)
        a1 = (m2[0] * (self.r[0] * w) ** 2, m2[1] * (self.r[1] * w) ** 2)
        # |a3| = a1^3 / (F^2 10^(2 g)),  a5 = a1^5 / (F^4 10^(4 g))
        a3 = (float(a1[0] ** 3 / (F ** 2 * 10 ** (2 * self.log_x3[1]))),
              float(a1[1] ** 3 / (F ** 2 * 10 ** (2 * self.log_x3[0]))))
        a5 = (float(a1[0] ** 5 / (F ** 4 * 10 ** (4 * self.log_x5[1]))),
              float(a1[1] ** 5 / (F ** 4 * 10 ** (4 * self.log_x5[0]))))
        return {"m2": m2, "a1": a1, "|a3|": a3, "a5": a5}


def _repo_relative(path: str | Path) -> str:
    """``path`` relative to the repository root when inside it, so that result files do
    not depend on where the clone lives."""
    root = default_bounds_path().resolve().parent.parent
    p = Path(path).resolve()
    try:
        return p.relative_to(root).as_posix()
    except ValueError:
        return str(p)


def load_bounds(path: str | Path | None = None) -> GABounds:
    """Read GA bounds from a TOML file (default ``data/ga_bounds.toml``).

    Each gene is a table with ``lower``, ``upper`` and a non-empty ``reason``;
    ``a3_sign`` and ``k_eff_margin`` are tables with ``value`` and ``reason``.

    Raises
    ------
    BoundsError
        On a missing file, invalid TOML, a missing key or reason, or bad values.
    """
    path = default_bounds_path() if path is None else Path(path)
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
    return GABounds(**kwargs, reasons=reasons, source=_repo_relative(path))


def _bpf_terms(scenario: Scenario) -> tuple[float, float, float]:
    return scenario.m1, 2.0 * math.pi * scenario.BPF, float(scenario.F0[scenario.bpf_index])


def genes_to_design(genes: ArrayLike, scenario: Scenario,
                    a3_sign: str = "negative") -> NDArray:
    """Physical rows ``(m2, a1, a3, a5)`` from gene rows ``(mu, r, log_x3, log_x5)``.

    ``m2 = mu m1``, ``a1 = m2 (2π BPF r)²``, ``a3 = ∓a1 / x3²``, ``a5 = a1 / x5⁴`` with
    ``x3, x5 = 10^log_x · F0_BPF / a1`` (see the module docstring).
    """
    if a3_sign not in _A3_SIGNS:
        raise ValueError(f"a3_sign: expected one of {list(_A3_SIGNS)}, got {a3_sign!r}")
    g = np.atleast_2d(np.asarray(genes, dtype=float))
    if g.ndim != 2 or g.shape[1] != 4:
        raise ValueError(f"genes: expected shape (n, 4) in the order {GENES}, got {g.shape}")
    m1, w, F = _bpf_terms(scenario)
    m2 = g[:, 0] * m1
    a1 = m2 * (g[:, 1] * w) ** 2
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        x_ref = F / a1
        x3 = 10.0 ** g[:, 2] * x_ref
        x5 = 10.0 ** g[:, 3] * x_ref
        sign = -1.0 if a3_sign == "negative" else 1.0
        return np.column_stack([m2, a1, sign * a1 / x3 ** 2, a1 / x5 ** 4])


def design_to_genes(X: ArrayLike, scenario: Scenario) -> NDArray:
    """Gene rows ``(mu, r, log_x3, log_x5)`` of physical rows ``(m2, a1, a3, a5)``.

    The inverse of :func:`genes_to_design` (the sign of a3 is dropped); ``log_x3`` is
    ``+inf`` for ``a3 = 0`` and ``log_x5`` for ``a5 = 0`` (a linear spring).
    """
    X = _as_design(X)
    m1, w, F = _bpf_terms(scenario)
    m2, a1, a3, a5 = X.T
    with np.errstate(divide="ignore", invalid="ignore"):
        x_ref = F / a1
        return np.column_stack([
            m2 / m1,
            np.sqrt(a1 / m2) / w,
            np.log10(np.sqrt(a1 / np.abs(a3)) / x_ref),
            np.log10((a1 / a5) ** 0.25 / x_ref),
        ])


def _as_design(X: ArrayLike) -> NDArray:
    try:
        X = np.atleast_2d(np.asarray(X, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(
            f"X: expected numbers in rows (m2, a1, a3, a5), got {X!r}"
        ) from None
    if X.ndim != 2 or X.shape[1] != 4:
        raise ValueError(
            f"X: expected shape (n, 4) in the order (m2, a1, a3, a5), got {X.shape}"
        )
    return X


def k_eff_constraint(X: ArrayLike, k_eff_margin: float = 0.0) -> NDArray:
    """Normalised Eq. (8) constraint ``G0 <= 0``: ``min_x k_eff >= k_eff_margin · a1``.

    ``G0 = 9 a3² / (20 a1 a5 (1 - k_eff_margin)) - 1`` for ``a3 < 0`` (the minimum of
    ``k_eff = a1 + 3 a3 x² + 5 a5 x⁴`` is ``a1 - 9 a3² / (20 a5)``); ``-1`` for
    ``a3 >= 0`` and ``a5 >= 0`` (``k_eff >= a1``); ``+inf`` where ``a5 < 0``, or
    ``a3 < 0 = a5`` (unbounded softening), or the row is not finite.
    """
    X = _as_design(X)
    _, a1, a3, a5 = X.T
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        g = 9.0 * a3 ** 2 / (20.0 * a1 * a5 * (1.0 - k_eff_margin)) - 1.0
    g = np.where(a3 >= 0, -1.0, g)
    bad = ~np.all(np.isfinite(X), axis=1) | (a5 < 0) | (a1 <= 0) | ((a3 < 0) & (a5 <= 0))
    return np.where(bad | ~np.isfinite(g), np.inf, g)


# -- Eq. (12) -------------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class Evaluation:
    """Eq. (12) for a batch of candidates, with what the measurement found.

    Attributes
    ----------
    fitness : ndarray, shape (n,)
        ``I = Σ w_i A(f_i)`` (m); ``inf`` where :attr:`valid` is False.
    amplitudes : ndarray, shape (n, n_harmonics)
        x1 amplitude (m) at each ``f_i``; NaN where no measurement exists.
    status : ndarray of int, shape (n,)
        Codes of :data:`EVAL_STATUS` (0 ok, 1 not converged, 2 diverged, 3 k_eff <= 0,
        4 under-resolved, 5 not periodic, 6 sensitive, 7 invalid parameters).
    valid : ndarray of bool, shape (n,)
        Whether ``fitness`` is a measurement.
    stroke : ndarray, shape (n,)
        Largest absorber stroke ``|x2 - x1|`` (m) in the last steady-state window (NaN
        for the record measurement or without a run).
    k_eff_g : ndarray, shape (n,)
        The constraint :func:`k_eff_constraint` (<= 0 is feasible).
    """

    fitness: NDArray
    amplitudes: NDArray
    status: NDArray
    valid: NDArray
    stroke: NDArray
    k_eff_g: NDArray


def evaluate(X: ArrayLike, scenario: Scenario, weights: ArrayLike | None = None,
             measurement: str = "steady", *, not_converged: str = "reject",
             not_periodic: str = "reject", k_eff_margin: float = 0.0,
             chunk: int = 256) -> Evaluation:
    """Eq. (12) for candidate rows ``X = (m2, a1, a3, a5)``, with status and amplitudes.

    Parameters
    ----------
    X : array_like, shape (n, 4)
        Absorber mass (kg) and spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵).
    scenario : Scenario
        Primary, excitation and ``zeta2`` (the ζ of Eq. (7)).
    weights : array_like, optional
        ``w_i`` of Eq. (12), one per harmonic; default Eq. (13)'s ``1/n``.
    measurement : {"steady", "record"}
        ``"steady"``: periodic steady state on the fast batched path
        (:func:`ndva_study.simulate.steady_state_batch`); ``"record"``: the paper's FFT of
        the whole record from rest (:func:`ndva_study.spectrum.record_amplitudes_batch`),
        with the steady state run as well for its status, so that a candidate without a
        T-periodic steady state is rejected whichever the measurement.
    not_converged : {"reject", "keep"}
        A steady state still approaching after ``scenario.max_windows`` windows:
        "reject" (default) counts it as invalid; "keep" uses the last period's amplitudes.
    not_periodic : {"reject", "keep"}
        A response that is not T-periodic (subharmonic, quasi-periodic or chaotic): its
        harmonic amplitudes miss the vibration between the harmonics that Eq. (12) never
        sees, so "reject" (default, and always in the optimisers) counts it as invalid;
        "keep" uses the last period's amplitudes, for comparisons that show what a
        design does (the status flags it).
    k_eff_margin : float
        Required reserve of tangent stiffness in the constraint (see
        :func:`k_eff_constraint`); rows that violate it are not simulated.
    chunk : int
        Rows per simulation call, which bounds memory whatever n is.

    Returns
    -------
    Evaluation
    """
    X = _as_design(X)
    w = validate_weights(weights, scenario)
    if measurement not in _MEASUREMENTS:
        raise ValueError(f"measurement: expected one of {list(_MEASUREMENTS)}, got "
                         f"{measurement!r}")
    for key, value in (("not_converged", not_converged), ("not_periodic", not_periodic)):
        if value not in _POLICIES:
            raise ValueError(f"{key}: expected one of {list(_POLICIES)}, got {value!r}")
    if int(chunk) < 1:
        raise ValueError(f"chunk: expected a positive number of rows, got {chunk!r}")
    if not (isinstance(k_eff_margin, (int, float)) and 0 <= k_eff_margin < 1):
        raise ValueError(f"k_eff_margin: expected a number in [0, 1), got {k_eff_margin!r}")
    n, nh = X.shape[0], scenario.f.size
    amps = np.full((n, nh), np.nan)
    stroke = np.full(n, np.nan)
    status = np.full(n, INVALID, dtype=np.int64)
    g0 = k_eff_constraint(X, k_eff_margin)
    physical = np.all(np.isfinite(X), axis=1) & (X[:, 0] > 0) & (X[:, 1] > 0) & (X[:, 3] >= 0)
    status[physical & (g0 > 0)] = K.NEGATIVE_STIFFNESS
    run = np.flatnonzero(physical & (g0 <= 0))
    for start in range(0, run.size, int(chunk)):
        rows = run[start:start + int(chunk)]
        P = candidate_params(X[rows], scenario.zeta2)
        b = steady_state_batch(scenario, P, chunk=int(chunk))
        amps[rows], status[rows], stroke[rows] = b.amplitudes, b.status, b.stroke
        if measurement == "record":
            a, s = record_amplitudes_batch(scenario, P, chunk=min(int(chunk), 64))
            amps[rows] = a
            status[rows] = np.where(s == K.OK, b.status, s)
    ok = status == K.OK
    if not_converged == "keep":
        ok |= status == K.NOT_CONVERGED
    if not_periodic == "keep":
        ok |= status == K.NOT_PERIODIC
    ok &= np.all(np.isfinite(amps), axis=1)
    I = np.full(n, np.inf)
    # An explicit per-row sum, not a BLAS product: its value must not depend on how many
    # rows share the call, or the GA's best would not re-evaluate to the same number.
    I[ok] = np.sum(amps[ok] * w, axis=1)
    return Evaluation(I, amps, status, ok, stroke, g0)


def fitness(X: ArrayLike, scenario: Scenario, weights: ArrayLike | None = None,
            measurement: str = "steady", **kwargs: Any) -> NDArray:
    """The GA's objective, Eq. (12): ``I = Σ_i w_i A(f_i)`` (m), one value per row of X.

    Parameters
    ----------
    X : array_like, shape (n, 4)
        Candidates ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
    scenario : Scenario
    weights : array_like, optional
        Non-negative, finite, one per harmonic; default the equal ``1/n`` of Eq. (13).
    measurement : {"steady", "record"}
        Steady-state amplitudes (fast batched path) or the paper's whole-record FFT.
    **kwargs
        ``not_converged``, ``not_periodic``, ``k_eff_margin``, ``chunk`` of
        :func:`evaluate`.

    Returns
    -------
    ndarray, shape (n,)
        ``inf`` for a candidate without a valid value (see :func:`evaluate`).

    Raises
    ------
    ValueError
        On bad weights, X of the wrong shape, or an unknown measurement.
    """
    return evaluate(X, scenario, weights, measurement, **kwargs).fitness


# -- the pymoo problem ----------------------------------------------------------------------

class NDVAProblem(Problem):
    """pymoo problem over the genes ``(mu, r, log_x3, log_x5)``, one objective Eq. (12).

    Vectorised: each ``_evaluate`` call takes the whole population and evaluates it in
    chunks of ``chunk`` rows on the fast path. Constraints (pymoo ``G <= 0``):

    * ``G0``: :func:`k_eff_constraint` (positive tangent stiffness for every stroke);
    * ``G1``: 0 where Eq. (12) has a valid value, 1 where not (see :func:`evaluate`).

    A candidate without a value gets the finite penalty objective
    ``divergence_limit(scenario)`` (m), far above any real response, so no NaN or inf
    reaches pymoo. The statuses of every evaluated candidate are counted in
    :attr:`status_counts` (codes of :data:`EVAL_STATUS`).
    """

    def __init__(self, scenario: Scenario, bounds: GABounds | None = None,
                 weights: ArrayLike | None = None, measurement: str = "steady",
                 not_converged: str = "reject", chunk: int = 256) -> None:
        self.ga_bounds = load_bounds() if bounds is None else bounds
        super().__init__(n_var=4, n_obj=1, n_ieq_constr=2, xl=self.ga_bounds.xl,
                         xu=self.ga_bounds.xu)
        self.scenario = scenario
        self.weights = validate_weights(weights, scenario)
        self.measurement = measurement
        self.not_converged = not_converged
        self.chunk = int(chunk)
        self.penalty = divergence_limit(scenario)
        self.status_counts = np.zeros(len(EVAL_STATUS), dtype=np.int64)

    def _evaluate(self, x, out, *args, **kwargs):
        X = genes_to_design(x, self.scenario, self.ga_bounds.a3_sign)
        ev = evaluate(X, self.scenario, self.weights, self.measurement,
                      not_converged=self.not_converged, k_eff_margin=self.ga_bounds.k_eff_margin,
                      chunk=self.chunk)
        g0 = np.where(np.isfinite(ev.k_eff_g), ev.k_eff_g, 1e6)
        out["F"] = np.where(ev.valid, ev.fitness, self.penalty)[:, None]
        out["G"] = np.column_stack([g0, np.where(ev.valid, 0.0, 1.0)])
        self.status_counts += np.bincount(ev.status, minlength=len(EVAL_STATUS))


class _History(Callback):
    """Per generation: best and mean Eq. (12) of the feasible population, status counts."""

    def __init__(self) -> None:
        super().__init__()
        self.rows: list[dict[str, Any]] = []

    def notify(self, algorithm) -> None:
        F = algorithm.pop.get("F")[:, 0]
        cv = algorithm.pop.get("CV")[:, 0]
        feas = cv <= 0.0
        counts = algorithm.problem.status_counts
        row = {
            "n_gen": int(algorithm.n_gen),
            "n_evals": int(algorithm.evaluator.n_eval),
            "best": float(F[feas].min()) if feas.any() else math.nan,
            "mean": float(F[feas].mean()) if feas.any() else math.nan,
            "n_feasible": int(feas.sum()),
        }
        for code, name in EVAL_STATUS.items():
            row[f"status_{_slug(name)}"] = int(counts[code])
        self.rows.append(row)


# -- one GA run -----------------------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class GAResult:
    """One seeded GA run of the NDVA design (paper Sec. 3).

    Attributes
    ----------
    scenario_name : str
    seed : int
    best_X : ndarray, shape (4,)
        Best design ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
    best_genes : ndarray, shape (4,)
        Its genes ``(mu, r, log_x3, log_x5)``.
    best_fitness : float
        Eq. (12) of ``best_X`` (m); NaN when no valid candidate was found.
    best_feasible : bool
        False when the run found no candidate satisfying every constraint.
    best_amplitudes : ndarray, shape (n_harmonics,)
        x1 amplitudes (m) of the best design.
    best_status : str
        Measurement status of the best design.
    best_stroke : float
        Its largest absorber stroke (m) in the steady state (NaN for "record").
    history : dict of ndarray
        Per generation: ``n_gen``, ``n_evals`` (cumulative), ``best`` and ``mean`` Eq. (12)
        over the feasible part of the population (NaN if none), ``n_feasible``, and the
        cumulative count of each evaluation status (``status_<name>``).
    n_evals : int
        Candidates evaluated (pymoo's count; duplicates are eliminated first).
    status_counts : dict
        Evaluation statuses over the whole run.
    settings : dict
        Everything that defines the run: population, generations, operators, bounds,
        weights, measurement, not-converged policy, scenario path.
    wall_time : float
        Seconds for the GA (simulations included, result assembly excluded); not written
        to result files (NaN after :func:`read_ga_result`), so reruns give identical files.
    versions : dict
        :func:`ndva_study.results.package_versions`.
    active_bounds : list of str
        The bounds of the gene box the best design sits on (:meth:`GABounds.active`):
        where it is not empty, the optimum is limited by the box.
    """

    scenario_name: str
    seed: int
    best_X: NDArray
    best_genes: NDArray
    best_fitness: float
    best_feasible: bool
    best_amplitudes: NDArray
    best_status: str
    best_stroke: float
    history: dict[str, NDArray]
    n_evals: int
    status_counts: dict[str, int]
    settings: dict[str, Any]
    wall_time: float
    versions: dict[str, str]
    active_bounds: list[str] = field(default_factory=list)

    @property
    def best(self) -> dict[str, float]:
        """Best design as ``{"m2": ..., "a1": ..., "a3": ..., "a5": ...}``."""
        return dict(zip(DESIGN_VARIABLES, map(float, self.best_X), strict=True))

    def to_dict(self) -> dict[str, Any]:
        """Plain dictionary (JSON-ready through :func:`ndva_study.results.to_jsonable`)."""
        d = dataclasses.asdict(self)
        d["best"] = self.best
        d["best_genes_named"] = dict(zip(GENES, map(float, self.best_genes), strict=True))
        d["units"] = {**_UNITS, "best_fitness": "m", "best_amplitudes": "m",
                      "best_stroke": "m"}
        # Timings vary run to run; they belong to `make bench`, not to a result file.
        d.pop("wall_time")
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> GAResult:
        """Inverse of :meth:`to_dict` (JSON nulls become NaN)."""
        def arr(v: Any) -> NDArray:
            return np.array([np.nan if x is None else x for x in v], dtype=float)

        def num(v: Any) -> float:
            return math.nan if v is None else float(v)

        hist = {k: (np.asarray(v, dtype=np.int64) if k.startswith(("n_", "status_"))
                    else arr(v)) for k, v in d["history"].items()}
        return cls(
            scenario_name=d["scenario_name"], seed=int(d["seed"]), best_X=arr(d["best_X"]),
            best_genes=arr(d["best_genes"]), best_fitness=num(d["best_fitness"]),
            best_feasible=bool(d["best_feasible"]),
            best_amplitudes=arr(d["best_amplitudes"]), best_status=d["best_status"],
            best_stroke=num(d["best_stroke"]), history=hist, n_evals=int(d["n_evals"]),
            status_counts={k: int(v) for k, v in d["status_counts"].items()},
            settings=dict(d["settings"]), wall_time=float(d.get("wall_time", math.nan)),
            versions=dict(d["versions"]), active_bounds=list(d.get("active_bounds", [])),
        )


def _slug(name: str) -> str:
    return name.replace("k_eff <= 0", "k_eff_nonpositive").replace(" ", "_").replace("-", "_")


def run_ga(scenario: Scenario, seed: int, pop_size: int = 50, n_gen: int = 50, *,
           bounds: GABounds | None = None, weights: ArrayLike | None = None,
           measurement: str = "steady", not_converged: str = "reject",
           crossover_eta: float = 15.0, crossover_prob: float = 0.9,
           mutation_eta: float = 20.0, chunk: int = 256, verbose: bool = True,
           scenario_path: str | None = None, max_windows: int | None = 6) -> GAResult:
    """One seeded run of pymoo's single-objective GA on :class:`NDVAProblem`.

    The operators are pymoo's real-coded defaults (the paper names only "selection,
    crossover, and mutation"): uniform random initial population in the gene box, binary
    tournament selection (feasible before infeasible, then lower Eq. (12)), simulated
    binary crossover (``crossover_prob``, ``crossover_eta``), polynomial mutation
    (``mutation_eta``), elitist (μ + λ) survival with as many offspring as parents, and
    elimination of duplicate genes.

    Parameters
    ----------
    scenario : Scenario
    seed : int
        Seed of pymoo's ``numpy.random.Generator``; the simulations are deterministic, so
        the same seed and settings give the same result.
    pop_size, n_gen : int
        Population size and number of generations (the initial population is generation 1).
    bounds : GABounds, optional
        Default :func:`load_bounds` (``data/ga_bounds.toml``).
    weights, measurement, not_converged, chunk
        As for :func:`evaluate`.
    verbose : bool
        Print pymoo's per-generation progress table (turn off in notebooks).
    scenario_path : str, optional
        Recorded in the settings.
    max_windows : int or None
        Steady-state windows a candidate gets before it counts as not periodic (default 6,
        11 s after the transient); None keeps the scenario's. Periodic candidates agree
        within two windows, so the cap only shortens the futile integration of chaotic
        ones, which are rejected anyway, and roughly halves the GA's time.

    Returns
    -------
    GAResult
    """
    for key, v in (("pop_size", pop_size), ("n_gen", n_gen)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise ValueError(f"{key}: expected a positive whole number, got {v!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"seed: expected a non-negative whole number, got {seed!r}")
    bounds = load_bounds() if bounds is None else bounds
    w = validate_weights(weights, scenario)
    if max_windows is not None:
        scenario = dataclasses.replace(scenario, max_windows=int(max_windows))
    problem = NDVAProblem(scenario, bounds, w, measurement, not_converged, chunk)
    algorithm = GA(pop_size=int(pop_size), crossover=SBX(prob=crossover_prob, eta=crossover_eta),
                   mutation=PM(eta=mutation_eta), eliminate_duplicates=True)
    callback = _History()
    t0 = time.perf_counter()
    res = minimize(problem, algorithm, ("n_gen", int(n_gen)), seed=int(seed), verbose=verbose,
                   callback=callback, return_least_infeasible=True)
    wall = time.perf_counter() - t0

    genes = np.asarray(res.X, dtype=float).reshape(4)
    X = genes_to_design(genes, scenario, bounds.a3_sign)
    ev = evaluate(X, scenario, w, measurement, not_converged=not_converged,
                  k_eff_margin=bounds.k_eff_margin, chunk=chunk)
    feasible = bool(ev.valid[0] and ev.k_eff_g[0] <= 0)
    best_f = float(ev.fitness[0]) if feasible else math.nan
    if feasible and best_f != float(res.F[0]):
        raise RuntimeError(  # the fast path must be deterministic for seeds to mean anything
            f"re-evaluating the GA's best design gave Eq. (12) = {best_f!r}, the GA saw "
            f"{float(res.F[0])!r}; expected identical values"
        )
    hist = {k: np.array([row[k] for row in callback.rows]) for k in callback.rows[0]}
    settings = {
        "algorithm": "pymoo GA", "pop_size": int(pop_size), "n_gen": int(n_gen),
        "n_offsprings": int(pop_size), "sampling": "FloatRandomSampling",
        "selection": "TournamentSelection(comp_by_cv_and_fitness)",
        "crossover": {"name": "SBX", "prob": crossover_prob, "eta": crossover_eta},
        "mutation": {"name": "PM", "eta": mutation_eta, "prob": "1/n_var"},
        "survival": "FitnessSurvival (elitist mu+lambda)", "eliminate_duplicates": True,
        "bounds": bounds.as_dict(), "genes": list(GENES), "weights": w.tolist(),
        "measurement": measurement, "not_converged": not_converged, "chunk": int(chunk),
        "penalty_objective": problem.penalty, "scenario_path": (None if scenario_path is None
                                                     else _repo_relative(scenario_path)),
        "scenario": _scenario_record(scenario),
    }
    counts = {_slug(name): int(problem.status_counts[code])
              for code, name in EVAL_STATUS.items()}
    return GAResult(
        scenario_name=scenario.name, seed=int(seed), best_X=X[0], best_genes=genes,
        best_fitness=best_f, best_feasible=feasible, best_amplitudes=ev.amplitudes[0],
        best_status=EVAL_STATUS[int(ev.status[0])], best_stroke=float(ev.stroke[0]),
        history=hist, n_evals=int(res.algorithm.evaluator.n_eval), status_counts=counts,
        settings=settings, wall_time=wall, versions=package_versions(),
        active_bounds=bounds.active(genes),
    )


def _scenario_record(s: Scenario) -> dict[str, Any]:
    keys = ("m1", "k1", "zeta1", "m2", "k2", "zeta2", "a1", "a3", "a5", "f", "F0", "n_blades",
            "steps_per_period", "settle_time_constants", "window_periods", "max_windows",
            "steady_rtol", "steady_atol", "periodic_tol", "start_perturbation",
            "sensitivity_limit", "t_end")
    return {k: getattr(s, k) for k in keys}


def write_ga_result(result: GAResult, path: str | Path) -> Path:
    """Write ``result`` as JSON atomically (temporary file, then rename)."""
    return write_json_atomic(path, result.to_dict())


def read_ga_result(path: str | Path) -> GAResult:
    """Read a :class:`GAResult` written by :func:`write_ga_result`."""
    return GAResult.from_dict(read_json(path))


def rejected_designs_path() -> Path:
    """Path of ``data/rejected_designs.toml`` in the source tree."""
    return default_bounds_path().parent / "rejected_designs.toml"


def read_rejected_designs(path: str | Path | None = None) -> dict[str, dict[str, Any]]:
    """Designs the study once reported and later rejected (``data/rejected_designs.toml``).

    Returns
    -------
    dict
        By name: ``X`` (ndarray ``(m2, a1, a3, a5)``, kg, N/m, N/m³, N/m⁵),
        ``reported_fitness`` (the Eq. (12) value once reported, m) and the entry's
        ``description``, ``provenance``, ``rejected_because`` and ``scenario``.

    Raises
    ------
    BoundsError
        On an unreadable file or an entry without its four design variables or texts.
    """
    path = rejected_designs_path() if path is None else Path(path)
    doc = read_toml(path, BoundsError, "rejected-designs file")
    out = {}
    for name, rec in doc.items():
        need = (*DESIGN_VARIABLES, "reported_fitness", "description", "provenance",
                "rejected_because", "scenario")
        missing = [k for k in need if k not in rec]
        if missing:
            raise BoundsError(f"{path}: [{name}] needs {missing[0]!r}")
        out[name] = {"X": np.array([float(rec[k]) for k in DESIGN_VARIABLES]),
                     "reported_fitness": float(rec["reported_fitness"]),
                     **{k: str(rec[k]) for k in need[5:]}}
    return out


# -- comparing designs, Table 1 --------------------------------------------------------------

@dataclass(frozen=True, eq=False)
class DesignComparison:
    """Several absorber designs in one scenario, per harmonic and in total.

    Attributes
    ----------
    attenuation : pandas.DataFrame
        Attenuation ratio (%) ``100 (1 - A / A_none)`` (Fig. 7), one row per harmonic
        (index ``f`` in Hz, with columns ``harmonic`` and ``F0``), one column per design.
    amplitudes : pandas.DataFrame
        x1 amplitudes (m), same layout, with the primary alone as column ``"none"``.
    summary : pandas.DataFrame
        One row per design: m2, a1, a3, a5, Eq. (12) fitness (m), status, stroke (m),
        ``k_eff_min`` (N/m).
    """

    attenuation: pd.DataFrame
    amplitudes: pd.DataFrame
    summary: pd.DataFrame


def compare_designs(scenario: Scenario, designs: Mapping[str, ArrayLike],
                    weights: ArrayLike | None = None,
                    measurement: str = "steady") -> DesignComparison:
    """Attenuation per harmonic and Eq. (12) of named designs ``(m2, a1, a3, a5)``.

    Not-converged and not-periodic responses are kept here, with the last period's
    amplitudes (and flagged in ``summary.status``): a comparison shows what a design does,
    a GA must not be rewarded for it.
    """
    names = list(designs)
    X = np.vstack([_as_design(designs[k]) for k in names])
    ev = evaluate(X, scenario, weights, measurement, not_converged="keep", not_periodic="keep")
    P0 = candidate_params(X[:1], scenario.zeta2)
    if measurement == "steady":
        A0 = steady_state_batch(scenario, P0, has_absorber=False).amplitudes[0]
    else:
        A0 = record_amplitudes(scenario, "none")
    index = pd.Index(scenario.f, name="f")
    cols = {"harmonic": scenario.harmonics, "F0": scenario.F0}
    att = pd.DataFrame(
        {**cols, **{k: attenuation_ratio(ev.amplitudes[i], A0) for i, k in enumerate(names)}},
        index=index)
    amps = pd.DataFrame({**cols, "none": A0,
                         **{k: ev.amplitudes[i] for i, k in enumerate(names)}}, index=index)
    summary = pd.DataFrame({
        **{v: X[:, j] for j, v in enumerate(DESIGN_VARIABLES)},
        "fitness": ev.fitness,
        "status": [EVAL_STATUS[int(s)] for s in ev.status],
        "stroke": ev.stroke,
        "k_eff_min": [k_eff_minimum(*row[1:]) for row in X],
    }, index=pd.Index(names, name="design"))
    none_I = float(A0 @ validate_weights(weights, scenario))
    summary.attrs["fitness_none"] = none_I
    return DesignComparison(att, amps, summary)


def comparison_scalars(scenario: Scenario, steady: DesignComparison,
                       record: DesignComparison | None = None,
                       keys: Mapping[str, str] | None = None) -> dict[str, float]:
    """Flat scalars of a design comparison, for sweeps and tables.

    For each design (renamed by ``keys``, e.g. ``{"DVA": "dva"}``): ``att_bpf_<key>``,
    ``att_mean_<key>``, ``att_mean_other_<key>``, ``att_neighbours_<key>`` (%, steady
    state, :func:`ndva_study.spectrum.attenuation_summary`), ``fitness_<key>`` (Eq. (12),
    m), ``status_<key>`` (the steady state's status: only "ok" is T-periodic); with
    ``record`` also ``att_bpf_record_<key>`` and ``att_mean_record_<key>`` (the
    whole-record FFT); and ``fitness_none`` for the primary alone.
    """
    from .spectrum import attenuation_summary

    keys = dict(keys or {})
    out: dict[str, float] = {}
    for name in steady.summary.index:
        k = keys.get(name, name)
        st = attenuation_summary(scenario, steady.attenuation[name])
        out.update({f"att_bpf_{k}": st["bpf"], f"att_mean_{k}": st["mean"],
                    f"att_mean_other_{k}": st["mean_other"],
                    f"att_neighbours_{k}": st["neighbours"],
                    f"fitness_{k}": float(steady.summary.loc[name, "fitness"]),
                    f"status_{k}": str(steady.summary.loc[name, "status"])})
        if record is not None:
            rc = attenuation_summary(scenario, record.attenuation[name])
            out.update({f"att_bpf_record_{k}": rc["bpf"], f"att_mean_record_{k}": rc["mean"]})
    out["fitness_none"] = float(steady.summary.attrs["fitness_none"])
    return out


def evaluate_table1(scenario: Scenario, ga_best: ArrayLike | None = None,
                    weights: ArrayLike | None = None,
                    measurement: str = "steady") -> DesignComparison:
    """The paper's Table 1 NDVA beside our GA optimum and the BPF-tuned linear DVA.

    Designs: ``"Table 1 NDVA"`` (a1, a3, a5 of :data:`TABLE1` with the scenario's m2),
    ``"GA NDVA"`` (``ga_best``, if given) and ``"DVA"`` (``(m2, k2, 0, 0)``, the
    scenario's linear absorber tuned to the BPF, Eq. (4)).
    """
    designs: dict[str, ArrayLike] = {
        "Table 1 NDVA": [scenario.m2, TABLE1["a1"], TABLE1["a3"], TABLE1["a5"]]}
    if ga_best is not None:
        designs["GA NDVA"] = ga_best
    designs["DVA"] = [scenario.m2, scenario.k2, 0.0, 0.0]
    return compare_designs(scenario, designs, weights, measurement)


# -- several seeds, CLI ---------------------------------------------------------------------

def summarise_results(results: Sequence[GAResult]) -> dict[str, Any]:
    """Spread over seeds: min / median / max of the fitness and of every design variable."""
    if not results:
        raise ValueError("results: expected at least one GAResult, got none")
    rows = [_result_row(r) for r in results]
    keys = ["best_fitness", *DESIGN_VARIABLES, *GENES, "best_stroke", "n_evals"]
    spread = {}
    for k in keys:
        v = np.array([row[k] for row in rows], dtype=float)
        spread[k] = {"min": float(np.nanmin(v)), "median": float(np.nanmedian(v)),
                     "max": float(np.nanmax(v))} if np.any(np.isfinite(v)) else None
    best = min(results, key=lambda r: r.best_fitness if r.best_feasible else math.inf)
    return {"scenario_name": results[0].scenario_name, "n_runs": len(results),
            "seeds": [r.seed for r in results], "spread": spread, "runs": rows,
            "best_seed": best.seed, "best": best.best,
            "settings": {k: v for k, v in results[0].settings.items() if k != "scenario"},
            "versions": results[0].versions}


def _result_row(r: GAResult) -> dict[str, Any]:
    return {"seed": r.seed, "best_fitness": r.best_fitness, "best_feasible": r.best_feasible,
            "best_status": r.best_status, **r.best,
            **dict(zip(GENES, map(float, r.best_genes), strict=True)),
            "best_stroke": r.best_stroke, "n_evals": r.n_evals,
            "active_bounds": "; ".join(r.active_bounds),
            **{f"n_{k}": v for k, v in r.status_counts.items()}}


def _rows_csv(rows: Sequence[Mapping[str, Any]]) -> str:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items()})
    return buf.getvalue()


def normalised_weights(scenario: Scenario) -> NDArray:
    """Weights ``w_i = 1 / (n A_none(f_i))`` that make Eq. (12) the mean relative amplitude.

    With them ``I = mean_i A(f_i) / A_none(f_i) = 1 - mean attenuation / 100``: every
    harmonic counts by how much it is reduced, not by how large it is. ``A_none`` is the
    exact steady state of the primary alone (:func:`ndva_study.frf.linear_amplitudes`).
    The paper allows weights "adjusted to prioritize certain frequencies" (Sec. 3); with
    equal weights the largest harmonic, here the primary's resonance, dominates.
    """
    from .frf import linear_amplitudes

    A0 = linear_amplitudes(scenario, None)
    return 1.0 / (A0.size * A0)


def with_fixed_mass_ratio(bounds: GABounds, mu: float, rel_width: float = 1e-3) -> GABounds:
    """The same bounds with the mass ratio pinned to ``mu`` (within ``rel_width``).

    For studies at a given absorber mass (the mass-ratio sweep): the GA then optimises
    the spring ``(a1, a3, a5)`` only. pymoo needs lower < upper, hence the narrow band.
    """
    if not (math.isfinite(mu) and mu > 0):
        raise BoundsError(f"mu: expected a positive mass ratio, got {mu!r}")
    return dataclasses.replace(bounds, mu=(mu * (1 - rel_width), mu * (1 + rel_width)))


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.optimise``: one GA per seed, result files and a summary."""
    p = argparse.ArgumentParser(prog="python -m ndva_study.optimise",
                                description="GA design of the NDVA (paper Sec. 3, Eq. (12)).")
    p.add_argument("--scenario", default="data/scenarios/reference.toml")
    p.add_argument("--seeds", type=int, nargs="+", default=[0])
    p.add_argument("--pop-size", type=int, default=50)
    p.add_argument("--n-gen", type=int, default=50)
    p.add_argument("--bounds", default=None, help="GA bounds TOML (default data/ga_bounds.toml)")
    p.add_argument("--measurement", choices=_MEASUREMENTS, default="steady")
    p.add_argument("--not-converged", choices=_POLICIES, default="reject")
    p.add_argument("--weights", type=float, nargs="+", default=None,
                   help="w_i of Eq. (12), one per harmonic (default 1/n, Eq. (13))")
    p.add_argument("--tag", default="", help="inserted in file names: ga_<scenario><tag>_...")
    p.add_argument("--out", default="data/results/")
    p.add_argument("--max-windows", type=int, default=6,
                   help="steady-state windows before a candidate counts as not periodic")
    p.add_argument("--quiet", action="store_true", help="no per-generation progress")
    a = p.parse_args(argv)

    scenario = load_scenario(a.scenario)
    bounds = load_bounds(a.bounds)
    out = Path(a.out)
    stem = f"ga_{scenario.name}{a.tag}"
    results = []
    for seed in a.seeds:
        r = run_ga(scenario, seed, a.pop_size, a.n_gen, bounds=bounds, weights=a.weights,
                   measurement=a.measurement, not_converged=a.not_converged,
                   verbose=not a.quiet, scenario_path=a.scenario,
                   max_windows=a.max_windows)
        path = write_ga_result(r, out / f"{stem}_seed{seed}.json")
        results.append(r)
        print(f"seed {seed}: I = {r.best_fitness:.6g} m, X = {r.best}, status {r.best_status}, "
              f"{r.n_evals} evaluations in {r.wall_time:.1f} s -> {path}", file=sys.stderr)
    summary = summarise_results(results)
    best = min(results, key=lambda r: r.best_fitness if r.best_feasible else math.inf)
    comp = evaluate_table1(scenario, best.best_X, a.weights, a.measurement)
    summary["comparison"] = {
        "attenuation_percent": comp.attenuation.reset_index().to_dict(orient="list"),
        "summary": comp.summary.reset_index().to_dict(orient="list"),
        "fitness_none": comp.summary.attrs["fitness_none"],
    }
    write_json_atomic(out / f"{stem}_summary.json", summary)
    write_text_atomic(out / f"{stem}_summary.csv", _rows_csv(summary["runs"]))
    write_text_atomic(out / f"{stem}_table1.csv", comp.attenuation.to_csv(float_format="%.4f"))
    with pd.option_context("display.width", 160, "display.max_columns", 20):
        print(comp.attenuation.round(2), file=sys.stderr)
        print(comp.summary, file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

