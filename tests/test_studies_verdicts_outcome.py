"""The verdict vocabulary (ndva_study.studies.verdicts.outcome): a number's verdict follows
its thresholds, and a Verdict holds one of the five outcomes, from best to worst."""

from __future__ import annotations

import math

import pytest

from ndva_study.studies import verdicts
from ndva_study.studies.verdicts import Outcome


def test_verdicts_follow_their_thresholds():
    assert verdicts.verdict_for(67.1, 66.0) == "reproduced"
    assert verdicts.verdict_for(67.1, 60.0) == "partly"
    assert verdicts.verdict_for(67.1, 52.0) == "not reproduced"
    assert verdicts.verdict_for(67.1, float("nan")) == "not checkable"
    assert verdicts.verdict_for(10.0, 12.0, close=2.0) == "reproduced"     # bounds included
    assert verdicts.verdict_for(10.0, 0.0, close=2.0, near=10.0) == "partly"
    assert verdicts.verdict_for(10.0, 12.5, close=0.5, near=2.0) == "not reproduced"


def test_a_verdict_outside_the_five_is_refused_and_a_string_becomes_an_outcome():
    with pytest.raises(ValueError, match=r"verdict: 'maybe'.*'undecided'"):
        verdicts.Verdict(id="C1", ours="ours", verdict="maybe", reason="why")
    v = verdicts.Verdict(id="C1", ours="ours", verdict="undecided", reason="why")
    assert v.verdict is Outcome.UNDECIDED and math.isnan(v.margin)
    assert [str(o) for o in verdicts.VERDICTS] == [
        "reproduced", "partly", "undecided", "not reproduced", "not checkable"]


def test_each_verdict_has_its_probability_column_from_best_to_worst():
    assert list(verdicts.PROBABILITY_COLUMNS) == list(verdicts.VERDICTS)
    assert list(verdicts.PROBABILITY_COLUMNS.values()) == [
        "p_reproduced", "p_partly", "p_undecided", "p_not_reproduced", "p_not_checkable"]
