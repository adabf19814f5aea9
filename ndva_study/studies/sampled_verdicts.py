"""The verdicts of the claims that need no GA over readings sampled from the prior.

The readings of ``data/readings.toml`` (:mod:`~ndva_study.studies.ensemble`) are a few
points of a space of readings; the prior of ``data/prior.toml``
(:mod:`~ndva_study.studies.prior`) spans it. In each plausible reading drawn from it,
:func:`sampled_verdict_probability` judges the claims that need no GA
(:data:`SAMPLED_CLAIMS`) by the study's own rules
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
ndva_study.studies.ensemble --sampled`` (``make ensemble``) writes
``data/results/verdict_probability.csv``.
"""

from __future__ import annotations

import concurrent.futures as cf
import hashlib
import json
import math
import multiprocessing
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
from ..paths import BUILD, RESULTS
from ..scenario import Scenario
from ..spectrum import amplitude_spectrum, attenuation_ratio
from .prior import UNKNOWNS, Prior, ReadingSample, sample_readings
from .replication import dva_bpf_attenuation_exact, neighbour_indices, paper_records
from .verdicts import (
    PROBABILITY_COLUMNS,
    VERDICTS,
    Evidence,
    Outcome,
    judge,
    load_claims,
    side_ratios,
)

__all__ = [
    "MIN_BIN",
    "SAMPLED_CHECKPOINT",
    "SAMPLED_CLAIMS",
    "SAMPLED_COLUMNS",
    "SAMPLED_SEED",
    "STAND_IN",
    "VERDICT_PROBABILITY",
    "Judged",
    "SampledVerdicts",
    "bootstrap_interval",
    "judge_sampled",
    "sampled_csv",
    "sampled_evidence",
    "sampled_table",
    "sampled_verdict_probability",
    "summary_frame",
    "unknown_split",
]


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
    comp = compare_designs(s, {DVA: [s.ndva.m2, s.dva.a1, 0.0, 0.0],
                               TABLE1_NDVA: [t1.m2, t1.a1, t1.a3, t1.a5]})
    att = comp.attenuation.drop(columns=["F0"]).set_index("harmonic")
    amps = comp.amplitudes.drop(columns=["F0"]).set_index("harmonic")
    r = paper_records(s, t1, s.settings.t_end)
    # The bins of the paper's measurement, as replication.paper_measures reads them.
    freq, spec_dva = amplitude_spectrum(r.x_dva[:-1], s.dt)
    _, spec_t1 = amplitude_spectrum(r.x_ndva[:-1], s.dt)
    _, spec_none = amplitude_spectrum(r.x_none[:-1], s.dt)
    k = np.rint(s.system.f / freq[1]).astype(np.int64)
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

    b, near = s.system.bpf_index, neighbour_indices(s)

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


def summary_frame(table: pd.DataFrame, not_checkable: bool = False) -> pd.DataFrame:
    """The printed form of a probability table: each verdict's share (E5) in %, the
    interval of the reproduced share (E6) and the driver (E7), per claim and measurement.

    Parameters
    ----------
    table : pandas.DataFrame
        As :func:`sampled_table` gives it (:data:`SAMPLED_COLUMNS`).
    not_checkable : bool
        Show the "not checkable" share too (the GA claims have one).

    Returns
    -------
    pandas.DataFrame
        One row per row of ``table``.
    """
    t = table
    cols = {"claim": t.claim, "measurement": t.measurement,
            "reproduced %": (100 * t.p_reproduced).round(1),
            "95 % interval": [f"{100 * lo:.1f}–{100 * hi:.1f}" for lo, hi in
                              zip(t.p_reproduced_low, t.p_reproduced_high, strict=True)],
            "partly %": (100 * t.p_partly).round(1),
            "undecided %": (100 * t.p_undecided).round(1),
            "not reproduced %": (100 * t.p_not_reproduced).round(1)}
    if not_checkable:
        cols["not checkable %"] = (100 * t.p_not_checkable).round(1)
    cols["driver"] = [f"{d} ({100 * s:.0f} points: {lo} .. {hi})" if d else "none"
                      for d, s, lo, hi in zip(t.driver, t.driver_spread, t.driver_low,
                                              t.driver_high, strict=True)]
    return pd.DataFrame(cols)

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

    def summary(self) -> str:
        """The printed summary of the run: the acceptance, and per claim and measurement
        each verdict's share (E5, in %), the interval (E6) and the driver (E7).

        Returns
        -------
        str
            A header line on the draws, then the table.
        """
        out = summary_frame(self.table)
        s = self.sample
        head = (f"{len(s.scenarios)} plausible readings of {len(s.draws)} drawn "
                f"(acceptance {100 * s.acceptance_rate:.1f} %; {s.n_rejected} rejected: bare "
                f"section above {s.limit_g:g} g)")
        return head + "\n" + out.to_string(index=False)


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
                                every: int = 25, progress: bool = True,
                                workers: int = 1) -> SampledVerdicts:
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
    workers : int
        Processes that judge the readings (in order, a few at a time each; give each one
        numba thread with ``NUMBA_NUM_THREADS=1``). Each reading is judged alone, so the
        outcomes do not depend on it.

    Returns
    -------
    SampledVerdicts

    Raises
    ------
    ValueError
        If ``workers`` is not a positive whole number.
    """
    from tqdm import tqdm

    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValueError(f"workers: expected a positive whole number, got {workers!r}")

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
    pool = (cf.ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"))
            if workers > 1 and len(todo) > 1 else None)
    try:
        # The workers load the claims themselves (a mapping proxy does not pickle).
        judged = (pool.map(judge_sampled, todo, chunksize=4) if pool is not None
                  else (judge_sampled(s, claims) for s in todo))
        for k, (s, out) in enumerate(tqdm(zip(todo, judged, strict=True), total=len(todo),
                                          desc="sampled readings", unit="reading",
                                          disable=not progress, file=sys.stderr,
                                          mininterval=5), start=1):
            done[s.name] = out
            if k % every == 0:
                save()
    finally:
        if pool is not None:
            pool.shutdown(cancel_futures=True)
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
