"""Robustness of fixed absorbers: rotor-speed drift and excitation level.

The paper motivates the NDVA by changing flight conditions but evaluates none. Here the
absorbers are hardware, tuned once; every excitation frequency ``f_i`` moves with the
rotor speed (:func:`rotor_speed_robustness`) or every force amplitude with a common scale
(:func:`force_level_sweep`), and the steady state from rest is measured at each point.
:func:`robustness_bands` gives the ranges where an absorber keeps its attenuation,
:func:`advantage_intervals` where one beats another, :func:`extreme_point` an absorber's
best and worst point and :func:`rotor_band_text` a band in words, and
:func:`periodic_rotor_sweep` the
states a slow run-up and run-down follow (a nonlinear absorber can have coexisting
states, of which a run from rest picks one). Responses that are not T-periodic, sensitive
to their start or still approaching are kept with their last period's amplitudes and
flagged in ``status`` and ``periodic``: reported, not hidden.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any, Literal

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from tqdm import tqdm

from ..checks import check_choice, positive_grid
from ..design.objective import validate_weights
from ..frf import linear_amplitudes
from ..model import Absorber, absorber_rows
from ..periodic.continuation import SweepDirection, natural_continuation
from ..scenario import Scenario, absorber_for, as_absorbers
from ..spectrum import attenuation_ratio
from ..status import Status
from ..steady import steady_state_batch

__all__ = [
    "DEFAULT_FACTORS",
    "DEFAULT_SCALES",
    "BandCriterion",
    "Extreme",
    "advantage_intervals",
    "extreme_point",
    "force_level_sweep",
    "parameter_sweep",
    "periodic_regime",
    "periodic_rotor_sweep",
    "robustness_bands",
    "rotor_band_text",
    "rotor_speed_robustness",
    "speed_deviation",
]

#: Rotor-speed factors of question 1: -10 % to +10 % in 1 % steps.
DEFAULT_FACTORS = np.linspace(0.9, 1.1, 21)


#: Force scales of question 2: 0.1x to 10x, 21 points evenly spaced in log.
DEFAULT_SCALES = np.geomspace(0.1, 10.0, 21)


_PERIODIC = (Status.OK,)


def _measure(scenario: Scenario, absorbers: Mapping[str, Absorber], w: NDArray
             ) -> list[dict[str, Any]]:
    """One batched steady state of every absorber (and the primary alone) in ``scenario``."""
    P = absorber_rows(absorbers)
    b = steady_state_batch(scenario, P)
    A0 = steady_state_batch(scenario, P[:1], has_absorber=False).amplitudes[0]
    I0 = float(np.sum(A0 * w))
    bpf = scenario.system.bpf_index
    rows = []
    for i, name in enumerate(absorbers):
        A = b.amplitudes[i]
        att = attenuation_ratio(A, A0)
        st = int(b.status[i])
        I = float(np.sum(A * w)) if b.valid[i] else math.nan
        row = {
            "absorber": name, "f_rot": scenario.system.f_rot, "BPF": scenario.system.BPF,
            "att_bpf": float(att[bpf]), "att_mean": float(np.mean(att)),
            "att_mean_other": float(np.mean(np.delete(att, bpf))),
            "fitness": I, "fitness_none": I0, "fitness_ratio": I / I0,
            "status": Status(st).label, "periodic": st in _PERIODIC,
            "stroke": float(b.stroke[i]), "windows": int(b.windows[i]),
        }
        for h, a in zip(scenario.system.harmonics, att, strict=True):
            row[f"att_{h}"] = float(a)
        for h, a in zip(scenario.system.harmonics, A, strict=True):
            row[f"A_{h}"] = float(a)
        rows.append(row)
    return rows


def parameter_sweep(scenario: Scenario, absorbers: Mapping[str, Any], values: ArrayLike,
          vary: Callable[[Scenario, float], Scenario], by: str, *,
          weights: ArrayLike | None = None, progress: bool = False) -> pd.DataFrame:
    """Steady state of fixed absorbers in ``vary(scenario, v)`` for each ``v`` of ``values``.

    The engine of :func:`rotor_speed_robustness` and :func:`force_level_sweep`: one
    batched steady state per value (all absorbers as rows of one batch, the primary alone
    as a second batch). Columns as documented there, with the value in column ``by``.

    Parameters
    ----------
    scenario : Scenario
        The nominal scenario.
    absorbers : mapping of str to Absorber, str or array_like
        Named absorbers, as for :func:`rotor_speed_robustness`.
    values : array_like
        Positive values of the swept variable; sorted and deduplicated.
    vary : callable
        ``vary(scenario, v)`` returns the scenario at value ``v``, e.g.
        :meth:`Scenario.with_rotor_speed`.
    by : str
        Name of the swept variable: the first column, and the name in error messages.
    weights : array_like, optional
        ``w_i`` of Eq. (12); default Eq. (13)'s equal ``1/n``.
    progress : bool
        Show a tqdm progress bar over the values.

    Returns
    -------
    pandas.DataFrame
        One row per (value, absorber).

    Raises
    ------
    ValueError
        On an empty or non-positive ``values``, an empty ``absorbers`` or bad weights.
    """
    abs_ = as_absorbers(scenario, absorbers)
    vals = positive_grid(values, by, np.array([1.0]))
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
        (``Status.OK``), ``stroke`` (largest ``|x2 - x1|``, m), ``windows``; ``att_<h>`` (%)
        and ``A_<h>`` (x1 amplitude, m) at harmonic order h.

    Raises
    ------
    ValueError
        On an empty or non-positive ``factors``, an empty ``absorbers`` or bad weights.
    """
    return parameter_sweep(scenario, absorbers, positive_grid(factors, "factors", DEFAULT_FACTORS),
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
    return parameter_sweep(scenario, absorbers, positive_grid(scales, "scales", DEFAULT_SCALES),
                 Scenario.with_force_scale, "scale", weights=weights, progress=progress)


def periodic_regime(sweep_df: pd.DataFrame) -> pd.DataFrame:
    """The part of a force-level sweep below the first scale with a response that is not periodic.

    Beyond that scale some absorber has no T-periodic steady state: its amplitudes are
    the last period of a response that depends on the last bit of its inputs (a force
    scaled by 1 + 2^-52 moves them), so comparisons of absorbers there are not results.

    Parameters
    ----------
    sweep_df : pandas.DataFrame
        From :func:`force_level_sweep` (or :func:`rotor_speed_robustness`), with the
        ``periodic`` column.

    Returns
    -------
    pandas.DataFrame
        The rows at grid values below the first one where any absorber's ``periodic`` is
        False; all rows if every response is periodic.
    """
    by = swept_variable(sweep_df)
    bad = sweep_df.loc[~sweep_df["periodic"].astype(bool), by]
    if bad.empty:
        return sweep_df
    return sweep_df[sweep_df[by] < bad.min()]


def swept_variable(df: pd.DataFrame) -> str:
    """The column a sweep table of this module varies: ``"factor"`` or ``"scale"``.

    Parameters
    ----------
    df : pandas.DataFrame
        A table of :func:`rotor_speed_robustness` or :func:`force_level_sweep`.
    """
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
    nominal : float
        The sweep's value around which the bands are sought (1: the nominal speed or
        force).
    require_periodic : bool
        Whether a point whose response is not T-periodic (``periodic`` False) fails both
        criteria.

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

    Raises
    ------
    ValueError
        For a non-finite ``threshold`` or a table with neither ``factor`` nor ``scale``.
    """
    by = swept_variable(sweep_df)
    if not math.isfinite(threshold):
        raise ValueError(f"threshold: expected a finite attenuation (%), got {threshold!r}")
    out = []
    for name, g in sweep_df.groupby("absorber", sort=False):
        g = g.sort_values(by, kind="stable")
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


#: The criteria of :func:`robustness_bands`: attenuation at the BPF, Eq. (12), or both.
BandCriterion = Literal["bpf", "fitness", "both"]

#: Which end of a metric :func:`extreme_point` finds: its best or its worst value.
Extreme = Literal["best", "worst"]


def speed_deviation(factor: float) -> str:
    """A rotor-speed factor as its signed deviation from nominal speed, in percent.

    Parameters
    ----------
    factor : float
        Rotor speed over nominal speed (-).

    Returns
    -------
    str
        ``100 (factor - 1)`` to two decimals with its sign, e.g. ``"-6.50 %"``.

    Examples
    --------
    >>> speed_deviation(0.935), speed_deviation(1.0275)
    ('-6.50 %', '+2.75 %')
    """
    return f"{100 * (factor - 1):+.2f} %"


def rotor_band_text(bands: pd.DataFrame, absorber: str, criterion: BandCriterion = "bpf"
                    ) -> str:
    """An absorber's band around nominal rotor speed (:func:`robustness_bands`) in words.

    Parameters
    ----------
    bands : pandas.DataFrame
        From :func:`robustness_bands` of a rotor-speed sweep (index ``absorber``).
    absorber : str
        The absorber, a row of ``bands``.
    criterion : {"bpf", "fitness", "both"}
        Which band: attenuation at the BPF at or above the threshold, Eq. (12) below the
        primary alone's, or both.

    Returns
    -------
    str
        ``"between -6.50 % and +2.75 % of nominal speed"`` (:func:`speed_deviation` of
        the band's ends), or ``"at no speed next to nominal"`` when the nominal point
        fails (the band's ends are NaN).

    Raises
    ------
    ValueError
        For an absorber not in ``bands`` or an unknown ``criterion``.
    """
    check_choice(criterion, "criterion", BandCriterion)
    if absorber not in bands.index:
        raise ValueError(f"absorber: expected one of {list(bands.index)}, got {absorber!r}")
    lo, hi = bands.loc[absorber, f"{criterion}_lo"], bands.loc[absorber, f"{criterion}_hi"]
    if not np.isfinite(lo):
        return "at no speed next to nominal"
    return f"between {speed_deviation(lo)} and {speed_deviation(hi)} of nominal speed"


_BETTER_IF_HIGHER = {"att_bpf": True, "att_mean": True, "att_mean_other": True,
                     "fitness": False, "fitness_ratio": False}


def extreme_point(sweep_df: pd.DataFrame, absorber: str, metric: str = "att_bpf",
                  which: Extreme = "best") -> tuple[float, float]:
    """An absorber's best or worst value of a metric over a sweep, and where it lies.

    Best is the highest attenuation (``att_*``, %) or the lowest Eq. (12) (``fitness``,
    m; ``fitness_ratio``, -); worst the other end. Missing values are skipped; of equal
    values the first in the table's order counts.

    Parameters
    ----------
    sweep_df : pandas.DataFrame
        From :func:`rotor_speed_robustness` or :func:`force_level_sweep`.
    absorber : str
        The absorber, a value of the ``absorber`` column.
    metric : str
        One of ``att_bpf``, ``att_mean``, ``att_mean_other``, ``fitness``,
        ``fitness_ratio``.
    which : {"best", "worst"}
        Which end.

    Returns
    -------
    value : float
        The metric there, in its units.
    at : float
        The swept variable there (the rotor-speed factor or the force scale, -).

    Raises
    ------
    ValueError
        For an absorber not in the table, an unknown metric or ``which``, a table with
        neither ``factor`` nor ``scale``, or an absorber without a value of the metric.
    """
    by = swept_variable(sweep_df)
    check_choice(which, "which", Extreme)
    if metric not in _BETTER_IF_HIGHER:
        raise ValueError(f"metric: expected one of {list(_BETTER_IF_HIGHER)}, got {metric!r}")
    rows = sweep_df[sweep_df["absorber"] == absorber]
    if rows.empty:
        raise ValueError(f"absorber: expected one of {list(dict.fromkeys(sweep_df['absorber']))}"
                         f", got {absorber!r}")
    values = rows[metric]
    if values.isna().all():
        raise ValueError(f"{metric}: no value for absorber {absorber!r} in the sweep")
    highest = _BETTER_IF_HIGHER[metric] == (which == "best")
    row = rows.loc[values.idxmax() if highest else values.idxmin()]
    return float(row[metric]), float(row[by])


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

    Parameters
    ----------
    sweep_df : pandas.DataFrame
        From :func:`rotor_speed_robustness` or :func:`force_level_sweep`.
    reference : str
        The absorber the others are compared with.
    metrics : sequence of str
        Columns compared, among ``att_bpf``, ``att_mean``, ``att_mean_other``, ``fitness``
        and ``fitness_ratio``.

    Returns
    -------
    pandas.DataFrame
        One row per interval: ``absorber``, ``metric``, ``outcome`` (``"better"``,
        ``"worse"`` or ``"no value"``), ``lo`` and ``hi`` (interpolated crossings, or the
        first/last grid point of the interval at the ends of the sweep or next to a
        missing value), ``n_points``, ``max_advantage`` (largest ``|d|`` in the interval,
        in the metric's units), ``not_periodic`` (grid values in the interval where this
        absorber's or the reference's response is not periodic: read these with care).

    Raises
    ------
    ValueError
        For a ``reference`` not in the table, an unknown metric, or a table with neither
        ``factor`` nor ``scale``.
    """
    by = swept_variable(sweep_df)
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
                         factors: ArrayLike = DEFAULT_FACTORS,
                         direction: SweepDirection = "both",
                         *, weights: ArrayLike | None = None) -> pd.DataFrame:
    """The periodic states a slow run-up and run-down follow, as attenuation and Eq. (12).

    :func:`ndva_study.periodic.natural_continuation` (shooting, each speed started from the
    previous solution, jumps where a branch ends), with the primary alone's exact
    steady state (:func:`ndva_study.frf.linear_amplitudes`) as the attenuation reference.
    For overlay on :func:`ndva_study.plots.rotor_speed_plot`: where it differs from
    :func:`rotor_speed_robustness` the absorber has coexisting states.

    Parameters
    ----------
    scenario : Scenario
        The nominal scenario (factor 1).
    absorber : Absorber or str
        A nonlinear or linear absorber, or its configuration name; not ``"none"``.
    factors : array_like
        Positive rotor-speed factors (-); sorted and deduplicated.
    direction : {"up", "down", "both"}
        As for :func:`ndva_study.periodic.natural_continuation`.
    weights : array_like, optional
        ``w_i`` of Eq. (12); default Eq. (13)'s equal ``1/n``.

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`ndva_study.periodic.natural_continuation` plus ``att_bpf``,
        ``att_mean`` (%), ``fitness_none`` (m) and ``fitness`` recomputed with
        ``weights`` (m).

    Raises
    ------
    ValueError
        On an empty or non-positive ``factors``, bad weights, an unknown ``direction`` or
        an absorber of ``"none"``.
    """
    fs = positive_grid(factors, "factors", DEFAULT_FACTORS)
    ab = absorber_for(scenario, absorber) if isinstance(absorber, str) else absorber
    w = validate_weights(weights, scenario)
    df = natural_continuation(scenario, ab, fs, direction)
    cols = [f"A_{h}" for h in scenario.system.harmonics]
    A = df[cols].to_numpy(dtype=float)
    A0 = np.vstack([linear_amplitudes(scenario.with_rotor_speed(f), None)
                    for f in df["factor"]])
    att = attenuation_ratio(A, A0)
    df["att_bpf"] = att[:, scenario.system.bpf_index]
    df["att_mean"] = np.mean(att, axis=1)
    df["fitness"] = np.sum(A * w, axis=1)
    df["fitness_none"] = np.sum(A0 * w, axis=1)
    return df
