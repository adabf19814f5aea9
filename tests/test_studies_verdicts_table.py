"""The verdict table (ndva_study.studies.verdicts.table): one row per claim of
data/claims.toml in file order, its verdict a plain string, its margin and uncertainty
rounded in the claim's unit."""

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
                                   "uncertainty", "unit", "reason", "free_mass", "spread"]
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
