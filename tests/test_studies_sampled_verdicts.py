"""The verdicts over readings sampled from the prior (ndva_study.studies.sampled_verdicts):
the bootstrap against the binomial interval, the split of an unknown and the table against
fractions worked by hand, the reference reading against its saved verdicts and the paper's
percentages measured independently, the checkpoint's resumption, and the committed table's
shape."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ndva_study.errors import DataError
from ndva_study.paths import RESULTS
from ndva_study.studies import sampled_verdicts as S
from ndva_study.studies.ga_ensemble import split_table
from ndva_study.studies.verdicts import PROBABILITY_COLUMNS


def test_the_bootstrap_of_a_certain_fraction_is_that_fraction():
    assert S.bootstrap_interval([True] * 50, 200, seed=1) == (1.0, 1.0)
    assert S.bootstrap_interval([False] * 50, 200, seed=1) == (0.0, 0.0)


def test_the_bootstrap_of_half_is_the_binomial_interval_and_the_same_for_a_seed():
    # n readings, half reproduced: the resampled fraction is Binomial(n, 1/2) / n, whose
    # 95 % interval is 1/2 -+ 1.96 sqrt(1/4 / n) (0.0155 for n = 4000).
    flags = [True, False] * 2000
    lo, hi = S.bootstrap_interval(flags, 4000, seed=5)
    half = 1.96 * math.sqrt(0.25 / 4000)
    assert lo == pytest.approx(0.5 - half, abs=0.002) and hi == pytest.approx(0.5 + half,
                                                                             abs=0.002)
    assert S.bootstrap_interval(flags, 4000, seed=5) == (lo, hi)
    assert S.bootstrap_interval(flags, 4000, seed=6) != (lo, hi)


@pytest.mark.parametrize(("args", "match"), [(([], 10), "no readings"),
                                            (([True], 0), "n_boot = 0"),
                                            (([True], 10, 1, 1.0), "level = 1.0")])
def test_the_bootstrap_refuses_bad_input(args, match):
    with pytest.raises(DataError, match=match):
        S.bootstrap_interval(*args)


def test_the_split_of_an_unknown_is_the_spread_of_its_bins_worked_by_hand():
    flags = pd.Series([True] * 3 + [False] * 7 + [True] * 8 + [False] * 2)
    by_text = pd.Series(["a"] * 10 + ["b"] * 10)
    assert S.unknown_split(by_text, flags, min_count=5) == pytest.approx(
        (0.5, "a: 0.300", "b: 0.800"))
    # a bin below min_count does not count: one bin left, nothing to compare
    assert S.unknown_split(pd.Series(["a"] * 19 + ["b"]), flags, min_count=5) == (0.0, "", "")
    # a continuous unknown in quartiles: 0..19, the flags above, 5 readings a bin
    spread, lo, hi = S.unknown_split(pd.Series(np.arange(20.0)), flags, min_count=5)
    assert spread == pytest.approx(1.0 - 0.0)     # bins 3/5, 0/5, 5/5, 3/5
    assert lo.endswith(": 0.000") and hi.endswith(": 1.000")


def test_the_sampled_probabilities_are_the_fractions_worked_by_hand():
    outcomes = pd.DataFrame({
        "X|steady": ["reproduced", "reproduced", "partly", "not reproduced"],
        "X|record": ["undecided", "not checkable", "not checkable", "reproduced"],
    }, index=list("pqrs"))
    values = pd.DataFrame({"u": ["a", "a", "b", "b"], "v": [1, 2, 1, 2]}, index=list("pqrs"))
    t = S.sampled_table(values, outcomes, n_drawn=6, n_boot=500, seed=2, min_count=1,
                        statements={"X": "claim X"})
    assert list(t.columns) == list(S.SAMPLED_COLUMNS)
    assert t.claim.tolist() == ["X", "X"] and t.measurement.tolist() == ["steady", "record"]
    assert (t.n_drawn == 6).all() and (t.n_accepted == 4).all()
    assert (t.statement == "claim X").all()
    cols = ["p_reproduced", "p_partly", "p_undecided", "p_not_reproduced", "p_not_checkable"]
    assert t.loc[0, cols].to_numpy(float) == pytest.approx([0.5, 0.25, 0, 0.25, 0])
    assert t.loc[1, cols].to_numpy(float) == pytest.approx([0.25, 0, 0.25, 0, 0.5])
    # u splits X|steady into P = 1 (a) and 0 (b); v into 1/2 and 1/2
    assert (t.loc[0, "driver"], t.loc[0, "driver_spread"]) == ("u", 1.0)
    assert (t.loc[0, "driver_low"], t.loc[0, "driver_high"]) == ("b: 0.000", "a: 1.000")
    # X|record is reproduced only in s (u = b, v = 2): both split it by 1/2; the first wins
    assert (t.loc[1, "driver"], t.loc[1, "driver_spread"]) == ("u", 0.5)
    for _, row in t.iterrows():
        assert 0 <= row.p_reproduced_low <= row.p_reproduced <= row.p_reproduced_high <= 1
    with pytest.raises(DataError, match=r"X\|steady has the outcome 'maybe'"):
        S.sampled_table(values, outcomes.replace("partly", "maybe"), 6, statements={})
    with pytest.raises(DataError, match="different rows"):
        S.sampled_table(values.iloc[:3], outcomes, 6, statements={})


@pytest.fixture(scope="module")
def reference_evidence():
    from ndva_study.readings import reading_scenario
    return S.sampled_evidence(reading_scenario("reference"))


def test_the_reference_reading_gets_its_saved_verdicts_on_the_claims_without_ga(
        reference_evidence):
    from ndva_study.studies.verdicts import judge, load_claims
    claims = load_claims()
    saved = pd.read_csv(RESULTS / "readings.csv")
    saved = saved[saved.reading == "reference"].set_index("claim")
    verdicts = judge(reference_evidence[S.Judged.BOTH],
                     {cid: claims[cid] for cid in S.SAMPLED_CLAIMS})
    assert [v.id for v in verdicts] == list(S.SAMPLED_CLAIMS)
    for v in verdicts:
        row = saved.loc[v.id]
        assert str(v.verdict) == row.verdict, v.id
        for got, want in ((v.margin, row.margin), (v.uncertainty, row.uncertainty)):
            assert (math.isnan(got) and math.isnan(want)) or round(got, 3) == want, v.id


def test_each_measurement_judges_on_its_own_values(reference_evidence):
    from ndva_study.readings import reading_scenario
    from ndva_study.studies.replication import paper_measures
    s = reading_scenario("reference")
    paper = paper_measures(s)    # the paper's three percentages, measured independently
    rec = reference_evidence[S.Judged.RECORD].measures
    assert rec["dva_exact"] == pytest.approx(paper["dva_bpf"], rel=1e-12)
    assert rec["record_ndva_bpf"] == pytest.approx(paper["ndva_bpf"], rel=1e-12)
    assert rec["record_ndva_neighbour"] == pytest.approx(paper["ndva_neighbour"], rel=1e-12)
    steady = reference_evidence[S.Judged.STEADY]
    assert steady.measures["record_dva_bpf"] == steady.measures["dva_exact"]
    assert steady.measures["record_ndva_bpf"] == float(
        steady.attenuation.loc[s.system.n_blades, "Table 1 NDVA"])
    # the record sees the start-up transient at 1-2/rev (22 % in readings.csv), the steady
    # state does not: C3 passes in the steady state only
    out = S.judge_sampled(s)
    assert (out["C3|steady"], out["C3|record"], out["C3|both"]) == (
        "reproduced", "not reproduced", "reproduced")
    assert list(out) == [f"{c}|{m.value}" for c, ms in S.SAMPLED_CLAIMS.items() for m in ms]


def test_a_sampled_run_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    from ndva_study.studies.prior import load_prior
    prior = load_prior()
    ck = tmp_path / "samples.csv"
    first = S.sampled_verdict_probability(prior, 3, seed=4, n_boot=50, checkpoint=ck,
                                          every=1, progress=False)
    t = first.table
    assert len(t) == sum(len(m) for m in S.SAMPLED_CLAIMS.values())
    assert (t.n_accepted == 3).all() and (t.n_drawn == len(first.sample.draws)).all()
    probs = t[list(PROBABILITY_COLUMNS.values())].sum(axis=1)
    assert probs.to_numpy() == pytest.approx(1.0)
    assert len(pd.read_csv(ck)) == 3
    # a rerun judges nothing again: every reading is in the checkpoint
    monkeypatch.setattr(S, "judge_sampled", lambda *a, **k: pytest.fail("judged again"))
    again = S.sampled_verdict_probability(prior, 3, seed=4, n_boot=50, checkpoint=ck,
                                          progress=False)
    pd.testing.assert_frame_equal(again.table, t)
    # another seed does not take the checkpoint's readings for its own
    with pytest.raises(pytest.fail.Exception, match="judged again"):
        S.sampled_verdict_probability(prior, 3, seed=5, n_boot=50, checkpoint=ck,
                                      progress=False)


def test_readings_judged_in_worker_processes_give_the_same_outcomes(tmp_path):
    from ndva_study.studies.prior import load_prior
    prior = load_prior()
    one = S.sampled_verdict_probability(prior, 3, seed=4, n_boot=50, progress=False)
    two = S.sampled_verdict_probability(prior, 3, seed=4, n_boot=50, progress=False,
                                        workers=2, checkpoint=tmp_path / "ck.csv")
    pd.testing.assert_frame_equal(two.outcomes, one.outcomes)
    pd.testing.assert_frame_equal(two.table, one.table)
    assert len(pd.read_csv(tmp_path / "ck.csv")) == 3
    with pytest.raises(ValueError, match="workers: expected a positive whole number, got 0"):
        S.sampled_verdict_probability(prior, 3, seed=4, progress=False, workers=0)


def test_the_committed_sampled_table_covers_2000_readings():
    t = pd.read_csv(S.VERDICT_PROBABILITY, keep_default_na=False)
    assert list(t.columns) == list(S.SAMPLED_COLUMNS)
    t, _ = split_table(t)   # the GA claims' rows after them are ga_ensemble's
    assert [(c, m) for c, m in zip(t.claim, t.measurement, strict=True)] == [
        (c, m.value) for c, ms in S.SAMPLED_CLAIMS.items() for m in ms]
    assert (t.n_accepted == 2000).all() and (t.n_drawn >= 2000).all()
    p = t[list(PROBABILITY_COLUMNS.values())].astype(float)
    assert p.sum(axis=1).to_numpy() == pytest.approx(1.0, abs=5e-6)
    assert (t.p_reproduced_low.astype(float) <= t.p_reproduced + 1e-9).all()
    assert (t.p_reproduced <= t.p_reproduced_high.astype(float) + 1e-9).all()


def test_the_summary_frame_is_the_table_in_percent():
    t = pd.DataFrame([{"claim": "C3", "measurement": "both", "p_reproduced": 0.125,
                       "p_reproduced_low": 0.05, "p_reproduced_high": 0.2, "p_partly": 0.25,
                       "p_undecided": 0.125, "p_not_reproduced": 0.5, "p_not_checkable": 0.0,
                       "driver": "zeta1", "driver_spread": 0.3, "driver_low": "a: 0.1",
                       "driver_high": "b: 0.4"}])
    f = S.summary_frame(t)
    row = f.iloc[0]
    assert (row["reproduced %"], row["partly %"], row["not reproduced %"]) == (12.5, 25.0, 50.0)
    assert row["95 % interval"] == "5.0–20.0"
    assert row["driver"] == "zeta1 (30 points: a: 0.1 .. b: 0.4)"
    assert "not checkable %" not in f.columns
    assert S.summary_frame(t, not_checkable=True)["not checkable %"].iloc[0] == 0.0
    assert S.summary_frame(t.assign(driver=""))["driver"].iloc[0] == "none"
