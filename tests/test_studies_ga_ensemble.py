"""The GA claims over sampled readings (issue 19, item 6): the seed rule per task, the join.

The GA itself and the judges have their own tests; here the runs are stand-ins with
chosen Eq. (12) values, so that the seeds the rule asks for, the readings that reach the
cap and the shares of the table are known by hand.
"""

from __future__ import annotations

import io
import json
import math
from types import SimpleNamespace

import pandas as pd
import pytest

from ndva_study.errors import DataError
from ndva_study.paper import TABLE1
from ndva_study.pipeline.sweep_spec import load_sweep
from ndva_study.studies import ga_ensemble as G
from ndva_study.studies.prior import load_prior, sample_readings
from ndva_study.studies.sampled_verdicts import (
    SAMPLED_CLAIMS,
    SAMPLED_COLUMNS,
    VERDICT_PROBABILITY,
    sampled_table,
)
from ndva_study.studies.seed_convergence import TOLERANCE, seed_needed
from ndva_study.studies.verdicts import PROBABILITY_COLUMNS

# Seeds 0-4 best 4.0; seeds 5-9 best 3.99: 1 - 3.99/4 = 0.25 % < 0.5 %, stop at 10.
CONVERGES_AT_10 = [5.0, 4.0, 6.0, 7.0, 8.0, 4.1, 3.99, 5.0, 5.0, 5.0] + [1.0] * 30
# Seeds 5-9 best 3.9 (2.5 % better: go on); seeds 10-19 best 3.89 (0.26 %: stop at 20).
CONVERGES_AT_20 = [5.0, 4.0, 6.0, 7.0, 8.0, 3.9, 5.0, 5.0, 5.0, 5.0,
                   3.89] + [5.0] * 9 + [1.0] * 20
# Every doubling 10 % better: the cap of 20 stops it unconverged.
NEVER = [4.0] * 5 + [3.6] * 5 + [3.24] * 10 + [1.0] * 20


def asked_for(values, seed, **kw):
    """The shared rule (seed_convergence's) at the ensemble's first set and cap."""
    asked = []

    def fitness(k):
        asked.append(k)
        return values[k]

    kw = {"n_start": G.N_START, "cap": G.CAP, **kw}
    return seed_needed(fitness, seed, **kw), asked


def test_seed_needed_stops_where_a_doubling_gains_less_than_half_a_percent():
    assert asked_for(CONVERGES_AT_10, 3) == (True, [])
    assert asked_for(CONVERGES_AT_10, 7) == (True, [0, 1, 2, 3, 4])
    assert asked_for(CONVERGES_AT_10, 12) == (False, list(range(10)))
    assert asked_for(CONVERGES_AT_20, 12) == (True, list(range(10)))
    assert asked_for(CONVERGES_AT_20, 19) == (True, list(range(10)))
    # The cap: seed 20 is never run, whatever the gain.
    assert asked_for(NEVER, 19)[0] is True
    assert asked_for(NEVER, 20) == (False, list(range(20)))
    # With a cap of 40 the same seeds go on.
    assert asked_for(NEVER, 25, cap=40)[0] is True


def test_seed_needed_goes_on_while_no_seed_is_feasible():
    values = [math.inf] * 10 + [1.0] * 10
    assert asked_for(values, 15)[0] is True


def test_the_gain_threshold_is_the_seed_rule_of_item_1():
    # 0.6 % better than 4.0 goes on, 0.4 % stops.
    on = [4.0] * 5 + [4.0 * (1 - 0.006)] * 5 + [1.0] * 10
    off = [4.0] * 5 + [4.0 * (1 - 0.004)] * 5 + [1.0] * 10
    assert TOLERANCE == 0.005
    assert asked_for(on, 10)[0] is True
    assert asked_for(off, 10)[0] is False


@pytest.fixture
def fake(monkeypatch):
    """Three real sampled readings whose GA runs are stand-ins with chosen values (m)."""
    sample = sample_readings(load_prior(), 3, 4)
    values = dict(zip([s.name for s in sample.scenarios],
                      [CONVERGES_AT_10, CONVERGES_AT_20, NEVER], strict=True))
    ran, judged = [], {}

    def saved_or_run(scenario, seed, pop_size=50, n_gen=50, folder=None):
        ran.append((scenario.name, seed))
        run = SimpleNamespace(best_fitness=1e-6 * values[scenario.name][seed],
                              best_feasible=True, seed=seed)
        return run, False

    def judge_reading(scenario, runs, claims=None):
        judged[scenario.name] = [r.seed for r in runs]
        # T1-a1 reproduced where 10 seeds sufficed, C1 partly where the cap was reached.
        out = dict.fromkeys(G.ga_columns(), "not reproduced")
        if len(runs) == 10:
            out["T1-a1|both"] = "reproduced"
        if min(r.best_fitness for r in runs) == pytest.approx(3.24e-6):
            out["C1|both"] = "partly"
        X = (TABLE1["mu"] * scenario.system.m1, TABLE1["a1"], TABLE1["a3"], TABLE1["a5"])
        return out, {"X": X, "fitness": min(r.best_fitness for r in runs)}

    monkeypatch.setattr(G, "ga_readings", lambda n, seed, prior="": sample)
    monkeypatch.setattr(G, "saved_or_run", saved_or_run)
    monkeypatch.setattr(G, "judge_reading", judge_reading)
    return SimpleNamespace(sample=sample, ran=ran, judged=judged, values=values)


def test_the_join_applies_the_rule_and_judges_the_final_seeds(fake, tmp_path):
    r = G.ga_verdicts(3, 4, folder=tmp_path, checkpoint=None, n_boot=200, progress=False)
    names = [s.name for s in fake.sample.scenarios]
    assert list(r.readings.index) == names
    assert list(r.readings["n_seeds"]) == [10, 20, 20]
    assert list(r.readings["converged"]) == [True, True, False]
    assert r.n_capped == 1
    assert [fake.judged[n] for n in names] == [list(range(10)), list(range(20)),
                                              list(range(20))]
    assert list(r.readings["best_eq12_um"]) == pytest.approx([3.99, 3.89, 3.24])
    t = r.table.set_index(["claim", "measurement"])
    assert [f"{c}|{m}" for c, m in t.index] == G.ga_columns()
    assert (t.n_accepted == 3).all() and (t.n_drawn == len(fake.sample.draws)).all()
    assert t.loc[("T1-a1", "both"), "p_reproduced"] == pytest.approx(1 / 3)
    assert t.loc[("C1", "both"), "p_partly"] == pytest.approx(1 / 3)
    assert t.loc[("C1", "steady"), "p_not_reproduced"] == 1.0
    assert t.loc[("C2", "both"), "p_not_reproduced"] == 1.0
    assert "3 plausible readings" in r.summary() and "1 reached the cap" in r.summary()


def test_the_join_resumes_from_its_checkpoint(fake, tmp_path):
    ck = tmp_path / "ga.csv"
    first = G.ga_verdicts(3, 4, folder=tmp_path, checkpoint=ck, n_boot=50, progress=False)
    assert len(pd.read_csv(ck)) == 3
    # A row stands while its saved runs give its best; here nothing is saved, so it is
    # redone, and comes out the same.
    fake.judged.clear()
    again = G.ga_verdicts(3, 4, folder=tmp_path, checkpoint=ck, n_boot=50, progress=False)
    assert len(fake.judged) == 3
    pd.testing.assert_frame_equal(first.table, again.table)


def test_a_task_not_asked_for_returns_without_running(fake, tmp_path):
    out = tmp_path / "p.json"
    name = fake.sample.scenarios[0].name
    got = G.ga_seed_task(block=0, offset=0, seed=12, ga_dir=str(tmp_path),
                         results_path=str(out))
    assert got["needed"] is False and got["fitness"] is None
    assert json.loads(out.read_text())["name"] == name
    assert (name, 12) not in fake.ran
    fake.ran.clear()
    # Reading 1 = block 0, offset 1 (or block 1, offset 0 with blocks of 1).
    got = G.ga_seed_task(block=1, offset=0, block_size=1, seed=12, ga_dir=str(tmp_path))
    assert got["needed"] is True and got["fitness"] == pytest.approx(5e-6)
    assert fake.ran[-1] == (fake.sample.scenarios[1].name, 12)
    with pytest.raises(DataError, match="offset = 3"):
        G.ga_seed_task(block=0, offset=3, seed=0, ga_dir=str(tmp_path))
    with pytest.raises(DataError, match="offset 2"):
        G.ga_seed_task(block=0, offset=2, block_size=2, seed=0, ga_dir=str(tmp_path))


def _ga_table(p_reproduced: float, n: int = 4) -> pd.DataFrame:
    k = round(p_reproduced * n)
    outcomes = pd.DataFrame({c: ["reproduced"] * k + ["not reproduced"] * (n - k)
                             for c in G.ga_columns()}, index=[f"s{i}" for i in range(n)])
    values = pd.DataFrame({"zeta1": [0.01 * (i + 1) for i in range(n)]}, index=outcomes.index)
    return sampled_table(values, outcomes, 7, n_boot=20, min_count=1)


def _sampled_text() -> str:
    """The committed file's header and rows of the claims that need no GA."""
    n = sum(len(ms) for ms in SAMPLED_CLAIMS.values())
    return "".join(VERDICT_PROBABILITY.read_text(encoding="utf-8").splitlines(True)[:n + 1])


def test_merged_csv_keeps_the_sampled_rows_byte_for_byte_and_replaces_the_ga_rows():
    text = _sampled_text()
    once = G.merged_csv(text, _ga_table(0.5))
    assert once.startswith(text)
    back = pd.read_csv(io.StringIO(once), keep_default_na=False)
    sampled, ga = G.split_table(back)
    assert len(sampled) == len(text.splitlines()) - 1
    assert [f"{c}|{m}" for c, m in zip(ga.claim, ga.measurement, strict=True)] == (
        G.ga_columns())
    assert (ga.n_accepted == 4).all() and (ga.p_reproduced == 0.5).all()
    # Merging again replaces the GA rows, the sampled ones still as they were.
    twice = G.merged_csv(once, _ga_table(0.25))
    assert twice == G.merged_csv(text, _ga_table(0.25)) and twice.startswith(text)
    with pytest.raises(DataError, match="columns"):
        G.merged_csv("a,b\n1,2\n", _ga_table(0.5))


def test_split_table_tells_conclusion_3_with_the_ga_from_its_sampled_row():
    t = pd.DataFrame({"claim": ["C3", "F5", "C3", "T1-a1"],
                      "measurement": ["both", "record", "both", "both"]})
    sampled, ga = G.split_table(t)
    assert list(sampled.index) == [0, 1] and list(ga.index) == [2, 3]


def test_the_sweep_runs_the_modules_rule_block_by_block():
    spec = load_sweep(G.SPEC)
    f = spec.fixed
    assert (f["n_readings"], f["n_start"], f["cap"], f["tolerance"]) == (
        G.GA_READINGS, G.N_START, G.CAP, TOLERANCE)
    assert spec.n_points == G.GA_READINGS * G.CAP
    size = f["block_size"]
    readings = [p["block"] * size + p["offset"] for p in spec.points]
    # Every reading and seed once; within a block every reading's seed k before any
    # reading's seed k + 1; block b's readings all before block b + 1's.
    assert sorted(zip(readings, [p["seed"] for p in spec.points], strict=True)) == [
        (r, k) for r in range(G.GA_READINGS) for k in range(G.CAP)]
    assert [p["seed"] for p in spec.points[:size]] == [0] * size
    assert spec.points[size] == {"block": 0, "seed": 1, "offset": 0}
    assert readings == sorted(readings, key=lambda r: r // size)


def test_ga_columns_are_each_claim_combined_then_by_its_measurements():
    cols = G.ga_columns()
    assert cols[:4] == ["T1-a1|both", "T1-a3|both", "T1-a5|both", "C1|both"]
    assert {"C1|steady", "C1|record", "C2|record", "C3|steady"} <= set(cols)
    assert not any(c.startswith("T1-") and not c.endswith("|both") for c in cols)


def test_the_committed_table_has_the_ga_claims_over_100_readings():
    t = pd.read_csv(VERDICT_PROBABILITY, keep_default_na=False)
    assert list(t.columns) == list(SAMPLED_COLUMNS)
    sampled, ga = G.split_table(t)
    assert [f"{c}|{m}" for c, m in zip(ga.claim, ga.measurement, strict=True)] == (
        G.ga_columns())
    # Issue 19 asks for 100; they are the first of the sampled rows' 2000: as many draws
    # as the first 100 accepted take.
    n = int(ga.n_accepted.iloc[0])
    assert (ga.n_accepted == n).all() and n == G.GA_READINGS == 100
    assert n < int(sampled.n_accepted.iloc[0])
    assert (ga.n_drawn == len(sample_readings(load_prior(), n, 19).draws)).all()
    p = ga[list(PROBABILITY_COLUMNS.values())].astype(float)
    assert p.sum(axis=1).to_numpy() == pytest.approx(1.0, abs=5e-6)
    assert (ga.p_reproduced_low.astype(float) <= ga.p_reproduced + 1e-9).all()
    assert (ga.p_reproduced <= ga.p_reproduced_high.astype(float) + 1e-9).all()
