"""The verdict on each statement of the paper: one small function per claim.

What each claim measures and its thresholds are data (``data/claims.toml``,
:func:`load_claims`); the measurements of one reading are gathered once
(:func:`gather_evidence`) into an :class:`Evidence`, and each claim's function turns the
evidence and its :class:`Claim` into a :class:`Verdict`. The verdicts compare the paper
with designs of its equal absorber mass: the BPF-tuned DVA, the Table 1 NDVA and our GA
at ``m2/m1 = 0.055``; the free-mass GA is shown beside them. A number that comes from a
GA is judged on the best seed by Eq. (12), with its :class:`Spread` over the seeds beside.

Every verdict carries a *margin*, the signed distance of the measured value from the
threshold nearest to deciding it (positive on the passing side, in the claim's unit), and
an *uncertainty*, how far a choice without physics moves the value toward that threshold:
the median seed instead of the best, the paper's whole-record measurement instead of the
steady state, the edge of the GA's box. A verdict whose margin is smaller than its
uncertainty is :attr:`Outcome.UNDECIDED` (:func:`settle`).

The module is longer than the others (about 900 lines) because it holds one concept in
full: the evidence, the margins, and the fifteen judging functions of the claims, each a
few lines, next to each other so that a reader can compare how the claims are judged.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike

from ..design.comparison import DVA, TABLE1_NDVA, compare_designs
from ..design.ga import GAResult
from ..errors import DataError
from ..io import read_toml
from ..paper import REPORTED, TABLE1, table1_absorber
from ..paths import CLAIMS
from ..scenario import Scenario
from ..spectrum import amplitude_spectrum
from .replication import (
    crossings,
    dva_bpf_attenuation_exact,
    dva_damping_for_attenuation,
    neighbour_indices,
    paper_measures,
    paper_records,
    table1_force_scan,
)

__all__ = [
    "JUDGES",
    "VERDICTS",
    "Claim",
    "Condition",
    "Evidence",
    "Optimum",
    "Outcome",
    "Spread",
    "Verdict",
    "best_seed",
    "claims_table",
    "gather_evidence",
    "judge",
    "load_claims",
    "settle",
    "side_ratios",
    "verdict_for",
    "verdict_table",
]


class Outcome(enum.StrEnum):
    """A verdict's value; its string is what the tables and files hold."""

    REPRODUCED = "reproduced"
    PARTLY = "partly"
    UNDECIDED = "undecided"
    NOT_REPRODUCED = "not reproduced"
    NOT_CHECKABLE = "not checkable"


#: The verdict values, from best to worst, "not checkable" last.
VERDICTS: tuple[Outcome, ...] = tuple(Outcome)


def verdict_for(paper: float, ours: float, close: float = 2.0, near: float = 10.0) -> Outcome:
    """Verdict on a number: within ``close`` of the paper reproduced, within ``near`` partly.

    Parameters
    ----------
    paper : float
        The paper's value.
    ours : float
        Ours, in the same unit; NaN gives "not checkable".
    close, near : float
        Largest differences (same unit) for "reproduced" and "partly".
    """
    if not np.isfinite(ours):
        return Outcome.NOT_CHECKABLE
    gap = abs(ours - paper)
    return (Outcome.REPRODUCED if gap <= close else Outcome.PARTLY if gap <= near
            else Outcome.NOT_REPRODUCED)


def _judged(flags: Sequence[bool]) -> Outcome:
    return (Outcome.REPRODUCED if all(flags) else Outcome.PARTLY if any(flags)
            else Outcome.NOT_REPRODUCED)


def _banded(flags: Sequence[bool]) -> Outcome:
    """The rule of a (within close, within near) pair of conditions."""
    return (Outcome.REPRODUCED if flags[0] else Outcome.PARTLY if flags[1]
            else Outcome.NOT_REPRODUCED)


@dataclass(frozen=True)
class Condition:
    """One condition of a claim's rule, as a signed margin and its alternatives.

    Parameters
    ----------
    margin : float
        Signed distance of the measured value from the condition's threshold, positive
        on the passing side (the claim's unit); NaN when it cannot be measured (the
        condition then fails).
    passed : bool
        Whether the condition holds (kept apart from the margin's sign so that a
        threshold itself can count as passed or not, as the criterion says).
    alternatives : tuple of float
        The same margin under choices without physics (the median seed, the paper's
        whole-record measurement, the box edge); NaN entries are ignored.
    """

    margin: float
    passed: bool
    alternatives: tuple[float, ...] = ()

    @classmethod
    def of(cls, margin: float, alternatives: Sequence[float] = (), strict: bool = False
           ) -> Condition:
        """A condition that passes when ``margin >= 0`` (``> 0`` when ``strict``).

        Parameters
        ----------
        margin : float
            Signed margin (the claim's unit).
        alternatives : sequence of float
            The margin under other choices.
        strict : bool
            Whether the threshold itself fails.
        """
        m = float(margin)
        ok = math.isfinite(m) and (m > 0 if strict else m >= 0)
        return cls(m, ok, tuple(float(a) for a in alternatives))

    @property
    def uncertainty(self) -> float:
        """How far the alternatives move the margin toward the threshold (≥ 0; NaN without
        alternatives): the largest fall of a passing margin, or rise of a failing one."""
        alts = [a for a in self.alternatives if math.isfinite(a)]
        if not alts or not math.isfinite(self.margin):
            return math.nan
        sign = 1.0 if self.passed else -1.0
        return max(0.0, *(sign * (self.margin - a) for a in alts))


def settle(rule: Callable[[tuple[bool, ...]], Outcome], conditions: Sequence[Condition]
           ) -> tuple[Outcome, float, float]:
    """A rule's outcome on its conditions, the margin that decides it, and "undecided".

    The deciding condition is, among those whose flip alone would change the outcome, the one
    with the least margin left over its uncertainty. When that margin is smaller than its
    uncertainty a choice without physics can flip the verdict, and it is "undecided".

    Parameters
    ----------
    rule : callable
        Tuple of the conditions' ``passed`` flags -> :class:`Outcome`.
    conditions : sequence of Condition
        In the order the rule expects.

    Returns
    -------
    (Outcome, float, float)
        The outcome, and the deciding condition's margin and uncertainty (NaN when no single
        condition can change the outcome).
    """
    flags = tuple(t.passed for t in conditions)
    outcome = rule(flags)

    def flips(k: int) -> bool:
        return rule((*flags[:k], not flags[k], *flags[k + 1:])) != outcome

    relevant = [t for k, t in enumerate(conditions) if math.isfinite(t.margin) and flips(k)]
    if not relevant:
        return outcome, math.nan, math.nan

    def slack(t: Condition) -> float:
        u = t.uncertainty
        return abs(t.margin) - (u if math.isfinite(u) else 0.0)

    weakest = min(relevant, key=slack)
    if slack(weakest) < 0:
        outcome = Outcome.UNDECIDED
    return outcome, weakest.margin, weakest.uncertainty


@dataclass(frozen=True)
class Claim:
    """One statement of the paper and how the study judges it (``data/claims.toml``).

    Parameters
    ----------
    id : str
        Short identifier (``"R-dva-bpf"``, ``"C1"``, ...).
    statement : str
        What the paper says, in brief.
    paper : str
        The paper's value or "yes".
    metric : str
        What the study measures for it.
    criterion : str
        When it counts as reproduced, in words.
    thresholds : mapping of str to float
        The numbers the criterion names (``close``, ``near``, ``effect``, ``lead``,
        ``effective``; units as the metric's).
    unit : str
        The unit of the verdict's margin and uncertainty ("" for a claim that is never
        checkable).
    uncertainty : str
        What the uncertainty is made of, in words.
    rationale : str
        Why the thresholds are where they are, where the criterion does not say.
    """

    id: str
    statement: str
    paper: str
    metric: str
    criterion: str
    thresholds: Mapping[str, float]
    unit: str = ""
    uncertainty: str = ""
    rationale: str = ""


_TEXTS = ("statement", "paper", "metric", "criterion")
_OPTIONAL_TEXTS = ("unit", "uncertainty", "rationale")


def load_claims(path: str | Path = CLAIMS) -> dict[str, Claim]:
    """The claims of ``data/claims.toml``, in file order.

    Parameters
    ----------
    path : str or pathlib.Path
        The claims file.

    Raises
    ------
    DataError
        Naming the claim for a missing text field, a non-numeric threshold, or a claim
        without a judging function in :data:`JUDGES`.
    """
    doc = read_toml(path, DataError, "claims file")
    out = {}
    for cid, rec in doc.items():
        if not isinstance(rec, dict):
            raise DataError(f"{path}: [{cid}] = {rec!r}; expected a table with "
                            f"{', '.join(_TEXTS)} and its thresholds")
        missing = [k for k in _TEXTS if not str(rec.get(k, "")).strip()]
        if missing:
            raise DataError(f"{path}: [{cid}] needs {missing[0]!r}")
        th = {k: v for k, v in rec.items() if k not in _TEXTS + _OPTIONAL_TEXTS}
        bad = [k for k, v in th.items() if isinstance(v, bool) or not isinstance(v, (int, float))]
        if bad:
            raise DataError(f"{path}: [{cid}] {bad[0]} = {th[bad[0]]!r}; expected a number")
        notext = [k for k in _OPTIONAL_TEXTS if k in rec and not isinstance(rec[k], str)]
        if notext:
            raise DataError(f"{path}: [{cid}] {notext[0]} = {rec[notext[0]]!r}; expected "
                            "a string")
        if cid not in JUDGES:
            raise DataError(f"{path}: [{cid}]: no judging function; expected one of "
                            f"{sorted(JUDGES)}")
        out[cid] = Claim(cid, *(str(rec[k]) for k in _TEXTS),
                         thresholds=MappingProxyType({k: float(v) for k, v in th.items()}),
                         **{k: str(rec.get(k, "")) for k in _OPTIONAL_TEXTS})
    return out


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
    """

    seed: int
    best_X: tuple[float, ...]  # GAResult's name for it
    active_bounds: tuple[str, ...] = ()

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
        The paper's whole-record measurement (%) for the DVA and the Table 1 NDVA.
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
        and the BPF line over it (``fig6_bpf_share_dva``, -), and the largest |x1| in the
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
        """The design names of one GA variant's seeds.

        Parameters
        ----------
        variant : {"equal", "free"}
            The equal-mass or the free-mass GA.
        """
        return list(self.designs.index[self.designs["variant"] == variant])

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
    """The design name of a GA variant's best seed: the lowest finite Eq. (12).

    A polished design added to the evidence as one more seed of the variant is picked
    the same way.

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
    names = [k for k in evidence.seeds(variant) if math.isfinite(float(d.loc[k, "fitness"]))]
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
    b = s.bpf_index
    away = 0.1 * s.f_rot
    bands = {"below": (freq > s.f[b - 1] + away) & (freq < s.f[b] - away)}
    if b + 1 < s.f.size:
        bands["above"] = (freq > s.f[b] + away) & (freq < s.f[b + 1] - away)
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
        Our GA at the paper's absorber mass, one result per seed (a run, or a saved one).
    ga_free : sequence of GAResult or Optimum
        Our GA with the mass free, one result per seed (shown beside the verdicts).

    Returns
    -------
    Evidence
    """
    s = scenario
    t1 = table1_absorber(s)
    designs: dict[str, Any] = {DVA: [s.m2, s.k2, 0.0, 0.0],
                               TABLE1_NDVA: [t1.m2, t1.a1, t1.a3, t1.a5]}
    variant = {DVA: "", TABLE1_NDVA: ""}
    bounds: dict[str, tuple[str, ...]] = {}
    for name, runs in (("equal", ga_equal), ("free", ga_free)):
        for r in runs:
            key = f"{name} seed{r.seed}"
            designs[key] = r.best_X
            variant[key] = name
            bounds[key] = tuple(r.active_bounds)
    comp = compare_designs(s, designs)
    att = comp.attenuation.drop(columns=["F0"]).set_index("harmonic")
    amps = comp.amplitudes.drop(columns=["F0"]).set_index("harmonic")
    summary = comp.summary.assign(variant=[variant[k] for k in comp.summary.index])
    rec = compare_designs(s, {DVA: designs[DVA], TABLE1_NDVA: designs[TABLE1_NDVA]},
                          measurement="record").attenuation.drop(columns=["F0"]).set_index(
                              "harmonic")
    paper_way = paper_measures(s, t1)
    r = paper_records(s, t1, s.t_end)
    peak_ratio = float(np.max(np.abs(r.x_ndva)) / np.max(np.abs(r.x_dva)))
    freq, spec_dva = amplitude_spectrum(r.x_dva[:-1], s.dt)
    _, spec_t1 = amplitude_spectrum(r.x_ndva[:-1], s.dt)
    side = side_ratios(s, freq, spec_t1, spec_dva)
    scan = table1_force_scan(s)
    fn = s.omega_n / (2.0 * np.pi)
    bpf_bin = int(np.argmin(np.abs(freq - s.BPF)))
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


@dataclass(frozen=True, kw_only=True)
class Verdict:
    """The study's verdict on one claim in one reading.

    Parameters
    ----------
    id : str
        The claim's identifier.
    ours : str
        What we measure, in words and numbers (GA numbers on the best seed, with the
        seeds' range).
    verdict : Outcome or str
        One of :data:`VERDICTS` (a string is converted).
    reason : str
        Why, in a sentence or two.
    free_mass : str
        The free-mass GA's number, shown beside the verdict ("" where it does not apply).
    spread : str
        The spread over the equal-mass GA's seeds, min / median / max, of the number the
        verdict rests on ("" where it rests on no GA number).
    margin : float
        Signed distance of the measured value from the threshold that decides the
        verdict, positive on the passing side, in the claim's unit; NaN where no
        threshold decides it (an input, advice).
    uncertainty : float
        How far a choice without physics (the median seed, the whole-record measurement,
        the box edge) moves the value toward that threshold, same unit; NaN where the
        evidence has no such choice.
    """

    id: str
    ours: str
    verdict: Outcome
    reason: str
    free_mass: str = ""
    spread: str = ""
    margin: float = math.nan
    uncertainty: float = math.nan

    def __post_init__(self) -> None:
        try:
            object.__setattr__(self, "verdict", Outcome(self.verdict))
        except ValueError:
            raise ValueError(f"verdict: {self.verdict!r}; expected one of "
                             f"{[str(v) for v in VERDICTS]}") from None


# -- the measures the claims share ---------------------------------------------------------

def _at(ev: Evidence, design: str, harmonic: int) -> float:
    return float(ev.attenuation.loc[harmonic, design])


def _neighbour_best(ev: Evidence, design: str) -> float:
    s = ev.scenario
    return max(_at(ev, design, int(s.harmonics[i])) for i in neighbour_indices(s))


def _around(ev: Evidence, design: str) -> float:
    s = ev.scenario
    rows = [int(s.harmonics[i]) for i in (s.bpf_index, *neighbour_indices(s))]
    return float(np.mean([_at(ev, design, h) for h in rows]))


def _effective(ev: Evidence, design: str, limit: float) -> list[int]:
    return [int(h) for h, v in ev.attenuation[design].items() if v > limit]


def _low(ev: Evidence) -> list[int]:
    s = ev.scenario
    return [int(h) for h in s.harmonics if h <= s.n_blades // 2]


def _coefficient(ev: Evidence, variant: str, name: str) -> Spread:
    return ev.over_seeds(variant, lambda d: float(ev.designs.loc[d, name]))


def _on_best(ev: Evidence, metric: Callable[[str], float]) -> tuple[float, Spread]:
    """``metric`` of the equal-mass GA's best seed (NaN without seeds) and over its seeds."""
    best = best_seed(ev, "equal")
    return (metric(best) if best else math.nan), ev.over_seeds("equal", metric)


def _ga_text(value: float, spread: Spread, fmt: str = ".1f", unit: str = "") -> str:
    """The best seed's number, with the seeds' range when they differ."""
    if not math.isfinite(value):
        return "no seed"
    if f"{spread.min:{fmt}}" == f"{spread.max:{fmt}}":
        return f"{value:{fmt}}{unit} (best seed)"
    return f"{value:{fmt}}{unit} (best seed; seeds {spread.min:{fmt}}..{spread.max:{fmt}})"


def _band(gap: float, alternatives: Sequence[float], close: float, near: float
          ) -> list[Condition]:
    """The two conditions of "within close, partly within near" on a gap from the paper."""
    return [Condition.of(close - gap, [close - a for a in alternatives]),
            Condition.of(near - gap, [near - a for a in alternatives])]


def _verdict(c: Claim, ours: str, rule: Callable[[tuple[bool, ...]], Outcome],
             conditions: Sequence[Condition], reason: str, **extra: str) -> Verdict:
    outcome, margin, unc = settle(rule, conditions)
    if outcome is Outcome.UNDECIDED:
        reason = (f"Undecided: {abs(margin):.3g} {c.unit} from its threshold, less than the "
                  f"{unc:.3g} {c.unit} a choice without physics moves it ({c.uncertainty}). "
                  + reason)
    return Verdict(id=c.id, ours=ours, verdict=outcome, reason=reason, margin=margin,
                   uncertainty=unc, **extra)


# -- one function per claim ------------------------------------------------------------------

def _t1_mu(ev: Evidence, c: Claim) -> Verdict:
    # An input, like T1-r and T1-zeta: the paper chose the mass and compares both absorbers
    # at it. The free-mass GA's ratio is shown beside it, but it cannot judge the choice:
    # Eq. (12) has no mass penalty, so that GA takes the heaviest absorber its box allows.
    s = ev.scenario
    mu = ev.over_seeds("free", lambda d: float(ev.designs.loc[d, "m2"]) / s.m1)
    paper = TABLE1["mu"]
    return Verdict(id=c.id, ours=f"{paper:g} (equal-mass GA, by construction)",
                   verdict=Outcome.NOT_CHECKABLE,
                   reason=(
                       "An input: Table 1 lists 0.055 for both absorbers and the paper compares "
                       "them "
                       "at the same mass, so the equal-mass GA keeps it. With the mass free, Eq. "
                       "(12), "
                       "which has no mass penalty, drives the GA to a heavier absorber, up to the "
                       "bound of its box: no evidence for or against the paper's choice."),
                   free_mass=f"{mu.text('.3f')} (free-mass GA)" if ev.seeds("free") else "")


def _input(ev: Evidence, c: Claim) -> Verdict:
    s = ev.scenario
    value = (f"{s.omega_dva / s.omega_n:.3f}" if c.id == "T1-r"
             else f"{s.zeta1:g} / {s.zeta2:g}")
    return Verdict(id=c.id, ours=value, verdict=Outcome.NOT_CHECKABLE,
                   reason="An input of the reading, not a result; other values are other readings.")


#: The gene that sets each coefficient, and whether the coefficient grows (+1) or shrinks
#: (-1) toward that gene's upper bound (data/ga_bounds.toml: a1 = m2 (2 pi BPF r)^2,
#: |a3| = a1 / x3^2, a5 = a1 / x5^4).
_GENE = {"a1": ("r", 1), "a3": ("log_x3", -1), "a5": ("log_x5", -1)}
#: How far past the box edge the coefficient is probed, as a multiple of its edge value:
#: where the box stops it from shrinking, down to zero; from growing, up to ten times.
_PAST_EDGE = {-1: 0.0, 1: 10.0}


def _edge(ev: Evidence, design: str, name: str) -> int:
    """+1 if the box stops ``name`` of ``design`` from growing, -1 from shrinking, else 0."""
    gene, grows = _GENE[name]
    for b in ev.active_bounds.get(design, ()):
        g, _, side = b.partition(" = ")
        if g == gene:
            return grows if side.startswith("upper") else -grows
    return 0


def _coefficient_claim(ev: Evidence, c: Claim, name: str, power: int) -> Verdict:
    paper = TABLE1[name]
    unit = {"a1": "N/m", "a3": "N/m^3", "a5": "N/m^5"}[name]
    best = best_seed(ev, "equal")
    coef = _coefficient(ev, "equal", name)
    free = _coefficient(ev, "free", name)
    free_text = f"{free.text('.3g', ' ' + unit)} (free-mass GA)" if ev.seeds("free") else ""
    spread = coef.triple(".3g", " " + unit)
    if best is None:
        return Verdict(id=c.id, ours="no equal-mass GA seed", verdict=Outcome.NOT_CHECKABLE,
                       reason="No equal-mass GA optimum to compare with Table 1.",
                       free_mass=free_text)
    d = ev.designs
    value = float(d.loc[best, name])
    ours = f"{_ga_text(value, coef, '.3g', ' ' + unit)} (equal-mass GA)"

    def effect(design: str) -> float:
        x = float(d.loc[design, "stroke"])
        return abs(float(d.loc[design, name])) * x**power / float(d.loc[design, "a1"])

    edge = _edge(ev, best, name)
    if power and not edge and not effect(best) >= c.thresholds["effect"]:
        return Verdict(id=c.id, ours=ours, verdict=Outcome.NOT_CHECKABLE,
                       reason=(
                           f"At the stroke our best equal-mass GA optimum reaches, this term "
                           f"adds {100 * effect(best):.1f} % of the linear force: below "
                           f"{100 * c.thresholds['effect']:g} %, it does nothing there, so its "
                           "value is not determined by the optimisation."),
                       free_mass=free_text, spread=spread)

    def gap(v: float) -> float:   # % of Table 1's value
        return 100.0 * abs(v / paper - 1.0)

    alternatives = [gap(coef.median)]
    if edge:
        # Past the edge the coefficient could lie anywhere between the edge value and the
        # probe: its far end, and the point of it nearest to Table 1's value.
        lo, hi = sorted((abs(value), _PAST_EDGE[edge] * abs(value)))
        alternatives += [gap(math.copysign(hi if edge > 0 else lo, value)),
                         gap(math.copysign(min(max(abs(paper), lo), hi), value))]
    close, near = 100.0 * c.thresholds["close"], 100.0 * c.thresholds["near"]
    conditions = _band(gap(value), alternatives, close, near)
    if edge:
        gene = _GENE[name][0]
        side = "upper" if (edge == _GENE[name][1]) else "lower"
        where = ("below" if abs(value) < abs(paper) else "above")
        t1_effect = (f"; Table 1's term adds {100 * effect(TABLE1_NDVA):.0f} % of the linear "
                     f"force at its own {1e3 * float(d.loc[TABLE1_NDVA, 'stroke']):.1f} mm "
                     "stroke" if power else "")
        reason = (
            f"The best optimum sits at the {side} edge of the GA's box in {gene} "
            f"(data/ga_bounds.toml), which stops |{name}| from "
            f"{'growing' if edge > 0 else 'shrinking'} further: Eq. (12) wants it "
            f"{'larger' if edge > 0 else 'smaller'} than {abs(value):.3g} {unit}, which is "
            f"already {gap(value):.0f} % {where} Table 1's{t1_effect}. Judged against the "
            "box edge: past it the coefficient could lie anywhere from the edge value "
            f"{'up to ten times it' if edge > 0 else 'down to zero'}.")
    elif name == "a1":
        reason = ("Our m2 is derived from Table 1's a1 (sqrt(a1/m2) = BPF), so Table 1's a1 is "
                  "tuned to the BPF by construction; the GA's depends on what Eq. (12) rewards.")
    else:
        reason = ("The optimum depends on the unreported forces (the stroke sets how much the "
                  "term matters) and on the GA's bounds: compare fitness, not coefficients.")
    return _verdict(c, ours, _banded, conditions, reason, free_mass=free_text, spread=spread)


def _dva_bpf(ev: Evidence, c: Claim) -> Verdict:
    m = ev.measures
    s = ev.scenario
    paper = REPORTED["dva_bpf"]
    conditions = _band(abs(m["dva_exact"] - paper), [abs(m["record_dva_bpf"] - paper)],
                  c.thresholds["close"], c.thresholds["near"])
    return _verdict(c, (
                        f"{m['dva_exact']:.1f} % (steady state, exact FRF); "
                        f"{m['record_dva_bpf']:.1f} % (whole {s.t_end:g} s record)"),
                    _banded, conditions,
                    (
                        "The steady-state value depends only on the mass ratio, the frequency "
                        "ratio and the damping, not on the unreported forces: 67.1 % would need "
                        f"zeta2 = {m['zeta_for_paper']:.4f} instead of {s.zeta2:g}. A "
                        "whole-record FFT from rest moves it by tens of points with the record's "
                        "length and window."))


def _ndva_bpf_rule(flags: tuple[bool, ...]) -> Outcome:
    close, near, order = flags
    return (Outcome.REPRODUCED if close and order else
            Outcome.PARTLY if (near and order) or close else Outcome.NOT_REPRODUCED)


def _ndva_bpf(ev: Evidence, c: Claim) -> Verdict:
    s = ev.scenario
    m = ev.measures
    ours = _at(ev, TABLE1_NDVA, s.n_blades)
    paper = REPORTED["ndva_bpf"]
    order = ours < m["dva_exact"]
    conditions = [*_band(abs(ours - paper), [abs(m["record_ndva_bpf"] - paper)],
                    c.thresholds["close"], c.thresholds["near"]),
             Condition.of(m["dva_exact"] - ours, [m["record_dva_bpf"] - m["record_ndva_bpf"]],
                     strict=True)]
    where = ("; the paper's 55.4 % is reached at F_BPF = " +
             " and ".join(f"{f:.0f} N" for f in ev.crossings) if ev.crossings
             else "; no force level reaches 55.4 %")
    return _verdict(c, (
                        f"{ours:.1f} % (steady state, F_BPF = {s.F0[s.bpf_index]:g} N); "
                        f"DVA {m['dva_exact']:.1f} %; whole record {m['record_ndva_bpf']:.1f} "
                        f"and {m['record_dva_bpf']:.1f} %"), _ndva_bpf_rule, conditions,
                    (
                        "Depends on the force level, which the paper does not give: the Table 1 "
                        "spring softens over the stroke the BPF force drives. At vanishing force "
                        f"it is the DVA; it peaks at {m['scan_peak']:.1f} % for F_BPF = "
                        f"{m['scan_peak_F']:.0f} N{where}. The paper has it below the DVA's; "
                        f"here it is {'below' if order else 'above'}."))


def _ndva_next(ev: Evidence, c: Claim) -> Verdict:
    t1 = _neighbour_best(ev, TABLE1_NDVA)
    ga, spread = _on_best(ev, lambda d: _neighbour_best(ev, d))
    free = ev.over_seeds("free", lambda d: _neighbour_best(ev, d))
    goal = REPORTED["ndva_neighbour"] - c.thresholds["close"]
    conditions = [Condition.of(t1 - goal, [ev.measures["record_ndva_neighbour"] - goal]),
             Condition.of(ga - goal, [spread.median - goal])]
    return _verdict(c, (
                        f"{t1:.1f} % (Table 1 NDVA; whole record "
                        f"{ev.measures['record_ndva_neighbour']:.1f} %), "
                        f"{_ga_text(ga, spread, unit=' %')} (equal-mass GA)"), _banded, conditions,
                    (
                        "The Table 1 NDVA, tuned to the BPF, does not notch its neighbours in "
                        "the steady state; in the paper's whole-record measurement the values "
                        "there are leakage of the start-up transient."),
                    free_mass=f"{free.text(unit=' %')} (free-mass GA)" if ev.seeds("free") else "",
                    spread=spread.triple(unit=" %"))


def _f5(ev: Evidence, c: Claim) -> Verdict:
    ratio = ev.measures["peak_ratio"]
    conditions = [Condition.of(c.thresholds["close"] - abs(ratio - 1.0))]
    return _verdict(c, (
                        f"max|x1| over the {ev.scenario.t_end:g} s record: Table 1 NDVA / DVA"
                        f" = {ratio:.2f}"), lambda f: _banded((f[0], False)), conditions,
                    (
                        "The record's envelope is set by its largest harmonic and the start-up "
                        "transient, which a BPF absorber changes little."))


def _f6(ev: Evidence, c: Claim) -> Verdict:
    m = ev.measures
    s = ev.scenario
    b = s.bpf_index
    above = (f", {m['side_ratio_above']:.1f} x above it (to {s.f[b + 1]:.1f} Hz)"
             if math.isfinite(m.get("side_ratio_above", math.nan)) else "")
    conditions = [Condition.of(m["side_ratio"] - c.thresholds["close"], strict=True)]
    return _verdict(c, (
                        f"whole-record FFT beside the BPF ({s.f[b]:.1f} Hz): Table 1 NDVA up to "
                        f"{m.get('side_ratio_below', m['side_ratio']):.1f} x the DVA's below it "
                        f"(from {s.f[b - 1]:.1f} Hz){above}; the largest, at {m['side_f']:.1f} "
                        f"Hz, is {100 * m.get('side_share', math.nan):.1f} % of the NDVA's "
                        "tallest line"), lambda f: _banded((f[0], False)), conditions,
                    (
                        "The softening spring's own free oscillation rings through the record "
                        "from rest beside the BPF: a transient between harmonics, not a harmonic "
                        "response."))


def _c1(ev: Evidence, c: Claim) -> Verdict:
    dva = _around(ev, DVA)
    t1 = _around(ev, TABLE1_NDVA)
    ga, spread = _on_best(ev, lambda d: _around(ev, d))
    free = ev.over_seeds("free", lambda d: _around(ev, d))
    lead = c.thresholds["lead"]
    conditions = [Condition.of(t1 - dva - lead, strict=True),
             Condition.of(ga - dva - lead, [spread.median - dva - lead], strict=True)]
    return _verdict(c, (
                        f"mean over the BPF and its neighbours: Table 1 NDVA {t1:.1f} %, "
                        f"equal-mass GA {_ga_text(ga, spread, unit=' %')}, DVA {dva:.1f} %"),
                    _judged, conditions,
                    (
                        "Steady-state attenuation at the BPF and its two neighbours. With the "
                        "paper's equal weights the GA spends the absorber on the largest "
                        "harmonic, wherever that is."),
                    free_mass=f"{free.text(unit=' %')} (free-mass GA)" if ev.seeds("free") else "",
                    spread=spread.triple(unit=" %"))


def _wider(ev: Evidence, design: str, dva_set: Sequence[int], limit: float) -> float:
    """Margin (points) by which ``design`` is effective at every harmonic of the DVA's set
    and at the BPF, and at one more: the smallest of those attenuations over ``limit``."""
    att = ev.attenuation[design]
    must = sorted({*dva_set, ev.scenario.n_blades})
    extra = [float(att[h]) - limit for h in att.index if int(h) not in dva_set]
    return min([float(att[h]) - limit for h in must] + [max(extra, default=-math.inf)])


def _c2(ev: Evidence, c: Claim) -> Verdict:
    limit = c.thresholds["effective"]
    bpf = ev.scenario.n_blades
    dva_att = ev.attenuation[DVA]
    dva = _effective(ev, DVA, limit)
    t1 = _effective(ev, TABLE1_NDVA, limit)
    best = best_seed(ev, "equal")
    ga = _effective(ev, best, limit) if best else []
    count = ev.over_seeds("equal", lambda d: len(_effective(ev, d, limit)))
    # The DVA effective at the BPF alone: above the limit there, at most the limit elsewhere.
    only = min([float(dva_att[bpf]) - limit]
               + [limit - float(v) for h, v in dva_att.items() if int(h) != bpf])
    only_bpf = Condition(only, dva == [bpf])
    # An equal-mass NDVA effective wherever the DVA is, at the BPF, and at one more harmonic.
    ga_margin, ga_spread = _on_best(ev, lambda d: _wider(ev, d, dva, limit))
    t1_margin = _wider(ev, TABLE1_NDVA, dva, limit)
    wider = Condition.of(max(t1_margin, ga_margin if math.isfinite(ga_margin) else -math.inf),
                    [max(t1_margin, ga_spread.median)], strict=True)
    return _verdict(c, (
                        f"harmonics above {limit:g} %: DVA {dva}, Table 1 NDVA {t1}, "
                        f"equal-mass GA (best seed) {ga}"), _judged, [only_bpf, wider],
                    (
                        "An NDVA counts as effective over a wider range only if it keeps every "
                        "harmonic the DVA is effective at, the BPF among them, and adds one. "
                        "Where the primary's resonance sits on a harmonic, the DVA also detunes "
                        "that resonance, so it is not effective at its tuned frequency only."),
                    spread=count.triple(".0f", " harmonics"))


def _c3(ev: Evidence, c: Claim) -> Verdict:
    low = _low(ev)
    limit = c.thresholds["effective"]

    def worst(table: pd.DataFrame, design: str) -> float:
        return max(abs(float(table.loc[h, design])) for h in low)

    dva, t1 = worst(ev.attenuation, DVA), worst(ev.attenuation, TABLE1_NDVA)
    ga, spread = _on_best(ev, lambda d: worst(ev.attenuation, d))
    rec = max(worst(ev.record_attenuation, DVA), worst(ev.record_attenuation, TABLE1_NDVA))
    conditions = [Condition.of(limit - dva, strict=True), Condition.of(limit - t1, strict=True),
             Condition.of(limit - ga, [limit - spread.median], strict=True)]
    return _verdict(c, (
                        f"largest |attenuation| at {', '.join(map(str, low))}/rev: DVA "
                        f"{dva:.1f} %, Table 1 NDVA {t1:.1f} %, equal-mass GA "
                        f"{_ga_text(ga, spread, unit=' %')}; in the paper's whole-record "
                        f"measurement {rec:.1f} %"), _judged, conditions,
                    (
                        "Far below the absorber's and the primary's resonances an absorber of a "
                        "few per cent of the mass changes the response little. Measured the "
                        "paper's way, from a record started at rest, the low harmonics are "
                        "swamped by leakage of the start-up transient, which is why the steady "
                        "state judges this conclusion about the absorbers."),
                    spread=spread.triple(unit=" %"))


def _c4(ev: Evidence, c: Claim) -> Verdict:
    t1 = float(ev.attenuation[TABLE1_NDVA].min())
    ga, spread = _on_best(ev, lambda d: float(ev.attenuation[d].min()))
    return Verdict(id=c.id, ours=(
                       f"most amplified harmonic: Table 1 NDVA {t1:.1f} %, equal-mass GA "
                       f"{_ga_text(ga, spread, unit=' %')}"), verdict=Outcome.NOT_CHECKABLE,
                   reason=(
                       "Advice rather than a finding: every absorber amplifies the harmonics just "
                       "above its coupled resonances; the Pareto front of notebook 06 quantifies "
                       "the trade-off instead."), spread=spread.triple(unit=" %"))


#: The judging function of each claim of ``data/claims.toml``.
JUDGES: Mapping[str, Callable[[Evidence, Claim], Verdict]] = MappingProxyType({
    "T1-mu": _t1_mu, "T1-r": _input, "T1-zeta": _input,
    "T1-a1": lambda ev, c: _coefficient_claim(ev, c, "a1", 0),
    "T1-a3": lambda ev, c: _coefficient_claim(ev, c, "a3", 2),
    "T1-a5": lambda ev, c: _coefficient_claim(ev, c, "a5", 4),
    "R-dva-bpf": _dva_bpf, "R-ndva-bpf": _ndva_bpf, "R-ndva-next": _ndva_next,
    "F5": _f5, "F6": _f6, "C1": _c1, "C2": _c2, "C3": _c3, "C4": _c4,
})


def judge(evidence: Evidence, claims: Mapping[str, Claim] | None = None) -> list[Verdict]:
    """The verdict on every claim, from one reading's evidence.

    Parameters
    ----------
    evidence : Evidence
        From :func:`gather_evidence`.
    claims : mapping of str to Claim, optional
        Default :func:`load_claims`.
    """
    claims = load_claims() if claims is None else claims
    return [JUDGES[cid](evidence, claim) for cid, claim in claims.items()]


def claims_table(claims: Mapping[str, Claim] | None = None) -> pd.DataFrame:
    """What each claim measures and when it counts as reproduced, for the reader.

    Parameters
    ----------
    claims : mapping of str to Claim, optional
        Default :func:`load_claims`.
    """
    claims = load_claims() if claims is None else claims
    return pd.DataFrame([{"id": c.id, "claim": c.statement, "paper": c.paper,
                          "metric": c.metric, "criterion": c.criterion,
                          "uncertainty": c.uncertainty}
                         for c in claims.values()]).set_index("id")


def _rounded(x: float) -> float:
    return round(float(x), 3) if math.isfinite(x) else math.nan


def verdict_table(evidence: Evidence, claims: Mapping[str, Claim] | None = None
                  ) -> pd.DataFrame:
    """One row per statement of the paper with our verdict, from one reading's evidence.

    Parameters
    ----------
    evidence : Evidence
        From :func:`gather_evidence`.
    claims : mapping of str to Claim, optional
        Default :func:`load_claims`.

    Returns
    -------
    pandas.DataFrame
        Columns ``id, claim, paper, ours, verdict, margin, uncertainty, unit, reason,
        free_mass, spread``: the verdict as its string, ``margin`` and ``uncertainty``
        rounded to 3 decimals in ``unit`` (NaN where they do not apply).
    """
    claims = load_claims() if claims is None else claims
    rows = []
    for v in judge(evidence, claims):
        c = claims[v.id]
        rows.append({"id": v.id, "claim": c.statement, "paper": c.paper, "ours": v.ours,
                     "verdict": str(v.verdict), "margin": _rounded(v.margin),
                     "uncertainty": _rounded(v.uncertainty),
                     "unit": c.unit if math.isfinite(v.margin) else "",
                     "reason": v.reason, "free_mass": v.free_mass, "spread": v.spread})
    return pd.DataFrame(rows)
