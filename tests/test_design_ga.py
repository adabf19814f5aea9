"""The pymoo GA (ndva_study.design.ga): finite penalties, seeded determinism, improvement,
result files written whole, and every saved design checked on DOP853."""

from __future__ import annotations

import dataclasses
import json
import math
import os

import numpy as np
import pytest
from pymoo.algorithms.soo.nonconvex.ga import FitnessSurvival
from pymoo.core.evaluator import Evaluator
from pymoo.core.population import Population

from ndva_study import design as O
from ndva_study import io as R
from ndva_study.model import Absorber
from ndva_study.paths import RESULTS, GAFile, ga_result, ga_seed_results
from ndva_study.periodic import solve_periodic
from ndva_study.status import Status
from ndva_study.steady import settle_periods, steady_state

TABLE1_A = (2.21e5, -8.1e9, 2.45e14)




def test_invalid_candidates_get_finite_penalty_and_violation_in_pymoo(ref):
    b = O.load_bounds()
    table1 = O.design_to_genes([ref.ndva.m2, *TABLE1_A], ref)[0]
    genes = np.array([
        table1,
        [0.05, 1.0, 0.0, 0.5],           # log_x5 - log_x3 > 0.087: k_eff < 0
        [math.nan, 1.0, 0.0, 0.0],
        [-0.05, 1.0, 0.0, 0.0],          # m2 < 0
        [0.05, 2000.0, 0.0, 0.0],        # absurdly stiff: diverges
    ])
    problem = O.NDVAProblem(ref, b)
    out = problem.evaluate(genes, return_as_dictionary=True)
    F, G = out["F"][:, 0], out["G"]
    assert np.all(np.isfinite(F)) and np.all(np.isfinite(G))
    cv = np.maximum(G, 0).sum(axis=1)
    assert cv[0] == 0 and np.all(cv[1:] > 0)
    assert np.all(F[1:] > 1e3 * F[0])
    # pymoo's own survival ranks the valid design first.
    pop = Population.new(X=genes)
    Evaluator().eval(problem, pop)
    best = FitnessSurvival().do(problem, pop, n_survive=1)
    np.testing.assert_array_equal(best[0].X, table1)


@pytest.fixture(scope="module")
def tiny_runs(cheap):
    kw = dict(pop_size=10, n_gen=6, verbose=False)
    return O.run_ga(cheap, 11, **kw), O.run_ga(cheap, 11, **kw), O.run_ga(cheap, 12, **kw)


def test_ga_is_deterministic_under_a_seed(tiny_runs):
    a, b, c = tiny_runs
    np.testing.assert_array_equal(a.best_X, b.best_X)
    assert a.best_fitness == b.best_fitness
    for k in a.history:
        np.testing.assert_array_equal(a.history[k], b.history[k])
    assert not np.array_equal(a.best_X, c.best_X)  # the seed does matter


def test_ga_improves_on_its_initial_population(tiny_runs, cheap):
    r = tiny_runs[0]
    best = r.history["best"]
    assert best[-1] < best[0]
    assert np.all(np.diff(best[np.isfinite(best)]) <= 0)  # elitist: never worse
    assert r.best_feasible and r.best_status is Status.OK
    assert r.best_fitness == best[-1] == O.fitness([r.best_X], cheap)[0]
    assert r.n_evals == r.history["n_evals"][-1] <= 10 * 6
    assert sum(r.status_counts.values()) == r.n_evals
    assert O.load_bounds().contains(r.best_genes)[0]


def test_ga_rejects_bad_settings(cheap):
    with pytest.raises(ValueError, match="pop_size"):
        O.run_ga(cheap, 0, pop_size=0, verbose=False)
    with pytest.raises(ValueError, match="seed"):
        O.run_ga(cheap, -1, verbose=False)


def test_result_round_trips_through_json(tiny_runs, tmp_path):
    r = tiny_runs[0]
    path = O.write_ga_result(r, tmp_path / "ga.json")
    back = O.read_ga_result(path)
    for f in dataclasses.fields(O.GAResult):
        x, y = getattr(r, f.name), getattr(back, f.name)
        if isinstance(x, np.ndarray):
            np.testing.assert_array_equal(x, y)
        elif f.name == "history":
            assert x.keys() == y.keys()
            for k in x:
                np.testing.assert_array_equal(x[k], y[k])
        elif f.name == "settings":
            assert json.dumps(R.to_jsonable(x), sort_keys=True) == json.dumps(y, sort_keys=True)
        elif f.name == "wall_time":  # not saved: a rerun must give the same file
            assert math.isnan(y)
        else:
            assert x == y or (isinstance(x, float) and math.isnan(x) and math.isnan(y))
    d = json.loads(path.read_text())
    assert d["settings"]["pop_size"] == 10 and d["seed"] == 11 and "numpy" in d["versions"]
    assert "wall_time" not in d


def test_failed_write_leaves_old_file_intact(tiny_runs, tmp_path, monkeypatch):
    path = tmp_path / "ga.json"
    path.write_text("old", encoding="utf-8")

    def broken_fsync(fd):
        raise OSError("disk full")

    monkeypatch.setattr(R.os, "fsync", broken_fsync)
    with pytest.raises(OSError, match="disk full"):
        O.write_ga_result(tiny_runs[0], path)
    assert path.read_text(encoding="utf-8") == "old"
    assert os.listdir(tmp_path) == ["ga.json"]  # no temporary file left behind


# The GA variants notebook 03 saves for the reference reading.
_VARIANTS = ("equal", "free", "relative", "wide")
_SEED_FILES = {p.name: p for v in _VARIANTS for p in ga_seed_results("reference", v)}
_SEEDS = sorted(_SEED_FILES)
# A design whose spring nearly loses its stiffness at its softest stroke settles for
# thousands of periods; on DOP853 at rtol 1e-10 that is minutes of make test for one case.
_DOP853_SETTLE_LIMIT = 1000


def test_the_saved_ga_files_are_the_seeds_best_and_summary_of_each_variant():
    # Nothing saved escapes the checks below: every ga_*.json of data/results is a seed,
    # the best or the summary of one of the variants.
    saved = {p.name for p in RESULTS.glob("ga_*.json")}
    named = set(_SEEDS) | {ga_result("reference", v, k).name
                           for v in _VARIANTS for k in (GAFile.BEST, GAFile.SUMMARY)}
    assert saved == named
    assert len(_SEEDS) == 18


@pytest.mark.parametrize("variant", _VARIANTS)
def test_every_saved_best_design_is_one_of_its_seeds(variant):
    # The *_best.json files are copies of a seed's result: the DOP853 checks below read
    # the best from its own file, and every seed from its.
    seeds = [O.read_ga_result(p) for p in ga_seed_results("reference", variant)]
    best = O.read_ga_result(ga_result("reference", variant, GAFile.BEST))
    assert seeds
    assert any(np.array_equal(best.best_X, r.best_X) for r in seeds), variant


@pytest.mark.parametrize("variant", _VARIANTS)
def test_write_ga_summary_gives_the_committed_best_and_summary_files(variant, tmp_path):
    # The one writer of both files, from the committed seed files: the same bytes.
    seeds = [O.read_ga_result(p) for p in ga_seed_results("reference", variant)]
    summary = O.write_ga_summary(seeds, variant, tmp_path)
    for kind in (GAFile.BEST, GAFile.SUMMARY):
        ours = ga_result("reference", variant, kind, tmp_path).read_bytes()
        assert ours == ga_result("reference", variant, kind).read_bytes(), (variant, kind)
    assert summary["best_seed"] == O.read_ga_result(
        ga_result("reference", variant, GAFile.BEST)).seed
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        ga_result("reference", variant, k).name for k in (GAFile.BEST, GAFile.SUMMARY))


def test_write_ga_summary_refuses_runs_of_two_readings_and_a_bad_variant(tiny_runs, tmp_path):
    other = dataclasses.replace(tiny_runs[1], scenario_name="other")
    with pytest.raises(ValueError, match="one reading, got 'cheap' and 'other'"):
        O.write_ga_summary([tiny_runs[0], other], "equal", tmp_path)
    with pytest.raises(ValueError, match=r"variant: expected lowercase .* got '_free'"):
        O.write_ga_summary(tiny_runs, "_free", tmp_path)
    assert not list(tmp_path.iterdir())


# From rest on DOP853: the paper's equal-mass optimum and the wide box's (the study's best
# NDVA). The free-mass and relative-weight optima, minutes more of make test, are checked
# by the periodic test below with every seed.
_FROM_REST = ("equal", "wide")


@pytest.mark.parametrize("variant", _FROM_REST)
def test_each_variants_best_design_is_a_reproducible_steady_state_under_dop853(ref, variant):
    # Independent of the fast RK4 path the GA used: scipy's DOP853 at rtol 1e-10 through
    # the same procedure from rest (settling, windows, one-period return, twin run from a
    # perturbed start) must find the variant's optimum T-periodic and reproducible.
    r = O.read_ga_result(ga_result("reference", variant, GAFile.BEST))
    assert r.best_feasible and r.best_status is Status.OK
    ab = Absorber.from_design_row(r.best_X, ref.ndva.zeta2)
    settle = int(settle_periods(ref, np.array([ab.kernel_row]))[0])
    if settle > _DOP853_SETTLE_LIMIT and not os.environ.get("NDVA_SLOW"):
        pytest.skip(f"{variant}: {settle} settling periods take DOP853 several minutes "
                    f"(the periodic check below covers the design); NDVA_SLOW=1 runs it")
    res = steady_state(ref, ab, method="reference",
                       solver="DOP853", rtol=1e-10, atol=1e-14)
    assert res.status is Status.OK, (variant, res.status, res.return_residual, res.growth)
    assert r.settings["measurement"] == "steady"
    # within the steady state's own tolerance, steady_rtol |X| + steady_atol, tenfold
    np.testing.assert_allclose(res.amplitudes, r.best_amplitudes, rtol=5e-4,
                               atol=10 * ref.settings.steady_atol)


@pytest.mark.parametrize("name", _SEEDS)
def test_every_saved_design_is_a_stable_periodic_state_under_dop853(ref, name,
                                                                      dop853_periodic):
    # Every seed, in a dozen DOP853 periods rather than its whole transient: Newton on
    # DOP853's one-period map, from the state the fast path's orbit starts at, must close
    # on a periodic orbit whose Floquet multipliers lie inside the unit circle and whose
    # amplitudes are the saved ones. The guess is the RK4 orbit at twice the GA's steps
    # per period (at 512, Newton on RK4's map misses seed 4's orbit, which time
    # integration and 1024 steps both find).
    r = O.read_ga_result(_SEED_FILES[name])
    assert r.best_feasible and r.best_status is Status.OK
    assert r.settings["measurement"] == "steady"
    ab = Absorber.from_design_row(r.best_X, ref.ndva.zeta2)
    guess = solve_periodic(ref, ab, steps_per_period=2 * ref.settings.steps_per_period)
    assert guess.converged, (name, guess.message)
    orbit = dop853_periodic(ref, ab, guess.y0)
    assert orbit.residual <= 1e-9, (name, orbit.residual, orbit.iterations)
    assert np.max(np.abs(orbit.multipliers)) < 1.0, (name, orbit.multipliers)
    np.testing.assert_allclose(orbit.amplitudes, r.best_amplitudes, rtol=5e-4,
                               atol=10 * ref.settings.steady_atol)
