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
from ndva_study.studies.verdicts import PROBABILITY_COLUMNS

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
    p = synth[list(PROBABILITY_COLUMNS.values())].sum(axis=1)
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
