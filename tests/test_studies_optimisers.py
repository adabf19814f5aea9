"""The optimiser comparison (ndva_study.studies.optimisers): budgets counted at the objective,
the GA equal to design.run_ga, pooled runs equal to runs alone, bad input named."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ndva_study import design as O
from ndva_study.studies import optimisers


@pytest.fixture
def counted_evaluate(monkeypatch):
    """Count every candidate that reaches Eq. (12), independently of the module's counter."""
    seen = {"rows": 0}
    real = optimisers.evaluate

    def wrapper(X, *args, **kwargs):
        seen["rows"] += np.atleast_2d(X).shape[0]
        return real(X, *args, **kwargs)

    monkeypatch.setattr(optimisers, "evaluate", wrapper)
    return seen


@pytest.mark.parametrize("optimiser", optimisers.OPTIMISERS)
def test_optimiser_respects_its_budget_and_reports_a_feasible_design(cheap, optimiser,
                                                                     counted_evaluate):
    budget = 40
    r = optimisers.run_optimiser(optimiser, cheap, seed=1, budget=budget, population=8,
                                 cma_popsize=4, max_windows=None)
    assert counted_evaluate["rows"] == r.n_evals <= budget
    assert r.n_evals >= budget - (4 if optimiser == "CMA-ES" else 8)
    assert r.trace.shape == (r.n_evals, 2)
    best = r.trace[:, 1]
    assert np.array_equal(best, np.minimum.accumulate(best))  # best so far never worsens
    assert np.array_equal(r.trace[:, 0], np.arange(1, r.n_evals + 1))
    assert math.isfinite(r.best_fitness)
    bounds = O.load_bounds()
    assert bounds.contains(r.best_genes).all()
    ev = O.evaluate(r.best_X[None, :], cheap)
    assert ev.valid[0] and ev.k_eff_g[0] <= 0
    assert ev.fitness[0] == r.best_fitness  # re-evaluates to the reported value exactly


def test_ga_of_the_comparison_is_design_run_ga(cheap):
    r = optimisers.run_optimiser("GA", cheap, seed=2, budget=24, population=8, max_windows=None)
    g = O.run_ga(cheap, seed=2, pop_size=8, n_gen=3, verbose=False, max_windows=None)
    assert r.best_fitness == g.best_fitness
    assert r.n_evals == g.n_evals


def test_pooled_comparison_gives_each_run_what_it_gives_alone(cheap):
    kw = {"budget": 24, "population": 8, "cma_popsize": 4, "max_windows": None}
    comp = optimisers.compare_optimisers(cheap, seeds=[0, 1], **kw)
    assert len(comp.runs) == 6
    for row in comp.runs.itertuples():
        alone = optimisers.run_optimiser(row.optimiser, cheap, row.seed, **kw)
        assert row.best_fitness == alone.best_fitness
        assert row.n_evals == alone.n_evals
    s = comp.summary
    assert list(s.index) == list(optimisers.OPTIMISERS)
    assert (s["best_min"] <= s["best_median"]).all() and (s["best_median"] <= s["best_max"]).all()
    assert (comp.traces.groupby(["optimiser", "seed"]).size().to_numpy()
            == comp.runs["n_evals"].to_numpy()).all()


def test_optimiser_bad_inputs(cheap):
    with pytest.raises(ValueError, match="optimiser"):
        optimisers.run_optimiser("PSO", cheap, 0)
    with pytest.raises(ValueError, match="budget"):
        optimisers.run_optimiser("GA", cheap, 0, budget=5, population=8)
    with pytest.raises(ValueError, match="seed"):
        optimisers.run_optimiser("DE", cheap, -1)
    with pytest.raises(ValueError, match="seeds"):
        optimisers.compare_optimisers(cheap, seeds=[])
    with pytest.raises(ValueError, match="optimisers"):
        optimisers.compare_optimisers(cheap, seeds=[0], optimisers=["GA", "PSO"])


def test_cmaes_of_the_comparison_is_the_portable_cmaes_and_repeats_to_the_bit(cheap):
    kw = {"budget": 24, "cma_popsize": 4, "max_windows": None}
    a = optimisers.run_optimiser("CMA-ES", cheap, 3, **kw)
    b = optimisers.run_optimiser("CMA-ES", cheap, 3, **kw)
    assert a.trace.tobytes() == b.trace.tobytes()
    assert a.best_genes.tobytes() == b.best_genes.tobytes()
    assert a.settings["implementation"] == "ndva_study.design.cmaes"
    assert a.settings["generations"] == 6 and a.n_evals == 24
    # The start is the seed's first four uniforms in [0, 1].
    assert a.settings["x0"] == np.random.default_rng(3).uniform(0.0, 1.0, 4).tolist()


def test_penalty_logarithm_is_log1p_without_numpys_simd_loop():
    x = np.concatenate([[0.0, 1e-300, 1e-17, 2.3e-16, 1e-8, 0.5, 1.0, 1e10, 1e300],
                        np.random.default_rng(0).exponential(3.0, 5000)])
    got = optimisers._log1p(x)
    np.testing.assert_allclose(got, np.log1p(x), rtol=1e-15, atol=0)
    order = np.argsort(x, kind="stable")
    assert np.all(np.diff(got[order]) >= 0)  # monotone: the ranking of violations kept


def test_seeds_within_counts_by_hand():
    import pandas as pd

    runs = pd.DataFrame({"optimiser": ["GA", "GA", "GA", "DE", "DE", "CMA-ES"],
                         "seed": [0, 1, 2, 0, 1, 0],
                         "best_fitness": [1.0005e-5, 1.0011e-5, math.nan, 1.0e-5, 2e-5, 0.9e-5],
                         "feasible": [True, True, False, True, True, True], "n_evals": 500})
    comp = optimisers.OptimiserComparison(runs=runs, traces=pd.DataFrame(), settings={})
    # 1e-5 (1 + 1e-3) = 1.001e-5: 1.0005e-5 in, 1.0011e-5 out, NaN (no design) out.
    assert comp.seeds_within(1e-5) == {"GA": 1, "DE": 1, "CMA-ES": 1}
    assert list(comp.seeds_within(1e-5)) == list(comp.summary.index)
    assert comp.seeds_within(1e-5, rtol=0.0) == {"GA": 0, "DE": 1, "CMA-ES": 1}
    assert comp.seeds_within(2e-5, rtol=0.0) == {"GA": 2, "DE": 2, "CMA-ES": 1}
    with pytest.raises(ValueError, match="target: expected a positive finite"):
        comp.seeds_within(math.nan)
    with pytest.raises(ValueError, match=r"rtol: expected a finite tolerance >= 0, got -0\.1"):
        comp.seeds_within(1e-5, rtol=-0.1)
