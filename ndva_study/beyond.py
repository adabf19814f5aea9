"""Beyond the paper: rotor-speed robustness, excitation level, the trade-off, optimisers.

The paper motivates the NDVA by changing flight conditions and concludes that it trades
peak attenuation at the blade-passing frequency (BPF) for bandwidth, but evaluates
neither claim. This module answers four questions, each in one or two calls that return
a :class:`pandas.DataFrame` and a plotting function that returns a matplotlib Figure:

1. **Rotor speed** (:func:`rotor_speed_robustness`, :func:`robustness_bands`,
   :func:`plot_rotor_speed`): attenuation per harmonic and Eq. (12) of fixed absorbers as
   every ``f_i`` moves with the rotor speed (:meth:`Scenario.with_rotor_speed`).
2. **Excitation level** (:func:`force_level_sweep`, :func:`advantage_intervals`,
   :func:`plot_force_level`): the same against a scale of every ``F0``
   (:meth:`Scenario.with_force_scale`); where the NDVA beats the DVA and where not.
3. **The trade-off** (:func:`pareto_front`, :func:`place_designs`,
   :func:`linear_family`, :func:`pareto_gap`, :func:`plot_pareto`): NSGA-II of the
   attenuation at the BPF against the mean attenuation over the other harmonics.
4. **Optimisers** (:func:`compare_optimisers`, :func:`plot_optimiser_comparison`): the GA
   of :mod:`ndva_study.optimise` against differential evolution and CMA-ES at an equal,
   counted number of Eq. (12) evaluations.

Every response is the periodic steady state of the fast batched path
(:func:`ndva_study.simulate.steady_state_batch`), integrated from rest; attenuation is the
paper's ratio ``100 (1 - A / A_none)`` (%) against the primary alone under the same
excitation. A nonlinear absorber can have several coexisting periodic states (the Table 1
NDVA has hysteresis between rotor-speed factors of about 0.853 and 0.942 and a
large-stroke state at every speed, see :mod:`ndva_study.periodic`): the run from rest
picks one of them, the one a machine started from rest at that speed would reach.
:func:`periodic_rotor_sweep` follows the branches up and down in speed for comparison.
Responses that are not T-periodic (``status = "not periodic"``: subharmonic,
quasi-periodic or chaotic) or still approaching (``"not converged"``) are kept with their
last period's amplitudes and flagged: they are reported, not hidden.
"""

from __future__ import annotations

import dataclasses
import math
import threading
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import cma
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import NullFormatter, ScalarFormatter
from numpy.typing import ArrayLike, NDArray
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.core.problem import Problem
from pymoo.operators.crossover.sbx import SBX
from pymoo.operators.mutation.pm import PM
from pymoo.optimize import minimize
from scipy.optimize import differential_evolution
from tqdm import tqdm

from . import _kernels as K
from .figures import COLORS
from .frf import linear_amplitudes
from .model import Absorber, absorber_for
from .optimise import (
    EVAL_STATUS,
    GENES,
    Evaluation,
    GABounds,
    design_to_genes,
    evaluate,
    genes_to_design,
    load_bounds,
    read_ga_result,
    validate_weights,
)
from .periodic import continuation
from .replication import table1_absorber
from .scenario import Scenario
from .simulate import STATUS, divergence_limit, steady_state_batch
from .spectrum import attenuation_ratio

__all__ = [
    "DEFAULT_FACTORS",
    "DEFAULT_SCALES",
    "DEFAULT_TUNING_RATIOS",
    "OPTIMISERS",
    "OptimiserComparison",
    "OptimiserRun",
    "ParetoResult",
    "TradeOffProblem",
    "advantage_intervals",
    "compare_optimisers",
    "force_level_sweep",
    "linear_family",
    "pareto_front",
    "pareto_gap",
    "periodic_rotor_sweep",
    "place_designs",
    "plot_force_level",
    "plot_optimiser_comparison",
    "plot_pareto",
    "plot_rotor_speed",
    "plot_sweep",
    "reference_absorbers",
    "robustness_bands",
    "rotor_speed_robustness",
    "run_optimiser",
    "sweep",
]

#: Rotor-speed factors of question 1: -10 % to +10 % in 1 % steps.
DEFAULT_FACTORS = np.linspace(0.9, 1.1, 21)
#: Force scales of question 2: 0.1x to 10x, 21 points evenly spaced in log.
DEFAULT_SCALES = np.geomspace(0.1, 10.0, 21)
#: Tuning ratios of the linear-absorber family on the Pareto plot (the GA box of r).
DEFAULT_TUNING_RATIOS = np.linspace(0.7, 1.3, 61)
#: Optimisers of question 4.
OPTIMISERS = ("GA", "DE", "CMA-ES")

_RESULTS = Path(__file__).resolve().parent.parent / "data" / "results"
_PERIODIC = (K.OK,)


# -- the absorbers ---------------------------------------------------------------------------

def reference_absorbers(scenario: Scenario, ga_path: str | Path | None = None,
                        relative_path: str | Path | None = None, *,
                        include_relative: bool = True) -> dict[str, Absorber]:
    """The absorbers the questions compare, by name, all with the scenario's ``zeta2``.

    ``"DVA"``: the linear absorber tuned to the BPF, ``(m2, k2)``, Eq. (4);
    ``"GA NDVA"``: our equal-weight GA optimum (``ga_path``, default
    ``data/results/ga_reference_best.json``); ``"Table 1 NDVA"``: the paper's a1, a3, a5
    with the scenario's m2; ``"GA NDVA (relative)"``: the GA optimum with
    :func:`ndva_study.optimise.normalised_weights` (``relative_path``, default
    ``data/results/ga_reference_relative_best.json``), if ``include_relative``.
    """
    ga_path = _RESULTS / "ga_reference_best.json" if ga_path is None else Path(ga_path)
    out = {"DVA": absorber_for(scenario, "linear"),
           "GA NDVA": _absorber_of(read_ga_result(ga_path).best_X, scenario.zeta2),
           "Table 1 NDVA": table1_absorber(scenario)}
    if include_relative:
        rel = (_RESULTS / "ga_reference_relative_best.json" if relative_path is None
               else Path(relative_path))
        out["GA NDVA (relative)"] = _absorber_of(read_ga_result(rel).best_X, scenario.zeta2)
    return out


def _absorber_of(X: ArrayLike, zeta2: float) -> Absorber:
    m2, a1, a3, a5 = (float(v) for v in np.asarray(X, dtype=float).ravel())
    return Absorber(m2, zeta2, a1, a3, a5)


def _absorbers(scenario: Scenario, absorbers: Mapping[str, Any]) -> dict[str, Absorber]:
    if not isinstance(absorbers, Mapping) or len(absorbers) == 0:
        raise ValueError(f"absorbers: expected a non-empty mapping of names to Absorber, "
                         f"got {absorbers!r}")
    out = {}
    for name, ab in absorbers.items():
        if isinstance(ab, Absorber):
            out[str(name)] = ab
        elif isinstance(ab, str):
            a = absorber_for(scenario, ab)
            if a is None:
                raise ValueError(f"absorbers[{name!r}]: expected an absorber, got {ab!r}")
            out[str(name)] = a
        else:
            row = np.asarray(ab, dtype=float).ravel()
            if row.size != 4:
                raise ValueError(f"absorbers[{name!r}]: expected an Absorber, a configuration "
                                 f"name or a design (m2, a1, a3, a5), got {ab!r}")
            out[str(name)] = _absorber_of(row, scenario.zeta2)
    return out


def _rows(absorbers: Mapping[str, Absorber]) -> NDArray:
    return np.array([[a.m2, a.zeta2, a.a1, a.a3, a.a5] for a in absorbers.values()])


def _positive_grid(values: ArrayLike | None, name: str, default: NDArray) -> NDArray:
    v = default if values is None else values
    try:
        arr = np.asarray(v, dtype=float).ravel()
    except (TypeError, ValueError):
        raise ValueError(f"{name}: expected positive numbers, got {v!r}") from None
    if arr.size == 0:
        raise ValueError(f"{name}: expected at least one value, got an empty sequence")
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0):
        raise ValueError(f"{name}: expected finite positive values, got {arr.tolist()!r}")
    return np.unique(arr)


# -- questions 1 and 2: sweeps ---------------------------------------------------------------

def _measure(scenario: Scenario, absorbers: Mapping[str, Absorber], w: NDArray
             ) -> list[dict[str, Any]]:
    """One batched steady state of every absorber (and the primary alone) in ``scenario``."""
    P = _rows(absorbers)
    b = steady_state_batch(scenario, P)
    A0 = steady_state_batch(scenario, P[:1], has_absorber=False).amplitudes[0]
    I0 = float(np.sum(A0 * w))
    bpf = scenario.bpf_index
    rows = []
    for i, name in enumerate(absorbers):
        A = b.amplitudes[i]
        att = attenuation_ratio(A, A0)
        st = int(b.status[i])
        I = float(np.sum(A * w)) if b.valid[i] else math.nan
        row = {
            "absorber": name, "f_rot": scenario.f_rot, "BPF": scenario.BPF,
            "att_bpf": float(att[bpf]), "att_mean": float(np.mean(att)),
            "att_mean_other": float(np.mean(np.delete(att, bpf))),
            "fitness": I, "fitness_none": I0, "fitness_ratio": I / I0,
            "status": STATUS[st], "periodic": st in _PERIODIC,
            "stroke": float(b.stroke[i]), "windows": int(b.windows[i]),
        }
        for h, a in zip(scenario.harmonics, att, strict=True):
            row[f"att_{h}"] = float(a)
        for h, a in zip(scenario.harmonics, A, strict=True):
            row[f"A_{h}"] = float(a)
        rows.append(row)
    return rows


def sweep(scenario: Scenario, absorbers: Mapping[str, Any], values: ArrayLike,
          vary: Callable[[Scenario, float], Scenario], by: str, *,
          weights: ArrayLike | None = None, progress: bool = False) -> pd.DataFrame:
    """Steady state of fixed absorbers in ``vary(scenario, v)`` for each ``v`` of ``values``.

    The engine of :func:`rotor_speed_robustness` and :func:`force_level_sweep`: one
    batched steady state per value (all absorbers as rows of one batch, the primary alone
    as a second batch). Columns as documented there, with the value in column ``by``.
    """
    abs_ = _absorbers(scenario, absorbers)
    vals = _positive_grid(values, by, np.array([1.0]))
    w = validate_weights(weights, scenario)
    rows = []
    for v in tqdm(vals, desc=by, disable=not progress):
        for row in _measure(vary(scenario, float(v)), abs_, w):
            rows.append({by: float(v), **row})
    return pd.DataFrame(rows)


def rotor_speed_robustness(scenario: Scenario, absorbers: Mapping[str, Any],
                           factors: ArrayLike = DEFAULT_FACTORS, *,
                           weights: ArrayLike | None = None,
                           progress: bool = False) -> pd.DataFrame:
    """Attenuation and Eq. (12) of fixed absorbers as the rotor speed deviates (question 1).

    At each factor every excitation frequency ``f_i`` is multiplied by it
    (:meth:`Scenario.with_rotor_speed`): the BPF and the other harmonics move together,
    the absorbers (hardware) and the primary stay as they are, so the BPF-tuned DVA is
    detuned and the primary's resonance (8/rev in the reference scenario) is left.

    The responses are periodic steady states reached from rest. A nonlinear absorber may
    have other coexisting periodic states at the same speed (the Table 1 NDVA: a
    hysteresis band between factors of about 0.853 and 0.942 and a large-stroke state at
    every speed); a run from rest reports one of them. :func:`periodic_rotor_sweep` gives
    the states a slow run-up and run-down would follow.

    Parameters
    ----------
    scenario : Scenario
        The nominal scenario (factor 1).
    absorbers : mapping of str to Absorber
        Named absorbers (an :class:`~ndva_study.model.Absorber`, a configuration name of
        :func:`~ndva_study.model.absorber_for`, or a design row ``(m2, a1, a3, a5)``), e.g.
        :func:`reference_absorbers`.
    factors : array_like
        Positive rotor-speed factors (-); sorted and deduplicated. Default 0.9 to 1.1 in
        steps of 0.01.
    weights : array_like, optional
        ``w_i`` of Eq. (12); default Eq. (13)'s equal ``1/n``.
    progress : bool
        Show a tqdm progress bar over the factors.

    Returns
    -------
    pandas.DataFrame
        One row per (factor, absorber): ``factor``, ``absorber``, ``f_rot`` and ``BPF``
        (Hz); ``att_bpf`` (attenuation at the BPF, %), ``att_mean`` (mean over all
        harmonics, %), ``att_mean_other`` (mean over all but the BPF, %); ``fitness``
        (Eq. (12) ``Σ w_i A(f_i)``, m; NaN without a measurement), ``fitness_none`` (the
        primary alone's, m), ``fitness_ratio``; ``status`` (``"ok"``; ``"not periodic"`` or
        ``"not converged"`` — last period's amplitudes —; ``"diverged"``, ...), ``periodic``
        (status ok), ``stroke`` (largest ``|x2 - x1|``, m), ``windows``; ``att_<h>`` (%)
        and ``A_<h>`` (x1 amplitude, m) at harmonic order h.

    Raises
    ------
    ValueError
        On an empty or non-positive ``factors``, an empty ``absorbers`` or bad weights.
    """
    return sweep(scenario, absorbers, _positive_grid(factors, "factors", DEFAULT_FACTORS),
                 Scenario.with_rotor_speed, "factor", weights=weights, progress=progress)


def force_level_sweep(scenario: Scenario, absorbers: Mapping[str, Any],
                      scales: ArrayLike = DEFAULT_SCALES, *,
                      weights: ArrayLike | None = None,
                      progress: bool = False) -> pd.DataFrame:
    """Attenuation and Eq. (12) of fixed absorbers against the force level (question 2).

    Every force amplitude ``F0_i`` of Eq. (9) is multiplied by the scale
    (:meth:`Scenario.with_force_scale`). For a linear absorber the attenuation cannot
    depend on it (the response is proportional to the force); for the NDVA the stroke,
    hence the tangent stiffness Eq. (8) and the tuning, change with it. At large scales
    some NDVA responses are not periodic: they keep ``status = "not periodic"``
    and the last window's amplitudes.

    Parameters
    ----------
    scales : array_like
        Positive force scales (-); sorted and deduplicated. Default 0.1 to 10, 21 points
        evenly spaced in log.
    scenario, absorbers, weights, progress
        As for :func:`rotor_speed_robustness`.

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`rotor_speed_robustness` with ``scale`` in place of
        ``factor``. Compare Eq. (12) across scales by ``fitness_ratio`` (it scales with
        the force for a linear system).

    Raises
    ------
    ValueError
        On an empty or non-positive ``scales``, an empty ``absorbers`` or bad weights.
    """
    return sweep(scenario, absorbers, _positive_grid(scales, "scales", DEFAULT_SCALES),
                 Scenario.with_force_scale, "scale", weights=weights, progress=progress)


def _by_column(df: pd.DataFrame) -> str:
    for by in ("factor", "scale"):
        if by in df.columns:
            return by
    raise ValueError(f"sweep: expected a DataFrame with a 'factor' or 'scale' column, got "
                     f"columns {list(df.columns)}")


def _run_around(x: NDArray, ok: NDArray, nominal: float) -> tuple[float, float]:
    """Lowest and highest x of the run of consecutive passing grid points around nominal."""
    i0 = int(np.argmin(np.abs(x - nominal)))
    if not ok[i0]:
        return math.nan, math.nan
    lo = hi = i0
    while lo > 0 and ok[lo - 1]:
        lo -= 1
    while hi < x.size - 1 and ok[hi + 1]:
        hi += 1
    return float(x[lo]), float(x[hi])


def _runs(x: NDArray, ok: NDArray) -> list[tuple[float, float]]:
    """(first, last) grid values of every run of consecutive passing points."""
    out, start = [], None
    for i, v in enumerate(ok):
        if v and start is None:
            start = i
        if start is not None and (not v or i == ok.size - 1):
            end = i if v else i - 1
            out.append((float(x[start]), float(x[end])))
            start = None
    return out


def robustness_bands(sweep_df: pd.DataFrame, threshold: float = 25.0, *,
                     nominal: float = 1.0, require_periodic: bool = True) -> pd.DataFrame:
    """Over what band around nominal each absorber keeps doing its job (question 1).

    Two criteria at each grid point: ``att_bpf >= threshold`` (%), and Eq. (12) below
    the primary alone's (``fitness < fitness_none``, the absorber helps overall). A band is
    the run of consecutive grid points containing the one nearest ``nominal`` where the
    criterion holds; its ends are grid points (the true edge lies within one grid step
    outside), NaN when the nominal point fails. With ``require_periodic`` a point whose
    response is not periodic fails.

    Parameters
    ----------
    sweep_df : pandas.DataFrame
        From :func:`rotor_speed_robustness` (or :func:`force_level_sweep`).
    threshold : float
        Attenuation at the BPF (%) to keep.

    Returns
    -------
    pandas.DataFrame
        Index ``absorber``; ``att_bpf_nominal`` (%); ``bpf_lo``, ``bpf_hi``, ``bpf_width``
        (band of ``att_bpf >= threshold``, in the sweep's variable; ×100 gives % of
        nominal speed); ``bpf_share`` (fraction of all grid points passing, band or not);
        ``bpf_ranges`` (list of ``(first, last)`` grid values of every run of passing
        points, around nominal or not); ``fitness_lo``, ``fitness_hi``, ``fitness_width``,
        ``fitness_share``, ``fitness_ranges`` (the same for Eq. (12) below the primary
        alone's); ``both_lo``, ``both_hi``, ``both_width``;
        ``n_not_periodic`` (grid points without a periodic response); ``grid_lo``,
        ``grid_hi`` (the sweep's range: a band ending there may extend beyond it).
    """
    by = _by_column(sweep_df)
    if not math.isfinite(threshold):
        raise ValueError(f"threshold: expected a finite attenuation (%), got {threshold!r}")
    out = []
    for name, g in sweep_df.groupby("absorber", sort=False):
        g = g.sort_values(by)
        x = g[by].to_numpy(dtype=float)
        periodic = g["periodic"].to_numpy(dtype=bool) if require_periodic else np.ones(
            x.size, dtype=bool)
        crit = {
            "bpf": (g["att_bpf"].to_numpy() >= threshold) & periodic,
            "fitness": (g["fitness"].to_numpy() < g["fitness_none"].to_numpy()) & periodic,
        }
        crit["both"] = crit["bpf"] & crit["fitness"]
        i0 = int(np.argmin(np.abs(x - nominal)))
        row: dict[str, Any] = {"absorber": name, "att_bpf_nominal": float(
            g["att_bpf"].iloc[i0])}
        for key, ok in crit.items():
            lo, hi = _run_around(x, ok, nominal)
            row[f"{key}_lo"], row[f"{key}_hi"], row[f"{key}_width"] = lo, hi, hi - lo
            if key != "both":
                row[f"{key}_share"] = float(np.mean(ok))
                row[f"{key}_ranges"] = _runs(x, ok)
        row["n_not_periodic"] = int(np.sum(~g["periodic"].to_numpy(dtype=bool)))
        row["grid_lo"], row["grid_hi"] = float(x[0]), float(x[-1])
        out.append(row)
    return pd.DataFrame(out).set_index("absorber")


_BETTER_IF_HIGHER = {"att_bpf": True, "att_mean": True, "att_mean_other": True,
                     "fitness": False, "fitness_ratio": False}


def advantage_intervals(sweep_df: pd.DataFrame, reference: str = "DVA",
                        metrics: Sequence[str] = ("att_bpf", "att_mean", "fitness"),
                        ) -> pd.DataFrame:
    """Where each absorber beats ``reference`` and where it does not (question 2).

    For each other absorber and metric, the advantage ``d`` at each grid point is
    ``metric - metric_ref`` (attenuations, higher is better) or ``metric_ref - metric``
    (Eq. (12), lower is better). Consecutive grid points of one sign form an interval;
    where the sign changes between two grid points the crossing is interpolated linearly
    in ``d`` against ``log(scale)`` (or the factor). Points where either value is missing
    (a diverged run) form ``"no value"`` intervals.

    Returns
    -------
    pandas.DataFrame
        One row per interval: ``absorber``, ``metric``, ``outcome`` (``"better"``,
        ``"worse"`` or ``"no value"``), ``lo`` and ``hi`` (interpolated crossings, or the
        first/last grid point of the interval at the ends of the sweep or next to a
        missing value), ``n_points``, ``max_advantage`` (largest ``|d|`` in the interval,
        in the metric's units), ``not_periodic`` (grid values in the interval where this
        absorber's or the reference's response is not periodic: read these with care).
    """
    by = _by_column(sweep_df)
    names = list(dict.fromkeys(sweep_df["absorber"]))
    if reference not in names:
        raise ValueError(f"reference: expected one of the absorbers {names}, got {reference!r}")
    for m in metrics:
        if m not in _BETTER_IF_HIGHER:
            raise ValueError(f"metrics: expected names among {list(_BETTER_IF_HIGHER)}, got "
                             f"{m!r}")
    logx = by == "scale"
    ref = sweep_df[sweep_df["absorber"] == reference].set_index(by).sort_index()
    out = []
    for name in names:
        if name == reference:
            continue
        g = sweep_df[sweep_df["absorber"] == name].set_index(by).sort_index()
        x = g.index.to_numpy(dtype=float)
        u = np.log(x) if logx else x
        np_ = ~(g["periodic"].to_numpy(dtype=bool) & ref.loc[x, "periodic"].to_numpy(
            dtype=bool))
        for m in metrics:
            sign = 1.0 if _BETTER_IF_HIGHER[m] else -1.0
            d = sign * (g[m].to_numpy(dtype=float) - ref.loc[x, m].to_numpy(dtype=float))
            cls = np.where(~np.isfinite(d), "no value", np.where(d > 0, "better", "worse"))
            start = 0
            for i in range(1, x.size + 1):
                if i < x.size and cls[i] == cls[start]:
                    continue
                seg = slice(start, i)
                lo = _crossing(u, d, start - 1, start, logx) if start > 0 else x[start]
                hi = _crossing(u, d, i - 1, i, logx) if i < x.size else x[i - 1]
                out.append({
                    "absorber": name, "metric": m, "outcome": str(cls[start]),
                    "lo": float(lo), "hi": float(hi), "n_points": i - start,
                    "max_advantage": float(np.nanmax(np.abs(d[seg]))) if np.any(
                        np.isfinite(d[seg])) else math.nan,
                    "not_periodic": [float(v) for v in x[seg][np_[seg]]],
                })
                start = i
    return pd.DataFrame(out, columns=["absorber", "metric", "outcome", "lo", "hi", "n_points",
                                      "max_advantage", "not_periodic"])


def _crossing(u: NDArray, d: NDArray, i: int, j: int, logx: bool) -> float:
    """Zero of d interpolated linearly in u between grid points i and j (or their edge)."""
    if np.isfinite(d[i]) and np.isfinite(d[j]) and d[i] != d[j]:
        t = d[i] / (d[i] - d[j])
        v = u[i] + t * (u[j] - u[i])
    else:  # next to a missing value the interval ends at its own grid point
        v = u[j] if np.isfinite(d[j]) else u[i]
    return float(np.exp(v)) if logx else float(v)


def periodic_rotor_sweep(scenario: Scenario, absorber: Absorber | str,
                         factors: ArrayLike = DEFAULT_FACTORS, direction: str = "both",
                         *, weights: ArrayLike | None = None) -> pd.DataFrame:
    """The periodic states a slow run-up and run-down follow, as attenuation and Eq. (12).

    :func:`ndva_study.periodic.continuation` (shooting, each speed started from the
    previous solution, jumps where a branch ends), with the primary alone's exact
    steady state (:func:`ndva_study.frf.linear_amplitudes`) as the attenuation reference.
    For overlay on :func:`plot_rotor_speed`: where it differs from
    :func:`rotor_speed_robustness` the absorber has coexisting states.

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`ndva_study.periodic.continuation` plus ``att_bpf``,
        ``att_mean`` (%), ``fitness_none`` (m) and ``fitness`` recomputed with
        ``weights`` (m).
    """
    fs = _positive_grid(factors, "factors", DEFAULT_FACTORS)
    ab = absorber_for(scenario, absorber) if isinstance(absorber, str) else absorber
    w = validate_weights(weights, scenario)
    df = continuation(scenario, ab, fs, direction)
    cols = [f"A_{h}" for h in scenario.harmonics]
    A = df[cols].to_numpy(dtype=float)
    A0 = np.vstack([linear_amplitudes(scenario.with_rotor_speed(f), None)
                    for f in df["factor"]])
    att = attenuation_ratio(A, A0)
    df["att_bpf"] = att[:, scenario.bpf_index]
    df["att_mean"] = np.mean(att, axis=1)
    df["fitness"] = np.sum(A * w, axis=1)
    df["fitness_none"] = np.sum(A0 * w, axis=1)
    return df


# -- question 4 (issue item 4): the trade-off, NSGA-II -------------------------------------------

def _objective_scenario(scenario: Scenario, max_windows: int | None) -> Scenario:
    return scenario if max_windows is None else dataclasses.replace(
        scenario, max_windows=int(max_windows))


def _primary_alone(scenario: Scenario) -> NDArray:
    return steady_state_batch(scenario, np.ones((1, 5)), has_absorber=False).amplitudes[0]


def _design_table(scenario: Scenario, X: NDArray, A0: NDArray, bounds: GABounds | None,
                  not_converged: str = "reject") -> pd.DataFrame:
    """Objectives of design rows X: attenuation at the BPF and over the other harmonics."""
    k_margin = 0.0 if bounds is None else bounds.k_eff_margin
    ev = evaluate(X, scenario, not_converged=not_converged, not_periodic=not_converged,
                  k_eff_margin=k_margin)
    att = attenuation_ratio(ev.amplitudes, A0)
    b = scenario.bpf_index
    genes = design_to_genes(X, scenario)
    df = pd.DataFrame({
        **{g: genes[:, j] for j, g in enumerate(GENES)},
        **{v: X[:, j] for j, v in enumerate(("m2", "a1", "a3", "a5"))},
        "att_bpf": att[:, b], "att_mean_other": np.mean(np.delete(att, b, axis=1), axis=1),
        "att_mean": np.mean(att, axis=1),
        "fitness": np.where(ev.valid, ev.fitness, np.nan),
        "status": [EVAL_STATUS[int(s)] for s in ev.status], "valid": ev.valid,
        "feasible": ev.valid & (ev.k_eff_g <= 0), "stroke": ev.stroke,
    })
    return df


class TradeOffProblem(Problem):
    """pymoo problem: maximise attenuation at the BPF and mean attenuation elsewhere.

    Genes, box and constraints as :class:`ndva_study.optimise.NDVAProblem`: ``G0`` the
    positive tangent stiffness of Eq. (8), ``G1`` a valid (periodic) steady state. The
    objectives are ``-att_bpf`` and ``-att_mean_other`` (%), where ``att_mean_other`` is
    the mean attenuation over every harmonic but the BPF; an invalid candidate gets the
    finite penalty 1e6 on both. Every evaluated candidate is kept in :attr:`archive`.
    """

    penalty = 1e6

    def __init__(self, scenario: Scenario, bounds: GABounds, A0: NDArray) -> None:
        super().__init__(n_var=4, n_obj=2, n_ieq_constr=2, xl=bounds.xl, xu=bounds.xu)
        self.scenario, self.ga_bounds, self.A0 = scenario, bounds, A0
        self.archive: list[pd.DataFrame] = []

    def _evaluate(self, x, out, *args, **kwargs):
        X = genes_to_design(x, self.scenario, self.ga_bounds.a3_sign)
        ev = evaluate(X, self.scenario, k_eff_margin=self.ga_bounds.k_eff_margin)
        att = attenuation_ratio(ev.amplitudes, self.A0)
        b = self.scenario.bpf_index
        F = np.column_stack([-att[:, b], -np.mean(np.delete(att, b, axis=1), axis=1)])
        ok = ev.valid & np.all(np.isfinite(F), axis=1)
        out["F"] = np.where(ok[:, None], F, self.penalty)
        g0 = np.where(np.isfinite(ev.k_eff_g), ev.k_eff_g, 1e6)
        out["G"] = np.column_stack([g0, np.where(ok, 0.0, 1.0)])
        self.archive.append(pd.DataFrame({
            **{g: x[:, j] for j, g in enumerate(GENES)},
            "att_bpf": -F[:, 0], "att_mean_other": -F[:, 1],
            "feasible": ok & (g0 <= 0),
            "status": [EVAL_STATUS[int(s)] for s in ev.status]}))


@dataclass(frozen=True, eq=False)
class ParetoResult:
    """The NSGA-II front of attenuation at the BPF against attenuation elsewhere.

    Attributes
    ----------
    front : pandas.DataFrame
        The non-dominated feasible designs of the final population, by increasing
        ``att_bpf``: genes ``mu, r, log_x3, log_x5``; ``m2, a1, a3, a5`` (kg, N/m, N/m³,
        N/m⁵); ``att_bpf``, ``att_mean_other``, ``att_mean`` (%); ``fitness`` (Eq. (12)
        with equal weights, m); ``status``; ``stroke`` (m).
    evaluated : pandas.DataFrame
        Every candidate evaluated: genes, ``att_bpf``, ``att_mean_other``, ``feasible``,
        ``status`` (a cloud for the plot).
    A0 : ndarray
        Primary alone's x1 amplitudes (m), the attenuation reference.
    n_evals : int
    wall_time : float
        Seconds.
    settings : dict
    scenario : Scenario
        The scenario the objectives were evaluated in (``max_windows`` applied).
    """

    front: pd.DataFrame
    evaluated: pd.DataFrame
    A0: NDArray
    n_evals: int
    wall_time: float
    settings: dict[str, Any] = field(default_factory=dict)
    scenario: Scenario | None = None


def _check_count(value: Any, name: str, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name}: expected a whole number >= {minimum}, got {value!r}")
    return int(value)


def pareto_front(scenario: Scenario, *, pop_size: int = 40, n_gen: int = 30, seed: int = 0,
                 bounds: GABounds | None = None, max_windows: int | None = 6,
                 verbose: bool = False) -> ParetoResult:
    """NSGA-II of attenuation at the BPF against mean attenuation elsewhere (issue item 4).

    Both objectives are maximised (pymoo minimises their negatives) over the GA's genes
    and box (:func:`ndva_study.optimise.load_bounds`) with its constraints: positive
    tangent stiffness, Eq. (8), and a periodic steady state (not-converged or failed
    candidates are infeasible, as in the GA). pymoo's NSGA-II with the GA's operators
    (SBX crossover, eta 15, prob 0.9; polynomial mutation, eta 20; duplicates
    eliminated). Budget ``pop_size × n_gen`` evaluations (default 40 × 30 = 1200, a few
    seconds on 2 cores). Deterministic for a given seed.

    Parameters
    ----------
    max_windows : int or None
        Steady-state windows before a candidate counts as not periodic (default 6, as
        :func:`ndva_study.optimise.run_ga`); None keeps the scenario's.

    Returns
    -------
    ParetoResult
    """
    pop_size = _check_count(pop_size, "pop_size", 2)
    n_gen = _check_count(n_gen, "n_gen")
    seed = _check_count(seed, "seed", 0)
    bounds = load_bounds() if bounds is None else bounds
    s = _objective_scenario(scenario, max_windows)
    A0 = _primary_alone(s)
    problem = TradeOffProblem(s, bounds, A0)
    algorithm = NSGA2(pop_size=pop_size, crossover=SBX(prob=0.9, eta=15.0),
                      mutation=PM(eta=20.0), eliminate_duplicates=True)
    t0 = time.perf_counter()
    res = minimize(problem, algorithm, ("n_gen", n_gen), seed=seed, verbose=verbose)
    wall = time.perf_counter() - t0
    evaluated = pd.concat(problem.archive, ignore_index=True)
    if res.X is None:
        front = _design_table(s, np.empty((0, 4)), A0, bounds)
    else:
        genes = np.atleast_2d(np.asarray(res.X, dtype=float))
        front = _design_table(s, genes_to_design(genes, s, bounds.a3_sign), A0, bounds)
        front = front.sort_values("att_bpf", kind="stable").reset_index(drop=True)
    settings = {"algorithm": "pymoo NSGA2", "pop_size": pop_size, "n_gen": n_gen,
                "seed": seed, "crossover": {"name": "SBX", "prob": 0.9, "eta": 15.0},
                "mutation": {"name": "PM", "eta": 20.0}, "eliminate_duplicates": True,
                "objectives": ["-att_bpf", "-att_mean_other"], "bounds": bounds.as_dict(),
                "max_windows": s.max_windows}
    return ParetoResult(front, evaluated, A0, int(res.algorithm.evaluator.n_eval), wall,
                        settings, s)


def place_designs(pareto: ParetoResult, absorbers: Mapping[str, Any]) -> pd.DataFrame:
    """The two objectives of named absorbers in the front's scenario, to place on it.

    Designs need not lie in the GA box (the linear DVA has ``a3 = a5 = 0``); they are
    evaluated like the front (periodic steady state from rest, same primary-alone
    reference). Columns as :attr:`ParetoResult.front`, plus ``design`` and ``gap``
    (:func:`pareto_gap`).
    """
    s = pareto.scenario
    abs_ = _absorbers(s, absorbers)
    X = np.array([[a.m2, a.a1, a.a3, a.a5] for a in abs_.values()])
    df = _design_table(s, X, pareto.A0, None, not_converged="keep")
    df.insert(0, "design", list(abs_))
    df["gap"] = pareto_gap(pareto.front, df)
    return df


def linear_family(pareto: ParetoResult, r: ArrayLike = DEFAULT_TUNING_RATIOS,
                  mu: ArrayLike | None = None) -> pd.DataFrame:
    """Linear absorbers (``a3 = a5 = 0``) over a tuning-ratio sweep, for the front's plot.

    ``a1 = m2 (2π BPF r)²`` with ``m2 = mu m1``; ``mu`` defaults to the scenario's mass
    ratio and the largest mass ratio on the front (the front's designs tend to use the
    heaviest absorber the box allows, and a fair comparison uses the same mass).

    Returns
    -------
    pandas.DataFrame
        Columns of :attr:`ParetoResult.front` with ``mu`` and ``r`` set, plus ``gap``.
    """
    s = pareto.scenario
    rr = _positive_grid(r, "r", np.array([1.0]))
    if mu is None:
        mus = [s.mu] + ([float(pareto.front["mu"].max())] if len(pareto.front) else [])
    else:
        mus = list(_positive_grid(mu, "mu", np.array([s.mu])))
    frames = []
    w = 2.0 * math.pi * s.BPF
    for m in dict.fromkeys(round(v, 12) for v in mus):
        m2 = m * s.m1
        X = np.column_stack([np.full(rr.size, m2), m2 * (rr * w) ** 2, np.zeros(rr.size),
                             np.zeros(rr.size)])
        df = _design_table(s, X, pareto.A0, None, not_converged="keep")
        df["mu"], df["r"] = m, rr
        frames.append(df)
    out = pd.concat(frames, ignore_index=True)
    out["gap"] = pareto_gap(pareto.front, out)
    return out


def pareto_gap(front: pd.DataFrame, points: pd.DataFrame) -> NDArray:
    """Additive ε-indicator of each point against the front (percentage points).

    ``gap = max_q min(q_bpf - p_bpf, q_other - p_other)`` over the front's points q: the
    smallest attenuation that, added to both of the point's objectives, leaves no front
    point dominating it. Positive: the point is dominated by that many percentage points
    in both objectives; zero or negative: it lies on or beyond the front.
    """
    if len(front) == 0:
        return np.full(len(points), math.nan)
    q = front[["att_bpf", "att_mean_other"]].to_numpy(dtype=float)
    p = points[["att_bpf", "att_mean_other"]].to_numpy(dtype=float)
    diff = q[None, :, :] - p[:, None, :]
    return np.max(np.min(diff, axis=2), axis=1)


# -- question 5 (issue item 5): optimisers -------------------------------------------------------

class _Pool:
    """Merges the Eq. (12) calls of concurrent runs (threads) into one batched evaluation.

    Each run's thread hands its candidates to :meth:`evaluate` and waits; when every
    active run is waiting, the last to arrive evaluates all of them in one call of
    :func:`ndva_study.optimise.evaluate` and wakes the others. Large batches keep both
    cores busy (a batch of 20 candidates waits for its slowest row), and the result of a
    row does not depend on which rows share its batch, so every run gives what it gives
    alone.
    """

    def __init__(self, scenario: Scenario, weights: NDArray, k_eff_margin: float) -> None:
        self.scenario, self.weights, self.k_eff_margin = scenario, weights, k_eff_margin
        self._cond = threading.Condition()
        self._pending: dict[int, NDArray] = {}
        self._results: dict[int, Any] = {}
        self._active = 0
        self.n_batches = 0

    def join(self) -> int:
        """Register a run (before any run starts); returns its key."""
        with self._cond:
            self._active += 1
            return self._active - 1

    def leave(self) -> None:
        """A run has finished: it will not call :meth:`evaluate` again."""
        with self._cond:
            self._active -= 1
            self._flush_if_ready()

    def evaluate(self, key: int, X: NDArray) -> Evaluation:
        with self._cond:
            self._pending[key] = X
            self._flush_if_ready()
            while key not in self._results:
                self._cond.wait()
            out = self._results.pop(key)
        if isinstance(out, BaseException):
            raise out
        return out

    def _flush_if_ready(self) -> None:
        if not self._pending or len(self._pending) < self._active:
            return
        keys = list(self._pending)
        sizes = [self._pending[k].shape[0] for k in keys]
        try:
            ev = evaluate(np.vstack([self._pending[k] for k in keys]), self.scenario,
                          self.weights, k_eff_margin=self.k_eff_margin)
            start = 0
            for k, n in zip(keys, sizes, strict=True):
                sl = slice(start, start + n)
                self._results[k] = Evaluation(**{f.name: getattr(ev, f.name)[sl]
                                                 for f in dataclasses.fields(ev)})
                start += n
        except Exception as exc:  # every waiting run must learn of it, not hang
            for k in keys:
                self._results[k] = exc
        self.n_batches += 1
        self._pending.clear()
        self._cond.notify_all()


class _Counted:
    """Eq. (12) over gene rows, counting every candidate and keeping the best feasible."""

    def __init__(self, scenario: Scenario, bounds: GABounds, weights: NDArray,
                 pool: _Pool | None = None) -> None:
        self.scenario, self.bounds, self.weights = scenario, bounds, weights
        self.penalty = divergence_limit(scenario)
        self.pool = pool
        self.key = -1 if pool is None else pool.join()
        self.n_evals = 0
        self.best = math.inf
        self.best_genes = np.full(4, np.nan)
        self.trace: list[tuple[int, float]] = []
        self.status_counts = np.zeros(len(EVAL_STATUS), dtype=np.int64)

    def __call__(self, genes: NDArray) -> tuple[Evaluation, NDArray]:
        genes = np.atleast_2d(np.asarray(genes, dtype=float))
        X = genes_to_design(genes, self.scenario, self.bounds.a3_sign)
        if self.pool is None:
            ev = evaluate(X, self.scenario, self.weights, k_eff_margin=self.bounds.k_eff_margin)
        else:
            ev = self.pool.evaluate(self.key, X)
        feasible = ev.valid & (ev.k_eff_g <= 0) & self.bounds.contains(genes)
        for i in range(genes.shape[0]):  # best-so-far in evaluation order
            self.n_evals += 1
            if feasible[i] and ev.fitness[i] < self.best:
                self.best, self.best_genes = float(ev.fitness[i]), genes[i].copy()
            self.trace.append((self.n_evals, self.best))
        self.status_counts += np.bincount(ev.status, minlength=len(EVAL_STATUS))
        return ev, feasible

    def penalised(self, genes: NDArray) -> NDArray:
        """Eq. (12), or the penalty plus ``log(1 + G0)`` of the k_eff violation if infeasible."""
        ev, feasible = self(genes)
        # log1p keeps violations of any size distinct (a clipped one would look flat).
        g0 = np.log1p(np.maximum(np.nan_to_num(ev.k_eff_g, nan=1e300, posinf=1e300), 0.0))
        return np.where(feasible, ev.fitness, self.penalty + g0)


class _CountedProblem(Problem):
    """:class:`ndva_study.optimise.NDVAProblem` on a :class:`_Counted` objective."""

    def __init__(self, objective: _Counted) -> None:
        b = objective.bounds
        super().__init__(n_var=4, n_obj=1, n_ieq_constr=2, xl=b.xl, xu=b.xu)
        self.objective = objective

    def _evaluate(self, x, out, *args, **kwargs):
        ev, _ = self.objective(x)
        g0 = np.where(np.isfinite(ev.k_eff_g), ev.k_eff_g, 1e6)
        out["F"] = np.where(ev.valid, ev.fitness, self.objective.penalty)[:, None]
        out["G"] = np.column_stack([g0, np.where(ev.valid, 0.0, 1.0)])


def _run_ga(obj: _Counted, seed: int, budget: int, population: int) -> dict[str, Any]:
    n_gen = budget // population
    algorithm = GA(pop_size=population, crossover=SBX(prob=0.9, eta=15.0),
                   mutation=PM(eta=20.0), eliminate_duplicates=True)
    minimize(_CountedProblem(obj), algorithm, ("n_gen", n_gen), seed=seed, verbose=False)
    return {"pop_size": population, "n_gen": n_gen, "crossover": "SBX(prob=0.9, eta=15)",
            "mutation": "PM(eta=20)", "eliminate_duplicates": True}


def _run_de(obj: _Counted, seed: int, budget: int, population: int) -> dict[str, Any]:
    n = len(GENES)
    mult = max(1, population // n)
    pop = mult * n
    maxiter = budget // pop - 1

    def f(x: NDArray) -> NDArray:  # scipy's vectorised call: x has shape (n_var, S)
        return obj.penalised(np.asarray(x, dtype=float).T)

    b = obj.bounds
    differential_evolution(f, list(zip(b.xl, b.xu, strict=True)), maxiter=maxiter,
                           popsize=mult, tol=0.0, atol=0.0, polish=False,
                           rng=np.random.default_rng(seed), vectorized=True,
                           updating="deferred", init="latinhypercube")
    return {"popsize": mult, "population": pop, "maxiter": maxiter, "strategy": "best1bin",
            "mutation": [0.5, 1.0], "recombination": 0.7, "init": "latinhypercube",
            "polish": False, "tol": 0.0}


def _run_cmaes(obj: _Counted, seed: int, budget: int, popsize: int,
               sigma0: float = 0.3) -> dict[str, Any]:
    b = obj.bounds
    rng = np.random.default_rng(seed)
    x0 = rng.uniform(0.0, 1.0, len(GENES))

    def randn(*shape: int) -> NDArray:  # cma's sampler, on our seeded Generator
        return rng.standard_normal(shape)

    # The budget stops the run, as tol = 0 does for DE: a flat start (every candidate
    # equally penalised) must not end it.
    es = cma.CMAEvolutionStrategy(x0, sigma0, {
        "bounds": [0.0, 1.0], "popsize": popsize, "randn": randn, "maxfevals": budget,
        "tolfun": 0.0, "tolfunhist": 0.0, "tolflatfitness": 10**9, "tolx": 0.0,
        "verbose": -9, "verb_log": 0, "verb_disp": 0})
    span = b.xu - b.xl
    while not es.stop() and obj.n_evals + popsize <= budget:
        U = np.asarray(es.ask(), dtype=float)
        es.tell(list(U), obj.penalised(b.xl + U * span).tolist())
    return {"popsize": popsize, "sigma0": sigma0, "x0": x0.tolist(),
            "coordinates": "genes scaled to [0, 1] over the box", "stop": dict(es.stop())}


_RUNNERS = {"GA": _run_ga, "DE": _run_de, "CMA-ES": _run_cmaes}


@dataclass(frozen=True, eq=False)
class OptimiserRun:
    """One seeded optimiser run on Eq. (12) with a counted evaluation budget.

    Attributes
    ----------
    optimiser : str
    seed : int
    best_fitness : float
        Best feasible Eq. (12) among all evaluated candidates (m); NaN if none.
    best_genes, best_X : ndarray, shape (4,)
        Its genes and design ``(m2, a1, a3, a5)``.
    n_evals : int
        Candidates evaluated (counted at the objective).
    trace : ndarray, shape (n_evals, 2)
        ``(evaluations so far, best feasible Eq. (12) so far)``.
    wall_time : float
        Seconds (run alone; in :func:`compare_optimisers` the runs share the time).
    settings : dict
    status_counts : dict
    """

    optimiser: str
    seed: int
    best_fitness: float
    best_genes: NDArray
    best_X: NDArray
    n_evals: int
    trace: NDArray
    wall_time: float
    settings: dict[str, Any]
    status_counts: dict[str, int]


def _check_run(optimiser: str, seed: Any, budget: Any, population: Any,
               cma_popsize: Any) -> tuple[int, int, int, int]:
    if optimiser not in OPTIMISERS:
        raise ValueError(f"optimiser: expected one of {list(OPTIMISERS)}, got {optimiser!r}")
    seed = _check_count(seed, "seed", 0)
    population = _check_count(population, "population", 4)
    cma_popsize = _check_count(cma_popsize, "cma_popsize", 2)
    budget = _check_count(budget, "budget", 1)
    need = cma_popsize if optimiser == "CMA-ES" else population // 4 * 4
    if budget < need:
        raise ValueError(f"budget: expected at least one population ({need} evaluations) for "
                         f"{optimiser}, got {budget}")
    return seed, budget, population, cma_popsize


def _execute(optimiser: str, obj: _Counted, seed: int, budget: int, population: int,
             cma_popsize: int) -> OptimiserRun:
    t0 = time.perf_counter()
    size = cma_popsize if optimiser == "CMA-ES" else population
    try:
        settings = _RUNNERS[optimiser](obj, seed, budget, size)
    finally:
        if obj.pool is not None:
            obj.pool.leave()
    wall = time.perf_counter() - t0
    s, bounds = obj.scenario, obj.bounds
    genes = obj.best_genes
    X = (genes_to_design(genes, s, bounds.a3_sign)[0] if np.all(np.isfinite(genes))
         else np.full(4, np.nan))
    settings = {**settings, "budget": budget, "max_windows": s.max_windows,
                "bounds": bounds.as_dict()}
    counts = {name: int(obj.status_counts[code]) for code, name in EVAL_STATUS.items()}
    best = obj.best if math.isfinite(obj.best) else math.nan
    return OptimiserRun(optimiser, seed, best, genes, X, obj.n_evals,
                        np.array(obj.trace, dtype=float).reshape(-1, 2), wall, settings,
                        counts)


def run_optimiser(optimiser: str, scenario: Scenario, seed: int, budget: int = 500, *,
                  bounds: GABounds | None = None, population: int = 20, cma_popsize: int = 10,
                  max_windows: int | None = 6) -> OptimiserRun:
    """One seeded run of ``"GA"``, ``"DE"`` or ``"CMA-ES"`` on Eq. (12), equal weights.

    All three search the GA's genes in its box (:func:`ndva_study.optimise.load_bounds`)
    through one counting objective (every candidate evaluated on the batched steady-state
    path is counted, whole populations at a time), and report the best feasible Eq. (12)
    they evaluated (positive tangent stiffness, Eq. (8), and a periodic steady state).

    * ``"GA"``: pymoo's GA with the operators of :func:`ndva_study.optimise.run_ga`,
      ``population`` individuals, ``budget // population`` generations; infeasible
      candidates via pymoo's constraints.
    * ``"DE"``: :func:`scipy.optimize.differential_evolution` (best1bin, Latin-hypercube
      start, no polishing, ``tol = atol = 0`` so it uses its whole budget), vectorised
      with deferred updating, ``population // 4 × 4`` individuals and
      ``budget // population - 1`` generations after the first; infeasible candidates get
      the penalty ``divergence_limit`` (m) plus ``log(1 + G0)`` of their k_eff violation
      (:func:`ndva_study.optimise.k_eff_constraint`).
    * ``"CMA-ES"``: the ``cma`` package in genes scaled to [0, 1] over the box (bounds by
      its transformation), a seeded random start, ``sigma0 = 0.3``, ``cma_popsize``
      candidates per iteration drawn from a seeded numpy Generator, its stopping
      tolerances off, stopped before a generation would exceed the budget; the same
      penalty as DE.

    Parameters
    ----------
    max_windows : int or None
        Steady-state windows before a candidate counts as not periodic (default 6, as
        :func:`ndva_study.optimise.run_ga`); None keeps the scenario's.

    Returns
    -------
    OptimiserRun

    Raises
    ------
    ValueError
        On an unknown optimiser, a negative seed, or a budget smaller than one population.
    """
    seed, budget, population, cma_popsize = _check_run(optimiser, seed, budget, population,
                                                       cma_popsize)
    bounds = load_bounds() if bounds is None else bounds
    s = _objective_scenario(scenario, max_windows)
    obj = _Counted(s, bounds, validate_weights(None, s))
    return _execute(optimiser, obj, seed, budget, population, cma_popsize)


@dataclass(frozen=True, eq=False)
class OptimiserComparison:
    """Optimisers over seeds at an equal evaluation budget (issue item 5).

    Attributes
    ----------
    runs : pandas.DataFrame
        One row per (optimiser, seed): ``best_fitness`` (m), ``n_evals``, ``feasible``,
        the genes and ``m2, a1, a3, a5`` of the best design, and the counts of evaluation
        statuses (``n_ok``, ``n_not_converged``, ``n_k_eff_nonpositive``, ...).
    traces : pandas.DataFrame
        Long table ``optimiser, seed, n_evals, best`` (best feasible Eq. (12) so far, m).
    settings : dict
        Per optimiser, the settings of its runs.
    wall_time : float
        Seconds for all runs together.
    n_batches : int
        Batched evaluation calls they shared.
    """

    runs: pd.DataFrame
    traces: pd.DataFrame
    settings: dict[str, Any]
    wall_time: float = math.nan
    n_batches: int = 0

    @property
    def summary(self) -> pd.DataFrame:
        """Per optimiser: min, median, max of the best Eq. (12) (m) and of evaluations."""
        g = self.runs.groupby("optimiser", sort=False)
        return pd.DataFrame({
            "n_runs": g.size(), "n_feasible": g["feasible"].sum(),
            "best_min": g["best_fitness"].min(), "best_median": g["best_fitness"].median(),
            "best_max": g["best_fitness"].max(),
            "n_evals_min": g["n_evals"].min(), "n_evals_max": g["n_evals"].max(),
        })


def compare_optimisers(scenario: Scenario, seeds: Iterable[int] = range(10),
                       budget: int = 500, *, optimisers: Sequence[str] = OPTIMISERS,
                       bounds: GABounds | None = None, population: int = 20,
                       cma_popsize: int = 10, max_windows: int | None = 6,
                       progress: bool = False) -> OptimiserComparison:
    """GA, differential evolution and CMA-ES on Eq. (12) at an equal budget, over seeds.

    Each (optimiser, seed) is one :func:`run_optimiser` with ``budget`` counted
    evaluations (default 500: GA 20 × 25 generations, DE 20 × (1 + 24), CMA-ES 10 × 50).
    The runs go concurrently, one thread each, and their candidates are evaluated
    together in shared batches (see :class:`_Pool`); each run's result is the same as
    alone. 30 runs of 500 take about a minute on 2 cores.

    Returns
    -------
    OptimiserComparison
        ``.runs``, ``.traces`` and ``.summary`` (min / median / max per optimiser).

    Raises
    ------
    ValueError
        On no seeds, a negative seed, an unknown optimiser or a budget below one population.
    """
    seeds = [_check_count(s, "seeds", 0) for s in seeds]
    if not seeds:
        raise ValueError("seeds: expected at least one seed, got none")
    optimisers = list(optimisers)
    if not optimisers:
        raise ValueError("optimisers: expected at least one name, got none")
    for o in optimisers:
        if o not in OPTIMISERS:
            raise ValueError(f"optimisers: expected names among {list(OPTIMISERS)}, got {o!r}")
        _check_run(o, 0, budget, population, cma_popsize)
    bounds = load_bounds() if bounds is None else bounds
    s = _objective_scenario(scenario, max_windows)
    w = validate_weights(None, s)
    pool = _Pool(s, w, bounds.k_eff_margin)
    jobs = [(o, seed, _Counted(s, bounds, w, pool)) for o in optimisers for seed in seeds]
    t0 = time.perf_counter()
    with ThreadPoolExecutor(max_workers=len(jobs)) as ex:
        futures = [ex.submit(_execute, o, obj, seed, int(budget), int(population),
                             int(cma_popsize)) for o, seed, obj in jobs]
        for _ in tqdm(as_completed(futures), total=len(futures), desc="runs",
                      disable=not progress):
            pass
        results = [f.result() for f in futures]
    wall = time.perf_counter() - t0
    rows, traces, settings = [], [], {}
    for r in results:
        rows.append({"optimiser": r.optimiser, "seed": r.seed, "best_fitness": r.best_fitness,
                     "n_evals": r.n_evals, "feasible": bool(np.isfinite(r.best_fitness)),
                     **dict(zip(GENES, map(float, r.best_genes), strict=True)),
                     **dict(zip(("m2", "a1", "a3", "a5"), map(float, r.best_X), strict=True)),
                     **{f"n_{_slug(k)}": v for k, v in r.status_counts.items()}})
        traces.append(pd.DataFrame({"optimiser": r.optimiser, "seed": r.seed,
                                    "n_evals": r.trace[:, 0].astype(np.int64),
                                    "best": r.trace[:, 1]}))
        settings.setdefault(r.optimiser, {k: v for k, v in r.settings.items()
                                          if k not in ("x0", "stop")})
    return OptimiserComparison(pd.DataFrame(rows), pd.concat(traces, ignore_index=True),
                               settings, wall, pool.n_batches)


def _slug(name: str) -> str:
    return (name.replace("k_eff <= 0", "k_eff_nonpositive").replace(" ", "_")
            .replace("-", "_"))


# -- plots -----------------------------------------------------------------------------------

_LABELS = {"att_bpf": "attenuation at BPF (%)", "att_mean": "mean attenuation (%)",
           "att_mean_other": "mean attenuation, other harmonics (%)"}


def plot_sweep(sweep_df: pd.DataFrame, panels: Sequence[str] = ("att_bpf", "fitness"), *,
               fitness: str = "absolute", threshold: float | None = None,
               periodic: Mapping[str, pd.DataFrame] | None = None,
               title: str | None = None) -> Figure:
    """Metrics of a sweep against its variable, one line per absorber.

    Filled markers: T-periodic steady states; open markers: not periodic, sensitive or
    not converged (the last period's amplitudes, flagged in ``status``). Eq. (12) is
    drawn in µm with the primary alone dashed (``fitness="absolute"``) or relative to the
    primary alone (``"relative"``, invariant to the force scale for a linear system).
    ``periodic`` maps absorber names to :func:`periodic_rotor_sweep` tables, drawn as thin
    lines (up solid, down dotted). The force scale is on a log axis.
    """
    by = _by_column(sweep_df)
    if fitness not in ("absolute", "relative"):
        raise ValueError(f"fitness: expected 'absolute' or 'relative', got {fitness!r}")
    for p in panels:
        if p not in (*_LABELS, "fitness"):
            raise ValueError(f"panels: expected names among {[*_LABELS, 'fitness']}, got {p!r}")
    names = list(dict.fromkeys(sweep_df["absorber"]))
    fig, axes = plt.subplots(len(panels), 1, figsize=(7.0, 2.4 * len(panels)), sharex=True)
    axes = np.atleast_1d(axes)
    scale = 1e6 if fitness == "absolute" else 1.0
    for ax, p in zip(axes, panels, strict=True):
        col = p if p != "fitness" else ("fitness" if fitness == "absolute" else "fitness_ratio")
        for i, name in enumerate(names):
            g = sweep_df[sweep_df["absorber"] == name].sort_values(by)
            c = COLORS[i % len(COLORS)] if i < len(COLORS) else plt.get_cmap("tab10")(i % 10)
            y = g[col].to_numpy(dtype=float) * (scale if col == "fitness" else 1.0)
            x = g[by].to_numpy(dtype=float)
            per = g["periodic"].to_numpy(dtype=bool)
            ax.plot(x, y, color=c, lw=1.0, label=name)
            ax.plot(x[per], y[per], "o", color=c, ms=3)
            if np.any(~per):
                ax.plot(x[~per], y[~per], "o", mfc="none", mec=c, ms=5)
            q = None if periodic is None else periodic.get(name)
            if q is not None and col in q.columns:
                for d, ls in (("up", "-"), ("down", ":")):
                    qq = q[q["direction"] == d].sort_values("factor")
                    yy = qq[col].to_numpy(dtype=float) * (scale if col == "fitness" else 1.0)
                    ax.plot(qq["factor"], yy, ls, color=c, lw=0.6, alpha=0.8)
        if col == "fitness":
            g = sweep_df[sweep_df["absorber"] == names[0]].sort_values(by)
            ax.plot(g[by], g["fitness_none"] * scale, "k--", lw=0.8, label="primary alone")
            ax.set_ylabel("Eq. (12) I (µm)")
            ax.set_ylim(bottom=0.0)
        elif col == "fitness_ratio":
            ax.axhline(1.0, color="k", ls="--", lw=0.8, label="primary alone")
            ax.set_ylabel("I / I_none, Eq. (12)")
            ax.set_ylim(bottom=0.0)
        else:
            ax.set_ylabel(_LABELS[col])
            ax.axhline(0.0, color="k", lw=0.5)
            if threshold is not None and col == "att_bpf":
                ax.axhline(threshold, color="0.4", ls=":", lw=0.8,
                           label=f"{threshold:g} % threshold")
    if by == "scale":
        axes[-1].set_xscale("log")
        axes[-1].xaxis.set_major_formatter(ScalarFormatter())
        axes[-1].set_xlabel("force scale on every F0_i (-)")
    else:
        axes[-1].set_xlabel("rotor-speed factor (-)")
    handles: dict[str, Any] = {}
    for ax in axes:
        for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
            handles.setdefault(lab, h)
    notes = ["dots: T-periodic steady state from rest; open circles: not T-periodic or not "
             "converged (last period)"]
    if periodic:
        notes.append("thin lines: periodic continuation, run-up solid, run-down dotted")
    top = (0.45 + 0.12 * len(notes)) / fig.get_figheight()
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 1.0 - top))
    fig.legend(list(handles.values()), list(handles), loc="upper center", ncol=4, fontsize=7,
               bbox_to_anchor=(0.5, 1.0))
    axes[0].set_title((title + "\n" if title else "") + "\n".join(notes), loc="left",
                      fontsize=6.5)
    return fig


def plot_rotor_speed(sweep_df: pd.DataFrame, *, threshold: float | None = 25.0,
                     periodic: Mapping[str, pd.DataFrame] | None = None) -> Figure:
    """Question 1: attenuation at the BPF and Eq. (12) against the rotor-speed factor."""
    return plot_sweep(sweep_df, ("att_bpf", "fitness"), fitness="absolute",
                      threshold=threshold, periodic=periodic)


def plot_force_level(sweep_df: pd.DataFrame) -> Figure:
    """Question 2: attenuation at the BPF, mean attenuation and ``I / I_none`` vs scale."""
    return plot_sweep(sweep_df, ("att_bpf", "att_mean", "fitness"), fitness="relative")


def plot_pareto(pareto: ParetoResult, designs: pd.DataFrame | None = None,
                family: pd.DataFrame | None = None) -> Figure:
    """The front (attenuation at the BPF vs mean attenuation elsewhere) and named designs.

    ``designs`` from :func:`place_designs` (markers with labels), ``family`` from
    :func:`linear_family` (one line per mass ratio); the grey cloud is every feasible
    candidate NSGA-II evaluated.
    """
    fig, ax = plt.subplots(figsize=(9.0, 4.2))
    ev = pareto.evaluated[pareto.evaluated["feasible"]]
    ax.plot(ev["att_mean_other"], ev["att_bpf"], ".", color="0.8", ms=2,
            label="evaluated (feasible)")
    fr = pareto.front.sort_values("att_bpf")
    ax.plot(fr["att_mean_other"], fr["att_bpf"], "o-", color="k", ms=3, lw=1.0,
            label=f"NSGA-II front ({len(fr)} designs)")
    if family is not None:
        for j, (m, g) in enumerate(family.groupby("mu", sort=True)):
            g = g[g["valid"]].sort_values("r")
            ax.plot(g["att_mean_other"], g["att_bpf"], ("x", "+", "1")[j % 3],
                    color=("0.35", "0.6", "0.5")[j % 3], ms=4, mew=0.8,
                    label=f"linear absorbers, mu = {m:.3g}, r = {g['r'].min():.2g}-"
                          f"{g['r'].max():.2g}")
    if designs is not None:
        markers = ("s", "D", "^", "v", "P", "X")
        for i, row in enumerate(designs.itertuples(index=False)):
            ax.plot(row.att_mean_other, row.att_bpf, markers[i % len(markers)],
                    color=COLORS[i % len(COLORS)], ms=7, mec="k", mew=0.5,
                    label=f"{row.design} (gap {row.gap:.1f} pp)")
    ax.set_xlabel("mean attenuation over the other harmonics (%)")
    ax.set_ylabel("attenuation at the BPF (%)")
    shown = [fr] + ([designs] if designs is not None else [])
    x = np.concatenate([d["att_mean_other"].to_numpy(dtype=float) for d in shown])
    y = np.concatenate([d["att_bpf"].to_numpy(dtype=float) for d in shown])
    if np.any(np.isfinite(x)):
        ax.set_xlim(np.nanmin(x) - 4.0, np.nanmax(x) + 3.0)
        ax.set_ylim(min(np.nanmin(y) - 10.0, -20.0), max(np.nanmax(y) + 8.0, 20.0))
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    ax.set_title(f"NSGA-II, {pareto.settings.get('pop_size')} x {pareto.settings.get('n_gen')}"
                 f" = {pareto.n_evals} evaluations; gap: ε-indicator to the front", loc="left",
                 fontsize=8)
    fig.tight_layout()
    return fig


def plot_optimiser_comparison(comparison: OptimiserComparison,
                              reference_fitness: float | None = None) -> Figure:
    """Best Eq. (12) per run (strip plot with medians) and best-so-far vs evaluations.

    ``reference_fitness`` (m), e.g. our 50 × 50 GA optimum, is drawn dashed.
    """
    runs = comparison.runs
    names = list(dict.fromkeys(runs["optimiser"]))
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(8.0, 3.4), gridspec_kw={"width_ratios": [1, 1.4]})
    rng = np.random.default_rng(0)  # jitter only
    for i, name in enumerate(names):
        y = 1e6 * runs.loc[runs["optimiser"] == name, "best_fitness"].to_numpy(dtype=float)
        ax.plot(i + rng.uniform(-0.12, 0.12, y.size), y, "o", color=COLORS[i % len(COLORS)],
                ms=4, alpha=0.8)
        ax.plot([i - 0.25, i + 0.25], [np.nanmedian(y)] * 2, "k-", lw=1.5)
        t = comparison.traces[comparison.traces["optimiser"] == name]
        piv = t.pivot_table(index="n_evals", columns="seed", values="best", aggfunc="last")
        piv = 1e6 * piv.replace([np.inf], np.nan)
        bx.plot(piv.index, piv.median(axis=1), color=COLORS[i % len(COLORS)], lw=1.2,
                label=f"{name} (median)")
        bx.fill_between(piv.index, piv.min(axis=1), piv.max(axis=1),
                        color=COLORS[i % len(COLORS)], alpha=0.15, lw=0)
    for a in (ax, bx):
        if reference_fitness is not None:
            a.axhline(1e6 * reference_fitness, color="k", ls="--", lw=0.8)
    bx.set_yscale("log")
    bx.yaxis.set_major_formatter(ScalarFormatter())
    bx.yaxis.set_minor_formatter(NullFormatter())
    ax.set_xticks(range(len(names)), names)
    ax.set_ylabel("best Eq. (12) I (µm)")
    n = int(runs["n_evals"].max())
    ax.set_title(f"{runs['seed'].nunique()} seeds, <= {n} evaluations each", loc="left",
                 fontsize=8)
    bx.set_xlabel("evaluations")
    bx.set_ylabel("best so far (µm)")
    bx.legend(fontsize=7)
    bx.set_title("median and range over seeds" + (
        "; dashed: GA reference optimum" if reference_fitness is not None else ""),
        loc="left", fontsize=8)
    fig.tight_layout()
    return fig
