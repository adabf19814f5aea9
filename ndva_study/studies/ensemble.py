"""The probability of each claim of the paper over every plausible reading.

Each reading of ``data/readings.toml`` gives every claim a verdict
(:mod:`~ndva_study.studies.across_readings`, saved in ``data/results/readings/``) and
carries a plausibility weight ``w_r >= 0`` with its reason
(:func:`ndva_study.readings.plausibility_weights`). Read as a prior over the readings, the
weights give each verdict ``v`` of a claim the probability::

    P(v) = sum of w_r over the readings r whose verdict is v / sum of w_r     (E1)

(dimensionless, 0 to 1; the five verdicts' probabilities add up to 1). A reading of weight
0 counts for nothing. How much the weights concentrate the evidence is Kish's effective
number of readings ``(sum w_r)^2 / sum w_r^2`` (E2): eleven readings of which five share one
implausible assumption count for fewer than eleven.

*Uncertainty: the weights are guesses.* Each is taken as good to a factor of
:data:`WEIGHT_FACTOR` (``f = 2``) either way. Over every set of weights ``w'_r`` in
``[w_r / f, f w_r]``, all varied at once, P(reproduced) stays within::

    [A / (A + f^2 B),  f^2 A / (f^2 A + B)]                                    (E3)

with ``A`` the weight of the readings that reproduce the claim and ``B`` that of the
others: (E1) rises with every weight in ``A`` and falls with every weight in ``B``, so its
extremes put each weight at an end of its range (:func:`probability_range`). This is the
worst case, not a confidence interval: no reading is dropped, and P(reproduced) stays 0
or 1, whatever the weights, when no reading or every reading of positive weight
reproduces the claim.

*Sensitivity: which reading carries a claim.* The change of P(reproduced) when one
reading is left out and the others are renormalised::

    dP_r = P_without r(reproduced) - P(reproduced)                             (E4)

(:func:`drop_one_sensitivity`); the reading with the largest ``|dP_r|`` is the claim's
*driver*.

``python -m ndva_study.studies.ensemble`` (``make ensemble``) writes the table of
:func:`verdict_probability` to ``data/results/claim_probability.csv`` from the saved
results, without running the GA.

*Sampled readings.* Eleven readings are eleven points of a space of readings; the prior
of ``data/prior.toml`` (:mod:`~ndva_study.studies.prior`) spans it. In each plausible
reading drawn from it, :func:`sampled_verdict_probability` judges the claims that need no
GA (:data:`SAMPLED_CLAIMS`) by the study's own rules
(:data:`ndva_study.studies.verdicts.JUDGES`), on the DVA and the Table 1 NDVA, by each
measurement (:class:`Judged`): the steady state alone, the paper's whole-record FFT from
rest alone, and both as the study judges them (the steady state, undecided where the
record's value would flip it). Over the ``n`` accepted readings, each of equal weight::

    P(v) = (readings whose verdict is v) / n                                   (E5)

with a percentile bootstrap interval of P(reproduced) (E6, :func:`bootstrap_interval`:
the readings resampled with replacement, seeded), and the unknown that drives it: per
unknown, the readings split into bins of its value (each choice, or quartiles), and the
spread ``max - min`` of P(reproduced) over the bins (E7, :func:`unknown_split`); the
unknown of the largest spread is the claim's driver. ``python -m
ndva_study.studies.ensemble --sampled`` writes ``data/results/verdict_probability.csv``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import math
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import Enum
from pathlib import Path
from types import MappingProxyType

import numpy as np
import pandas as pd

from ..design.comparison import DVA, TABLE1_NDVA, compare_designs
from ..errors import DataError
from ..io import write_text_atomic
from ..paper import table1_absorber
from ..paths import BUILD, READINGS_RESULTS, RESULTS
from ..scenario import Scenario
from ..spectrum import amplitude_spectrum, attenuation_ratio
from .across_readings import ReadingResult, read_reading_results, verdict_matrix
from .prior import PRIOR, UNKNOWNS, Prior, ReadingSample, load_prior, sample_readings
from .replication import dva_bpf_attenuation_exact, neighbour_indices, paper_records
from .verdicts import VERDICTS, Evidence, Outcome, judge, load_claims, side_ratios

__all__ = [
    "CLAIM_PROBABILITY",
    "COLUMNS",
    "MIN_BIN",
    "PROBABILITY_COLUMNS",
    "SAMPLED_CHECKPOINT",
    "SAMPLED_CLAIMS",
    "SAMPLED_COLUMNS",
    "SAMPLED_SEED",
    "STAND_IN",
    "VERDICT_PROBABILITY",
    "WEIGHT_FACTOR",
    "Judged",
    "SampledVerdicts",
    "bootstrap_interval",
    "check_weights",
    "drop_one_sensitivity",
    "judge_sampled",
    "main",
    "probability_csv",
    "probability_range",
    "sampled_csv",
    "sampled_evidence",
    "sampled_table",
    "sampled_verdict_probability",
    "unknown_split",
    "verdict_probability",
]

#: How far each plausibility weight may be off, either way (E3): a judgement of how likely
#: a reading is, good to about a factor of 2, keeps a reading whose bare section shakes at
#: several g below one at cockpit levels (their weights differ by ten times or more).
WEIGHT_FACTOR = 2.0
#: Where ``python -m ndva_study.studies.ensemble`` writes :func:`verdict_probability`.
CLAIM_PROBABILITY = RESULTS / "claim_probability.csv"
#: The column of each verdict's probability (E1).
PROBABILITY_COLUMNS: Mapping[Outcome, str] = {
    v: "p_" + v.value.replace(" ", "_") for v in VERDICTS}
#: The columns of :func:`verdict_probability`, in order (the claim is the index).
COLUMNS = ("statement", "n_readings", "n_effective", *PROBABILITY_COLUMNS.values(),
           "p_reproduced_low", "p_reproduced_high", "driver", "driver_shift")


def check_weights(weights: Mapping[str, float], readings: Sequence[str]) -> dict[str, float]:
    """The plausibility weights of exactly ``readings``, checked, in their order.

    Parameters
    ----------
    weights : mapping of str to float
        Weight (-, ≥ 0, relative) by reading name.
    readings : sequence of str
        The readings that have results.

    Returns
    -------
    dict of str to float
        By reading, in the order of ``readings``.

    Raises
    ------
    DataError
        Naming the reading and its value for a weight that is not a finite number ≥ 0, a
        reading without a weight, a weight of a reading without a result, or weights that
        are all 0.
    """
    missing = [r for r in readings if r not in weights]
    if missing:
        raise DataError(f"no weight for the reading {missing[0]!r}; expected one for every "
                        f"reading with a result ({list(readings)})")
    extra = [r for r in weights if r not in readings]
    if extra:
        raise DataError(f"a weight for the reading {extra[0]!r}, which has no result; "
                        f"expected weights of {list(readings)} only")
    out = {}
    for r in readings:
        w = weights[r]
        if (isinstance(w, bool) or not isinstance(w, (int, float)) or not math.isfinite(w)
                or w < 0):
            raise DataError(f"weight of the reading {r!r} = {w!r}; expected a finite number "
                            ">= 0")
        out[r] = float(w)
    if not any(out.values()):
        raise DataError(f"every weight is 0 ({list(readings)}); expected at least one "
                        "reading with a positive weight")
    return out


def _factor(factor: float) -> float:
    if (isinstance(factor, bool) or not isinstance(factor, (int, float))
            or not math.isfinite(factor) or factor < 1):
        raise DataError(f"factor = {factor!r}; expected a finite number >= 1 (how far each "
                        "weight may be off, either way)")
    return float(factor)


def probability_range(holds: Sequence[bool], weights: Sequence[float],
                      factor: float = WEIGHT_FACTOR) -> tuple[float, float]:
    """The range of a weighted fraction when every weight is off by up to ``factor`` (E3).

    Parameters
    ----------
    holds : sequence of bool
        Per reading, whether it counts for the fraction (the claim reproduced).
    weights : sequence of float
        Per reading, its weight (-, ≥ 0), not all 0.
    factor : float
        Each weight may be anywhere from ``w / factor`` to ``w * factor`` (≥ 1).

    Returns
    -------
    (float, float)
        The lowest and highest fraction (-, 0 to 1) over all such weights at once.

    Raises
    ------
    DataError
        For a ``factor`` below 1, lengths that differ, or weights that add up to 0.
    """
    f2 = _factor(factor) ** 2
    if len(holds) != len(weights):
        raise DataError(f"probability_range: {len(holds)} flags for {len(weights)} weights; "
                        "expected one flag per weight")
    a = math.fsum(w for h, w in zip(holds, weights, strict=True) if h)
    b = math.fsum(w for h, w in zip(holds, weights, strict=True) if not h)
    if a + b <= 0:
        raise DataError("probability_range: the weights add up to 0; expected a positive sum")
    return a / (a + f2 * b), f2 * a / (f2 * a + b)


def _matrix(results: Mapping[str, ReadingResult]) -> pd.DataFrame:
    """The verdict matrix of ``results``, every entry a known verdict."""
    if not results:
        raise DataError("no reading results; expected at least one (make readings)")
    m = verdict_matrix(results)
    known = {v.value for v in VERDICTS}
    for claim, row in m.iterrows():
        for reading, v in row.items():
            if v not in known:
                raise DataError(f"reading {reading!r}, claim {claim!r}: verdict {v!r}; "
                                f"expected one of {sorted(known)} (every reading judges "
                                "every claim: rerun `make readings`)")
    return m


def _fraction(row: pd.Series, weights: Mapping[str, float], verdict: Outcome,
              leave_out: str | None = None) -> float:
    """(E1) for one claim's verdicts ``row``, optionally without one reading."""
    names = [r for r in row.index if r != leave_out]
    total = math.fsum(weights[r] for r in names)
    if total <= 0:
        return math.nan
    return math.fsum(weights[r] for r in names if row[r] == verdict) / total


def drop_one_sensitivity(results: Mapping[str, ReadingResult], weights: Mapping[str, float]
                         ) -> pd.DataFrame:
    """How much each claim's P(reproduced) moves when one reading is left out (E4).

    Parameters
    ----------
    results : mapping of str to ReadingResult
        By reading name (:func:`~ndva_study.studies.across_readings.read_reading_results`).
    weights : mapping of str to float
        Plausibility weight (-, ≥ 0) of every reading of ``results``.

    Returns
    -------
    pandas.DataFrame
        Index the claims, one column per reading: ``P_without(reproduced) -
        P(reproduced)`` (-, from -1 to 1); NaN where the reading is the only one with a
        positive weight.

    Raises
    ------
    DataError
        For bad weights (:func:`check_weights`) or a reading without a verdict on a claim.
    """
    m = _matrix(results)
    w = check_weights(weights, list(m.columns))
    rep = Outcome.REPRODUCED
    out = {}
    for claim, row in m.iterrows():
        p = _fraction(row, w, rep)
        out[claim] = {r: _fraction(row, w, rep, leave_out=r) - p for r in m.columns}
    return pd.DataFrame.from_dict(out, orient="index").rename_axis("claim")


def verdict_probability(results: Mapping[str, ReadingResult], weights: Mapping[str, float],
                        factor: float = WEIGHT_FACTOR) -> pd.DataFrame:
    """Per claim, the probability of each verdict over the readings, weighted by plausibility.

    Parameters
    ----------
    results : mapping of str to ReadingResult
        By reading name (:func:`~ndva_study.studies.across_readings.read_reading_results`).
    weights : mapping of str to float
        Plausibility weight (-, ≥ 0, relative) of every reading of ``results``
        (:func:`ndva_study.readings.plausibility_weights`).
    factor : float
        How far each weight may be off, either way, for the range of P(reproduced) (E3).

    Returns
    -------
    pandas.DataFrame
        Index ``claim`` (the ids, in the claims' order), columns :data:`COLUMNS`:
        ``statement``; ``n_readings`` (readings judging it) and ``n_effective`` (E2);
        ``p_reproduced``, ``p_partly``, ``p_undecided``, ``p_not_reproduced`` and
        ``p_not_checkable`` (E1, -, adding up to 1); ``p_reproduced_low`` and
        ``p_reproduced_high`` (E3, -); ``driver``, the reading whose leaving out moves
        P(reproduced) most, and ``driver_shift``, that move (E4, -, signed; ``""`` and 0
        when no reading moves it).

    Raises
    ------
    DataError
        For bad weights (:func:`check_weights`), a ``factor`` below 1, or a reading
        without a known verdict on a claim.
    """
    factor = _factor(factor)
    m = _matrix(results)
    w = check_weights(weights, list(m.columns))
    sens = drop_one_sensitivity(results, w)
    statements: dict[str, str] = {}
    for r in results.values():
        for cid, text in zip(r.verdicts["id"], r.verdicts["claim"], strict=True):
            statements.setdefault(cid, str(text))
    ws = list(w.values())
    n_eff = math.fsum(ws) ** 2 / math.fsum(v * v for v in ws)
    rows = {}
    for claim, row in m.iterrows():
        rec: dict[str, object] = {"statement": statements.get(claim, ""),
                                  "n_readings": int(row.size), "n_effective": n_eff}
        rec.update({col: _fraction(row, w, v) for v, col in PROBABILITY_COLUMNS.items()})
        holds = [row[r] == Outcome.REPRODUCED for r in m.columns]
        rec["p_reproduced_low"], rec["p_reproduced_high"] = probability_range(
            holds, [w[r] for r in m.columns], factor)
        shifts = sens.loc[claim].dropna()
        big = shifts.abs()
        if big.empty or big.max() == 0:
            rec["driver"], rec["driver_shift"] = "", 0.0
        else:
            top = str(big.idxmax())
            rec["driver"], rec["driver_shift"] = top, float(shifts[top])
        rows[claim] = rec
    return pd.DataFrame.from_dict(rows, orient="index")[list(COLUMNS)].rename_axis("claim")


def probability_csv(table: pd.DataFrame) -> str:
    """The text of ``data/results/claim_probability.csv`` for a :func:`verdict_probability`.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`verdict_probability`.

    Returns
    -------
    str
        CSV with the claim first; probabilities to six decimals, so that the last bit of
        a sum, which may differ between CPUs, does not change the file.
    """
    return table.reset_index().to_csv(index=False, float_format="%.6f", lineterminator="\n")


# -- sampled readings (E5)-(E7) ----------------------------------------------------------


class Judged(Enum):
    """The measurement a sampled reading's claim is judged on.

    ``STEADY`` the periodic steady state alone; ``RECORD`` the paper's whole-record FFT
    from rest alone; ``BOTH`` as the study judges it (``data/results/readings.csv``): the
    steady state, with the record's value as the uncertainty that can make it undecided.
    """

    STEADY = "steady"
    RECORD = "record"
    BOTH = "both"


#: The claims that need no GA, and the measurements each is judged by: F5 and F6 are
#: about the paper's record from rest (Figs. 5 and 6), which has no steady-state form.
SAMPLED_CLAIMS: Mapping[str, tuple[Judged, ...]] = MappingProxyType({
    "R-dva-bpf": (Judged.BOTH, Judged.STEADY, Judged.RECORD),
    "R-ndva-bpf": (Judged.BOTH, Judged.STEADY, Judged.RECORD),
    "R-ndva-next": (Judged.BOTH, Judged.STEADY, Judged.RECORD),
    "F5": (Judged.RECORD,),
    "F6": (Judged.RECORD,),
    "C3": (Judged.BOTH, Judged.STEADY, Judged.RECORD),
})
#: The name under which the Table 1 NDVA stands in a sampled reading's evidence for the
#: equal-mass GA, which is not run: R-ndva-next's and C3's rules then test their GA
#: condition on the Table 1 NDVA, which repeats its own (close_or_near and all_or_some
#: decide as on the DVA and the Table 1 NDVA alone; without a stand-in the missing GA
#: would fail C3 in every reading).
STAND_IN = "equal Table 1 NDVA"
#: The seed of ``make ensemble``'s sampled readings (issue 19).
SAMPLED_SEED = 19
#: Where ``python -m ndva_study.studies.ensemble --sampled`` writes its table.
VERDICT_PROBABILITY = RESULTS / "verdict_probability.csv"
#: Where a sampled run keeps its finished readings, to resume after an interruption.
SAMPLED_CHECKPOINT = BUILD / "ensemble" / "verdict_probability_samples.csv"
#: The columns of :func:`sampled_table`, in order.
SAMPLED_COLUMNS = ("claim", "measurement", "statement", "n_drawn", "n_accepted",
                   *PROBABILITY_COLUMNS.values(), "p_reproduced_low", "p_reproduced_high",
                   "driver", "driver_spread", "driver_low", "driver_high")
#: Fewest readings a bin of an unknown needs to count in its split (E7).
MIN_BIN = 10


def sampled_evidence(scenario: Scenario) -> dict[Judged, Evidence]:
    """What the claims of :data:`SAMPLED_CLAIMS` are judged on in one reading, per measurement.

    The measurements of :func:`ndva_study.studies.verdicts.gather_evidence` for the DVA and
    the Table 1 NDVA (the steady state through
    :func:`~ndva_study.design.comparison.compare_designs`, the records from rest through
    :func:`~ndva_study.studies.replication.paper_records`, both batched), without the GA
    and the force scan (which only the verdicts' prose reads). For ``STEADY`` the
    record's values are replaced by the steady state's, for ``RECORD`` the steady state's
    by the record's, so that neither carries the other as its uncertainty; ``BOTH`` keeps
    them as the study does.

    Parameters
    ----------
    scenario : Scenario
        The reading.

    Returns
    -------
    dict of Judged to Evidence
        With the Table 1 NDVA also under :data:`STAND_IN`, as the equal-mass design.
    """
    s = scenario
    t1 = table1_absorber(s)
    comp = compare_designs(s, {DVA: [s.m2, s.k2, 0.0, 0.0],
                               TABLE1_NDVA: [t1.m2, t1.a1, t1.a3, t1.a5]})
    att = comp.attenuation.drop(columns=["F0"]).set_index("harmonic")
    amps = comp.amplitudes.drop(columns=["F0"]).set_index("harmonic")
    r = paper_records(s, t1, s.t_end)
    # The bins of the paper's measurement, as replication.paper_measures reads them.
    freq, spec_dva = amplitude_spectrum(r.x_dva[:-1], s.dt)
    _, spec_t1 = amplitude_spectrum(r.x_ndva[:-1], s.dt)
    _, spec_none = amplitude_spectrum(r.x_none[:-1], s.dt)
    k = np.rint(s.f / freq[1]).astype(np.int64)
    rec = pd.DataFrame({DVA: attenuation_ratio(spec_dva[k], spec_none[k]),
                        TABLE1_NDVA: attenuation_ratio(spec_t1[k], spec_none[k])},
                       index=att.index)
    if not r.ok:   # a diverged record is zero after its failure: nothing to measure
        rec[:] = math.nan
    designs = comp.summary.assign(variant="")
    stand_in = designs.loc[[TABLE1_NDVA]].assign(variant="equal").rename(
        index={TABLE1_NDVA: STAND_IN})
    designs = pd.concat([designs, stand_in])

    def with_stand_in(table: pd.DataFrame) -> pd.DataFrame:
        return table.assign(**{STAND_IN: table[TABLE1_NDVA]})

    b, near = s.bpf_index, neighbour_indices(s)

    def paper_three(table: pd.DataFrame) -> dict[str, float]:
        return {"dva_bpf": float(table[DVA].iloc[b]),
                "ndva_bpf": float(table[TABLE1_NDVA].iloc[b]),
                "ndva_neighbour": float(max(table[TABLE1_NDVA].iloc[i] for i in near))}

    steady, record = paper_three(att), paper_three(rec)
    steady["dva_bpf"] = dva_bpf_attenuation_exact(s)
    common = {"zeta_for_paper": math.nan, "scan_peak": math.nan, "scan_peak_F": math.nan,
              "peak_ratio": (float(np.max(np.abs(r.x_ndva)) / np.max(np.abs(r.x_dva)))
                             if r.ok else math.nan),
              **side_ratios(s, freq, spec_t1, spec_dva)}

    def evidence(value: pd.DataFrame, value3: dict[str, float], other: pd.DataFrame,
                 other3: dict[str, float]) -> Evidence:
        measures = {**common, "dva_exact": value3["dva_bpf"],
                    **{f"record_{key}": v for key, v in other3.items()}}
        return Evidence(scenario=s, attenuation=with_stand_in(value),
                        record_attenuation=with_stand_in(other),
                        amplitudes=with_stand_in(amps), designs=designs,
                        measures=MappingProxyType(measures), crossings=())

    return {Judged.BOTH: evidence(att, steady, rec, record),
            Judged.STEADY: evidence(att, steady, att, steady),
            Judged.RECORD: evidence(rec, record, rec, record)}


def judge_sampled(scenario: Scenario, claims: Mapping | None = None) -> dict[str, str]:
    """The outcome of every claim of :data:`SAMPLED_CLAIMS` by each of its measurements.

    Parameters
    ----------
    scenario : Scenario
        One reading.
    claims : mapping of str to Claim, optional
        Default :func:`~ndva_study.studies.verdicts.load_claims`.

    Returns
    -------
    dict of str to str
        ``"<claim>|<measurement>"`` (``"C3|steady"``) to the outcome's text, by the study's
        rules (:func:`~ndva_study.studies.verdicts.judge`).
    """
    claims = load_claims() if claims is None else claims
    wanted = {cid: claims[cid] for cid in SAMPLED_CLAIMS}
    out = {}
    for judged, ev in sampled_evidence(scenario).items():
        for v in judge(ev, wanted):
            if judged in SAMPLED_CLAIMS[v.id]:
                out[f"{v.id}|{judged.value}"] = str(v.verdict)
    return {f"{c}|{m.value}": out[f"{c}|{m.value}"] for c, ms in SAMPLED_CLAIMS.items()
            for m in ms}


def bootstrap_interval(flags: Sequence[bool], n_boot: int = 2000, seed: int = SAMPLED_SEED,
                       level: float = 0.95) -> tuple[float, float]:
    """Percentile bootstrap interval of a fraction (E6).

    Parameters
    ----------
    flags : sequence of bool
        Per reading, whether it counts (the claim reproduced); at least one.
    n_boot : int
        Resamples (≥ 1), each of ``len(flags)`` readings drawn with replacement.
    seed : int
        Seed of :func:`numpy.random.default_rng` for the resamples.
    level : float
        Coverage (-, between 0 and 1).

    Returns
    -------
    (float, float)
        The ``(1 - level) / 2`` and ``(1 + level) / 2`` quantiles of the resampled
        fractions (-).

    Raises
    ------
    DataError
        For no flags, ``n_boot`` below 1 or ``level`` outside (0, 1).
    """
    f = np.asarray(flags, dtype=bool)
    if f.size == 0:
        raise DataError("bootstrap_interval: no readings; expected at least one flag")
    if isinstance(n_boot, bool) or not isinstance(n_boot, int) or n_boot < 1:
        raise DataError(f"n_boot = {n_boot!r}; expected a whole number of resamples >= 1")
    if not 0 < level < 1:
        raise DataError(f"level = {level!r}; expected a coverage between 0 and 1")
    rng = np.random.default_rng(seed)
    means = np.empty(n_boot)
    step = max(1, 2_000_000 // f.size)   # resamples per block: bounded memory
    for start in range(0, n_boot, step):
        m = min(step, n_boot - start)
        means[start:start + m] = f[rng.integers(0, f.size, (m, f.size))].mean(axis=1)
    lo, hi = np.quantile(means, [(1 - level) / 2, (1 + level) / 2])
    return float(lo), float(hi)


def unknown_split(values: pd.Series, flags: pd.Series, bins: int = 4,
                  min_count: int = MIN_BIN) -> tuple[float, str, str]:
    """How much a fraction changes across bins of one unknown (E7).

    Parameters
    ----------
    values : pandas.Series
        The unknown's value per reading; text or whole numbers with at most ``bins``
        distinct values are split by value, other numbers into ``bins`` quantile bins.
    flags : pandas.Series
        Per reading (same index), whether it counts (the claim reproduced).
    bins : int
        Quantile bins of a continuous unknown.
    min_count : int
        Fewest readings a bin needs to count.

    Returns
    -------
    (float, str, str)
        The spread ``max - min`` of the fraction over the bins (-; 0 with fewer than two
        bins), and the bins of the lowest and the highest fraction as ``"<bin>: <P>"``.
    """
    v = values
    numeric = pd.api.types.is_numeric_dtype(v)
    if numeric and v.nunique() > bins:
        key = pd.qcut(v, bins, duplicates="drop").astype(str)
    else:
        key = v.astype(str)
    groups = pd.DataFrame({"key": key, "flag": flags.astype(float)}).groupby("key")["flag"]
    p = groups.mean()[groups.size() >= min_count]
    if p.size < 2:
        return 0.0, "", ""
    lo, hi = p.idxmin(), p.idxmax()
    return float(p[hi] - p[lo]), f"{lo}: {p[lo]:.3f}", f"{hi}: {p[hi]:.3f}"


def sampled_table(values: pd.DataFrame, outcomes: pd.DataFrame, n_drawn: int,
                  n_boot: int = 2000, seed: int = SAMPLED_SEED, min_count: int = MIN_BIN,
                  statements: Mapping[str, str] | None = None) -> pd.DataFrame:
    """Per claim and measurement, the probability of each verdict over sampled readings.

    Parameters
    ----------
    values : pandas.DataFrame
        Per accepted reading (rows), the unknowns it was drawn with (the columns split
        for the driver, E7).
    outcomes : pandas.DataFrame
        Same rows; one column ``"<claim>|<measurement>"`` per judged claim, each entry an
        outcome's text.
    n_drawn : int
        Readings drawn, rejected ones included.
    n_boot : int
        Bootstrap resamples (E6).
    seed : int
        The bootstrap's seed.
    min_count : int
        Fewest readings a bin of an unknown needs (E7).
    statements : mapping of str to str, optional
        The claims' statements (default from :func:`~ndva_study.studies.verdicts.load_claims`).

    Returns
    -------
    pandas.DataFrame
        Columns :data:`SAMPLED_COLUMNS`: the claim and measurement, ``n_drawn`` and
        ``n_accepted``, each verdict's probability (E5), the bootstrap interval of
        P(reproduced) (E6), and the driver (the unknown of the largest spread, ``""``
        when none moves it), its spread and its lowest and highest bins (E7).

    Raises
    ------
    DataError
        For no readings, rows that differ between the two tables, or an outcome that is
        not a verdict.
    """
    if outcomes.empty:
        raise DataError("sampled_table: no readings; expected at least one accepted reading")
    if not values.index.equals(outcomes.index):
        raise DataError("sampled_table: the unknowns and the outcomes have different rows; "
                        "expected one row per accepted reading in both")
    known = {v.value for v in VERDICTS}
    if statements is None:
        statements = {cid: c.statement for cid, c in load_claims().items()}
    rows = []
    for col in outcomes.columns:
        bad = sorted(set(outcomes[col]) - known)
        if bad:
            raise DataError(f"sampled_table: {col} has the outcome {bad[0]!r}; expected one "
                            f"of {sorted(known)}")
        claim, _, measurement = col.partition("|")
        o = outcomes[col]
        rec: dict[str, object] = {"claim": claim, "measurement": measurement,
                                  "statement": statements.get(claim, ""),
                                  "n_drawn": int(n_drawn), "n_accepted": int(o.size)}
        rec.update({c: float((o == v.value).mean()) for v, c in PROBABILITY_COLUMNS.items()})
        flags = o == Outcome.REPRODUCED.value
        rec["p_reproduced_low"], rec["p_reproduced_high"] = bootstrap_interval(
            flags.to_numpy(), n_boot, seed)
        best = (0.0, "", "", "")
        for name in values.columns:
            spread, lo, hi = unknown_split(values[name], flags, min_count=min_count)
            if spread > best[0]:
                best = (spread, name, lo, hi)
        rec["driver_spread"], rec["driver"], rec["driver_low"], rec["driver_high"] = best
        rows.append(rec)
    return pd.DataFrame(rows)[list(SAMPLED_COLUMNS)]


@dataclass(frozen=True, eq=False)
class SampledVerdicts:
    """The verdicts over readings sampled from a prior, and their table.

    Attributes
    ----------
    table : pandas.DataFrame
        From :func:`sampled_table`.
    outcomes : pandas.DataFrame
        Per accepted reading (index its name), the unknowns and the outcome of every
        ``"<claim>|<measurement>"``.
    sample : ReadingSample
        The draws, rejected ones included.
    """

    table: pd.DataFrame
    outcomes: pd.DataFrame
    sample: ReadingSample


def _key(prior: Prior, n: int, seed: int) -> str:
    """What a checkpoint must have been made with to be resumed."""
    return hashlib.sha256(repr((prior, n, seed, SAMPLED_CLAIMS)).encode()).hexdigest()


def _resume(path: Path, key: str) -> dict[str, dict[str, str]]:
    meta = path.with_suffix(".json")
    if not (path.is_file() and meta.is_file()):
        return {}
    if json.loads(meta.read_text(encoding="utf-8")).get("key") != key:
        return {}
    done = pd.read_csv(path, index_col="name", dtype=str, keep_default_na=False)
    return {str(k): dict(row) for k, row in done.iterrows()}


def sampled_verdict_probability(prior: Prior, n: int = 2000, seed: int = SAMPLED_SEED, *,
                                n_boot: int = 2000, checkpoint: str | Path | None = None,
                                every: int = 25, progress: bool = True) -> SampledVerdicts:
    """The claims that need no GA, judged in ``n`` plausible readings drawn from ``prior``.

    Parameters
    ----------
    prior : Prior
        From :func:`~ndva_study.studies.prior.load_prior`.
    n : int
        Accepted readings (:func:`~ndva_study.studies.prior.sample_readings`).
    seed : int
        Seed of the draws and of the bootstrap.
    n_boot : int
        Bootstrap resamples (E6).
    checkpoint : str or pathlib.Path, optional
        A CSV where the finished readings' outcomes are kept every ``every`` readings
        (with a ``.json`` beside it naming the prior, ``n`` and ``seed``); a run with the
        same prior, ``n`` and ``seed`` resumes from it. None keeps nothing.
    every : int
        Readings between checkpoints.
    progress : bool
        Show a tqdm bar on stderr.

    Returns
    -------
    SampledVerdicts
    """
    from tqdm import tqdm

    sample = sample_readings(prior, n, seed)
    claims = load_claims()
    path = Path(checkpoint) if checkpoint is not None else None
    key = _key(prior, n, seed)
    done = _resume(path, key) if path is not None else {}
    if path is not None:
        path.parent.mkdir(parents=True, exist_ok=True)
        write_text_atomic(path.with_suffix(".json"), json.dumps({"key": key, "n": n,
                                                                 "seed": seed}) + "\n")

    def save() -> None:
        if path is not None:
            frame = pd.DataFrame.from_dict(done, orient="index").rename_axis("name")
            write_text_atomic(path, frame.to_csv(lineterminator="\n"))

    todo = [s for s in sample.scenarios if s.name not in done]
    for k, s in enumerate(tqdm(todo, desc="sampled readings", unit="reading",
                               disable=not progress, file=sys.stderr, mininterval=5),
                           start=1):
        done[s.name] = judge_sampled(s, claims)
        if k % every == 0:
            save()
    save()
    names = [s.name for s in sample.scenarios]
    outcomes = pd.DataFrame.from_dict({k: done[k] for k in names}, orient="index")
    drawn = sample.draws.set_index("name").loc[names]
    values = drawn[list(UNKNOWNS)]
    table = sampled_table(values, outcomes, len(sample.draws), n_boot, seed,
                          statements={cid: c.statement for cid, c in claims.items()})
    return SampledVerdicts(table, pd.concat([values, outcomes], axis=1).rename_axis("name"),
                           sample)


def sampled_csv(table: pd.DataFrame) -> str:
    """The text of ``data/results/verdict_probability.csv`` for a :func:`sampled_table`.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`sampled_table`.

    Returns
    -------
    str
        CSV, probabilities and spreads to six decimals.
    """
    return table.to_csv(index=False, float_format="%.6f", lineterminator="\n")


def _sampled_short(result: SampledVerdicts) -> str:
    """The printed summary of a sampled run, in %."""
    t = result.table
    out = pd.DataFrame({
        "claim": t.claim, "measurement": t.measurement,
        "reproduced %": (100 * t.p_reproduced).round(1),
        "95 % interval": [f"{100 * lo:.1f}–{100 * hi:.1f}" for lo, hi in
                          zip(t.p_reproduced_low, t.p_reproduced_high, strict=True)],
        "partly %": (100 * t.p_partly).round(1),
        "undecided %": (100 * t.p_undecided).round(1),
        "not reproduced %": (100 * t.p_not_reproduced).round(1),
        "driver": [f"{d} ({100 * s:.0f} points: {lo} .. {hi})" if d else "none"
                   for d, s, lo, hi in zip(t.driver, t.driver_spread, t.driver_low,
                                           t.driver_high, strict=True)]})
    s = result.sample
    head = (f"{len(s.scenarios)} plausible readings of {len(s.draws)} drawn "
            f"(acceptance {100 * s.acceptance_rate:.1f} %; {s.n_rejected} rejected: bare "
            f"section above {s.limit_g:g} g)")
    return head + "\n" + out.to_string(index=False)


def _short(table: pd.DataFrame) -> str:
    """The printed summary: P(reproduced) with its range and driver, in %."""
    pct = {k: (100 * table[k]).round(0).astype(int) for k in
           ("p_reproduced", "p_reproduced_low", "p_reproduced_high", "p_partly",
            "p_undecided", "p_not_reproduced", "p_not_checkable")}
    out = pd.DataFrame({
        "reproduced %": pct["p_reproduced"],
        f"range (weights x/÷ {WEIGHT_FACTOR:g})": [
            f"{lo}–{hi}" for lo, hi in zip(pct["p_reproduced_low"], pct["p_reproduced_high"],
                                           strict=True)],
        "partly %": pct["p_partly"], "undecided %": pct["p_undecided"],
        "not reproduced %": pct["p_not_reproduced"],
        "not checkable %": pct["p_not_checkable"],
        "driver": [f"{d} ({100 * s:+.0f})" if d else "none" for d, s in
                   zip(table["driver"], table["driver_shift"], strict=True)]},
        index=table.index)
    return out.to_string()


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.studies.ensemble [--sampled] [--check]``: the claims' probabilities.

    By default reads the saved results of every reading of ``data/readings.toml`` and
    their weights, writes :func:`verdict_probability` to
    ``data/results/claim_probability.csv`` atomically, and prints P(reproduced) per claim.
    With ``--sampled``, draws ``--n`` plausible readings from ``--prior`` and writes
    :func:`sampled_verdict_probability`'s table to ``data/results/verdict_probability.csv``
    atomically, keeping a checkpoint in ``build/ensemble/`` that a rerun resumes from.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0, or 1 when ``--check`` finds the file out of date.
    """
    from ..readings import load_readings, plausibility_weights

    p = argparse.ArgumentParser(prog="python -m ndva_study.studies.ensemble",
                                description="The probability of each claim over the "
                                            "readings, weighted by their plausibility; "
                                            "with --sampled, over readings drawn from the "
                                            "prior of data/prior.toml.")
    p.add_argument("--results-dir", default=str(READINGS_RESULTS),
                   help="where <reading>.json are")
    p.add_argument("--out", default=None,
                   help=f"the CSV to write (default {CLAIM_PROBABILITY.name}, with --sampled "
                        f"{VERDICT_PROBABILITY.name}, in data/results)")
    p.add_argument("--check", action="store_true",
                   help="write nothing; exit 1 if the CSV is not what the results give")
    p.add_argument("--sampled", action="store_true",
                   help="the claims that need no GA over readings sampled from the prior")
    p.add_argument("--prior", default=str(PRIOR), help="the prior file (--sampled)")
    p.add_argument("--n", type=int, default=2000, help="plausible readings (--sampled)")
    p.add_argument("--seed", type=int, default=SAMPLED_SEED, help="seed (--sampled)")
    p.add_argument("--checkpoint", default=str(SAMPLED_CHECKPOINT),
                   help="where finished readings are kept to resume (--sampled)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    a = p.parse_args(argv)
    if a.sampled:
        result = sampled_verdict_probability(load_prior(a.prior), a.n, a.seed,
                                             checkpoint=a.checkpoint,
                                             progress=not a.no_progress)
        text = sampled_csv(result.table)
        summary = _sampled_short(result)
        out = Path(a.out) if a.out else VERDICT_PROBABILITY
    else:
        defined = load_readings()
        table = verdict_probability(read_reading_results(a.results_dir, defined),
                                    plausibility_weights(defined))
        text = probability_csv(table)
        summary = _short(table)
        out = Path(a.out) if a.out else CLAIM_PROBABILITY
    if a.check:
        ok = out.is_file() and out.read_text(encoding="utf-8") == text
        if not ok:
            print(f"{out}: out of date; run make ensemble", file=sys.stderr)
        return 0 if ok else 1
    write_text_atomic(out, text)
    print(summary)
    print(f"wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
