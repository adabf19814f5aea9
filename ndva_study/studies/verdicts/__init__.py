"""The verdict on each statement of the paper: one small function per claim.

What each claim measures and its thresholds are data (``data/claims.toml``,
:func:`load_claims`); the measurements of one reading are gathered once
(:func:`gather_evidence`) into an :class:`Evidence`, and each claim's function turns the
evidence and its :class:`Claim` into a :class:`Verdict`. The verdicts compare the paper
with designs of its equal absorber mass: the BPF-tuned DVA, the Table 1 NDVA and our GA
at ``m2/m1 = 0.055``; the free-mass GA is shown beside them. A number that comes from a
GA is judged on the best design by Eq. (12), the best seed polished
(:mod:`ndva_study.studies.polish`), with its :class:`Spread` over the seeds beside.

Every verdict carries a *margin*, the signed distance of the measured value from the
threshold nearest to deciding it (positive on the passing side, in the claim's unit), and
an *uncertainty*, how far a choice without physics moves the value toward that threshold:
the median seed instead of the best, the paper's whole-record measurement instead of the
steady state, the edge of the GA's box. A verdict whose margin is smaller than its
uncertainty is :attr:`Outcome.UNDECIDED` (:func:`settle`).

A claim about a figure or a percentage is also judged by each measurement alone
(:class:`Measured`, the claim's ``measurements`` in ``data/claims.toml``): the same
function on the evidence as the steady state alone or the paper's whole-record FFT from
rest alone sees it (:func:`measured_by`, :func:`judge_measurements`), the columns
``verdict_steady, margin_steady, ...`` of :func:`verdict_table`.

One module per concept, in the order they build on each other:

* :mod:`~ndva_study.studies.verdicts.outcome` — the five outcomes and :class:`Verdict`;
* :mod:`~ndva_study.studies.verdicts.rules` — conditions, margins, uncertainties and
  "undecided" (:class:`Condition`, :func:`settle`) and the shapes of the claims' rules;
* :mod:`~ndva_study.studies.verdicts.evidence` — the measurements of one reading
  (:func:`gather_evidence`, :class:`Evidence`, :class:`Spread`, :class:`Optimum`);
* :mod:`~ndva_study.studies.verdicts.judges` — one judging function per claim
  (:data:`JUDGES`);
* :mod:`~ndva_study.studies.verdicts.claims` — ``data/claims.toml`` (:class:`Claim`,
  :func:`load_claims`, :func:`claims_table`);
* :mod:`~ndva_study.studies.verdicts.table` — every claim judged, and the verdict table
  (:func:`judge`, :func:`verdict_table`).

Every name below is importable from here, as it was from the single module before.
"""

from ...design.comparison import DVA as DVA  # across_readings takes the design names here
from ...design.comparison import TABLE1_NDVA as TABLE1_NDVA
from .claims import claims_table, load_claims
from .evidence import (
    POLISHED,
    Evidence,
    Optimum,
    Spread,
    best_seed,
    design_name,
    gather_evidence,
    measured_by,
    side_ratios,
)
from .judges import JUDGES
from .outcome import (
    MEASURED,
    PROBABILITY_COLUMNS,
    VERDICTS,
    Claim,
    Measured,
    Outcome,
    Verdict,
    verdict_for,
)
from .rules import Condition, all_or_some, band, close_or_near, passes, settle
from .table import MEASUREMENT_COLUMNS, judge, judge_measurements, verdict_table

__all__ = [
    "JUDGES",
    "MEASURED",
    "MEASUREMENT_COLUMNS",
    "POLISHED",
    "PROBABILITY_COLUMNS",
    "VERDICTS",
    "Claim",
    "Condition",
    "Evidence",
    "Measured",
    "Optimum",
    "Outcome",
    "Spread",
    "Verdict",
    "all_or_some",
    "band",
    "best_seed",
    "claims_table",
    "close_or_near",
    "design_name",
    "gather_evidence",
    "judge",
    "judge_measurements",
    "load_claims",
    "measured_by",
    "passes",
    "settle",
    "side_ratios",
    "verdict_for",
    "verdict_table",
]
