"""One reading's saved result (ndva_study.studies.reading_result): the tables across readings
on hand-built results, and the errors that name what is missing."""

from __future__ import annotations

import dataclasses
import math

import pandas as pd
import pytest

from ndva_study.errors import DataError
from ndva_study.studies import reading_result as R
from ndva_study.studies import verdicts


def _result(name, verdict_of):
    v = pd.DataFrame([{"id": cid, "claim": f"claim {cid}", "paper": "yes", "ours": f"{name} {cid}",
                       "verdict": verdict, "margin": -0.5 if verdict == "undecided" else 3.0,
                       "uncertainty": 1.25, "unit": "points", "reason": "r", "free_mass": "",
                       "spread": "1 / 2 / 3", "verdict_steady": "partly", "margin_steady": 0.75,
                       "uncertainty_steady": math.nan, "verdict_record": "reproduced",
                       "margin_record": 2.5, "uncertainty_record": 0.5}
                      for cid, verdict in verdict_of.items()])
    return R.ReadingResult(name=name, statement=f"statement of {name}", scenario={},
                           designs=pd.DataFrame(), verdicts=v, accelerations=pd.DataFrame(),
                           signature={}, ga={}, settings={})


@pytest.fixture
def hand_results():
    return {"reference": _result("reference", {"C1": "reproduced", "C2": "partly",
                                               "C3": "not checkable"}),
            "b": _result("b", {"C1": "reproduced", "C2": "partly", "C3": "reproduced"}),
            "c": _result("c", {"C1": "reproduced", "C2": "not reproduced", "C3": "undecided"})}


def test_verdict_matrix_and_robustness_on_a_hand_built_matrix(hand_results):
    m = R.verdict_matrix(hand_results)
    assert list(m.columns) == ["reference", "b", "c"] and list(m.index) == ["C1", "C2", "C3"]
    assert m.loc["C3", "b"] == "reproduced" and m.loc["C2", "c"] == "not reproduced"
    rob = R.robustness(m)
    assert rob.index.name == "claim" and list(rob.index) == ["C1", "C2", "C3"]
    assert list(rob.robust) == [True, False, False]
    assert list(rob.verdict) == ["reproduced", "partly", "not checkable"]
    assert list(rob.hinges_on) == ["", "c: not reproduced", "b: reproduced; c: undecided"]
    assert rob.loc["C1", "counts"] == "reproduced 3"
    assert rob.loc["C2", "counts"] == "partly 2, not reproduced 1"
    # Another reference column: the others are compared with it.
    rob_b = R.robustness(m, reference="b")
    assert rob_b.loc["C3", "hinges_on"] == "reference: not checkable; c: undecided"
    with pytest.raises(DataError, match="no reading 'zzz'"):
        R.robustness(m, reference="zzz")
    with pytest.raises(DataError, match="no reading 'reference'"):
        R.robustness(m[["b", "c"]])


def test_readings_table_is_one_row_per_claim_and_reading(hand_results):
    t = R.readings_table(hand_results)
    assert list(t.columns) == ["claim", "reading", "statement", "paper", "ours", "verdict",
                               "margin", "uncertainty", "unit", "spread", "free_mass",
                               "verdict_steady", "margin_steady", "uncertainty_steady",
                               "verdict_record", "margin_record", "uncertainty_record"]
    assert len(t) == 9
    row = t[(t.claim == "C3") & (t.reading == "c")].iloc[0]
    assert (row.verdict, row.ours, row.statement) == ("undecided", "c C3", "claim C3")
    assert (row.margin, row.uncertainty, row.unit) == (-0.5, 1.25, "points")
    # Each measurement's own verdict beside; a result saved before them: "" and NaN.
    assert (row.verdict_steady, row.margin_steady) == ("partly", 0.75)
    assert (row.verdict_record, row.margin_record) == ("reproduced", 2.5)
    old = {k: dataclasses.replace(r, verdicts=r.verdicts.drop(
        columns=list(verdicts.MEASUREMENT_COLUMNS))) for k, r in hand_results.items()}
    t = R.readings_table(old)
    assert (t.verdict_steady == "").all() and t.margin_record.isna().all()
    # A result saved before margins existed, or with a NaN margin (a JSON null): NaN.
    old = dict(hand_results)
    old["b"] = dataclasses.replace(old["b"], verdicts=old["b"].verdicts.drop(
        columns=["margin", "uncertainty", "unit"]).assign(margin=None))
    t = R.readings_table(old)
    assert t[t.reading == "b"].margin.isna().all() and (t[t.reading == "b"].unit == "").all()


def test_read_reading_results_names_the_missing_reading_and_make_readings(tmp_path):
    with pytest.raises(DataError, match=r"no result for reading 'reference'.*make readings"):
        R.read_reading_results(tmp_path, ["reference"])


def test_from_dict_names_the_first_missing_field(hand_results):
    d = hand_results["b"].to_dict()
    del d["ga"]
    with pytest.raises(DataError, match="reading result 'b': no 'ga'"):
        R.ReadingResult.from_dict(d)
