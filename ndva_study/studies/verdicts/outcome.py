"""The verdict vocabulary: the claim, the five outcomes and the verdict on one claim.

A :class:`Claim` is one statement of the paper as ``data/claims.toml`` holds it (read by
:func:`~ndva_study.studies.verdicts.claims.load_claims`).

An :class:`Outcome` is what a verdict says ("reproduced", "partly", "undecided", "not
reproduced", "not checkable"); :data:`VERDICTS` lists them from best to worst. A
:class:`Verdict` is the study's verdict on one claim in one reading: the outcome, what we
measure, why, and the margin and uncertainty that decide it (in the claim's unit).
"""

from __future__ import annotations

import enum
import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

__all__ = ["MEASURED", "PROBABILITY_COLUMNS", "VERDICTS", "Claim", "Measured", "Outcome",
           "Verdict", "verdict_for"]


class Measured(enum.StrEnum):
    """The measurement a claim is judged by, alone (``data/claims.toml``'s ``measurements``).

    ``STEADY``: the periodic steady state of each design (the exact FRF for the linear
    DVA); ``RECORD``: the paper's own method, the FFT of the whole record of ``x1`` from
    rest over the reading's ``t_end``, on the bins nearest the harmonics. The study's
    combined verdict (:attr:`Verdict.verdict`) is the steady state's, with the record as
    one of the choices its uncertainty is made of; each measurement alone gives the
    columns ``verdict_<measurement>`` and ``margin_<measurement>`` beside it. Its string is
    what files hold, and a valid ``measurement`` of
    :func:`~ndva_study.design.comparison.compare_designs`.
    """

    STEADY = "steady"
    RECORD = "record"


#: The measurements, in the order of the tables' columns.
MEASURED: tuple[Measured, ...] = tuple(Measured)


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
    short : str
        A few words for the claim's row of a figure (``"DVA at the BPF"``).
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
    measurements : tuple of Measured
        The measurements the claim is also judged by alone (its ``verdict_<measurement>``
        columns); empty for a claim that no measurement decides (an input, a GA
        coefficient, advice).
    measurements_reason : str
        Why a measurement of :data:`MEASURED` is not among ``measurements``.
    """

    id: str
    statement: str
    paper: str
    metric: str
    criterion: str
    short: str
    thresholds: Mapping[str, float]
    unit: str = ""
    uncertainty: str = ""
    rationale: str = ""
    measurements: tuple[Measured, ...] = ()
    measurements_reason: str = ""


class Outcome(enum.StrEnum):
    """A verdict's value; its string is what the tables and files hold."""

    REPRODUCED = "reproduced"
    PARTLY = "partly"
    UNDECIDED = "undecided"
    NOT_REPRODUCED = "not reproduced"
    NOT_CHECKABLE = "not checkable"


#: The verdict values, from best to worst, "not checkable" last.
VERDICTS: tuple[Outcome, ...] = tuple(Outcome)
#: The column of each verdict's probability in the tables of probabilities
#: (:mod:`~ndva_study.studies.ensemble`'s (E1), :mod:`~ndva_study.studies.sampled_verdicts`'
#: (E5)): ``p_`` and the verdict, spaces as underscores.
PROBABILITY_COLUMNS: Mapping[Outcome, str] = {
    v: "p_" + v.value.replace(" ", "_") for v in VERDICTS}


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


@dataclass(frozen=True, kw_only=True)
class Verdict:
    """The study's verdict on one claim in one reading.

    Parameters
    ----------
    id : str
        The claim's identifier.
    ours : str
        What we measure, in words and numbers (GA numbers on the best design, with the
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
