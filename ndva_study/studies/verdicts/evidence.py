"""The measurements of one reading that its claims are judged on, made once.

:func:`gather_evidence` measures the steady state of the BPF-tuned DVA, the Table 1
NDVA and every seed of our GA at the paper's equal absorber mass and with the mass free,
the paper's whole-record measurement, the force scan of the Table 1 NDVA and the
spectra of Figs. 5 and 6, into an :class:`Evidence`. A number that comes from a GA is
judged on the best design by Eq. (12) (:func:`best_seed`): the best seed polished
(:data:`POLISHED`, :mod:`ndva_study.studies.polish`) where the evidence has it, with its
:class:`Spread` over the seeds beside; a saved GA run, or a polished design, is an
:class:`Optimum`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from ...design.comparison import DVA, TABLE1_NDVA, compare_designs
from ...design.ga import GAResult
from ...errors import DataError
from ...paper import REPORTED, table1_absorber
from ...scenario import Scenario
from ...spectrum import amplitude_spectrum
from ..replication import (
    crossings,
    dva_bpf_attenuation_exact,
    dva_damping_for_attenuation,
    paper_measures,
    paper_records,
    table1_force_scan,
)
from .outcome import Measured

__all__ = ["POLISHED", "Evidence", "Optimum", "Spread", "best_seed", "design_name",
           "gather_evidence", "measured_by", "side_ratios"]

#: The label of a GA variant's polished best seed: its design is ``"<variant> polished"``.
POLISHED = "polished"


@dataclass(frozen=True)
class Spread:
    """A number over GA seeds: its min, median and max (same unit as the number).

    Parameters
    ----------
    min, median, max : float
        Over the seeds; NaN without seeds.
    """

    min: float
    median: float
    max: float

    @classmethod
    def of(cls, values: Sequence[float]) -> Spread:
        """The spread of ``values`` (NaN entries ignored).

        Parameters
        ----------
        values : sequence of float
            One value per seed.
        """
        v = np.asarray(values, dtype=float)
        v = v[np.isfinite(v)]
        if v.size == 0:
            return cls(math.nan, math.nan, math.nan)
        return cls(float(v.min()), float(np.median(v)), float(v.max()))

    def text(self, fmt: str = ".1f", unit: str = "") -> str:
        """``"median (min..max)"`` in ``fmt``, with ``unit`` after the median.

        Parameters
        ----------
        fmt : str
            A format spec for each number.
        unit : str
            Appended to the median (``" %"``, ``" N/m"``).
        """
        if f"{self.min:{fmt}}" == f"{self.max:{fmt}}":
            return f"{self.median:{fmt}}{unit}"
        return f"{self.median:{fmt}}{unit} ({self.min:{fmt}}..{self.max:{fmt}})"

    def triple(self, fmt: str = ".1f", unit: str = "") -> str:
        """``"min / median / max"`` in ``fmt``, then ``unit``; "" without seeds.

        Parameters
        ----------
        fmt : str
            A format spec for each number.
        unit : str
            Appended once, at the end.
        """
        if not math.isfinite(self.median):
            return ""
        return f"{self.min:{fmt}} / {self.median:{fmt}} / {self.max:{fmt}}{unit}"


@dataclass(frozen=True)
class Optimum:
    """One GA run as a reading's result file keeps it: enough to measure it again.

    :func:`gather_evidence` takes these or :class:`~ndva_study.design.ga.GAResult` runs,
    which have the same three attributes.

    Parameters
    ----------
    seed : int
        The run's seed.
    best_X : tuple of float
        Its best design ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
    active_bounds : tuple of str
        The bounds of the GA's box it sits on (``"log_x3 = upper (1)"``, ...).
    label : str
        ``""`` for a GA run (its design is ``"<variant> seed<n>"``), or :data:`POLISHED`
        for the polished best seed (``seed`` then the seed it started from).
    """

    seed: int
    best_X: tuple[float, ...]  # GAResult's name for it
    active_bounds: tuple[str, ...] = ()
    label: str = ""

    @classmethod
    def of(cls, record: Mapping[str, Any]) -> Optimum:
        """From one saved GA record (``seed``, ``X``, ``active_bounds``).

        Parameters
        ----------
        record : mapping
            One record of a reading result's ``ga`` (across_readings.ReadingResult).
        """
        return cls(int(record["seed"]), tuple(float(v) for v in record["X"]),
                   tuple(record.get("active_bounds", ())))


def design_name(variant: str, run: GAResult | Optimum) -> str:
    """The design name of a GA run or a polished design in :attr:`Evidence.designs`.

    Parameters
    ----------
    variant : {"equal", "free"}
        The GA variant.
    run : GAResult or Optimum
        A run (``"<variant> seed<n>"``) or a polished design (``"<variant> polished"``).
    """
    label = run.label if isinstance(run, Optimum) else ""
    return f"{variant} {label or f'seed{run.seed}'}"


@dataclass(frozen=True, eq=False, kw_only=True)
class Evidence:
    """Everything the claims of one reading are judged on, measured once.

    Attributes
    ----------
    scenario : Scenario
        The reading's scenario.
    attenuation : pandas.DataFrame
        Steady-state attenuation (%) per harmonic (rows, by order) for ``"DVA"``,
        ``"Table 1 NDVA"`` and every GA seed (``"equal seed0"``, ``"free seed3"``, ...).
    record_attenuation : pandas.DataFrame
        The paper's whole-record measurement (%), same layout: the FFT of each design's
        record of x1 from rest over ``t_end``, on the bins nearest the harmonics. The
        combined verdicts read only its DVA and Table 1 NDVA columns;
        :func:`measured_by` with ``RECORD`` needs every design of ``attenuation``.
    amplitudes : pandas.DataFrame
        Steady-state x1 amplitude (m) per harmonic (rows, by order) for the primary alone
        (``"none"``) and every design of ``attenuation``.
    designs : pandas.DataFrame
        One row per design: ``m2, a1, a3, a5`` (kg, N/m, N/m³, N/m⁵), ``fitness`` (Eq. (12),
        m), ``status``, ``stroke`` (m), ``variant`` (``"equal"``, ``"free"`` or ``""``).
    measures : mapping of str to float
        Scalars: ``dva_exact`` (%), ``zeta_for_paper`` (-), ``record_dva_bpf``,
        ``record_ndva_bpf``, ``record_ndva_neighbour`` (%), ``peak_ratio`` (-); for Fig. 6,
        the largest ratio of the Table 1 NDVA's whole-record spectrum to the DVA's between
        harmonics below the BPF (``side_ratio_below``, -) and above it
        (``side_ratio_above``), the larger of the two (``side_ratio``), its frequency
        (``side_f``, Hz) and the NDVA's line there over its tallest line (``side_share``,
        -); ``scan_peak`` (%), ``scan_peak_F`` (N); for what the paper's figures would
        show (figure_signature of :mod:`ndva_study.studies.across_readings`), the tallest
        line of each whole-record spectrum (``fig6_peak_dva``, ``fig6_peak_ndva``, f/f_n)
        and the BPF line over it (``fig6_bpf_share_dva``, -), and the largest ``|x1|`` in the
        record's first quarter over its last quarter (``fig5_decay_dva``, -).
    crossings : tuple of float
        Forces at the BPF (N) at which the Table 1 NDVA reaches the paper's 55.4 %.
    active_bounds : mapping of str to tuple of str
        Per GA design name, the bounds of the GA's box (``data/ga_bounds.toml``) it sits
        on (``"log_x3 = upper (1)"``); designs on no bound may be left out.
    """

    scenario: Scenario
    attenuation: pd.DataFrame
    record_attenuation: pd.DataFrame
    amplitudes: pd.DataFrame
    designs: pd.DataFrame
    measures: Mapping[str, float]
    crossings: tuple[float, ...]
    active_bounds: Mapping[str, tuple[str, ...]] = field(
        default_factory=lambda: MappingProxyType({}))

    def seeds(self, variant: str) -> list[str]:
        """The design names of one GA variant's seeds (its polished design left out).

        Parameters
        ----------
        variant : {"equal", "free"}
            The equal-mass or the free-mass GA.
        """
        return [k for k in self.designs.index[self.designs["variant"] == variant]
                if k != f"{variant} {POLISHED}"]

    def polished(self, variant: str) -> str | None:
        """The design name of a GA variant's polished best seed; None without one.

        Parameters
        ----------
        variant : {"equal", "free"}
            The equal-mass or the free-mass GA.
        """
        name = f"{variant} {POLISHED}"
        return name if name in self.designs.index else None

    def over_seeds(self, variant: str, metric: Callable[[str], float]) -> Spread:
        """``metric`` of every seed of a GA variant, as a :class:`Spread`.

        Parameters
        ----------
        variant : {"equal", "free"}
            The equal-mass or the free-mass GA.
        metric : callable
            Design name -> number.
        """
        return Spread.of([metric(d) for d in self.seeds(variant)])


def best_seed(evidence: Evidence, variant: str) -> str | None:
    """The design name of a GA variant's best design: the lowest finite Eq. (12).

    Among the variant's seeds and its polished best seed (:meth:`Evidence.polished`),
    which the polish makes at least as good as the seed it started from.

    Parameters
    ----------
    evidence : Evidence
        Holds ``designs`` with ``variant`` and ``fitness`` columns.
    variant : {"equal", "free"}
        The GA variant.

    Returns
    -------
    str or None
        None when the variant has no seed with a finite Eq. (12).
    """
    d = evidence.designs
    candidates = evidence.seeds(variant) + [p for p in [evidence.polished(variant)] if p]
    names = [k for k in candidates if math.isfinite(float(d.loc[k, "fitness"]))]
    return min(names, key=lambda k: float(d.loc[k, "fitness"])) if names else None


def side_ratios(scenario: Scenario, freq: ArrayLike, spec_ndva: ArrayLike,
                spec_dva: ArrayLike) -> dict[str, float]:
    """How far the NDVA's spectrum rises over the DVA's just beside the BPF (Fig. 6).

    On each side of the BPF, between it and the neighbouring harmonic and a tenth of the
    rotor frequency away from both (the harmonic lines themselves are the absorbers'
    steady response), the largest ratio of the two amplitude spectra. The paper says only
    "just beside the blade-passing frequency", so both sides count.

    Parameters
    ----------
    scenario : Scenario
        Supplies the harmonics' frequencies, the BPF's index and the rotor frequency.
    freq : array_like
        The spectra's frequencies (Hz).
    spec_ndva, spec_dva : array_like
        Amplitude spectra of x1 with the NDVA and with the DVA (m), on ``freq``.

    Returns
    -------
    dict
        ``side_ratio_below`` and ``side_ratio_above`` (-; NaN above when the BPF is the
        last harmonic), ``side_ratio`` the larger, ``side_f`` its frequency (Hz), and
        ``side_share``, the NDVA's level there over its tallest line above 0 Hz (-).
    """
    s = scenario
    freq = np.asarray(freq, dtype=float)
    ndva, dva = np.asarray(spec_ndva, dtype=float), np.asarray(spec_dva, dtype=float)
    b = s.system.bpf_index
    away = 0.1 * s.system.f_rot
    bands = {"below": (freq > s.system.f[b - 1] + away) & (freq < s.system.f[b] - away)}
    if b + 1 < s.system.f.size:
        bands["above"] = (freq > s.system.f[b] + away) & (freq < s.system.f[b + 1] - away)
    found = {}
    for key, band in bands.items():
        ratio = ndva[band] / dva[band]
        k = int(np.argmax(ratio))
        found[key] = (float(ratio[k]), float(freq[band][k]), float(ndva[band][k]))
    top = max(found, key=lambda key: found[key][0])
    return {"side_ratio_below": found["below"][0],
            "side_ratio_above": found["above"][0] if "above" in found else math.nan,
            "side_ratio": found[top][0], "side_f": found[top][1],
            "side_share": found[top][2] / float(np.max(ndva[freq > 0]))}


def gather_evidence(scenario: Scenario, ga_equal: Sequence[GAResult | Optimum],
                    ga_free: Sequence[GAResult | Optimum] = ()) -> Evidence:
    """Measure, once, everything the claims of one reading need.

    Parameters
    ----------
    scenario : Scenario
        The reading's scenario.
    ga_equal : sequence of GAResult or Optimum
        Our GA at the paper's absorber mass, one result per seed (a run, or a saved one),
        and its polished best seed (an :class:`Optimum` labelled :data:`POLISHED`).
    ga_free : sequence of GAResult or Optimum
        Our GA with the mass free, likewise (shown beside the verdicts).

    Returns
    -------
    Evidence
    """
    s = scenario
    t1 = table1_absorber(s)
    designs: dict[str, Any] = {DVA: [s.ndva.m2, s.dva.a1, 0.0, 0.0],
                               TABLE1_NDVA: [t1.m2, t1.a1, t1.a3, t1.a5]}
    variant = {DVA: "", TABLE1_NDVA: ""}
    bounds: dict[str, tuple[str, ...]] = {}
    for name, runs in (("equal", ga_equal), ("free", ga_free)):
        for r in runs:
            key = design_name(name, r)
            designs[key] = r.best_X
            variant[key] = name
            bounds[key] = tuple(r.active_bounds)
    comp = compare_designs(s, designs)
    att = comp.attenuation.drop(columns=["F0"]).set_index("harmonic")
    amps = comp.amplitudes.drop(columns=["F0"]).set_index("harmonic")
    summary = comp.summary.assign(variant=[variant[k] for k in comp.summary.index])
    # Every design recorded too, so that each claim can be judged by the record alone
    # (measured_by); each design's record is its own run, the DVA's and the Table 1 NDVA's
    # the same whatever else is recorded beside them.
    rec = compare_designs(s, designs, measurement="record").attenuation.drop(
        columns=["F0"]).set_index("harmonic")
    paper_way = paper_measures(s, t1)
    r = paper_records(s, t1, s.settings.t_end)
    peak_ratio = float(np.max(np.abs(r.x_ndva)) / np.max(np.abs(r.x_dva)))
    freq, spec_dva = amplitude_spectrum(r.x_dva[:-1], s.dt)
    _, spec_t1 = amplitude_spectrum(r.x_ndva[:-1], s.dt)
    side = side_ratios(s, freq, spec_t1, spec_dva)
    scan = table1_force_scan(s)
    fn = s.system.omega_n / (2.0 * np.pi)
    bpf_bin = int(np.argmin(np.abs(freq - s.system.BPF)))
    quarter = r.x_dva.size // 4
    measures = {
        "dva_exact": dva_bpf_attenuation_exact(s),
        "zeta_for_paper": dva_damping_for_attenuation(s),
        "record_dva_bpf": paper_way["dva_bpf"], "record_ndva_bpf": paper_way["ndva_bpf"],
        "record_ndva_neighbour": paper_way["ndva_neighbour"],
        "peak_ratio": peak_ratio,
        **side,
        "scan_peak": float(scan.bpf.max()), "scan_peak_F": float(scan.F_bpf[scan.bpf.idxmax()]),
        "fig6_peak_dva": float(freq[1:][np.argmax(spec_dva[1:])] / fn),
        "fig6_peak_ndva": float(freq[1:][np.argmax(spec_t1[1:])] / fn),
        "fig6_bpf_share_dva": float(spec_dva[bpf_bin] / np.max(spec_dva[1:])),
        "fig5_decay_dva": float(np.max(np.abs(r.x_dva[:quarter]))
                                / np.max(np.abs(r.x_dva[-quarter:]))),
    }
    return Evidence(scenario=s, attenuation=att, record_attenuation=rec, amplitudes=amps,
                    designs=summary, measures=MappingProxyType(measures),
                    crossings=tuple(crossings(scan.F_bpf, scan.bpf, REPORTED["ndva_bpf"])),
                    active_bounds=MappingProxyType(bounds))


def measured_by(evidence: Evidence, measured: Measured | str) -> Evidence:
    """The evidence as one measurement alone sees it, for its claims' judges.

    The judges (:data:`~ndva_study.studies.verdicts.judges.JUDGES`) read the steady state
    from ``attenuation`` and ``dva_exact``, and the paper's whole-record measurement, as
    an alternative value of their uncertainty, from the ``record_*`` measures. Seen by one
    measurement, ``attenuation`` and ``dva_exact`` hold that measurement's values and the
    ``record_*`` measures are NaN, so a judge applies its one rule to that measurement
    alone and no other measurement counts in its uncertainty (the median seed and the box
    edge still do; NaN where nothing else does):

    * ``STEADY``: the evidence's own ``attenuation`` and ``dva_exact`` (the exact FRF);
    * ``RECORD``: ``attenuation`` is ``record_attenuation`` (every design, the GA's seeds
      and best design too) and ``dva_exact`` its DVA's value at the BPF.

    ``record_attenuation`` is set to the same table (only the judges' words read it). The
    measures of Figs. 5 and 6 (``peak_ratio``, ``side_*``), which only the record has, and
    ``amplitudes``, ``designs`` (the best design stays the best by Eq. (12)),
    ``crossings`` and the force scan, which no rule reads, are kept.

    Parameters
    ----------
    evidence : Evidence
        One reading's evidence (:func:`gather_evidence`).
    measured : Measured or str
        ``"steady"`` or ``"record"``.

    Returns
    -------
    Evidence

    Raises
    ------
    DataError
        For another measurement, or, with ``RECORD``, a design of ``attenuation`` that
        ``record_attenuation`` lacks.
    """
    try:
        m = Measured(measured)
    except ValueError:
        raise DataError(f"measured = {measured!r}; expected one of "
                        f"{[v.value for v in Measured]}") from None
    ev = evidence
    if m is Measured.STEADY:
        table, dva = ev.attenuation, float(ev.measures["dva_exact"])
    else:
        missing = [k for k in ev.attenuation.columns if k not in ev.record_attenuation.columns]
        if missing:
            raise DataError(f"record_attenuation: no column {missing[0]!r}; expected every "
                            "design of the steady attenuation (gather_evidence records "
                            "them all)")
        table = ev.record_attenuation[list(ev.attenuation.columns)]
        dva = float(table[DVA].iloc[ev.scenario.system.bpf_index])
    other = {k: math.nan for k in ("record_dva_bpf", "record_ndva_bpf", "record_ndva_neighbour")}
    return dataclasses.replace(ev, attenuation=table, record_attenuation=table,
                               measures=MappingProxyType({**ev.measures, "dva_exact": dva,
                                                          **other}))
