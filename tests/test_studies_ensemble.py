"""The claims' probabilities over the readings (ndva_study.studies.ensemble): against
fractions worked by hand on three synthetic readings, against a brute force over the
weights' ranges, and the committed CSV against the saved results and the weights of
data/readings.toml, read here without the package."""

from __future__ import annotations

import itertools
import math
import re
import tomllib
from fractions import Fraction

import numpy as np
import pandas as pd
import pytest

from ndva_study.errors import DataError
from ndva_study.paths import READINGS, READINGS_RESULTS, RESULTS
from ndva_study.readings import load_readings, plausibility_weights
from ndva_study.studies import ensemble as E
from ndva_study.studies.across_readings import ReadingResult, read_reading_results

RAW = tomllib.loads(READINGS.read_text(encoding="utf-8"))
VERDICTS = ("reproduced", "partly", "undecided", "not reproduced", "not checkable")


def _result(name, verdicts):
    """A reading result that holds only its verdicts (claim id -> verdict)."""
    table = pd.DataFrame({"id": list(verdicts), "claim": [f"claim {c}" for c in verdicts],
                          "verdict": list(verdicts.values())})
    return ReadingResult(name=name, statement=name, scenario={}, designs=pd.DataFrame(),
                         verdicts=table, accelerations=pd.DataFrame(), signature={}, ga={},
                         settings={})


#: Three readings of weights 1, 2 and 5 (sum 8) and their verdicts on three claims.
SYNTH = {
    "a": _result("a", {"X": "reproduced", "Y": "undecided", "Z": "not checkable"}),
    "b": _result("b", {"X": "partly", "Y": "reproduced", "Z": "not checkable"}),
    "c": _result("c", {"X": "not reproduced", "Y": "reproduced", "Z": "not checkable"}),
}
WEIGHTS = {"a": 1.0, "b": 2.0, "c": 5.0}


@pytest.fixture(scope="module")
def synth():
    return E.verdict_probability(SYNTH, WEIGHTS)


def test_the_probabilities_are_the_weighted_fractions_worked_by_hand(synth):
    assert list(synth.index) == ["X", "Y", "Z"] and list(synth.columns) == list(E.COLUMNS)
    want = {"X": (1 / 8, 2 / 8, 0, 5 / 8, 0), "Y": (7 / 8, 0, 1 / 8, 0, 0), "Z": (0, 0, 0, 0, 1)}
    cols = ["p_reproduced", "p_partly", "p_undecided", "p_not_reproduced", "p_not_checkable"]
    for claim, p in want.items():
        assert synth.loc[claim, cols].to_numpy(float) == pytest.approx(p, abs=1e-15)
    assert synth.loc["X", "statement"] == "claim X"
    assert (synth.n_readings == 3).all()
    assert synth.n_effective.to_numpy() == pytest.approx([64 / 30] * 3)   # 8^2 / (1+4+25)


def test_the_range_is_every_weight_off_by_a_factor_2_at_once(synth):
    # X: A = 1 (a), B = 7: [1 / (1 + 4*7), 4 / (4 + 7)]; Y: A = 7, B = 1: [7/11, 28/29].
    assert synth.loc["X", ["p_reproduced_low", "p_reproduced_high"]].to_numpy(float) == \
        pytest.approx([1 / 29, 4 / 11])
    assert synth.loc["Y", ["p_reproduced_low", "p_reproduced_high"]].to_numpy(float) == \
        pytest.approx([7 / 11, 28 / 29])
    assert synth.loc["Z", ["p_reproduced_low", "p_reproduced_high"]].tolist() == [0.0, 0.0]


def test_dropping_a_reading_moves_p_reproduced_as_worked_by_hand(synth):
    s = E.drop_one_sensitivity(SYNTH, WEIGHTS)
    # X without a: 0/7, without b: 1/6, without c: 1/3, all against 1/8.
    assert s.loc["X"].to_numpy(float) == pytest.approx([-1 / 8, 1 / 24, 5 / 24])
    # Y without a: 7/7, without b: 5/6, without c: 2/3, all against 7/8.
    assert s.loc["Y"].to_numpy(float) == pytest.approx([1 / 8, -1 / 24, -5 / 24])
    assert s.loc["Z"].tolist() == [0.0, 0.0, 0.0]
    assert synth.loc["X", "driver"] == "c" and synth.loc["X", "driver_shift"] == \
        pytest.approx(5 / 24)
    assert synth.loc["Y", "driver"] == "c" and synth.loc["Y", "driver_shift"] == \
        pytest.approx(-5 / 24)
    assert synth.loc["Z", "driver"] == "" and synth.loc["Z", "driver_shift"] == 0.0


def test_a_reading_of_weight_0_counts_for_nothing():
    t = E.verdict_probability(SYNTH, {"a": 1.0, "b": 2.0, "c": 0.0})
    assert t.loc["X", ["p_reproduced", "p_partly", "p_not_reproduced"]].to_numpy(float) == \
        pytest.approx([1 / 3, 2 / 3, 0.0])
    assert t.loc["X", "n_readings"] == 3 and t.loc["X", "n_effective"] == pytest.approx(9 / 5)
    s = E.drop_one_sensitivity(SYNTH, {"a": 1.0, "b": 0.0, "c": 0.0})
    assert np.isnan(s.loc["X", "a"]) and s.loc["X", ["b", "c"]].tolist() == [0.0, 0.0]


def test_the_probabilities_of_a_claim_add_up_to_1(synth):
    p = synth[list(E.PROBABILITY_COLUMNS.values())].sum(axis=1)
    assert p.to_numpy() == pytest.approx(1.0, abs=1e-15)


@pytest.mark.parametrize("seed", range(5))
def test_the_range_is_the_brute_force_extreme_over_the_weights_box(seed):
    rng = np.random.default_rng(seed)
    n = 5
    holds = [bool(v) for v in rng.integers(0, 2, n)]
    holds[0], holds[1] = True, False
    w = rng.uniform(0.01, 1.0, n)
    f = 1.5 + seed
    lo, hi = E.probability_range(holds, list(w), f)
    h = np.array(holds, float)
    corners = [float(np.dot(h, c) / c.sum()) for c in
               (w * np.array(s) for s in itertools.product((1 / f, f), repeat=n))]
    assert min(corners) == pytest.approx(lo, rel=1e-12)
    assert max(corners) == pytest.approx(hi, rel=1e-12)
    inner = w * np.exp(rng.uniform(-math.log(f), math.log(f), (2000, n)))
    frac = inner @ h / inner.sum(axis=1)
    assert lo - 1e-12 <= frac.min() and frac.max() <= hi + 1e-12
    assert E.probability_range(holds, list(w), 1.0) == pytest.approx(
        (float(np.dot(h, w) / w.sum()),) * 2)


# -- bad input -----------------------------------------------------------------------------


@pytest.mark.parametrize(("weights", "match"), [
    ({"a": 1.0, "b": -2.0, "c": 5.0}, r"weight of the reading 'b' = -2.0; expected a finite "
                                      "number >= 0"),
    ({"a": 1.0, "b": math.nan, "c": 5.0}, r"weight of the reading 'b' = nan; expected"),
    ({"a": 1.0, "b": math.inf, "c": 5.0}, r"weight of the reading 'b' = inf; expected"),
    ({"a": True, "b": 2.0, "c": 5.0}, r"weight of the reading 'a' = True; expected"),
    ({"a": "1", "b": 2.0, "c": 5.0}, r"weight of the reading 'a' = '1'; expected"),
    ({"a": 1.0, "b": 2.0}, r"no weight for the reading 'c'; expected one for every reading "
                           r"with a result \(\['a', 'b', 'c'\]\)"),
    ({**WEIGHTS, "d": 1.0}, r"a weight for the reading 'd', which has no result"),
    ({"a": 0, "b": 0.0, "c": 0.0}, r"every weight is 0 \(\['a', 'b', 'c'\]\); expected at least "
                                   "one reading with a positive weight"),
])
def test_bad_weights_are_refused_naming_the_reading_and_the_value(weights, match):
    with pytest.raises(DataError, match=match):
        E.verdict_probability(SYNTH, weights)
    with pytest.raises(DataError, match=match):
        E.drop_one_sensitivity(SYNTH, weights)


@pytest.mark.parametrize("factor", [0.5, -1.0, math.nan, True])
def test_a_weight_factor_below_1_is_refused(factor):
    with pytest.raises(DataError, match=r"factor = .*; expected a finite number >= 1"):
        E.verdict_probability(SYNTH, WEIGHTS, factor=factor)


def test_an_unknown_or_missing_verdict_is_refused_naming_the_reading_and_claim():
    odd = {**SYNTH, "c": _result("c", {"X": "maybe", "Y": "reproduced", "Z": "not checkable"})}
    with pytest.raises(DataError, match=r"reading 'c', claim 'X': verdict 'maybe'; expected "
                                        "one of"):
        E.verdict_probability(odd, WEIGHTS)
    short = {**SYNTH, "c": _result("c", {"X": "reproduced", "Y": "reproduced"})}
    with pytest.raises(DataError, match=r"reading 'c', claim 'Z': verdict nan"):
        E.verdict_probability(short, WEIGHTS)
    with pytest.raises(DataError, match="no reading results"):
        E.verdict_probability({}, {})


def test_probability_range_refuses_mismatched_or_zero_weights():
    with pytest.raises(DataError, match="2 flags for 3 weights"):
        E.probability_range([True, False], [1.0, 1.0, 1.0])
    with pytest.raises(DataError, match="the weights add up to 0"):
        E.probability_range([True, False], [0.0, 0.0])


# -- the committed table ------------------------------------------------------------------


@pytest.fixture(scope="module")
def committed():
    defined = load_readings()
    return E.verdict_probability(read_reading_results(READINGS_RESULTS, defined),
                                 plausibility_weights(defined))


def test_the_committed_csv_is_what_the_saved_results_and_weights_give(committed):
    assert E.CLAIM_PROBABILITY == RESULTS / "claim_probability.csv"
    assert E.CLAIM_PROBABILITY.read_text(encoding="utf-8") == E.probability_csv(committed)
    assert E.main(["--check"]) == 0


def test_main_writes_the_csv_and_check_finds_a_stale_one(tmp_path, capsys):
    out = tmp_path / "p.csv"
    assert E.main(["--out", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == E.CLAIM_PROBABILITY.read_text(encoding="utf-8")
    assert "reproduced %" in capsys.readouterr().out
    out.write_text("stale\n", encoding="utf-8")
    assert E.main(["--out", str(out), "--check"]) == 1
    assert "out of date" in capsys.readouterr().err


def test_the_committed_probabilities_are_the_fractions_of_readings_csv():
    # Independently of the package: the long table of notebook 07 and the weights of
    # data/readings.toml, as exact fractions.
    long = pd.read_csv(RESULTS / "readings.csv")
    w = {name: Fraction(str(rec["weight"])) for name, rec in RAW.items()}
    table = pd.read_csv(E.CLAIM_PROBABILITY).set_index("claim")
    assert list(table.index) == list(dict.fromkeys(long.claim))
    total = sum(w.values())
    for claim, rows in long.groupby("claim", sort=False):
        assert set(rows.reading) == set(w)
        for v in VERDICTS:
            p = sum((w[r] for r in rows.reading[rows.verdict == v]), Fraction(0)) / total
            assert table.loc[claim, "p_" + v.replace(" ", "_")] == pytest.approx(
                float(p), abs=5e-7)
        assert table.loc[claim, "n_readings"] == len(rows)


def test_every_weight_reason_quotes_the_saved_bare_section_level():
    results = read_reading_results(READINGS_RESULTS, RAW)
    for name, rec in RAW.items():
        m = re.search(r"(\d+(?:\.(\d+))?) g at (\d+)/rev", rec["weight_reason"])
        assert m, f"{name}: its weight_reason quotes no 'x g at n/rev'"
        sig = results[name].signature
        decimals = len(m.group(2) or "")
        assert float(m.group(1)) == round(sig["bare_peak_g"], decimals), name
        assert int(m.group(3)) == sig["bare_peak_per_rev"], name


# -- readings sampled from the prior (E5)-(E7) ---------------------------------------------

def test_the_bootstrap_of_a_certain_fraction_is_that_fraction():
    assert E.bootstrap_interval([True] * 50, 200, seed=1) == (1.0, 1.0)
    assert E.bootstrap_interval([False] * 50, 200, seed=1) == (0.0, 0.0)


def test_the_bootstrap_of_half_is_the_binomial_interval_and_the_same_for_a_seed():
    # n readings, half reproduced: the resampled fraction is Binomial(n, 1/2) / n, whose
    # 95 % interval is 1/2 -+ 1.96 sqrt(1/4 / n) (0.0155 for n = 4000).
    flags = [True, False] * 2000
    lo, hi = E.bootstrap_interval(flags, 4000, seed=5)
    half = 1.96 * math.sqrt(0.25 / 4000)
    assert lo == pytest.approx(0.5 - half, abs=0.002) and hi == pytest.approx(0.5 + half,
                                                                             abs=0.002)
    assert E.bootstrap_interval(flags, 4000, seed=5) == (lo, hi)
    assert E.bootstrap_interval(flags, 4000, seed=6) != (lo, hi)


@pytest.mark.parametrize(("args", "match"), [(([], 10), "no readings"),
                                            (([True], 0), "n_boot = 0"),
                                            (([True], 10, 1, 1.0), "level = 1.0")])
def test_the_bootstrap_refuses_bad_input(args, match):
    with pytest.raises(DataError, match=match):
        E.bootstrap_interval(*args)


def test_the_split_of_an_unknown_is_the_spread_of_its_bins_worked_by_hand():
    flags = pd.Series([True] * 3 + [False] * 7 + [True] * 8 + [False] * 2)
    by_text = pd.Series(["a"] * 10 + ["b"] * 10)
    assert E.unknown_split(by_text, flags, min_count=5) == pytest.approx(
        (0.5, "a: 0.300", "b: 0.800"))
    # a bin below min_count does not count: one bin left, nothing to compare
    assert E.unknown_split(pd.Series(["a"] * 19 + ["b"]), flags, min_count=5) == (0.0, "", "")
    # a continuous unknown in quartiles: 0..19, the flags above, 5 readings a bin
    spread, lo, hi = E.unknown_split(pd.Series(np.arange(20.0)), flags, min_count=5)
    assert spread == pytest.approx(1.0 - 0.0)     # bins 3/5, 0/5, 5/5, 3/5
    assert lo.endswith(": 0.000") and hi.endswith(": 1.000")


def test_the_sampled_probabilities_are_the_fractions_worked_by_hand():
    outcomes = pd.DataFrame({
        "X|steady": ["reproduced", "reproduced", "partly", "not reproduced"],
        "X|record": ["undecided", "not checkable", "not checkable", "reproduced"],
    }, index=list("pqrs"))
    values = pd.DataFrame({"u": ["a", "a", "b", "b"], "v": [1, 2, 1, 2]}, index=list("pqrs"))
    t = E.sampled_table(values, outcomes, n_drawn=6, n_boot=500, seed=2, min_count=1,
                        statements={"X": "claim X"})
    assert list(t.columns) == list(E.SAMPLED_COLUMNS)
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
        E.sampled_table(values, outcomes.replace("partly", "maybe"), 6, statements={})
    with pytest.raises(DataError, match="different rows"):
        E.sampled_table(values.iloc[:3], outcomes, 6, statements={})


@pytest.fixture(scope="module")
def reference_evidence():
    from ndva_study.readings import reading_scenario
    return E.sampled_evidence(reading_scenario("reference"))


def test_the_reference_reading_gets_its_saved_verdicts_on_the_claims_without_ga(
        reference_evidence):
    from ndva_study.studies.verdicts import judge, load_claims
    claims = load_claims()
    saved = pd.read_csv(RESULTS / "readings.csv")
    saved = saved[saved.reading == "reference"].set_index("claim")
    verdicts = judge(reference_evidence[E.Judged.BOTH],
                     {cid: claims[cid] for cid in E.SAMPLED_CLAIMS})
    assert [v.id for v in verdicts] == list(E.SAMPLED_CLAIMS)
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
    rec = reference_evidence[E.Judged.RECORD].measures
    assert rec["dva_exact"] == pytest.approx(paper["dva_bpf"], rel=1e-12)
    assert rec["record_ndva_bpf"] == pytest.approx(paper["ndva_bpf"], rel=1e-12)
    assert rec["record_ndva_neighbour"] == pytest.approx(paper["ndva_neighbour"], rel=1e-12)
    steady = reference_evidence[E.Judged.STEADY]
    assert steady.measures["record_dva_bpf"] == steady.measures["dva_exact"]
    assert steady.measures["record_ndva_bpf"] == float(
        steady.attenuation.loc[s.n_blades, "Table 1 NDVA"])
    # the record sees the start-up transient at 1-2/rev (22 % in readings.csv), the steady
    # state does not: C3 passes in the steady state only
    out = E.judge_sampled(s)
    assert (out["C3|steady"], out["C3|record"], out["C3|both"]) == (
        "reproduced", "not reproduced", "reproduced")
    assert list(out) == [f"{c}|{m.value}" for c, ms in E.SAMPLED_CLAIMS.items() for m in ms]


def test_a_sampled_run_resumes_from_its_checkpoint(tmp_path, monkeypatch):
    from ndva_study.studies.prior import load_prior
    prior = load_prior()
    ck = tmp_path / "samples.csv"
    first = E.sampled_verdict_probability(prior, 3, seed=4, n_boot=50, checkpoint=ck,
                                          every=1, progress=False)
    t = first.table
    assert len(t) == sum(len(m) for m in E.SAMPLED_CLAIMS.values())
    assert (t.n_accepted == 3).all() and (t.n_drawn == len(first.sample.draws)).all()
    probs = t[list(E.PROBABILITY_COLUMNS.values())].sum(axis=1)
    assert probs.to_numpy() == pytest.approx(1.0)
    assert len(pd.read_csv(ck)) == 3
    # a rerun judges nothing again: every reading is in the checkpoint
    monkeypatch.setattr(E, "judge_sampled", lambda *a, **k: pytest.fail("judged again"))
    again = E.sampled_verdict_probability(prior, 3, seed=4, n_boot=50, checkpoint=ck,
                                          progress=False)
    pd.testing.assert_frame_equal(again.table, t)
    # another seed does not take the checkpoint's readings for its own
    with pytest.raises(pytest.fail.Exception, match="judged again"):
        E.sampled_verdict_probability(prior, 3, seed=5, n_boot=50, checkpoint=ck,
                                      progress=False)


def test_the_committed_sampled_table_covers_2000_readings():
    t = pd.read_csv(E.VERDICT_PROBABILITY, keep_default_na=False)
    assert list(t.columns) == list(E.SAMPLED_COLUMNS)
    assert [(c, m) for c, m in zip(t.claim, t.measurement, strict=True)] == [
        (c, m.value) for c, ms in E.SAMPLED_CLAIMS.items() for m in ms]
    assert (t.n_accepted == 2000).all() and (t.n_drawn >= 2000).all()
    p = t[list(E.PROBABILITY_COLUMNS.values())].astype(float)
    assert p.sum(axis=1).to_numpy() == pytest.approx(1.0, abs=5e-6)
    assert (t.p_reproduced_low.astype(float) <= t.p_reproduced + 1e-9).all()
    assert (t.p_reproduced <= t.p_reproduced_high.astype(float) + 1e-9).all()
