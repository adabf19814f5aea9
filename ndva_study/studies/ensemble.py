"""The probability of each claim of the paper over every plausible reading.

Each reading of ``data/readings.toml`` gives every claim a verdict
(:mod:`~ndva_study.studies.across_readings`, saved in ``data/results/readings/``) and
carries a plausibility weight ``w_r >= 0`` with its reason
(:func:`ndva_study.readings.plausibility_weights`). Read as a prior over the readings, the
weights give each verdict ``v`` of a claim the probability::

    P(v) = sum of w_r over the readings r whose verdict is v / sum of w_r     (E1)

(dimensionless, 0 to 1; the five verdicts' probabilities add up to 1). A reading of weight
0 counts for nothing. How much the weights concentrate the evidence is Kish's effective
number of readings ``(sum w_r)^2 / sum w_r^2`` (E2): readings of which several share one
implausible assumption count for fewer than their number.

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
results, without running the GA. With ``--sampled`` it writes the verdicts over readings
drawn from the prior of ``data/prior.toml``
(:func:`ndva_study.studies.sampled_verdicts.sampled_verdict_probability`, Eqs. (E5)–(E7)
there) to ``data/results/verdict_probability.csv``.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path

import pandas as pd

from ..errors import DataError
from ..io import write_text_atomic
from ..paths import READINGS_RESULTS, RESULTS
from .across_readings import ReadingResult, read_reading_results, verdict_matrix
from .prior import PRIOR, load_prior
from .sampled_verdicts import (
    SAMPLED_CHECKPOINT,
    SAMPLED_SEED,
    VERDICT_PROBABILITY,
    sampled_csv,
    sampled_verdict_probability,
)
from .verdicts import PROBABILITY_COLUMNS, VERDICTS, Outcome

__all__ = [
    "CLAIM_PROBABILITY",
    "COLUMNS",
    "WEIGHT_FACTOR",
    "check_weights",
    "drop_one_sensitivity",
    "main",
    "probability_csv",
    "probability_range",
    "verdict_probability",
]

#: How far each plausibility weight may be off, either way (E3): a judgement of how likely
#: a reading is, good to about a factor of 2, keeps a reading whose bare section shakes at
#: several g below one at cockpit levels (their weights differ by ten times or more).
WEIGHT_FACTOR = 2.0
#: Where ``python -m ndva_study.studies.ensemble`` writes :func:`verdict_probability`.
CLAIM_PROBABILITY = RESULTS / "claim_probability.csv"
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
    :func:`~ndva_study.studies.sampled_verdicts.sampled_verdict_probability`'s table to
    ``data/results/verdict_probability.csv`` atomically, keeping a checkpoint in
    ``build/ensemble/`` that a rerun resumes from.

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
    p.add_argument("--workers", type=int, default=1,
                   help="processes judging the sampled readings (--sampled; give each one "
                        "numba thread with NUMBA_NUM_THREADS=1)")
    a = p.parse_args(argv)
    if a.sampled:
        result = sampled_verdict_probability(load_prior(a.prior), a.n, a.seed,
                                             checkpoint=a.checkpoint,
                                             progress=not a.no_progress, workers=a.workers)
        text = sampled_csv(result.table)
        summary = result.summary()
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
