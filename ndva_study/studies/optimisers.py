"""Does the optimiser matter? The GA against differential evolution and CMA-ES.

Each (optimiser, seed) is one run on Eq. (12) with an equal, counted number of
evaluations (:func:`run_optimiser`); :func:`compare_optimisers` runs them concurrently
and evaluates their candidates in shared batches, each run giving what it gives alone.
"""

from __future__ import annotations

import dataclasses
import math
import threading
import time
from collections.abc import Iterable, Sequence
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import dataclass
from typing import Any, Literal, get_args

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.core.problem import Problem
from pymoo.optimize import minimize
from scipy.optimize import differential_evolution
from tqdm import tqdm

from ..checks import check_choice, check_count
from ..design import cmaes
from ..design.ga import GA_MAX_WINDOWS, operator_settings, optimiser_scenario, variation
from ..design.genes import GENES, GABounds, genes_to_design, load_bounds
from ..design.objective import Evaluation, evaluate, validate_weights
from ..portable import log10
from ..scenario import Scenario
from ..simulate import divergence_limit
from ..status import Status

__all__ = [
    "OPTIMISERS",
    "Optimiser",
    "OptimiserComparison",
    "OptimiserRun",
    "compare_optimisers",
    "run_optimiser",
]

#: ln 10 (the double nearest), for natural logarithms from :func:`ndva_study.portable.log10`.
_LN10 = 2.302585092994046

#: An optimiser of question 4.
Optimiser = Literal["GA", "DE", "CMA-ES"]
#: All of them, in the order of the comparison's tables.
OPTIMISERS: tuple[str, ...] = get_args(Optimiser)


class _Pool:
    """Merges the Eq. (12) calls of concurrent runs (threads) into one batched evaluation.

    Each run's thread hands its candidates to :meth:`evaluate` and waits; when every
    active run is waiting, the last to arrive evaluates all of them in one call of
    :func:`ndva_study.design.objective.evaluate` and wakes the others. Large batches keep both
    cores busy (a batch of 20 candidates waits for its slowest row), and the result of a
    row does not depend on which rows share its batch, so every run gives what it gives
    alone.
    """

    def __init__(self, scenario: Scenario, weights: NDArray, k_eff_margin: float) -> None:
        self.scenario, self.weights, self.k_eff_margin = scenario, weights, k_eff_margin
        self._cond = threading.Condition()
        self._pending: dict[int, NDArray] = {}
        self._results: dict[int, Any] = {}
        self._active = 0
        self.n_batches = 0

    def join(self) -> int:
        """Register a run (before any run starts); returns its key."""
        with self._cond:
            self._active += 1
            return self._active - 1

    def leave(self) -> None:
        """A run has finished: it will not call :meth:`evaluate` again."""
        with self._cond:
            self._active -= 1
            self._flush_if_ready()

    def evaluate(self, key: int, X: NDArray) -> Evaluation:
        with self._cond:
            self._pending[key] = X
            self._flush_if_ready()
            while key not in self._results:
                self._cond.wait()
            out = self._results.pop(key)
        if isinstance(out, BaseException):
            raise out
        return out

    def _flush_if_ready(self) -> None:
        if not self._pending or len(self._pending) < self._active:
            return
        keys = list(self._pending)
        sizes = [self._pending[k].shape[0] for k in keys]
        try:
            ev = evaluate(np.vstack([self._pending[k] for k in keys]), self.scenario,
                          self.weights, k_eff_margin=self.k_eff_margin)
            start = 0
            for k, n in zip(keys, sizes, strict=True):
                sl = slice(start, start + n)
                self._results[k] = Evaluation(**{f.name: getattr(ev, f.name)[sl]
                                                 for f in dataclasses.fields(ev)})
                start += n
        except Exception as exc:  # every waiting run must learn of it, not hang
            for k in keys:
                self._results[k] = exc
        self.n_batches += 1
        self._pending.clear()
        self._cond.notify_all()


def _log1p(x: NDArray) -> NDArray:
    """``ln(1 + x)`` for ``x >= 0`` from the correctly rounded ``log10``, not NumPy's SIMD loop.

    ``log10(u) ln10 x / (u - 1)`` with ``u = 1 + x`` (Goldberg's form, accurate where ``u``
    rounds) and ``x`` itself where ``u`` rounds to 1: ``numpy.log1p``'s last bit follows
    the CPU, and the CMA-ES and DE rank infeasible candidates by it.
    """
    u = 1.0 + x
    d = u - 1.0
    return np.where(d == 0.0, x, log10(u) * _LN10 * (x / np.where(d == 0.0, 1.0, d)))


class _Counted:
    """Eq. (12) over gene rows, counting every candidate and keeping the best feasible."""

    def __init__(self, scenario: Scenario, bounds: GABounds, weights: NDArray,
                 pool: _Pool | None = None) -> None:
        self.scenario, self.bounds, self.weights = scenario, bounds, weights
        self.penalty = divergence_limit(scenario)
        self.pool = pool
        self.key = -1 if pool is None else pool.join()
        self.n_evals = 0
        self.best = math.inf
        self.best_genes = np.full(4, np.nan)
        self.trace: list[tuple[int, float]] = []
        self.status_counts = np.zeros(len(Status), dtype=np.int64)

    def __call__(self, genes: NDArray) -> tuple[Evaluation, NDArray]:
        genes = np.atleast_2d(np.asarray(genes, dtype=float))
        X = genes_to_design(genes, self.scenario, self.bounds.a3_sign)
        if self.pool is None:
            ev = evaluate(X, self.scenario, self.weights, k_eff_margin=self.bounds.k_eff_margin)
        else:
            ev = self.pool.evaluate(self.key, X)
        feasible = ev.valid & (ev.k_eff_g <= 0) & self.bounds.contains(genes)
        for i in range(genes.shape[0]):  # best-so-far in evaluation order
            self.n_evals += 1
            if feasible[i] and ev.fitness[i] < self.best:
                self.best, self.best_genes = float(ev.fitness[i]), genes[i].copy()
            self.trace.append((self.n_evals, self.best))
        self.status_counts += np.bincount(ev.status, minlength=len(Status))
        return ev, feasible

    def penalised(self, genes: NDArray) -> NDArray:
        """Eq. (12), or the penalty plus ``log(1 + G0)`` of the k_eff violation if infeasible."""
        ev, feasible = self(genes)
        # log1p keeps violations of any size distinct (a clipped one would look flat).
        g0 = _log1p(np.maximum(np.nan_to_num(ev.k_eff_g, nan=1e300, posinf=1e300), 0.0))
        return np.where(feasible, ev.fitness, self.penalty + g0)


class _CountedProblem(Problem):
    """:class:`ndva_study.design.ga.NDVAProblem` on a :class:`_Counted` objective."""

    def __init__(self, objective: _Counted) -> None:
        b = objective.bounds
        super().__init__(n_var=4, n_obj=1, n_ieq_constr=2, xl=b.xl, xu=b.xu)
        self.objective = objective

    def _evaluate(self, x, out, *args, **kwargs):
        ev, _ = self.objective(x)
        g0 = np.where(np.isfinite(ev.k_eff_g), ev.k_eff_g, 1e6)
        out["F"] = np.where(ev.valid, ev.fitness, self.objective.penalty)[:, None]
        out["G"] = np.column_stack([g0, np.where(ev.valid, 0.0, 1.0)])


def _run_ga(obj: _Counted, seed: int, budget: int, population: int) -> dict[str, Any]:
    n_gen = budget // population
    algorithm = GA(pop_size=population, **variation())
    minimize(_CountedProblem(obj), algorithm, ("n_gen", n_gen), seed=seed, verbose=False)
    return {"pop_size": population, "n_gen": n_gen, **operator_settings()}


def _run_de(obj: _Counted, seed: int, budget: int, population: int) -> dict[str, Any]:
    n = len(GENES)
    mult = max(1, population // n)
    pop = mult * n
    maxiter = budget // pop - 1

    def f(x: NDArray) -> NDArray:  # scipy's vectorised call: x has shape (n_var, S)
        return obj.penalised(np.asarray(x, dtype=float).T)

    b = obj.bounds
    differential_evolution(f, list(zip(b.xl, b.xu, strict=True)), maxiter=maxiter,
                           popsize=mult, tol=0.0, atol=0.0, polish=False,
                           rng=np.random.default_rng(seed), vectorized=True,
                           updating="deferred", init="latinhypercube")
    return {"popsize": mult, "population": pop, "maxiter": maxiter, "strategy": "best1bin",
            "mutation": [0.5, 1.0], "recombination": 0.7, "init": "latinhypercube",
            "polish": False, "tol": 0.0}


def _run_cmaes(obj: _Counted, seed: int, budget: int, popsize: int,
               sigma0: float = 0.3) -> dict[str, Any]:
    b = obj.bounds
    rng = np.random.default_rng(seed)
    x0 = rng.uniform(0.0, 1.0, len(GENES))
    span = b.xu - b.xl
    # The budget alone stops the run, as tol = 0 does for DE: a flat start (every
    # candidate equally penalised) must not end it.
    res = cmaes.minimize(lambda U: obj.penalised(b.xl + U * span), x0, sigma0, rng,
                         budget - obj.n_evals, popsize=popsize, bounds=(0.0, 1.0))
    return {"popsize": popsize, "sigma0": sigma0, "x0": x0.tolist(),
            "coordinates": "genes scaled to [0, 1] over the box",
            "bounds_handling": "cma's periodic linear-quadratic box transformation",
            "implementation": "ndva_study.design.cmaes", "generations": res.generations}


_RUNNERS = {"GA": _run_ga, "DE": _run_de, "CMA-ES": _run_cmaes}


@dataclass(frozen=True, eq=False, kw_only=True)
class OptimiserRun:
    """One seeded optimiser run on Eq. (12) with a counted evaluation budget.

    Attributes
    ----------
    optimiser : str
    seed : int
    best_fitness : float
        Best feasible Eq. (12) among all evaluated candidates (m); NaN if none.
    best_genes, best_X : ndarray, shape (4,)
        Its genes and design ``(m2, a1, a3, a5)``.
    n_evals : int
        Candidates evaluated (counted at the objective).
    trace : ndarray, shape (n_evals, 2)
        ``(evaluations so far, best feasible Eq. (12) so far)``.
    wall_time : float
        Seconds (run alone; in :func:`compare_optimisers` the runs share the time).
    settings : dict
    status_counts : dict
    """

    optimiser: Optimiser
    seed: int
    best_fitness: float
    best_genes: NDArray
    best_X: NDArray
    n_evals: int
    trace: NDArray
    wall_time: float
    settings: dict[str, Any]
    status_counts: dict[str, int]


def _check_run(optimiser: Optimiser, seed: Any, budget: Any, population: Any,
               cma_popsize: Any) -> tuple[int, int, int, int]:
    check_choice(optimiser, "optimiser", Optimiser)
    seed = check_count(seed, "seed", 0)
    population = check_count(population, "population", 4)
    cma_popsize = check_count(cma_popsize, "cma_popsize", 2)
    budget = check_count(budget, "budget", 1)
    need = cma_popsize if optimiser == "CMA-ES" else population // 4 * 4
    if budget < need:
        raise ValueError(f"budget: expected at least one population ({need} evaluations) for "
                         f"{optimiser}, got {budget}")
    return seed, budget, population, cma_popsize


def _execute(optimiser: Optimiser, obj: _Counted, seed: int, budget: int, population: int,
             cma_popsize: int) -> OptimiserRun:
    t0 = time.perf_counter()
    size = cma_popsize if optimiser == "CMA-ES" else population
    try:
        settings = _RUNNERS[optimiser](obj, seed, budget, size)
    finally:
        if obj.pool is not None:
            obj.pool.leave()
    wall = time.perf_counter() - t0
    s, bounds = obj.scenario, obj.bounds
    genes = obj.best_genes
    X = (genes_to_design(genes, s, bounds.a3_sign)[0] if np.all(np.isfinite(genes))
         else np.full(4, np.nan))
    settings = {**settings, "budget": budget, "max_windows": s.settings.max_windows,
                "bounds": bounds.as_dict()}
    counts = {st.slug: int(obj.status_counts[st]) for st in Status}
    best = obj.best if math.isfinite(obj.best) else math.nan
    return OptimiserRun(optimiser=optimiser, seed=seed, best_fitness=best, best_genes=genes,
                        best_X=X, n_evals=obj.n_evals,
                        trace=np.array(obj.trace, dtype=float).reshape(-1, 2), wall_time=wall,
                        settings=settings,
                        status_counts=counts)


def run_optimiser(optimiser: Optimiser, scenario: Scenario, seed: int, budget: int = 500, *,
                  bounds: GABounds | None = None, population: int = 20, cma_popsize: int = 10,
                  max_windows: int | None = GA_MAX_WINDOWS) -> OptimiserRun:
    """One seeded run of ``"GA"``, ``"DE"`` or ``"CMA-ES"`` on Eq. (12), equal weights.

    All three search the GA's genes in its box (:func:`ndva_study.design.genes.load_bounds`)
    through one counting objective (every candidate evaluated on the batched steady-state
    path is counted, whole populations at a time), and report the best feasible Eq. (12)
    they evaluated (positive tangent stiffness, Eq. (8), and a periodic steady state).

    * ``"GA"``: pymoo's GA with the operators of :func:`ndva_study.design.ga.run_ga`,
      ``population`` individuals, ``budget // population`` generations; infeasible
      candidates via pymoo's constraints.
    * ``"DE"``: :func:`scipy.optimize.differential_evolution` (best1bin, Latin-hypercube
      start, no polishing, ``tol = atol = 0`` so it uses its whole budget), vectorised
      with deferred updating, ``population // 4 × 4`` individuals and
      ``budget // population - 1`` generations after the first; infeasible candidates get
      the penalty ``divergence_limit`` (m) plus ``log(1 + G0)`` of their k_eff violation
      (:func:`ndva_study.design.objective.k_eff_constraint`).
    * ``"CMA-ES"``: :func:`ndva_study.design.cmaes.minimize` (the tutorial's
      (μ/μ_w, λ)-CMA-ES with its default parameters, every operation CPU-independent)
      in genes scaled to [0, 1] over the box (bounds by ``cma``'s periodic
      linear-quadratic transformation, :func:`ndva_study.design.cmaes.box_transform`),
      a start drawn uniformly in the box, ``sigma0 = 0.3``, ``cma_popsize`` candidates
      per generation from standard normals of the same seeded numpy Generator, no
      stopping rule but the budget (whole generations); the same penalty as DE.

    Parameters
    ----------
    optimiser : {"GA", "DE", "CMA-ES"}
        The optimiser.
    scenario : Scenario
        Primary, excitation and ``zeta2`` (the ζ of Eq. (7)).
    seed : int
        Seed of the optimiser's random generator, non-negative.
    budget : int
        Evaluations allowed, at least one population.
    bounds : GABounds, optional
        The gene box; default :func:`ndva_study.design.genes.load_bounds`.
    population : int
        Individuals per generation of the GA and DE, at least 4 (DE uses a multiple of 4).
    cma_popsize : int
        Candidates per CMA-ES iteration, at least 2.
    max_windows : int or None
        Steady-state windows before a candidate counts as not periodic (default 6, as
        :func:`ndva_study.design.ga.run_ga`); None keeps the scenario's.

    Returns
    -------
    OptimiserRun

    Raises
    ------
    ValueError
        On an unknown optimiser, a negative seed, or a budget smaller than one population.
    """
    seed, budget, population, cma_popsize = _check_run(optimiser, seed, budget, population,
                                                       cma_popsize)
    bounds = load_bounds() if bounds is None else bounds
    s = optimiser_scenario(scenario, max_windows)
    obj = _Counted(s, bounds, validate_weights(None, s))
    return _execute(optimiser, obj, seed, budget, population, cma_popsize)


@dataclass(frozen=True, eq=False, kw_only=True)
class OptimiserComparison:
    """Optimisers over seeds at an equal evaluation budget (issue item 5).

    Attributes
    ----------
    runs : pandas.DataFrame
        One row per (optimiser, seed): ``best_fitness`` (m), ``n_evals``, ``feasible``,
        the genes and ``m2, a1, a3, a5`` of the best design, and the counts of evaluation
        statuses (``n_ok``, ``n_not_converged``, ``n_k_eff_nonpositive``, ...).
    traces : pandas.DataFrame
        Long table ``optimiser, seed, n_evals, best`` (best feasible Eq. (12) so far, m).
    settings : dict
        Per optimiser, the settings of its runs.
    wall_time : float
        Seconds for all runs together.
    n_batches : int
        Batched evaluation calls they shared.
    """

    runs: pd.DataFrame
    traces: pd.DataFrame
    settings: dict[str, Any]
    wall_time: float = math.nan
    n_batches: int = 0

    def seeds_within(self, target: float, rtol: float = 1e-3) -> dict[str, int]:
        """Per optimiser, how many of its seeds came within ``rtol`` of ``target``.

        A seed counts when its best Eq. (12) is at most ``target (1 + rtol)``: it found
        (nearly) the design of a longer run. Seeds without a feasible design never count.

        Parameters
        ----------
        target : float
            The Eq. (12) value to reach (m), e.g. the best of the long GA runs.
        rtol : float
            Relative tolerance (-), at least 0.

        Returns
        -------
        dict of str to int
            Optimiser to its number of seeds, in the order of :attr:`summary`.

        Raises
        ------
        ValueError
            For a ``target`` that is not a positive finite number or a negative or
            non-finite ``rtol``.
        """
        if not (math.isfinite(target) and target > 0):
            raise ValueError(f"target: expected a positive finite Eq. (12) value (m), got "
                             f"{target!r}")
        if not (math.isfinite(rtol) and rtol >= 0):
            raise ValueError(f"rtol: expected a finite tolerance >= 0, got {rtol!r}")
        limit = target * (1 + rtol)
        return {name: int((g["best_fitness"] <= limit).sum())
                for name, g in self.runs.groupby("optimiser", sort=False)}

    @property
    def summary(self) -> pd.DataFrame:
        """Per optimiser: min, median, max of the best Eq. (12) (m) and of evaluations."""
        g = self.runs.groupby("optimiser", sort=False)
        return pd.DataFrame({
            "n_runs": g.size(), "n_feasible": g["feasible"].sum(),
            "best_min": g["best_fitness"].min(), "best_median": g["best_fitness"].median(),
            "best_max": g["best_fitness"].max(),
            "n_evals_min": g["n_evals"].min(), "n_evals_max": g["n_evals"].max(),
        })


def compare_optimisers(scenario: Scenario, seeds: Iterable[int] = range(10),
                       budget: int = 500, *, optimisers: Sequence[str] = OPTIMISERS,
                       bounds: GABounds | None = None, population: int = 20,
                       cma_popsize: int = 10, max_windows: int | None = GA_MAX_WINDOWS,
                       progress: bool = False) -> OptimiserComparison:
    """GA, differential evolution and CMA-ES on Eq. (12) at an equal budget, over seeds.

    Each (optimiser, seed) is one :func:`run_optimiser` with ``budget`` counted
    evaluations (default 500: GA 20 × 25 generations, DE 20 × (1 + 24), CMA-ES 10 × 50).
    The runs go concurrently, one thread each, and their candidates are evaluated
    together in shared batches (see :class:`_Pool`); each run's result is the same as
    alone. 30 runs of 500 take about a minute on 2 cores.

    Parameters
    ----------
    scenario : Scenario
        Primary, excitation and ``zeta2`` (the ζ of Eq. (7)).
    seeds : iterable of int
        Seeds, each run with every optimiser; non-negative.
    budget : int
        Evaluations allowed per run, at least one population.
    optimisers : sequence of str
        Names among :data:`OPTIMISERS`.
    bounds : GABounds, optional
        The gene box; default :func:`ndva_study.design.genes.load_bounds`.
    population : int
        Individuals per generation of the GA and DE, at least 4 (DE uses a multiple of 4).
    cma_popsize : int
        Candidates per CMA-ES iteration, at least 2.
    max_windows : int or None
        Steady-state windows before a candidate counts as not periodic (default 6, as
        :func:`ndva_study.design.ga.run_ga`); None keeps the scenario's.
    progress : bool
        Show a tqdm progress bar counting finished runs.

    Returns
    -------
    OptimiserComparison
        ``.runs``, ``.traces`` and ``.summary`` (min / median / max per optimiser).

    Raises
    ------
    ValueError
        On no seeds, a negative seed, an unknown optimiser or a budget below one population.
    """
    seeds = [check_count(s, "seeds", 0) for s in seeds]
    if not seeds:
        raise ValueError("seeds: expected at least one seed, got none")
    optimisers = list(optimisers)
    if not optimisers:
        raise ValueError("optimisers: expected at least one name, got none")
    for o in optimisers:
        check_choice(o, "optimisers", Optimiser)
        _check_run(o, 0, budget, population, cma_popsize)
    bounds = load_bounds() if bounds is None else bounds
    s = optimiser_scenario(scenario, max_windows)
    w = validate_weights(None, s)
    pool = _Pool(s, w, bounds.k_eff_margin)
    jobs = [(o, seed, _Counted(s, bounds, w, pool)) for o in optimisers for seed in seeds]
    t0 = time.perf_counter()
    with ThreadPoolExecutor(max_workers=len(jobs)) as ex:
        futures = [ex.submit(_execute, o, obj, seed, int(budget), int(population),
                             int(cma_popsize)) for o, seed, obj in jobs]
        for _ in tqdm(as_completed(futures), total=len(futures), desc="runs",
                      disable=not progress):
            pass
        results = [f.result() for f in futures]
    wall = time.perf_counter() - t0
    rows, traces, settings = [], [], {}
    for r in results:
        rows.append({"optimiser": r.optimiser, "seed": r.seed, "best_fitness": r.best_fitness,
                     "n_evals": r.n_evals, "feasible": bool(np.isfinite(r.best_fitness)),
                     **dict(zip(GENES, map(float, r.best_genes), strict=True)),
                     **dict(zip(("m2", "a1", "a3", "a5"), map(float, r.best_X), strict=True)),
                     **{f"n_{k}": v for k, v in r.status_counts.items()}})
        traces.append(pd.DataFrame({"optimiser": r.optimiser, "seed": r.seed,
                                    "n_evals": r.trace[:, 0].astype(np.int64),
                                    "best": r.trace[:, 1]}))
        settings.setdefault(r.optimiser, {k: v for k, v in r.settings.items()
                                          if k not in ("x0", "generations")})
    return OptimiserComparison(runs=pd.DataFrame(rows), traces=pd.concat(traces, ignore_index=True),
                               settings=settings, wall_time=wall, n_batches=pool.n_batches)
