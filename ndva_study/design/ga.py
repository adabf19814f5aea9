"""The genetic algorithm of the paper (Sec. 3), on pymoo, and its result files.

:class:`NDVAProblem` hands whole populations of genes (:mod:`ndva_study.design.genes`) to
the batched objective (:mod:`ndva_study.design.objective`); :func:`run_ga` runs one
seeded GA and returns a :class:`GAResult` that :func:`write_ga_result` stores atomically;
:func:`write_ga_summary` writes the best seed's result and the spread over seeds, and
:func:`write_ga_variants` every file of a set of variants (file names from
:func:`ndva_study.paths.ga_result`); :func:`run_table` puts the runs side by side.
A candidate without a valid Eq. (12) value gets a finite penalty objective with the
violated constraint ``G1 = 1``, so it can neither crash the run (no NaN reaches pymoo) nor
win it; the result counts the candidates rejected for each reason.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from pymoo.algorithms.soo.nonconvex.ga import GA
from pymoo.core.callback import Callback
from pymoo.core.problem import Problem
from pymoo.optimize import minimize

from ..checks import check_choice, check_count
from ..io import package_versions, read_json, write_json_atomic
from ..paths import RESULTS, GAFile, ga_result, repo_relative
from ..scenario import Scenario
from ..simulate import divergence_limit
from ..spectrum import Measurement
from ..status import Status
from .genes import GENES, GABounds, genes_to_design, load_bounds
from .objective import DESIGN_UNITS, DESIGN_VARIABLES, Policy, evaluate, validate_weights
from .operators import PortablePM, PortableSBX

__all__ = [
    "CROSSOVER_ETA",
    "CROSSOVER_PROB",
    "GA_MAX_WINDOWS",
    "GA_SENSITIVITY_MARGIN",
    "MUTATION_ETA",
    "GAResult",
    "NDVAProblem",
    "operator_settings",
    "optimiser_scenario",
    "read_ga_result",
    "run_ga",
    "run_table",
    "summarise_results",
    "variation",
    "write_ga_result",
    "write_ga_summary",
    "write_ga_variants",
]


#: The GA's variation operators, pymoo's real-coded defaults (the paper names only
#: "selection, crossover, and mutation"); every breeding optimiser of the study uses them.
CROSSOVER_PROB = 0.9
CROSSOVER_ETA = 15.0
MUTATION_ETA = 20.0
#: Steady-state windows a GA candidate gets (11 s after the transient) before it counts as
#: not periodic: periodic candidates agree within two, so the cap only shortens the futile
#: integration of chaotic ones, which are rejected anyway.
GA_MAX_WINDOWS = 6
#: An optimum must be robustly reproducible, not just inside the chaos test's threshold:
#: an optimiser accepts a candidate only if a twin run from a perturbed start separates
#: from it at most ``sensitivity_limit / GA_SENSITIVITY_MARGIN`` times. Eq. (12) improves
#: towards the onset of a chaotic start-up, so without the margin the GA's optima sit on
#: the threshold (growth 999 against 1000), where another integrator can tip them over.
GA_SENSITIVITY_MARGIN = 10.0


def optimiser_scenario(scenario: Scenario, max_windows: int | None = GA_MAX_WINDOWS,
                       sensitivity_margin: float = GA_SENSITIVITY_MARGIN) -> Scenario:
    """The scenario an optimiser evaluates its candidates in.

    The same model and steady-state definition, with two settings of the search: at most
    ``max_windows`` steady-state windows (periodic candidates agree within two, so the cap
    only shortens the futile integration of chaotic ones), and the sensitivity limit
    divided by ``sensitivity_margin`` (:data:`GA_SENSITIVITY_MARGIN`), so that an accepted
    optimum passes the full limit with room to spare.

    Parameters
    ----------
    scenario : Scenario
        The reading's scenario.
    max_windows : int or None
        Steady-state windows per candidate (None keeps the scenario's).
    sensitivity_margin : float
        Factor (≥ 1) by which the optimiser's sensitivity limit is stricter (-).

    Returns
    -------
    Scenario

    Raises
    ------
    ValueError
        For a margin below 1 or not finite.
    """
    if not (math.isfinite(sensitivity_margin) and sensitivity_margin >= 1.0):
        raise ValueError(f"sensitivity_margin: expected a number >= 1, got "
                         f"{sensitivity_margin!r}")
    changes: dict[str, Any] = {
        "sensitivity_limit": scenario.settings.sensitivity_limit / float(sensitivity_margin)}
    if max_windows is not None:
        changes["max_windows"] = int(max_windows)
    return scenario.with_values(**changes)


def variation(crossover_prob: float = CROSSOVER_PROB, crossover_eta: float = CROSSOVER_ETA,
              mutation_eta: float = MUTATION_ETA) -> dict[str, Any]:
    """The crossover and mutation operators, as keyword arguments of a pymoo algorithm.

    Parameters
    ----------
    crossover_prob : float
        Probability of simulated binary crossover (SBX) for a pair of parents (-).
    crossover_eta : float
        SBX distribution index (-): larger keeps children nearer their parents.
    mutation_eta : float
        Polynomial mutation distribution index (-); each gene mutates with probability
        1/n_var.

    Returns
    -------
    dict
        ``{"crossover": SBX(...), "mutation": PM(...), "eliminate_duplicates": True}``.
    """
    # pymoo's SBX and PM, with powers that are the same bits on every CPU.
    return {"crossover": PortableSBX(prob=crossover_prob, eta=crossover_eta),
            "mutation": PortablePM(eta=mutation_eta), "eliminate_duplicates": True}


def operator_settings(crossover_prob: float = CROSSOVER_PROB,
                      crossover_eta: float = CROSSOVER_ETA,
                      mutation_eta: float = MUTATION_ETA) -> dict[str, Any]:
    """The operators of :func:`variation` as plain data, for result files.

    Parameters
    ----------
    crossover_prob, crossover_eta, mutation_eta : float
        As for :func:`variation`.
    """
    return {"crossover": {"name": "SBX", "prob": crossover_prob, "eta": crossover_eta},
            "mutation": {"name": "PM", "eta": mutation_eta, "prob": "1/n_var"},
            "eliminate_duplicates": True}


class NDVAProblem(Problem):
    """pymoo problem over the genes ``(mu, r, log_x3, log_x5)``, one objective Eq. (12).

    Vectorised: each ``_evaluate`` call takes the whole population and evaluates it in
    chunks of ``chunk`` rows on the fast path. Constraints (pymoo ``G <= 0``):

    * ``G0``: :func:`k_eff_constraint` (positive tangent stiffness for every stroke);
    * ``G1``: 0 where Eq. (12) has a valid value, 1 where not (see :func:`evaluate`).

    A candidate without a value gets the finite penalty objective
    ``divergence_limit(scenario)`` (m), far above any real response, so no NaN or inf
    reaches pymoo. The statuses of every evaluated candidate are counted in
    :attr:`status_counts` (indexed by :class:`~ndva_study.status.Status` code).

    Parameters
    ----------
    scenario : Scenario
        Primary, excitation and ``zeta2`` (the ζ of Eq. (7)).
    bounds : GABounds, optional
        The gene box and the sign of a3; default :func:`load_bounds`.
    weights : array_like, optional
        ``w_i`` of Eq. (12), one per harmonic; default Eq. (13)'s ``1/n``.
    measurement : {"steady", "record"}
        As for :func:`evaluate`.
    not_converged : {"reject", "keep"}
        As for :func:`evaluate`; a response that is not periodic is always rejected.
    chunk : int
        Rows per simulation call.

    Raises
    ------
    ValueError
        On bad weights.
    """

    def __init__(self, scenario: Scenario, bounds: GABounds | None = None,
                 weights: ArrayLike | None = None, measurement: Measurement = "steady",
                 not_converged: Policy = "reject", chunk: int = 256) -> None:
        self.ga_bounds = load_bounds() if bounds is None else bounds
        super().__init__(n_var=4, n_obj=1, n_ieq_constr=2, xl=self.ga_bounds.xl,
                         xu=self.ga_bounds.xu)
        self.scenario = scenario
        self.weights = validate_weights(weights, scenario)
        self.measurement = measurement
        self.not_converged = not_converged
        self.chunk = int(chunk)
        self.penalty = divergence_limit(scenario)
        self.status_counts = np.zeros(len(Status), dtype=np.int64)

    def _evaluate(self, x, out, *args, **kwargs):
        X = genes_to_design(x, self.scenario, self.ga_bounds.a3_sign)
        ev = evaluate(X, self.scenario, self.weights, self.measurement,
                      not_converged=self.not_converged, k_eff_margin=self.ga_bounds.k_eff_margin,
                      chunk=self.chunk)
        g0 = np.where(np.isfinite(ev.k_eff_g), ev.k_eff_g, 1e6)
        out["F"] = np.where(ev.valid, ev.fitness, self.penalty)[:, None]
        out["G"] = np.column_stack([g0, np.where(ev.valid, 0.0, 1.0)])
        self.status_counts += np.bincount(ev.status, minlength=len(Status))


class _History(Callback):
    """Per generation: best and mean Eq. (12) of the feasible population, status counts."""

    def __init__(self) -> None:
        super().__init__()
        self.rows: list[dict[str, Any]] = []

    def notify(self, algorithm) -> None:
        F = algorithm.pop.get("F")[:, 0]
        cv = algorithm.pop.get("CV")[:, 0]
        feas = cv <= 0.0
        counts = algorithm.problem.status_counts
        row = {
            "n_gen": int(algorithm.n_gen),
            "n_evals": int(algorithm.evaluator.n_eval),
            "best": float(F[feas].min()) if feas.any() else math.nan,
            "mean": float(F[feas].mean()) if feas.any() else math.nan,
            "n_feasible": int(feas.sum()),
        }
        for st in Status:
            row[f"status_{st.slug}"] = int(counts[st])
        self.rows.append(row)


@dataclass(frozen=True, eq=False, kw_only=True)
class GAResult:
    """One seeded GA run of the NDVA design (paper Sec. 3).

    Attributes
    ----------
    scenario_name : str
    seed : int
    best_X : ndarray, shape (4,)
        Best design ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
    best_genes : ndarray, shape (4,)
        Its genes ``(mu, r, log_x3, log_x5)``.
    best_fitness : float
        Eq. (12) of ``best_X`` (m); NaN when no valid candidate was found.
    best_feasible : bool
        False when the run found no candidate satisfying every constraint.
    best_amplitudes : ndarray, shape (n_harmonics,)
        x1 amplitudes (m) of the best design.
    best_status : Status
        Measurement status of the best design (its label in result files).
    best_stroke : float
        Its largest absorber stroke (m) in the steady state (NaN for "record").
    history : dict of ndarray
        Per generation: ``n_gen``, ``n_evals`` (cumulative), ``best`` and ``mean`` Eq. (12)
        over the feasible part of the population (NaN if none), ``n_feasible``, and the
        cumulative count of each evaluation status (``status_<name>``).
    n_evals : int
        Candidates evaluated (pymoo's count; duplicates are eliminated first).
    status_counts : dict
        Evaluation statuses over the whole run.
    settings : dict
        Everything that defines the run: population, generations, operators, bounds,
        weights, measurement, not-converged policy, scenario path.
    wall_time : float
        Seconds for the GA (simulations included, result assembly excluded); not written
        to result files (NaN after :func:`read_ga_result`), so reruns give identical files.
    versions : dict
        :func:`ndva_study.io.package_versions`.
    active_bounds : list of str
        The bounds of the gene box the best design sits on (:meth:`GABounds.active`):
        where it is not empty, the optimum is limited by the box.
    """

    scenario_name: str
    seed: int
    best_X: NDArray
    best_genes: NDArray
    best_fitness: float
    best_feasible: bool
    best_amplitudes: NDArray
    best_status: Status
    best_stroke: float
    history: dict[str, NDArray]
    n_evals: int
    status_counts: dict[str, int]
    settings: dict[str, Any]
    wall_time: float
    versions: dict[str, str]
    active_bounds: list[str] = field(default_factory=list)

    @property
    def best(self) -> dict[str, float]:
        """Best design as ``{"m2": ..., "a1": ..., "a3": ..., "a5": ...}``."""
        return dict(zip(DESIGN_VARIABLES, map(float, self.best_X), strict=True))

    def to_dict(self) -> dict[str, Any]:
        """Plain dictionary (JSON-ready through :func:`ndva_study.io.to_jsonable`)."""
        d = dataclasses.asdict(self)
        d["best"] = self.best
        d["best_status"] = self.best_status.label
        d["best_genes_named"] = dict(zip(GENES, map(float, self.best_genes), strict=True))
        d["units"] = {**DESIGN_UNITS, "best_fitness": "m", "best_amplitudes": "m",
                      "best_stroke": "m"}
        # Timings vary run to run; they belong to `make bench`, not to a result file.
        d.pop("wall_time")
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> GAResult:
        """Inverse of :meth:`to_dict` (JSON nulls become NaN)."""
        def arr(v: Any) -> NDArray:
            return np.array([np.nan if x is None else x for x in v], dtype=float)

        def num(v: Any) -> float:
            return math.nan if v is None else float(v)

        hist = {k: (np.asarray(v, dtype=np.int64) if k.startswith(("n_", "status_"))
                    else arr(v)) for k, v in d["history"].items()}
        return cls(
            scenario_name=d["scenario_name"], seed=int(d["seed"]), best_X=arr(d["best_X"]),
            best_genes=arr(d["best_genes"]), best_fitness=num(d["best_fitness"]),
            best_feasible=bool(d["best_feasible"]),
            best_amplitudes=arr(d["best_amplitudes"]),
            best_status=Status.from_label(d["best_status"]),
            best_stroke=num(d["best_stroke"]), history=hist, n_evals=int(d["n_evals"]),
            status_counts={k: int(v) for k, v in d["status_counts"].items()},
            settings=dict(d["settings"]), wall_time=float(d.get("wall_time", math.nan)),
            versions=dict(d["versions"]), active_bounds=list(d.get("active_bounds", [])),
        )


def run_ga(scenario: Scenario, seed: int, pop_size: int = 50, n_gen: int = 50, *,
           bounds: GABounds | None = None, weights: ArrayLike | None = None,
           measurement: Measurement = "steady", not_converged: Policy = "reject",
           crossover_eta: float = CROSSOVER_ETA, crossover_prob: float = CROSSOVER_PROB,
           mutation_eta: float = MUTATION_ETA, chunk: int = 256, verbose: bool = True,
           scenario_path: str | None = None,
           max_windows: int | None = GA_MAX_WINDOWS,
           sensitivity_margin: float = GA_SENSITIVITY_MARGIN) -> GAResult:
    """One seeded run of pymoo's single-objective GA on :class:`NDVAProblem`.

    The operators are pymoo's real-coded defaults (the paper names only "selection,
    crossover, and mutation"): uniform random initial population in the gene box, binary
    tournament selection (feasible before infeasible, then lower Eq. (12)), simulated
    binary crossover (``crossover_prob``, ``crossover_eta``), polynomial mutation
    (``mutation_eta``), elitist (μ + λ) survival with as many offspring as parents, and
    elimination of duplicate genes.

    Parameters
    ----------
    scenario : Scenario
    seed : int
        Seed of pymoo's ``numpy.random.Generator``; the simulations are deterministic, so
        the same seed and settings give the same result.
    pop_size, n_gen : int
        Population size and number of generations (the initial population is generation 1).
    bounds : GABounds, optional
        Default :func:`load_bounds` (``data/ga_bounds.toml``).
    weights, measurement, not_converged, chunk
        As for :func:`evaluate`.
    crossover_eta, crossover_prob, mutation_eta : float
        Variation operators (-), as for :func:`variation`.
    verbose : bool
        Print pymoo's per-generation progress table (turn off in notebooks).
    scenario_path : str, optional
        Recorded in the settings.
    max_windows : int or None
        Steady-state windows a candidate gets before it counts as not periodic (default 6,
        11 s after the transient); None keeps the scenario's. Periodic candidates agree
        within two windows, so the cap only shortens the futile integration of chaotic
        ones, which are rejected anyway, and roughly halves the GA's time.
    sensitivity_margin : float
        The optimiser's sensitivity limit is the scenario's divided by this
        (:func:`optimiser_scenario`), so that the optimum is robustly reproducible.

    Returns
    -------
    GAResult

    Raises
    ------
    ValueError
        For a ``pop_size``, ``n_gen`` or ``seed`` that is not a whole number (positive,
        non-negative for the seed), or bad weights.
    RuntimeError
        If the best design does not re-evaluate to the value the GA saw.
    """
    check_count(pop_size, "pop_size")
    check_count(n_gen, "n_gen")
    check_count(seed, "seed", minimum=0)
    check_choice(measurement, "measurement", Measurement)
    check_choice(not_converged, "not_converged", Policy)
    bounds = load_bounds() if bounds is None else bounds
    w = validate_weights(weights, scenario)
    scenario = optimiser_scenario(scenario, max_windows, sensitivity_margin)
    problem = NDVAProblem(scenario, bounds, w, measurement, not_converged, chunk)
    algorithm = GA(pop_size=int(pop_size),
                   **variation(crossover_prob, crossover_eta, mutation_eta))
    callback = _History()
    t0 = time.perf_counter()
    res = minimize(problem, algorithm, ("n_gen", int(n_gen)), seed=int(seed), verbose=verbose,
                   callback=callback, return_least_infeasible=True)
    wall = time.perf_counter() - t0

    genes = np.asarray(res.X, dtype=float).reshape(4)
    X = genes_to_design(genes, scenario, bounds.a3_sign)
    ev = evaluate(X, scenario, w, measurement, not_converged=not_converged,
                  k_eff_margin=bounds.k_eff_margin, chunk=chunk)
    feasible = bool(ev.valid[0] and ev.k_eff_g[0] <= 0)
    best_f = float(ev.fitness[0]) if feasible else math.nan
    if feasible and best_f != float(res.F[0]):
        raise RuntimeError(  # the fast path must be deterministic for seeds to mean anything
            f"re-evaluating the GA's best design gave Eq. (12) = {best_f!r}, the GA saw "
            f"{float(res.F[0])!r}; expected identical values"
        )
    hist = {k: np.array([row[k] for row in callback.rows]) for k in callback.rows[0]}
    settings = {
        "algorithm": "pymoo GA", "pop_size": int(pop_size), "n_gen": int(n_gen),
        "n_offsprings": int(pop_size), "sampling": "FloatRandomSampling",
        "selection": "TournamentSelection(comp_by_cv_and_fitness)",
        **operator_settings(crossover_prob, crossover_eta, mutation_eta),
        "survival": "FitnessSurvival (elitist mu+lambda)",
        "bounds": bounds.as_dict(), "genes": list(GENES), "weights": w.tolist(),
        "measurement": measurement, "not_converged": not_converged, "chunk": int(chunk),
        "sensitivity_margin": float(sensitivity_margin),
        "penalty_objective": problem.penalty, "scenario_path": (None if scenario_path is None
                                                     else repo_relative(scenario_path)),
        "scenario": _scenario_record(scenario),
    }
    counts = {st.slug: int(problem.status_counts[st]) for st in Status}
    return GAResult(
        scenario_name=scenario.name, seed=int(seed), best_X=X[0], best_genes=genes,
        best_fitness=best_f, best_feasible=feasible, best_amplitudes=ev.amplitudes[0],
        best_status=Status(int(ev.status[0])), best_stroke=float(ev.stroke[0]),
        history=hist, n_evals=int(res.algorithm.evaluator.n_eval), status_counts=counts,
        settings=settings, wall_time=wall, versions=package_versions(),
        active_bounds=bounds.active(genes),
    )


def _scenario_record(s: Scenario) -> dict[str, Any]:
    keys = ("m1", "k1", "zeta1", "m2", "k2", "zeta2", "a1", "a3", "a5", "f", "F0", "n_blades",
            "steps_per_period", "settle_time_constants", "window_periods", "max_windows",
            "steady_rtol", "steady_atol", "periodic_tol", "start_perturbation",
            "sensitivity_limit", "t_end")
    return {k: s.value(k) for k in keys}


def write_ga_result(result: GAResult, path: str | Path) -> Path:
    """Write ``result`` as JSON atomically (temporary file, then rename).

    Parameters
    ----------
    result : GAResult
        The run; its ``wall_time`` is left out, so reruns give identical files.
    path : str or pathlib.Path
        The target file.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    return write_json_atomic(path, result.to_dict())


def read_ga_result(path: str | Path) -> GAResult:
    """Read a :class:`GAResult` written by :func:`write_ga_result`.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    GAResult
        With ``wall_time`` NaN and JSON nulls as NaN.
    """
    return GAResult.from_dict(read_json(path))


def summarise_results(results: Sequence[GAResult]) -> dict[str, Any]:
    """Spread over seeds: min / median / max of the fitness and of every design variable.

    Parameters
    ----------
    results : sequence of GAResult
        Runs of one scenario and one set of settings, typically one per seed.

    Returns
    -------
    dict
        ``spread`` (per quantity ``{"min", "median", "max"}`` over the runs, NaN ignored;
        None when no run has a finite value), ``runs`` (one flat row per run), ``best_seed``
        and ``best`` of the run with the lowest feasible Eq. (12), and the first run's
        ``settings`` and ``versions``.

    Raises
    ------
    ValueError
        If ``results`` is empty.
    """
    if not results:
        raise ValueError("results: expected at least one GAResult, got none")
    rows = [_result_row(r) for r in results]
    keys = ["best_fitness", *DESIGN_VARIABLES, *GENES, "best_stroke", "n_evals"]
    spread = {}
    for k in keys:
        v = np.array([row[k] for row in rows], dtype=float)
        spread[k] = {"min": float(np.nanmin(v)), "median": float(np.nanmedian(v)),
                     "max": float(np.nanmax(v))} if np.any(np.isfinite(v)) else None
    best = min(results, key=lambda r: r.best_fitness if r.best_feasible else math.inf)
    return {"scenario_name": results[0].scenario_name, "n_runs": len(results),
            "seeds": [r.seed for r in results], "spread": spread, "runs": rows,
            "best_seed": best.seed, "best": best.best,
            "settings": {k: v for k, v in results[0].settings.items() if k != "scenario"},
            "versions": results[0].versions}


def write_ga_summary(results: Sequence[GAResult], variant: str,
                     folder: str | Path = RESULTS) -> dict[str, Any]:
    """Write the best seed's result and the spread over seeds of one GA variant.

    The one writer of ``ga_<reading><tag>_best.json`` (:func:`write_ga_result` of the run
    with the lowest feasible Eq. (12)) and ``..._summary.json``
    (:func:`summarise_results`), named by :func:`ndva_study.paths.ga_result`; each seed's
    own file is ``write_ga_result(r, ga_result(reading, variant, r.seed, folder))``.

    Parameters
    ----------
    results : sequence of GAResult
        The variant's runs, one per seed, all of one reading (their ``scenario_name``).
    variant : str
        The GA variant (``"equal"``, ``"free"``, ...; see
        :func:`ndva_study.paths.ga_result`).
    folder : str or pathlib.Path
        Where the files go; default ``data/results``.

    Returns
    -------
    dict
        The summary written (:func:`summarise_results`).

    Raises
    ------
    ValueError
        If ``results`` is empty or mixes readings, or ``variant`` is not a variant name.
    """
    summary = summarise_results(results)
    reading = results[0].scenario_name
    mixed = sorted({r.scenario_name for r in results} - {reading})
    if mixed:
        raise ValueError(f"results: expected runs of one reading, got {reading!r} and "
                         f"{mixed[0]!r}")
    best = next(r for r in results if r.seed == summary["best_seed"])
    write_ga_result(best, ga_result(reading, variant, GAFile.BEST, folder))
    write_json_atomic(ga_result(reading, variant, GAFile.SUMMARY, folder), summary)
    return summary


def write_ga_variants(variants: Mapping[str, Sequence[GAResult]],
                      folder: str | Path = RESULTS) -> list[Path]:
    """Write every file of a set of GA variants: each seed's result, the best, the summary.

    The layout of ``data/results`` for the GA (:func:`ndva_study.paths.ga_result`): per
    variant, ``ga_<reading><tag>_seed<n>.json`` for each run (:func:`write_ga_result`),
    then ``..._best.json`` and ``..._summary.json`` (:func:`write_ga_summary`). A variant
    without runs writes nothing.

    Parameters
    ----------
    variants : mapping of str to sequence of GAResult
        Variant name (``"equal"``, ``"free"``, ``"relative"``, ``"wide"``, ...) to its
        runs, one per seed, all of one reading.
    folder : str or pathlib.Path
        Where the files go; default ``data/results``.

    Returns
    -------
    list of pathlib.Path
        The files written, in the order written.

    Raises
    ------
    ValueError
        For a variant that is not a variant name, or whose runs mix readings.
    """
    written = []
    for variant, results in variants.items():
        for r in results:
            written.append(write_ga_result(r, ga_result(r.scenario_name, variant, r.seed,
                                                        folder)))
        if results:
            write_ga_summary(results, variant, folder)
            reading = results[0].scenario_name
            written += [ga_result(reading, variant, GAFile.BEST, folder),
                        ga_result(reading, variant, GAFile.SUMMARY, folder)]
    return written


def run_table(variants: Mapping[str, Sequence[GAResult]]) -> pd.DataFrame:
    """The best design of each GA run, and the candidates it rejected, one row per run.

    Parameters
    ----------
    variants : mapping of str to sequence of GAResult
        A name for each set of runs (e.g. ``"equal mass"``) to its runs, one per seed.

    Returns
    -------
    pandas.DataFrame
        Index ``(variant, seed)``; ``best_fitness`` (Eq. (12) of the best design, m),
        ``m2`` (kg), ``a1`` (N/m), ``a3`` (N/m³), ``a5`` (N/m⁵), ``status`` (the best
        design's :attr:`Status.label`), one column per rejection reason (every
        :class:`~ndva_study.status.Status` but ``OK``, by its slug: candidates of the run
        with that status), and ``rejected`` (the nonzero counts in words, e.g.
        ``"1 not converged, 32 k_eff <= 0"``; ``"none"`` when nothing was rejected).

    Raises
    ------
    ValueError
        If no variant has a run.
    """
    rows = []
    for variant, results in variants.items():
        for r in results:
            m2, a1, a3, a5 = map(float, r.best_X)
            rejected = {st: int(r.status_counts.get(st.slug, 0)) for st in Status
                        if st is not Status.OK}
            rows.append({"variant": variant, "seed": r.seed,
                         "best_fitness": float(r.best_fitness), "m2": m2, "a1": a1,
                         "a3": a3, "a5": a5, "status": r.best_status.label,
                         **{st.slug: n for st, n in rejected.items()},
                         "rejected": ", ".join(f"{n} {st.label}" for st, n in rejected.items()
                                               if n) or "none"})
    if not rows:
        raise ValueError(f"variants: expected at least one GA run, got {dict(variants)!r}")
    return pd.DataFrame(rows).set_index(["variant", "seed"])


def _result_row(r: GAResult) -> dict[str, Any]:
    return {"seed": r.seed, "best_fitness": r.best_fitness, "best_feasible": r.best_feasible,
            "best_status": r.best_status.label, **r.best,
            **dict(zip(GENES, map(float, r.best_genes), strict=True)),
            "best_stroke": r.best_stroke, "n_evals": r.n_evals,
            "active_bounds": "; ".join(r.active_bounds),
            **{f"n_{k}": v for k, v in r.status_counts.items()}}
