"""The verdicts of one reading: every claim judged on its evidence, and their table.

:func:`judge` applies each claim's judging function
(:data:`~ndva_study.studies.verdicts.judges.JUDGES`) to one reading's
:class:`~ndva_study.studies.verdicts.evidence.Evidence`; :func:`judge_measurements`
applies the same functions to the evidence as each measurement alone sees it
(:func:`~ndva_study.studies.verdicts.evidence.measured_by`), for the measurements each
claim lists; :func:`verdict_table` puts both in the table that notebooks 05 and 07 show
and ``data/results`` keeps.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import pandas as pd

from .claims import load_claims
from .evidence import Evidence, measured_by
from .judges import JUDGES
from .outcome import MEASURED, Claim, Measured, Verdict

__all__ = ["MEASUREMENT_COLUMNS", "judge", "judge_measurements", "verdict_table"]

#: The columns of :func:`verdict_table` that hold each measurement's own verdict, in order:
#: ``verdict_steady, margin_steady, uncertainty_steady, verdict_record, ...``.
MEASUREMENT_COLUMNS: tuple[str, ...] = tuple(
    f"{k}_{m.value}" for m in MEASURED for k in ("verdict", "margin", "uncertainty"))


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


def judge_measurements(evidence: Evidence, claims: Mapping[str, Claim] | None = None
                       ) -> dict[str, dict[Measured, Verdict]]:
    """Per claim, its verdict by each measurement it lists, that measurement alone.

    The claim's own judging function and thresholds on
    :func:`~ndva_study.studies.verdicts.evidence.measured_by` of the evidence: the same
    rule, on the steady state alone or on the paper's whole-record measurement alone.

    Parameters
    ----------
    evidence : Evidence
        From :func:`gather_evidence` (every design recorded).
    claims : mapping of str to Claim, optional
        Default :func:`load_claims`.

    Returns
    -------
    dict of str to dict of Measured to Verdict
        By claim id, in file order, the claim's :attr:`Claim.measurements` (none for a
        claim that lists none).
    """
    claims = load_claims() if claims is None else claims
    seen = {m: measured_by(evidence, m) for m in MEASURED
            if any(m in c.measurements for c in claims.values())}
    return {cid: {m: JUDGES[cid](seen[m], c) for m in c.measurements}
            for cid, c in claims.items()}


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
        free_mass, spread``, then :data:`MEASUREMENT_COLUMNS`: the verdict as its string,
        ``margin`` and ``uncertainty`` rounded to 3 decimals in ``unit`` (NaN where they
        do not apply); per measurement (:func:`judge_measurements`) its own verdict,
        margin and uncertainty, the same way, and ``""`` and NaN for a measurement the
        claim does not list (``data/claims.toml`` says why).
    """
    claims = load_claims() if claims is None else claims
    by = judge_measurements(evidence, claims)
    rows = []
    for v in judge(evidence, claims):
        c = claims[v.id]
        row = {"id": v.id, "claim": c.statement, "paper": c.paper, "ours": v.ours,
               "verdict": str(v.verdict), "margin": _rounded(v.margin),
               "uncertainty": _rounded(v.uncertainty),
               "unit": c.unit if math.isfinite(v.margin) else "",
               "reason": v.reason, "free_mass": v.free_mass, "spread": v.spread}
        for m in MEASURED:
            w = by[v.id].get(m)
            row[f"verdict_{m.value}"] = "" if w is None else str(w.verdict)
            row[f"margin_{m.value}"] = math.nan if w is None else _rounded(w.margin)
            row[f"uncertainty_{m.value}"] = math.nan if w is None else _rounded(w.uncertainty)
        rows.append(row)
    return pd.DataFrame(rows)
