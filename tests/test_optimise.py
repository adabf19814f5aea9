"""Tests of ndva_study.optimise: Eq. (12), the bounds, the pymoo problem, seeded GA runs,
result files."""

from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest
from pymoo.algorithms.soo.nonconvex.ga import FitnessSurvival
from pymoo.core.evaluator import Evaluator
from pymoo.core.population import Population

from ndva_study import design as O
from ndva_study import io as R
from ndva_study import paths
from ndva_study.design.cli import main as cli_main
from ndva_study.errors import BoundsError
from ndva_study.frf import linear_amplitudes
from ndva_study.model import Absorber, k_eff
from ndva_study.spectrum import record_amplitudes, steady_state, steady_state_amplitudes
from ndva_study.status import Status

TABLE1_A = (2.21e5, -8.1e9, 2.45e14)


@pytest.fixture(scope="module")
def ref(reference):
    return reference


@pytest.fixture(scope="module")
def cheap(ref):
    """A cheaper steady-state procedure for GA runs (same physics; coarser step,
    shorter windows)."""
    return dataclasses.replace(ref, steps_per_period=256,
                               window_periods=4, max_windows=4, steady_rtol=1e-3,
                               name="cheap")


def _candidates(s):
    """Table 1 NDVA, the BPF-tuned DVA and a milder NDVA, rows (m2, a1, a3, a5)."""
    return np.array([
        [s.m2, *TABLE1_A],
        [s.m2, s.k2, 0.0, 0.0],
        [1.2 * s.m2, 1.1 * s.k2, -2.0e9, 1.0e14],
    ])


# -- Eq. (12) --------------------------------------------------------------------------------

def test_fitness_is_eq12_of_steady_state_amplitudes_with_equal_weights(ref):
    X = _candidates(ref)
    I = O.fitness(X, ref)
    for row, value in zip(X, I, strict=True):
        A = steady_state_amplitudes(ref, Absorber(row[0], ref.zeta2, *row[1:]))
        assert value == pytest.approx(sum(a / 11.0 for a in A), rel=1e-12)


def test_fitness_is_eq12_with_non_uniform_weights(ref):
    X = _candidates(ref)
    w = np.random.default_rng(7).uniform(0.0, 3.0, ref.f.size)
    I = O.fitness(X, ref, weights=w)
    bpf_only = O.fitness(X, ref, weights=np.eye(ref.f.size)[ref.bpf_index])
    for i, row in enumerate(X):
        A = steady_state_amplitudes(ref, Absorber(row[0], ref.zeta2, *row[1:]))
        assert I[i] == pytest.approx(sum(wi * a for wi, a in zip(w, A, strict=True)), rel=1e-12)
        assert bpf_only[i] == pytest.approx(A[ref.bpf_index], rel=1e-12)


def test_default_weights_are_eq13(ref):
    X = _candidates(ref)[:1]
    assert O.fitness(X, ref)[0] == O.fitness(X, ref, weights=[1 / 11] * 11)[0]
    np.testing.assert_array_equal(O.equal_weights(ref), np.full(11, 1 / 11))


def test_fitness_of_linear_dva_matches_exact_frf(ref):
    # Independent truth: the 2-DOF receptance; Eq. (12) of the exact amplitudes.
    dva = Absorber(ref.m2, ref.zeta2, ref.k2)
    exact = linear_amplitudes(ref, dva).mean()
    assert O.fitness([[ref.m2, ref.k2, 0.0, 0.0]], ref)[0] == pytest.approx(exact, rel=1e-3)


def test_record_measurement_is_eq12_of_whole_record_fft(ref):
    X = _candidates(ref)[:2]
    I = O.fitness(X, ref, measurement="record")
    for row, value in zip(X, I, strict=True):
        A = record_amplitudes(ref, Absorber(row[0], ref.zeta2, *row[1:]))
        assert value == pytest.approx(A.mean(), rel=1e-12)


def test_unknown_measurement_is_rejected(ref):
    with pytest.raises(ValueError, match="measurement"):
        O.fitness(_candidates(ref)[:1], ref, measurement="fft")


# -- weights ---------------------------------------------------------------------------------

@pytest.mark.parametrize("weights, why", [
    ([-0.1] + [0.1] * 10, "non-negative"),
    ([math.nan] + [0.1] * 10, "finite"),
    ([math.inf] + [0.1] * 10, "finite"),
    ([0.1] * 10, "11 values"),
    ([0.1] * 12, "11 values"),
    ([[0.1] * 11], "11 values"),
    ([0.0] * 11, "positive"),
    (["a"] * 11, "non-negative numbers"),
])
def test_bad_weights_raise_naming_weights(ref, weights, why):
    with pytest.raises(ValueError, match="weights") as err:
        O.fitness(_candidates(ref)[:1], ref, weights=weights)
    assert why in str(err.value)


# -- invalid candidates ----------------------------------------------------------------------

def test_invalid_candidates_are_flagged_not_crashed_on(ref):
    m2 = ref.m2
    valid = [m2, *TABLE1_A]
    X = np.array([
        valid,
        [m2, 2.21e5, -1.0e11, 1.0e14],   # 9 a3^2 > 20 a1 a5: k_eff < 0 near 2.6 mm
        [m2, 2.21e5, -1.0e9, 0.0],       # unbounded softening
        [m2, 2.21e5, 0.0, -1.0e14],      # a5 < 0: softens without bound at large stroke
        [-1.0, 2.21e5, 0.0, 0.0],        # m2 < 0
        [0.0, 2.21e5, 0.0, 0.0],         # m2 = 0
        [math.nan, 2.21e5, 0.0, 0.0],
        [m2, math.inf, 0.0, 0.0],
        [m2, -2.21e5, 0.0, 0.0],         # a1 < 0
        [m2, 1.0e12, 0.0, 0.0],          # omega dt ~ 100: RK4 blows up
    ])
    ev = O.evaluate(X, ref)
    assert ev.valid.tolist() == [True] + [False] * 9
    assert np.isfinite(ev.fitness[0]) and np.all(np.isinf(ev.fitness[1:]))
    assert ev.status[:-1].tolist() == [0, 3, 3] + [Status.INVALID] * 6
    assert ev.status[-1] in (2, 4)  # diverged, or under-resolved at every refinement
    # The valid row is the same whatever shares its batch.
    assert ev.fitness[0] == O.fitness([valid], ref)[0]


def test_invalid_candidates_get_finite_penalty_and_violation_in_pymoo(ref):
    b = O.load_bounds()
    table1 = O.design_to_genes([ref.m2, *TABLE1_A], ref)[0]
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


def test_not_converged_is_rejected_by_default_and_kept_on_request(ref):
    # Strongly quintic hardening: the response never becomes periodic.
    g = [0.044, 1.248, 0.263, -0.712]
    X = O.genes_to_design(g, ref)
    rej = O.evaluate(X, ref)
    keep = O.evaluate(X, ref, not_converged="keep")
    assert rej.status[0] == 1 and not rej.valid[0] and np.isinf(rej.fitness[0])
    assert keep.valid[0] and keep.fitness[0] == pytest.approx(keep.amplitudes[0].mean())
    with pytest.raises(ValueError, match="not_converged"):
        O.evaluate(X, ref, not_converged="maybe")


# -- bounds and the gene encoding -----------------------------------------------------------

def test_bounds_file_loads_with_reasons_and_contains_table1(ref):
    b = O.load_bounds()
    assert set(b.reasons) == {*O.GENES, "a3_sign", "k_eff_margin"}
    assert all(len(r) > 40 for r in b.reasons.values())
    g = O.design_to_genes([ref.m2, *TABLE1_A], ref)
    assert b.contains(g)[0]
    assert O.k_eff_constraint([[ref.m2, *TABLE1_A]])[0] < 0
    np.testing.assert_allclose(g[0, :2], [0.055, 1.0], rtol=1e-4)


def test_genes_round_trip_to_design(ref):
    rng = np.random.default_rng(3)
    b = O.load_bounds()
    g = b.xl + rng.random((20, 4)) * (b.xu - b.xl)
    X = O.genes_to_design(g, ref)
    assert np.all(X[:, 2] < 0) and np.all(X[:, 3] > 0)
    np.testing.assert_allclose(O.design_to_genes(X, ref), g, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(O.genes_to_design(g, ref, "positive")[:, 2], -X[:, 2])


def test_k_eff_constraint_agrees_with_brute_force_minimum(ref):
    # Independent truth: min of k_eff(x) = a1 + 3 a3 x^2 + 5 a5 x^4 on a fine stroke grid.
    rng = np.random.default_rng(5)
    b = O.load_bounds()
    g = b.xl + rng.random((200, 4)) * (b.xu - b.xl)
    X = O.genes_to_design(g, ref)
    G0 = O.k_eff_constraint(X)
    for (_, a1, a3, a5), g0 in zip(X, G0, strict=True):
        x_soft = math.sqrt(-3 * a3 / (10 * a5))
        x = np.linspace(0, 3 * x_soft, 20001)
        kmin = k_eff(x, a1, a3, a5).min()
        if abs(g0) > 1e-6:
            assert (kmin > 0) == (g0 < 0)
    # In genes the condition reads log_x5 - log_x3 < log10(20/9) / 4.
    np.testing.assert_array_equal(G0 < 0, g[:, 3] - g[:, 2] < math.log10(20 / 9) / 4)


def test_k_eff_margin_tightens_the_constraint():
    a1, a3, a5 = 2.0e5, -3.0e9, 1.0e14
    x = np.linspace(0.0, 0.02, 200001)
    reserve = k_eff(x, a1, a3, a5).min() / a1  # brute force: 0.7975
    for margin in (0.0, 0.5, 0.79, 0.80, 0.9):
        assert (O.k_eff_constraint([[20.0, a1, a3, a5]], margin)[0] <= 0) == (reserve >= margin)


@pytest.mark.parametrize("edit, match", [
    (lambda d: d["mu"].update(lower=0.2), "mu"),
    (lambda d: d["r"].pop("reason"), "reason"),
    (lambda d: d.pop("log_x5"), "log_x5"),
    (lambda d: d["a3_sign"].update(value="both"), "a3_sign"),
    (lambda d: d["k_eff_margin"].update(value=1.5), "k_eff_margin"),
])
def test_bad_bounds_files_raise(tmp_path, edit, match):
    import tomllib
    doc = tomllib.loads(paths.BOUNDS.read_text(encoding="utf-8"))
    edit(doc)
    lines = []
    for table, rec in doc.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {json.dumps(v)}" for k, v in rec.items()]
    path = tmp_path / "bounds.toml"
    path.write_text("\n".join(lines), encoding="utf-8")
    with pytest.raises(BoundsError, match=match):
        O.load_bounds(path)


# -- the GA ----------------------------------------------------------------------------------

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
    assert r.best_feasible and r.best_status == "ok"
    assert r.best_fitness == best[-1] == O.fitness([r.best_X], cheap)[0]
    assert r.n_evals == r.history["n_evals"][-1] <= 10 * 6
    assert sum(r.status_counts.values()) == r.n_evals
    assert O.load_bounds().contains(r.best_genes)[0]


def test_ga_rejects_bad_settings(cheap):
    with pytest.raises(ValueError, match="pop_size"):
        O.run_ga(cheap, 0, pop_size=0, verbose=False)
    with pytest.raises(ValueError, match="seed"):
        O.run_ga(cheap, -1, verbose=False)


# -- result files ----------------------------------------------------------------------------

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


def test_cli_writes_one_file_per_seed_and_a_summary(ref, tmp_path, capsys):
    scen = Path(__file__).resolve().parent.parent / "data" / "scenarios" / "reference.toml"
    rc = cli_main(["--scenario", str(scen), "--seeds", "0", "1", "--pop-size", "4",
                 "--n-gen", "2", "--out", str(tmp_path), "--quiet"])
    assert rc == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["ga_reference_seed0.json", "ga_reference_seed1.json",
                     "ga_reference_summary.csv", "ga_reference_summary.json",
                     "ga_reference_table1.csv"]
    s = json.loads((tmp_path / "ga_reference_summary.json").read_text())
    runs = [O.read_ga_result(tmp_path / f"ga_reference_seed{k}.json") for k in (0, 1)]
    fit = [r.best_fitness for r in runs]   # NaN for a run without a feasible candidate
    assert np.isfinite(np.nanmin(fit))
    assert s["spread"]["best_fitness"]["min"] == np.nanmin(fit)
    assert s["spread"]["best_fitness"]["max"] == np.nanmax(fit)
    for v in ("m2", "a1", "a3", "a5"):
        sp = s["spread"][v]
        assert sp["min"] <= sp["median"] <= sp["max"]


# -- Table 1 comparison ----------------------------------------------------------------------

def test_table1_comparison_dva_matches_exact_attenuation(ref):
    c = O.evaluate_table1(ref)
    assert list(c.attenuation.columns) == ["harmonic", "F0", "Table 1 NDVA", "DVA"]
    assert len(c.attenuation) == ref.f.size
    dva = Absorber(ref.m2, ref.zeta2, ref.k2)
    exact = 100 * (1 - linear_amplitudes(ref, dva) / linear_amplitudes(ref, "none"))
    np.testing.assert_allclose(c.attenuation["DVA"], exact, atol=0.05)
    assert c.summary.loc["Table 1 NDVA", "status"] == "ok"
    assert c.summary.loc["DVA", "fitness"] == pytest.approx(
        linear_amplitudes(ref, dva).mean(), rel=1e-3)


def test_relative_weights_make_eq12_the_mean_relative_amplitude(reference):
    from ndva_study.design import fitness, normalised_weights
    from ndva_study.frf import linear_amplitudes
    # For the DVA, the mean relative amplitude is the mean of |H_dva / H_alone| at the f_i
    # from the exact FRF (an independent truth; the fitness comes from time integration).
    X = np.array([[reference.m2, reference.k2, 0.0, 0.0]])
    w = normalised_weights(reference)
    A = linear_amplitudes(reference, "linear")
    A0 = linear_amplitudes(reference, "none")
    assert fitness(X, reference, w)[0] == pytest.approx(np.mean(A / A0), rel=1e-4)


def test_fixed_mass_ratio_pins_mu_and_rejects_nonsense():
    from ndva_study.design import load_bounds, with_fixed_mass_ratio

    b = with_fixed_mass_ratio(load_bounds(), 0.04)
    assert b.mu[0] < 0.04 < b.mu[1] and b.mu[1] - b.mu[0] < 1e-4
    assert b.r == load_bounds().r
    with pytest.raises(BoundsError, match="mu"):
        with_fixed_mass_ratio(load_bounds(), -1.0)


@pytest.mark.parametrize("margin", [1.0, -0.5, "x"])
def test_k_eff_margin_outside_0_1_is_refused(reference, margin):
    X = np.array([[reference.m2, reference.k2, 0.0, 0.0]])
    with pytest.raises(ValueError, match="k_eff_margin"):
        O.fitness(X, reference, k_eff_margin=margin)


def test_comparison_scalars_read_the_attenuation_table(reference):
    from ndva_study.frf import linear_amplitudes
    from ndva_study.spectrum import attenuation_ratio

    cmp = O.compare_designs(reference, {"DVA": [reference.m2, reference.k2, 0.0, 0.0]})
    out = O.comparison_scalars(reference, cmp, keys={"DVA": "dva"})
    exact = attenuation_ratio(linear_amplitudes(reference, "linear"),
                              linear_amplitudes(reference, "none"))
    b = reference.bpf_index
    assert out["att_bpf_dva"] == pytest.approx(exact[b], abs=0.01)
    assert out["att_mean_other_dva"] == pytest.approx(np.mean(np.delete(exact, b)), abs=0.01)
    assert out["att_neighbours_dva"] == pytest.approx((exact[b - 1] + exact[b + 1]) / 2, abs=0.01)
    assert out["fitness_dva"] == pytest.approx(np.mean(linear_amplitudes(reference, "linear")),
                                               rel=1e-3)
    assert out["fitness_none"] == pytest.approx(np.mean(linear_amplitudes(reference, "none")),
                                                rel=1e-3)


# -- the saved results -------------------------------------------------------------------------

_RESULTS = Path(__file__).resolve().parent.parent / "data" / "results"


@pytest.mark.parametrize("name", sorted(p.name for p in _RESULTS.glob("ga_*.json")
                                        if "best_X" in json.loads(p.read_text())))
def test_every_saved_design_is_a_reproducible_steady_state_under_dop853(ref, name):
    # Independent of the fast RK4 path the GA used: scipy's DOP853 at rtol 1e-10 through
    # the same procedure (settling, windows, one-period return, twin run from a perturbed
    # start) must find the saved optimum T-periodic and reproducible.
    r = O.read_ga_result(_RESULTS / name)
    assert r.best_feasible and r.best_status == "ok"
    m2, a1, a3, a5 = r.best_X
    res = steady_state(ref, Absorber(m2, ref.zeta2, a1, a3, a5), method="reference",
                       solver="DOP853", rtol=1e-10, atol=1e-14)
    assert res.status == "ok", (name, res.status, res.return_residual, res.growth)
    if r.settings["measurement"] == "steady":   # a record GA saves whole-record amplitudes
        np.testing.assert_allclose(res.amplitudes, r.best_amplitudes, rtol=5e-4)
