"""The verdict table (ndva_study.studies.verdicts.table): one row per claim of
data/claims.toml in file order, its verdict a plain string, its margin and uncertainty
rounded in the claim's unit, and beside them the verdict of each measurement alone."""

from __future__ import annotations

import math

import pytest
from verdicts_evidence import DVA, T1, col, evidence, seed

from ndva_study.studies import verdicts


@pytest.fixture(scope="module")
def claims():
    return verdicts.load_claims()


def test_verdict_table_has_one_row_per_claim_in_file_order(ref, claims):
    seeds = [seed("equal", 0), seed("equal", 1), seed("free", 0, m2=0.08 * ref.system.m1)]
    ev = evidence(ref, {T1: col({3: 20.0, 4: 55.0, 5: 15.0}), DVA: col({4: 60.0})}, seeds,
                   measures={"dva_exact": 66.0, "record_dva_bpf": 66.5,
                             "record_ndva_bpf": 55.0})
    table = verdicts.verdict_table(ev, claims)
    assert list(table.columns) == ["id", "claim", "paper", "ours", "verdict", "margin",
                                   "uncertainty", "unit", "reason", "free_mass", "spread",
                                   "verdict_steady", "margin_steady", "uncertainty_steady",
                                   "verdict_record", "margin_record", "uncertainty_record"]
    assert tuple(table.columns[-6:]) == verdicts.MEASUREMENT_COLUMNS
    assert list(table.id) == list(claims)
    assert list(table.claim) == [c.statement for c in claims.values()]
    assert list(table.paper) == [c.paper for c in claims.values()]
    assert set(table.verdict) <= set(verdicts.VERDICTS)
    assert all(type(v) is str for v in table.verdict)       # plain strings in files
    got = table.set_index("id")
    assert got.verdict["R-dva-bpf"] == "reproduced" and got.verdict["R-ndva-bpf"] == "reproduced"
    assert got.verdict["C2"] == "reproduced" and got.verdict["T1-r"] == "not checkable"
    # R-dva-bpf: 66.0 is 1.1 points off, 0.9 inside the 2; the record 0.6 off moves away.
    assert (got.margin["R-dva-bpf"], got.uncertainty["R-dva-bpf"]) == (0.9, 0.0)
    assert got.unit["R-dva-bpf"] == "points"
    assert math.isnan(got.margin["T1-r"]) and got.unit["T1-r"] == ""


def _rows(table):
    return table.set_index("id")


def test_each_measurement_alone_by_the_claims_own_rule(ref, claims):
    # R-dva-bpf: the steady state 59 % is 8.1 points off 67.1 (partly, 1.9 inside the 10),
    # the record 69 % 1.9 off (reproduced, 0.1 inside the 2). Together the record can
    # flip the steady state's "partly": undecided, 6.1 points from the 2 against 6.2.
    ev = evidence(ref, {DVA: col({4: 59.0})}, [seed("equal", 0), seed("equal", 1)],
                  measures={"dva_exact": 59.0, "record_dva_bpf": 69.0},
                  record={DVA: col({4: 69.0})})
    got = _rows(verdicts.verdict_table(ev, claims))
    r = got.loc["R-dva-bpf"]
    assert (r.verdict, r.margin, r.uncertainty) == ("undecided", -6.1, 6.2)
    assert (r.verdict_steady, r.margin_steady) == ("partly", 1.9)
    assert (r.verdict_record, r.margin_record) == ("reproduced", 0.1)
    # Neither measurement alone has another value to be moved by: no uncertainty.
    assert math.isnan(r.uncertainty_steady) and math.isnan(r.uncertainty_record)


def test_the_record_judges_the_ga_design_by_its_own_record(ref, claims):
    # C3 at 1 and 2/rev (4 blades): all quiet in the steady state (reproduced, 10 inside
    # the 10 % limit); in the record the DVA and the Table 1 NDVA stay inside, but the
    # best GA seed reads -25 % at 1/rev: partly, 15 points past the limit, and the median
    # of the two seeds' records (-25 and -3 -> -14) would be 4 past it: 11 points closer.
    seeds = [seed("equal", 0), seed("equal", 1)]
    rec = {DVA: col({1: 4.0}), T1: col({2: -6.0}), "equal seed0": col({1: -25.0}),
           "equal seed1": col({2: -3.0})}
    ev = evidence(ref, {}, seeds, record=rec)
    r = _rows(verdicts.verdict_table(ev, claims)).loc["C3"]
    assert (r.verdict, r.margin) == ("reproduced", 10.0)
    assert (r.verdict_steady, r.margin_steady) == ("reproduced", 10.0)
    assert (r.verdict_record, r.margin_record, r.uncertainty_record) == ("partly", -15.0, 11.0)


def test_a_measurement_a_claim_does_not_list_is_an_empty_cell(ref, claims):
    ev = evidence(ref, {}, [seed("equal", 0)], measures={"peak_ratio": 1.2})
    got = _rows(verdicts.verdict_table(ev, claims))
    for cid, c in claims.items():
        for m in verdicts.MEASURED:
            listed = m in c.measurements
            assert (got.loc[cid, f"verdict_{m.value}"] != "") == listed, (cid, m)
            if not listed:
                assert math.isnan(got.loc[cid, f"margin_{m.value}"]), (cid, m)
    # F5 is the record itself: its record verdict is the study's (1.2 is 0.2 off 1,
    # 0.05 past the 15 %).
    f5 = got.loc["F5"]
    assert f5.verdict == f5.verdict_record == "not reproduced"
    assert f5.margin == f5.margin_record == -0.05 and f5.verdict_steady == ""
    # The combined verdicts are those of judge, measurement by measurement unchanged.
    assert list(got.verdict) == [str(v.verdict) for v in verdicts.judge(ev, claims)]
    by = verdicts.judge_measurements(ev, claims)
    assert list(by) == list(claims) and by["T1-r"] == {}
    assert set(by["C1"]) == {verdicts.Measured.STEADY, verdicts.Measured.RECORD}
