"""Measuring the paper's three percentages our way, and what moves them.

The paper reports three percentages (Section 4, Fig. 7): the DVA's 67.1 % attenuation at
the BPF, the NDVA's 55.4 % there, and "up to 67 %" at the harmonic next to it. They come
from a whole-record FFT of a simulation from rest whose force amplitudes, record length
and window the paper does not give. This module gives the exact steady-state DVA value
(:func:`dva_bpf_attenuation_exact`), measures how the measurement's choices move the
numbers (:func:`measurement_sensitivity`), scans the Table 1 NDVA's force level
(:func:`table1_force_scan`) and computes what Figs. 5–7 show (:func:`figure_data`). The
search for the unreported values that best reproduce all three at once is
:mod:`ndva_study.studies.consistency`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
import pandas as pd
from numpy.typing import NDArray

from ..design.comparison import DesignComparison, compare_designs
from ..frf import linear_amplitudes
from ..model import Absorber
from ..paper import REPORTED, table1_absorber
from ..scenario import Scenario, absorber_for
from ..simulate import TimeHistory, record_batch, simulate
from ..spectrum import amplitude_spectrum, attenuation_ratio
from ..status import Status
from ..steady import steady_state_batch

__all__ = [
    "FigureData",
    "PaperRecords",
    "crossings",
    "dva_bpf_attenuation_exact",
    "dva_damping_for_attenuation",
    "figure_data",
    "force_profile",
    "measurement_sensitivity",
    "neighbour_indices",
    "paper_measures",
    "paper_records",
    "table1_force_scan",
]


def dva_bpf_attenuation_exact(scenario: Scenario) -> float:
    """Steady-state attenuation (%) of the linear DVA at the BPF, exact from the FRF.

    ``100 (1 - |X1_DVA(BPF)| / |X1_alone(BPF)|)``: independent of the force amplitudes,
    record length and window, it depends only on Table 1's ratios and damping.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the DVA (m2, k2, zeta2) and the BPF.

    Returns
    -------
    float
        The attenuation (%).
    """
    A = linear_amplitudes(scenario, "linear")
    A0 = linear_amplitudes(scenario, "none")
    return float(attenuation_ratio(A, A0)[scenario.system.bpf_index])


def dva_damping_for_attenuation(scenario: Scenario, target: float | None = None) -> float:
    """The absorber damping ratio zeta2 at which the BPF-tuned DVA attenuates ``target`` %.

    Attenuation at the tuned frequency falls monotonically with zeta2 (the notch fills
    in), so a bracketing root finder on the exact FRF gives the unique value, or NaN if
    ``target`` cannot be reached for zeta2 in (1e-6, 1).

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary and the DVA (m2, k2); its own zeta2 is replaced.
    target : float, optional
        Attenuation at the BPF (%); default the paper's 67.1 % (read when called: an
        installed package without ``data/paper.toml`` still imports).

    Returns
    -------
    float
        zeta2 (-), or NaN.
    """
    from scipy.optimize import brentq

    goal = REPORTED["dva_bpf"] if target is None else target

    def gap(z: float) -> float:
        return dva_bpf_attenuation_exact(scenario.with_values(zeta2=z)) - goal

    lo, hi = 1e-6, 1.0
    if gap(lo) * gap(hi) > 0:
        return float("nan")
    return float(brentq(gap, lo, hi, xtol=1e-10))


def force_profile(scenario: Scenario, F_bpf: float, r_2bpf: float, r_other: float) -> NDArray:
    """Force amplitudes F0 (N): ``F_bpf`` at the BPF, ``r_2bpf F_bpf`` at 2 BPF, ``r_other
    F_bpf`` at every other harmonic — the three-number family the consistency search
    (:mod:`ndva_study.studies.consistency`) explores.

    Parameters
    ----------
    scenario : Scenario
        Supplies the harmonic orders and the number of blades.
    F_bpf : float
        Force amplitude at the BPF (N).
    r_2bpf, r_other : float
        Amplitude at 2 BPF and at every other harmonic, relative to ``F_bpf`` (-).

    Returns
    -------
    numpy.ndarray, shape (n_harmonics,)
        F0 (N), in the order of ``scenario.system.f``.
    """
    h = scenario.system.harmonics
    F0 = np.full(h.size, r_other * F_bpf)
    F0[h == scenario.system.n_blades] = F_bpf
    F0[h == 2 * scenario.system.n_blades] = r_2bpf * F_bpf
    return F0


def neighbour_indices(scenario: Scenario) -> list[int]:
    """Indices, among the harmonics, of the two next to the BPF (one at either end).

    Parameters
    ----------
    scenario : Scenario
        Supplies the harmonics and the BPF's place among them.

    Returns
    -------
    list of int
        Indices into ``scenario.system.f``.
    """
    b = scenario.system.bpf_index
    return [i for i in (b - 1, b + 1) if 0 <= i < scenario.system.f.size]


def _measures(scenario: Scenario, att_dva: NDArray, att_ndva: NDArray) -> dict[str, float]:
    b = scenario.system.bpf_index
    return {"dva_bpf": float(att_dva[b]), "ndva_bpf": float(att_ndva[b]),
            "ndva_neighbour": float(max(att_ndva[i] for i in neighbour_indices(scenario)))}


def _bins(x1: NDArray, scenario: Scenario, n: int, n_skip: int, window: str) -> NDArray:
    """Amplitudes at f_i of samples ``x1[n_skip:n]`` (nearest FFT bin, window-corrected)."""
    freq, amp = amplitude_spectrum(x1[n_skip:n], scenario.dt, window)
    return amp[np.rint(scenario.system.f / freq[1]).astype(np.int64)]


@dataclass(frozen=True, kw_only=True)
class PaperRecords:
    """x1 from rest of the primary alone, with the DVA and with an NDVA (the fast path).

    Attributes
    ----------
    x_none, x_dva, x_ndva : ndarray, shape (n_samples,)
        x1 (m) every ``scenario.dt`` from ``t = 0``.
    ok : bool
        Whether all three runs reached the end of the record.
    """

    x_none: NDArray
    x_dva: NDArray
    x_ndva: NDArray
    ok: bool


def paper_records(scenario: Scenario, ndva: Absorber, t_end: float) -> PaperRecords:
    """The three records the paper's measurements read, from rest over ``[0, t_end]``.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the DVA and the excitation.
    ndva : Absorber
        The NDVA.
    t_end : float
        Record length (s).

    Returns
    -------
    PaperRecords
    """
    dva = absorber_for(scenario, "linear")
    P = np.array([dva.kernel_row, ndva.kernel_row])
    _, X1, _, status = record_batch(scenario, P, t_end)
    _, X0, _, s0 = record_batch(scenario, P[:1], t_end, has_absorber=False)
    return PaperRecords(x_none=X0[0], x_dva=X1[0], x_ndva=X1[1],
                        ok=bool(np.all(status == Status.OK) and s0[0] == Status.OK))


def paper_measures(scenario: Scenario, ndva: Absorber | None = None, *,
                   t_end: float | None = None, t_start: float = 0.0,
                   window: str = "boxcar") -> dict[str, float]:
    """The paper's three percentages measured our way from records started at rest.

    Returns ``{"dva_bpf", "ndva_bpf", "ndva_neighbour"}`` (%), the attenuation at the BPF
    of the DVA and the NDVA, and the NDVA's larger attenuation at the two harmonics next
    to the BPF; each from the FFT of x1 over ``[t_start, t_end]`` with ``window``.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the DVA, the excitation and the sampling interval.
    ndva : Absorber, optional
        The NDVA; default the paper's Table 1 absorber with the scenario's m2 and zeta2
        (:func:`ndva_study.paper.table1_absorber`).
    t_end : float, optional
        Record length from rest (s); default ``scenario.settings.t_end``.
    t_start : float
        Start of the analysed part of the record (s), rounded to a sample.
    window : str
        Any :func:`scipy.signal.get_window` name.

    Returns
    -------
    dict of str to float
    """
    ndva = table1_absorber(scenario) if ndva is None else ndva
    t_end = scenario.settings.t_end if t_end is None else t_end
    r = paper_records(scenario, ndva, t_end)
    n = r.x_none.size - 1
    skip = int(round(t_start / scenario.dt))
    A0, A1, A2 = (_bins(x, scenario, n, skip, window) for x in (r.x_none, r.x_dva, r.x_ndva))
    return _measures(scenario, attenuation_ratio(A1, A0), attenuation_ratio(A2, A0))


def measurement_sensitivity(scenario: Scenario, ndva: Absorber | None = None, *,
                            t_ends: Sequence[float] = (2.0, 5.0, 10.0, 20.0, 40.0, 80.0),
                            windows: Sequence[str] = ("boxcar", "hann"),
                            skip_transient: Sequence[bool] = (False, True)) -> pd.DataFrame:
    """How record length, start-up transient and window move the paper's three numbers.

    For each record length, window and choice of keeping or skipping the first half of
    the record (the start-up transient), the three percentages of :func:`paper_measures`.
    A last row gives the exact steady state of the DVA from the FRF.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the DVA, the excitation and the sampling interval.
    ndva : Absorber, optional
        The NDVA; default the paper's Table 1 absorber with the scenario's m2 and zeta2
        (:func:`ndva_study.paper.table1_absorber`).
    t_ends : sequence of float
        Record lengths from rest (s); one simulation of the longest serves them all.
    windows : sequence of str
        :func:`scipy.signal.get_window` names.
    skip_transient : sequence of bool
        Whether to drop the first half of the record (keeping whole periods), each.

    Returns
    -------
    pandas.DataFrame
        Columns ``record_s`` (s; ``inf`` on the exact row), ``transient``
        (``"included"``, ``"skipped"``), ``window``, ``dva_bpf``, ``ndva_bpf`` and
        ``ndva_neighbour`` (%).
    """
    ndva = table1_absorber(scenario) if ndva is None else ndva
    r = paper_records(scenario, ndva, max(t_ends))
    rows = []
    for T in t_ends:
        n = int(round(T / scenario.dt))
        for skip in skip_transient:
            # Skipping keeps the last whole periods of the second half of the record.
            n_per = scenario.settings.steps_per_period
            n_skip = n - (n // 2 // n_per) * n_per if skip else 0
            for w in windows:
                A0, A1, A2 = (_bins(x, scenario, n, n_skip, w)
                              for x in (r.x_none, r.x_dva, r.x_ndva))
                m = _measures(scenario, attenuation_ratio(A1, A0), attenuation_ratio(A2, A0))
                rows.append({"record_s": T, "transient": "skipped" if skip else "included",
                             "window": w, **m})
    exact = attenuation_ratio(linear_amplitudes(scenario, "linear"),
                              linear_amplitudes(scenario, "none"))[scenario.system.bpf_index]
    rows.append({"record_s": np.inf, "transient": "none (exact FRF)", "window": "-",
                 "dva_bpf": float(exact), "ndva_bpf": np.nan, "ndva_neighbour": np.nan})
    return pd.DataFrame(rows)


def table1_force_scan(scenario: Scenario,
                      scales: Sequence[float] = tuple(np.geomspace(0.02, 2.0, 41))) -> pd.DataFrame:
    """Steady-state attenuation (%) of the Table 1 NDVA at the BPF and its neighbours
    against a common scale of every force amplitude (the level the paper does not give).

    Columns: scale, F_bpf (N), bpf, below, above (the harmonics next to the BPF), stroke
    (m), status. At vanishing force the NDVA is its linear part ``a1 x``, so ``bpf`` tends
    to the linear DVA's value.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation at scale 1, m2 and zeta2.
    scales : sequence of float
        Factors on every force amplitude (-), positive.

    Returns
    -------
    pandas.DataFrame
        One row per scale.
    """
    t1 = table1_absorber(scenario)
    P = np.array([[t1.m2, t1.zeta2, t1.a1, t1.a3, t1.a5]])
    b = scenario.system.bpf_index
    rows = []
    for g in scales:
        s = scenario.with_force_scale(g)
        res = steady_state_batch(s, P)
        A0 = linear_amplitudes(s, None)
        att = attenuation_ratio(res.amplitudes[0], A0)
        rows.append({"scale": float(g), "F_bpf": float(s.system.F0[b]), "bpf": float(att[b]),
                     "below": float(att[b - 1]) if b > 0 else np.nan,
                     "above": float(att[b + 1]) if b + 1 < att.size else np.nan,
                     "stroke": float(res.stroke[0]), "status": Status(int(res.status[0])).label})
    return pd.DataFrame(rows)


def crossings(x: Sequence[float], y: Sequence[float], target: float) -> list[float]:
    """Where the piecewise-linear curve ``y(x)`` crosses ``target`` (log-linear in x > 0).

    Parameters
    ----------
    x : sequence of float
        Abscissae, positive and increasing; the curve is linear in ``log x``.
    y : sequence of float
        Ordinates; a non-finite value breaks the curve.
    target : float
        The level sought, in the units of ``y``.

    Returns
    -------
    list of float
        Every crossing, in order of ``x``; a point exactly on ``target`` counts once.
    """
    x = np.log(np.asarray(x, dtype=float))
    y = np.asarray(y, dtype=float) - target
    out = []
    for i in range(x.size):
        if y[i] == 0.0:
            out.append(float(np.exp(x[i])))
        elif (i + 1 < x.size and np.isfinite(y[i]) and np.isfinite(y[i + 1])
              and y[i] * y[i + 1] < 0):
            out.append(float(np.exp(x[i] - y[i] * (x[i + 1] - x[i]) / (y[i + 1] - y[i]))))
    return out


class FigureData(NamedTuple):
    """What the paper's Figs. 5–7 show, for named absorbers in one scenario.

    Attributes
    ----------
    histories : dict of str to TimeHistory
        Fig. 5: the record of x1 from rest over ``scenario.settings.t_end``, per absorber.
    spectra : dict of str to (ndarray, ndarray)
        Fig. 6: the whole-record amplitude spectrum of x1 (Hz, m), per absorber.
    steady : dict of str to ndarray
        Fig. 7's bars: the steady-state attenuation (%) per harmonic, per absorber.
    record : dict of str to ndarray
        Fig. 7's ticks: the whole-record attenuation (%) per harmonic, per absorber.
    x_max_dva : float
        The DVA's largest |x1| over its record (m), the paper's normalisation.
    comparison : DesignComparison
        The steady-state comparison of the designs at the scenario's ``zeta2``:
        amplitudes, Eq. (12), strokes.
    """

    histories: dict[str, TimeHistory]
    spectra: dict[str, tuple[NDArray, NDArray]]
    steady: dict[str, NDArray]
    record: dict[str, NDArray]
    x_max_dva: float
    comparison: DesignComparison


def figure_data(scenario: Scenario, absorbers: Mapping[str, Absorber],
                dva: str = "DVA") -> FigureData:
    """The data of the paper's Figs. 5–7 (Section 4) for named absorbers.

    Parameters
    ----------
    scenario : Scenario
        Primary, excitation and record length.
    absorbers : mapping of str to Absorber
        The absorbers, by the names the figures show.
    dva : str
        The name of the absorber whose largest |x1| normalises the displacements.

    Returns
    -------
    FigureData

    Raises
    ------
    KeyError
        If ``dva`` is not among ``absorbers``.
    """
    if dva not in absorbers:
        raise KeyError(f"dva: {dva!r} is not among the absorbers; expected one of "
                       f"{sorted(absorbers)}")
    histories = {k: simulate(scenario, ab, method="fast") for k, ab in absorbers.items()}
    spectra = {k: amplitude_spectrum(h.x1[:-1], scenario.dt) for k, h in histories.items()}
    designs = {k: ab.design_row for k, ab in absorbers.items()}
    steady = compare_designs(scenario, designs)
    bars, ticks = {}, {}
    for k, ab in absorbers.items():
        # compare_designs gives every design the scenario's zeta2; an absorber of its own
        # damping is measured in a scenario with that damping.
        s_k = scenario if ab.zeta2 == scenario.ndva.zeta2 else scenario.with_values(zeta2=ab.zeta2)
        bars[k] = (steady.attenuation[k] if s_k is scenario
                   else compare_designs(s_k, {k: designs[k]}).attenuation[k]).to_numpy()
        ticks[k] = compare_designs(s_k, {k: designs[k]},
                                   measurement="record").attenuation[k].to_numpy()
    return FigureData(histories, spectra, bars, ticks,
                      float(np.max(np.abs(histories[dva].x1))), steady)
