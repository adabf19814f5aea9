"""The verdicts of one reading: every claim judged on its evidence, and their table.

:func:`judge` applies each claim's judging function
(:data:`~ndva_study.studies.verdicts.judges.JUDGES`) to one reading's
:class:`~ndva_study.studies.verdicts.evidence.Evidence`; :func:`verdict_table` puts the
verdicts in the table that notebooks 05 and 07 show and ``data/results`` keeps.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import pandas as pd

from .claims import load_claims
from .evidence import Evidence
from .judges import JUDGES
from .outcome import Claim, Verdict

__all__ = ["judge", "verdict_table"]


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
