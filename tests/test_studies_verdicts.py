"""Verdicts (ndva_study.studies.verdicts) follow their stated thresholds."""

from __future__ import annotations

from ndva_study.studies import verdicts


def test_verdicts_follow_their_thresholds():
    assert verdicts.verdict_for(67.1, 66.0) == "reproduced"
    assert verdicts.verdict_for(67.1, 60.0) == "partly"
    assert verdicts.verdict_for(67.1, 52.0) == "not reproduced"
    assert verdicts.verdict_for(67.1, float("nan")) == "not checkable"
