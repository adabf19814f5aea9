"""Tests of ndva_study.studies.seed_convergence: the seed-doubling rule on synthetic
fitnesses, a tiny real run that resumes from its saved runs, the sweep's per-seed task on
stand-in GA runs, and the committed table."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pandas as pd
import pytest

from ndva_study.design.ga import optimiser_scenario, read_ga_result
from ndva_study.design.genes import design_to_genes
from ndva_study.design.objective import evaluate
from ndva_study.errors import DataError
from ndva_study.paths import READINGS_RESULTS, SEED_CONVERGENCE, ga_result
from ndva_study.readings import load_readings, reading_scenario
from ndva_study.status import Status
from ndva_study.studies import seed_convergence as SC
from ndva_study.studies.across_readings import VARIANTS, read_reading_result, variant_setup


class _Seeds:
    """Synthetic per-seed fitnesses, recording which seeds the rule asked for."""

    def __init__(self, f):
        self.f, self.asked = f, []

    def __call__(self, seeds):
        self.asked += list(seeds)
        return [self.f(k) for k in seeds]


def test_the_rule_stops_at_the_first_doubling_below_the_tolerance():
    # best 100 (seeds 0-4), 90 with seed 7 (10 % better), 89.9 with seed 13 (0.11 %)
    f = {7: 90.0, 13: 89.9}
    run = _Seeds(lambda k: f.get(k, 100.0 + k))
    d = SC.doubling_rule(run)
    assert d.stages == ((5, 100.0), (10, 90.0), (20, 89.9))
    assert d.converged and d.n_seeds == 20
    assert d.gain == pytest.approx(1 - 89.9 / 90.0)
    assert run.asked == list(range(20))              # each seed once, in order
    assert d.fitness == tuple(run.f(k) for k in range(20))


def test_a_doubling_that_gains_more_than_the_tolerance_doubles_again():
    # 100 -> 99.4 (0.6 %) with seed 5: not converged; 99.4 -> 99.0 (0.4 %) with seed 12
    f = {5: 99.4, 12: 99.0}
    d = SC.doubling_rule(_Seeds(lambda k: f.get(k, 100.0)))
    assert d.stages == ((5, 100.0), (10, 99.4), (20, 99.0))
    assert d.converged and d.gain == pytest.approx(1 - 99.0 / 99.4)


def test_the_rule_caps_at_forty_seeds_and_says_not_converged():
    # every new set holds a seed 10 % better than the last best
    run = _Seeds(lambda k: 0.9 ** k)
    d = SC.doubling_rule(run)
    assert [n for n, _ in d.stages] == [5, 10, 20, 40]
    assert not d.converged and d.n_seeds == SC.CAP
    assert d.gain == pytest.approx(1 - 0.9 ** 39 / 0.9 ** 19)
    assert run.asked == list(range(40))
    # a cap between doublings is the last set
    assert [n for n, _ in SC.doubling_rule(_Seeds(lambda k: 0.9 ** k), cap=30).stages] == \
        [5, 10, 20, 30]


def test_infeasible_seeds_never_count_as_converged():
    # No feasible seed in the first five, then one: a gain of 100 %; never any: to the cap.
    d = SC.doubling_rule(_Seeds(lambda k: math.inf if k < 5 else 50.0))
    assert d.stages[1] == (10, 50.0) and d.gain == 0.0 and d.converged
    assert d.n_seeds == 20
    none = SC.doubling_rule(_Seeds(lambda k: math.inf))
    assert none.n_seeds == SC.CAP and not none.converged and math.isnan(none.gain)


def test_bad_rule_settings_are_named():
    with pytest.raises(ValueError, match="cap: expected a whole number above n_start = 5"):
        SC.doubling_rule(_Seeds(float), cap=5)
    with pytest.raises(ValueError, match="n_start"):
        SC.doubling_rule(_Seeds(float), n_start=0)
    with pytest.raises(ValueError, match="tolerance"):
        SC.doubling_rule(_Seeds(float), tolerance=0.0)
    with pytest.raises(ValueError, match="run: expected 5 values"):
        SC.doubling_rule(lambda seeds: [1.0])


def test_the_saved_seeds_are_the_reading_files_and_their_settings_checked(ref):
    result = read_reading_result(READINGS_RESULTS / "reference.json")
    recs = SC.saved_seeds(result, "free", ref)
    assert [r.seed for r in recs] == [0, 1, 2, 3, 4]
    assert [r.fitness for r in recs] == [g["fitness"] for g in result.ga["free"]]
    with pytest.raises(DataError, match="saved GA pop_size = 50; expected 20"):
        SC.saved_seeds(result, "free", ref, pop_size=20)
    # a result file of another scenario (a reading changed since `make readings`)
    with pytest.raises(DataError, match=r"its saved result has zeta1 = 0\.005, its scenario "
                                        r"0\.02; expected the same"):
        SC.saved_seeds(result, "free", ref.with_values(zeta1=0.02))


TINY = {"pop_size": 6, "n_gen": 2, "n_start": 2, "cap": 8}


@pytest.fixture(scope="module")
def tiny(ref, tmp_path_factory):
    folder = tmp_path_factory.mktemp("seed_convergence")
    return folder, SC.converge("reference", "equal", ref, folder=folder, **TINY)


def test_a_tiny_real_run_end_to_end(ref, tiny):
    folder, c = tiny
    row = c.row()
    assert list(row) == list(SC.COLUMNS)
    n = row["n_seeds"]
    assert n in (4, 8) and len(c.records) == n
    # every seed's run saved under the paths' name, and the rows are its optimum
    for rec in c.records:
        saved = read_ga_result(ga_result("reference", "equal", rec.seed, folder))
        assert saved.settings["pop_size"] == 6 and tuple(saved.best_X) == rec.X
    f = [r.fitness for r in c.records]
    assert row["best_eq12_um"] == 1e6 * min(f) == row["min_eq12_um"]
    assert row["max_eq12_um"] == 1e6 * max(f)
    assert row["median_eq12_um"] == pytest.approx(1e6 * float(np.median(f)))
    assert row["converged"] == (row["gain_pct"] < 100 * SC.TOLERANCE)
    # the polish starts from the best seed, never worsens it, and keeps the mass
    best = c.records[row["best_seed"]]
    assert c.polished.start_X == best.X and c.polished.start_fitness == best.fitness
    assert row["polished_eq12_um"] <= row["best_eq12_um"]
    assert row["m2"] == pytest.approx(best.X[0], rel=1e-14)
    s, _ = variant_setup(ref, "equal")
    ev = evaluate([[row["m2"], row["a1"], row["a3"], row["a5"]]], optimiser_scenario(s))
    assert ev.status[0] == Status.OK and 1e6 * ev.fitness[0] == row["polished_eq12_um"]


def test_a_rerun_resumes_from_the_saved_runs(ref, tiny, monkeypatch):
    folder, c = tiny
    calls = []
    real = SC.ga_run

    def counted(*args, **kwargs):
        calls.append(args[2])      # (scenario, variant, seed, ...)
        return real(*args, **kwargs)

    monkeypatch.setattr(SC, "ga_run", counted)
    again = SC.converge("reference", "equal", ref, folder=folder, **TINY)
    assert calls == [] and again.row() == c.row()
    # an interrupted run: the last seed's file missing, only that seed runs again
    last = c.records[-1].seed
    ga_result("reference", "equal", last, folder).unlink()
    resumed = SC.converge("reference", "equal", ref, folder=folder, **TINY)
    assert calls == [last] and resumed.row() == c.row()


def test_saved_seeds_start_the_rule_and_a_stale_run_is_run_again(ref, tiny, tmp_path,
                                                                  monkeypatch, capsys):
    folder, c = tiny
    saved = c.records[:2]
    again = SC.converge("reference", "equal", ref, saved=saved, folder=folder, **TINY)
    assert again.row() == c.row()
    # Saved runs of other GA settings or of another scenario are not this run's: each
    # is run again (in copies of the folder, which the other tests share).
    def copied(name):
        out = tmp_path / name
        out.mkdir()
        for p in folder.iterdir():
            (out / p.name).write_bytes(p.read_bytes())
        return out

    calls = []
    real = SC.ga_run
    monkeypatch.setattr(SC, "ga_run", lambda *a, **k: calls.append(a[2]) or real(*a, **k))
    SC.converge("reference", "equal", ref, saved=saved, folder=copied("pop"),
                **{**TINY, "pop_size": 7}, progress=True)
    assert calls[:2] == [2, 3]
    assert "stale (its pop_size was 6, now 7): run again" in capsys.readouterr().out
    calls.clear()
    SC.converge("reference", "equal", ref.with_values(zeta1=0.01), saved=saved,
                folder=copied("scenario"), **TINY, progress=True)
    assert calls[:2] == [2, 3]
    assert "stale (its scenario's zeta1 was 0.005): run again" in capsys.readouterr().out


@pytest.fixture
def stand_in(tiny, monkeypatch):
    """The GA replaced by stand-in runs of chosen Eq. (12) (m) for the reference reading's
    equal-mass seeds 5 and up; the reading's own five seeds are its result file's."""
    folder, _ = tiny
    template = read_ga_result(ga_result("reference", "equal", 0, folder))
    saved = read_reading_result(READINGS_RESULTS / "reference.json").ga["equal"]
    best0 = min(g["fitness"] for g in saved)
    values, ran = {}, []

    def ga_run(scenario, variant, seed, pop_size=50, n_gen=50, bounds=None):
        ran.append(seed)
        return dataclasses.replace(
            template, seed=seed, best_fitness=values[seed], best_feasible=True,
            settings={**template.settings, "pop_size": pop_size, "n_gen": n_gen})

    monkeypatch.setattr(SC, "ga_run", ga_run)
    return best0, values, ran


def test_the_task_runs_a_seed_the_rule_needs_and_the_missing_seeds_before_it(stand_in,
                                                                              tmp_path):
    best0, values, ran = stand_in
    # Seed 7 is 1 % better than the five saved seeds' best: 1 % >= 0.5 %, so the rule
    # doubles to 20 seeds and seed 12 is needed. Seeds 5-9 are not saved yet: the task
    # runs them first (in order), then seed 12.
    values.update(dict.fromkeys(range(5, 40), 2 * best0))
    values[7], values[12] = 0.99 * best0, 0.5 * best0
    out = tmp_path / "point.json"
    got = SC.convergence_task("reference", "equal", 12, runs_dir=str(tmp_path / "runs"),
                              results_path=str(out))
    assert ran == [5, 6, 7, 8, 9, 12]
    assert got["needed"] and got["ran"] and got["ran_seeds"] == 6
    assert got["fitness"] == 0.5 * best0
    assert json.loads(out.read_text()) == got
    assert read_ga_result(ga_result("reference", "equal", 12, tmp_path / "runs")).seed == 12
    # Again: every run is found saved, nothing runs.
    ran.clear()
    again = SC.convergence_task("reference", "equal", 12, runs_dir=str(tmp_path / "runs"))
    assert ran == [] and again["needed"] and not again["ran"]
    assert again["fitness"] == 0.5 * best0


def test_the_task_skips_a_seed_the_rule_does_not_need(stand_in, tmp_path):
    best0, values, ran = stand_in
    # Seeds 5-9 all worse than the saved best: the doubling gains 0 %, the rule stops at
    # 10 seeds, and no seed from 10 on runs (the earlier ones, missing, run first).
    values.update(dict.fromkeys(range(5, 40), 1.5 * best0))
    runs = str(tmp_path / "runs")
    got = SC.convergence_task("reference", "equal", 10, runs_dir=runs)
    assert ran == [5, 6, 7, 8, 9]
    assert not got["needed"] and got["fitness"] is None and got["ran_seeds"] == 5
    ran.clear()
    for seed in (19, 39):
        got = SC.convergence_task("reference", "equal", seed, runs_dir=runs)
        assert not got["needed"] and not got["ran"]
    assert ran == [] and not ga_result("reference", "equal", 10, runs).exists()
    # a seed of the saved first set is the reading's own: never run here
    assert SC.convergence_task("reference", "equal", 3, runs_dir=runs)["needed"] is False
    # the first doubling always runs
    assert SC.convergence_task("reference", "equal", 8, runs_dir=runs)["needed"] is True
    assert ran == []


def test_the_tasks_of_every_seed_run_the_set_the_join_stops_at(stand_in, ref, tmp_path):
    best0, values, ran = stand_in
    # Seeds 5-9: 1 % better than the saved best (double again); seeds 10-19: 0.1 % better
    # than that (stop at 20). The tasks of seeds 5-39, in the sweep's order, run 5-19.
    values.update(dict.fromkeys(range(5, 40), 2 * best0))
    values[6], values[15] = 0.99 * best0, 0.99 * 0.999 * best0
    runs = tmp_path / "runs"
    needed = [k for k in range(5, 40)
              if SC.convergence_task("reference", "equal", k, runs_dir=str(runs))["needed"]]
    assert needed == list(range(5, 20)) and ran == needed
    # the join's rule, on the saved seeds and these runs, stops there too
    saved = read_reading_result(READINGS_RESULTS / "reference.json").ga["equal"]
    d = SC.doubling_rule(
        lambda seeds: [SC.SeedRecord.of(saved[k]).fitness if k < 5 else
                       SC.seed_record("reference", "equal", ref, k, folder=runs)[0].fitness
                       for k in seeds])
    assert d.n_seeds == 20 and d.converged and ran == needed

CSV = SEED_CONVERGENCE


@pytest.fixture(scope="module")
def table():
    return pd.read_csv(CSV, keep_default_na=False)


def test_the_committed_table_holds_both_variants_of_its_readings_in_file_order(table):
    # Readings added to data/readings.toml after the table was made are not in it (run
    # `make convergence`); every reading in it is one of the file's, in its order.
    assert list(table.columns) == list(SC.COLUMNS)
    names = [r for r in load_readings() if r in set(table.reading)]
    assert "reference" in names and len(names) == table.reading.nunique()
    assert list(zip(table.reading, table.variant, strict=True)) == [
        (r, v) for r in names for v in VARIANTS]
    assert set(table.n_seeds) <= {10, 20, 40}
    ok = table.n_seeds < SC.CAP
    assert (table.converged[ok]).all()
    assert ((table.gain_pct < 100 * SC.TOLERANCE) == table.converged).all()
    assert (table.polished_eq12_um <= table.best_eq12_um).all()
    assert (table.best_eq12_um == table.min_eq12_um).all()
    assert ((table.min_eq12_um <= table.median_eq12_um)
            & (table.median_eq12_um <= table.max_eq12_um)).all()
    assert (table.best_eq12_um <= table.first_best_eq12_um).all()


def test_the_committed_polished_designs_re_evaluate_to_their_eq12(table):
    for rec in table.to_dict("records"):
        # the first set is the reading's own five seeds, as its result file holds them
        saved = read_reading_result(READINGS_RESULTS / f"{rec['reading']}.json")
        first = min(saved.ga[rec["variant"]], key=lambda g: (g["fitness"], g["seed"]))
        assert rec["first_best_seed"] == first["seed"], rec["reading"]
        assert rec["first_best_eq12_um"] == pytest.approx(1e6 * first["fitness"], rel=1e-9)
        s, b = variant_setup(reading_scenario(rec["reading"]), rec["variant"])
        X = [[rec["m2"], rec["a1"], rec["a3"], rec["a5"]]]
        ev = evaluate(X, optimiser_scenario(s), k_eff_margin=b.k_eff_margin)
        assert ev.status[0] == Status.OK, rec["reading"]
        # the CSV keeps 10 digits
        assert 1e6 * ev.fitness[0] == pytest.approx(rec["polished_eq12_um"], rel=1e-8)
        # inside the variant's box (to the last bits of the genes' round trip)
        g = design_to_genes(X, s)[0]
        tol = 1e-9 * (b.xu - b.xl)
        assert np.all((g >= b.xl - tol) & (g <= b.xu + tol)), rec["reading"]
