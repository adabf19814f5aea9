"""Enough GA seeds, and the polished best: the seed-doubling rule per reading and variant.

A GA optimum over five seeds says little about whether a sixth would find a better basin.
For every reading (``data/readings.toml``) and GA variant (the paper's equal absorber mass,
the mass free; :data:`~ndva_study.studies.across_readings.VARIANTS`), :func:`converge`
starts from the five seeds saved in ``data/results/readings/<reading>.json`` and runs seeds
5-9, then 10-19, then 20-39, with the same GA and settings (50 × 50, the variant's box), until
one doubling improves the best Eq. (12) by less than :data:`TOLERANCE` (0.5 %), or the
:data:`CAP` of 40 seeds is reached ("not converged"; :func:`doubling_rule`). The best seed
of the final set is then polished (:func:`ndva_study.studies.polish.polish`), and the
seeds' median and spread (min / max) are kept beside it as its uncertainty.

The extra GA runs are a sweep (``data/sweeps/seed_convergence.toml``): one task per
reading × variant × seed 5-39 (:func:`convergence_task`), seeds slowest, so that every
reading's earlier stages are done before a later stage is asked for. A task runs its GA
only if the doubling rule asks for its seed given the earlier seeds' saved results
(:func:`seed_needed`, the rule's one home, which :mod:`~ndva_study.studies.ga_ensemble`
shares; a missing earlier seed is run there); otherwise it returns at once. Each run is
saved in ``build/seed_convergence/`` (file names from :func:`ndva_study.paths.ga_result`,
:func:`seed_record`), where :func:`converge` finds it again.

``python -m ndva_study.studies.seed_convergence`` is the join: it writes
``data/results/seed_convergence.csv`` (:func:`convergence_table`, one row per reading and
variant) atomically, running only the GA runs no finished sweep has saved (all of them
without the sweep, one after another), so that an interrupted run resumes where it
stopped. Measured for the 11 readings × 2 variants from an empty ``build/seed_convergence/``
as one process before the sweep (130 extra GA runs; 18 December 2026, one numba thread per
process, on 2 cores that other jobs kept at a load of 4 to 6): 44 min of one process's wall
time in all, run as two processes of 25 and 19 min (some 12 s per GA run, against 5 to 8 s
on an idle core); 45 s to rebuild the table from the saved runs (the 22 polishes, 1 to 4 s
each). As the sweep, for the 15 readings (25 December 2026, one process, a load of 3 to 10
on the 2 cores): 1050 tasks in 29 min, 190 of them GA runs the rule asked for (median
6.4 s), the other 860 returning at once (median 0.1 s); then the join gave the committed
table byte for byte, running nothing.
"""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..design.ga import GAResult, optimiser_scenario, read_ga_result, write_ga_result
from ..design.genes import GABounds, design_to_genes
from ..errors import DataError
from ..io import to_jsonable, write_json_atomic, write_text_atomic
from ..paths import BUILD, READINGS_RESULTS, SEED_CONVERGENCE, SWEEPS, ga_result
from ..scenario import Scenario
from .across_readings import VARIANTS, ReadingResult, ga_run, read_reading_result, variant_setup
from .polish import PolishResult, polish

__all__ = ["CAP", "COLUMNS", "RUNS", "SPEC", "TOLERANCE", "Convergence",
           "Doubling", "SeedRecord", "converge", "convergence_table", "convergence_task",
           "doubling_rule", "main", "saved_seeds", "seed_needed", "seed_record"]

#: One doubling of the seeds must improve the best Eq. (12) by less than this (-).
TOLERANCE = 0.005
#: The most seeds per reading and variant.
CAP = 40
#: Where the extra GA runs are saved, for a resumed run.
RUNS = BUILD / "seed_convergence"
#: The sweep of the extra GA runs.
SPEC = SWEEPS / "seed_convergence.toml"
#: The table's columns.
COLUMNS = ("reading", "variant", "n_seeds", "converged", "gain_pct", "best_seed",
           "best_eq12_um", "polished_eq12_um", "polish_gain_pct", "median_eq12_um",
           "min_eq12_um", "max_eq12_um", "n_feasible", "first_best_seed",
           "first_best_eq12_um", "first_best_r", "best_r", "polished_r", "m2", "a1", "a3",
           "a5", "active_bounds", "polish_evals", "polish_converged")


@dataclass(frozen=True, kw_only=True)
class SeedRecord:
    """One seed's GA optimum.

    Attributes
    ----------
    seed : int
    X : tuple of float
        Its best design ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
    fitness : float
        Its Eq. (12) (m); ``inf`` when the run found no feasible design.
    status : str
        The design's status label (``"ok"``, ...).
    """

    seed: int
    X: tuple[float, ...]
    fitness: float
    status: str

    @classmethod
    def of(cls, run: GAResult | Mapping[str, Any]) -> SeedRecord:
        """The record of a GA run, or of a seed's entry in a reading's result file.

        Parameters
        ----------
        run : GAResult or mapping
            A run, or a mapping with ``seed``, ``X``, ``fitness`` (m, None or NaN when
            infeasible) and ``status``.
        """
        if isinstance(run, GAResult):
            seed, X, f, st = run.seed, run.best_X, run.best_fitness, run.best_status.label
            f = f if run.best_feasible else math.nan
        else:
            seed, X, f, st = run["seed"], run["X"], run["fitness"], run["status"]
        f = math.inf if f is None or not math.isfinite(float(f)) else float(f)
        return cls(seed=int(seed), X=tuple(float(v) for v in X), fitness=f, status=str(st))


@dataclass(frozen=True, kw_only=True)
class Doubling:
    """The seed-doubling rule's course.

    Attributes
    ----------
    stages : tuple of (int, float)
        ``(n_seeds, best Eq. (12) over seeds 0 .. n_seeds - 1)`` (-, m), one per stage.
    gain : float
        The last doubling's relative improvement of the best, ``1 - new / old`` (-); NaN
        when no stage had a feasible seed.
    converged : bool
        The last doubling improved the best by less than the tolerance.
    fitness : tuple of float
        Eq. (12) of every seed run (m), seed order.
    """

    stages: tuple[tuple[int, float], ...]
    gain: float
    converged: bool
    fitness: tuple[float, ...]

    @property
    def n_seeds(self) -> int:
        """The seeds of the final set."""
        return self.stages[-1][0]


def _gain(old: float, new: float) -> float:
    if math.isinf(old) and math.isinf(new):
        return math.nan
    return 1.0 - new / old


def doubling_rule(run: Callable[[range], Sequence[float]], n_start: int = 5, cap: int = CAP,
                  tolerance: float = TOLERANCE) -> Doubling:
    """Double the seeds until one doubling improves the best by less than ``tolerance``.

    Seeds ``0 .. n_start - 1`` first, then ``n .. 2n - 1`` at each stage (the last stage
    stops at ``cap``), until the best Eq. (12) of the set improves by less than
    ``tolerance`` (converged) or the set holds ``cap`` seeds (not converged).

    Parameters
    ----------
    run : callable
        ``run(range(a, b))`` gives Eq. (12) (m, ``inf`` for an infeasible seed) of seeds
        ``a .. b - 1``; it is asked for each seed once, in order.
    n_start : int
        Seeds of the first set.
    cap : int
        Largest set, more than ``n_start``.
    tolerance : float
        Relative improvement of one doubling below which the best has converged (-).

    Returns
    -------
    Doubling

    Raises
    ------
    ValueError
        For ``n_start < 1``, ``cap <= n_start``, a tolerance that is not positive, or a
        ``run`` that does not give one value per seed.
    """
    if int(n_start) != n_start or n_start < 1:
        raise ValueError(f"n_start: expected a positive whole number, got {n_start!r}")
    if int(cap) != cap or cap <= n_start:
        raise ValueError(f"cap: expected a whole number above n_start = {n_start}, got "
                         f"{cap!r}")
    if not (math.isfinite(tolerance) and tolerance > 0):
        raise ValueError(f"tolerance: expected a positive number, got {tolerance!r}")

    values: list[float] = []

    def more(a: int, b: int) -> None:
        got = [float(v) for v in run(range(a, b))]
        if len(got) != b - a:
            raise ValueError(f"run: expected {b - a} values for seeds {a}-{b - 1}, got "
                             f"{len(got)}")
        values.extend(got)

    n = int(n_start)
    more(0, n)
    stages = [(n, min(values))]
    while True:
        new = min(2 * n, int(cap))
        more(n, new)
        stages.append((new, min(values)))
        gain = _gain(stages[-2][1], stages[-1][1])
        n = new
        if gain < tolerance or n >= cap:
            # NaN (no feasible seed yet) is not below the tolerance: keep doubling.
            return Doubling(stages=tuple(stages), gain=gain, converged=bool(gain < tolerance),
                            fitness=tuple(values))


class _Asked(Exception):
    """The doubling rule asked for the seed in question."""


def seed_needed(fitness: Callable[[int], float], seed: int, n_start: int = 5,
                cap: int = CAP, tolerance: float = TOLERANCE) -> bool:
    """Whether the seed-doubling rule runs ``seed``, given the seeds before it.

    :func:`doubling_rule` itself is followed, with ``fitness`` for the seeds of the stages
    before ``seed``'s, until it asks for the stage that holds ``seed`` (needed) or stops
    before it (not needed). A seed of the first set is needed.

    Parameters
    ----------
    fitness : callable
        Seed -> its Eq. (12) (m, ``inf`` infeasible); asked only for seeds of earlier
        stages.
    seed : int
        The seed in question (≥ 0).
    n_start, cap : int
        The first set's seeds and the most seeds.
    tolerance : float
        Relative improvement below which the best has converged (-).

    Returns
    -------
    bool
    """
    def run(seeds: range) -> list[float]:
        if seed in seeds:
            raise _Asked
        return [fitness(k) for k in seeds]

    try:
        doubling_rule(run, n_start, cap, tolerance)
    except _Asked:
        return True
    return False


#: The numbers of a reading's result file (``ReadingResult.scenario``) that must be its
#: scenario's for its saved seeds to be this reading's.
_READING_KEYS = ("m1", "k1", "zeta1", "m2", "zeta2", "k2", "F0", "n_blades", "t_end")


def _differs(record: Mapping[str, Any], scenario: Scenario) -> str | None:
    """The first key of ``record`` whose value is not the scenario's (as JSON holds it)."""
    for key, saved in record.items():
        if to_jsonable(scenario.value(key)) != to_jsonable(saved):
            return key
    return None


def saved_seeds(result: ReadingResult, variant: str, scenario: Scenario, pop_size: int = 50,
                n_gen: int = 50) -> list[SeedRecord]:
    """The seeds a reading's result file holds for one variant, checked against the GA's.

    Parameters
    ----------
    result : ReadingResult
        :func:`~ndva_study.studies.across_readings.read_reading_result`.
    variant : {"equal", "free"}
        The GA variant.
    scenario : Scenario
        The reading's scenario now: the file's must be the same.
    pop_size, n_gen : int
        The GA settings the doubling runs with; the saved seeds must have used them.

    Returns
    -------
    list of SeedRecord
        Seeds ``0 .. n - 1``, in order.

    Raises
    ------
    DataError
        If the file's scenario or GA settings differ, or its seeds are not ``0 .. n - 1``.
    """
    key = _differs({k: result.scenario[k] for k in _READING_KEYS if k in result.scenario},
                   scenario)
    if key is not None:
        raise DataError(f"reading {result.name!r}: its saved result has {key} = "
                        f"{result.scenario[key]!r}, its scenario {scenario.value(key)!r}; "
                        "expected the same (run `make readings`)")
    st = result.settings
    for key, want in (("pop_size", pop_size), ("n_gen", n_gen)):
        if int(st.get(key, -1)) != int(want):
            raise DataError(f"reading {result.name!r}: saved GA {key} = {st.get(key)!r}; "
                            f"expected {want} (the seeds' settings must be the same)")
    records = [SeedRecord.of(g) for g in result.ga.get(variant, [])]
    seeds = [r.seed for r in records]
    if not records or seeds != list(range(len(seeds))):
        raise DataError(f"reading {result.name!r}: saved {variant}-mass seeds {seeds}; "
                        "expected 0 .. n - 1")
    return records


def _saved_run(path: Path, scenario: Scenario, bounds: GABounds, pop_size: int,
               n_gen: int) -> tuple[GAResult | None, str]:
    """A run saved at ``path`` if it is the run asked for, else None and why not."""
    if not path.is_file():
        return None, "none saved"
    r = read_ga_result(path)
    st = r.settings
    got = {"pop_size": st.get("pop_size"), "n_gen": st.get("n_gen"),
           "bounds": st.get("bounds")}
    want = {"pop_size": int(pop_size), "n_gen": int(n_gen),
            "bounds": to_jsonable(bounds.as_dict())}
    for key in want:
        if got[key] != want[key]:
            return None, f"its {key} was {got[key]!r}, now {want[key]!r}"
    # run_ga records the scenario its candidates were measured in, the optimiser's
    key = _differs(st.get("scenario", {}), optimiser_scenario(scenario))
    if key is not None:
        return None, f"its scenario's {key} was {st['scenario'][key]!r}"
    return r, ""


def seed_record(reading: str, variant: str, scenario: Scenario, seed: int, *,
                pop_size: int = 50, n_gen: int = 50, folder: str | Path = RUNS,
                bounds: GABounds | None = None, progress: bool = False
                ) -> tuple[SeedRecord, bool]:
    """One seed's GA run of a reading and variant: the saved one, or run now and saved.

    Parameters
    ----------
    reading : str
        The reading's name (for the run's file name, :func:`ndva_study.paths.ga_result`).
    variant : {"equal", "free"}
        The GA variant.
    scenario : Scenario
        The reading's scenario.
    seed : int
        The GA's seed.
    pop_size, n_gen : int
        Population and generations.
    folder : str or pathlib.Path
        Where the run is saved (atomically) and found again; a saved run of other GA
        settings or another scenario is stale, and run again.
    bounds : GABounds, optional
        The box before the variant pins the mass; default ``data/ga_bounds.toml``.
    progress : bool
        Print a line for a stale run and for a run made now.

    Returns
    -------
    (SeedRecord, bool)
        The seed's optimum, and whether its GA ran now.
    """
    s, b = variant_setup(scenario, variant, bounds)
    path = ga_result(reading, variant, int(seed), folder)
    r, why = _saved_run(path, s, b, pop_size, n_gen)
    if r is not None:
        return SeedRecord.of(r), False
    if progress and path.is_file():
        print(f"  {path.name} is stale ({why}): run again", flush=True)
    r = ga_run(scenario, variant, int(seed), pop_size, n_gen, bounds)
    Path(folder).mkdir(parents=True, exist_ok=True)
    write_ga_result(r, path)
    if progress:
        print(f"  {reading} {variant} seed {seed}: {1e6 * r.best_fitness:.3f} um "
              f"({r.best_status.label}, {r.wall_time:.1f} s)", flush=True)
    return SeedRecord.of(r), True


@dataclass(frozen=True, kw_only=True)
class Convergence:
    """The seed-doubling rule and the polish, for one reading and GA variant.

    Attributes
    ----------
    reading, variant : str
    doubling : Doubling
    records : tuple of SeedRecord
        Every seed of the final set.
    first : int
        Seeds saved before the doubling (the reading's own).
    polished : PolishResult
        The final set's best seed, polished.
    first_best_r, best_r, polished_r : float
        The tuning ratio ``r`` (-) of the first set's best seed, of the final set's and of
        the polished design: a change of basin (tuned to the BPF, to a higher harmonic, to
        the box's edge) shows in them.
    """

    reading: str
    variant: str
    doubling: Doubling
    records: tuple[SeedRecord, ...]
    first: int
    polished: PolishResult
    first_best_r: float
    best_r: float
    polished_r: float

    def row(self) -> dict[str, Any]:
        """One row of :data:`COLUMNS` (Eq. (12) in µm, gains in %)."""
        f = np.array([r.fitness for r in self.records])
        best = min(self.records, key=lambda r: (r.fitness, r.seed))
        first = min(self.records[:self.first], key=lambda r: (r.fitness, r.seed))
        p = self.polished
        return {"reading": self.reading, "variant": self.variant,
                "n_seeds": self.doubling.n_seeds, "converged": self.doubling.converged,
                "gain_pct": 100.0 * self.doubling.gain, "best_seed": best.seed,
                "best_eq12_um": 1e6 * best.fitness, "polished_eq12_um": 1e6 * p.fitness,
                "polish_gain_pct": 100.0 * p.gain,
                "median_eq12_um": 1e6 * float(np.median(f)),
                "min_eq12_um": 1e6 * float(f.min()), "max_eq12_um": 1e6 * float(f.max()),
                "n_feasible": int(np.isfinite(f).sum()), "first_best_seed": first.seed,
                "first_best_eq12_um": 1e6 * first.fitness,
                "first_best_r": self.first_best_r, "best_r": self.best_r,
                "polished_r": self.polished_r,
                **dict(zip(("m2", "a1", "a3", "a5"), p.X, strict=True)),
                "active_bounds": "; ".join(p.active_bounds), "polish_evals": p.n_evals,
                "polish_converged": p.converged}


def converge(reading: str, variant: str, scenario: Scenario, *,
             saved: Sequence[SeedRecord] | None = None, n_start: int = 5,
             pop_size: int = 50, n_gen: int = 50, cap: int = CAP,
             tolerance: float = TOLERANCE, folder: str | Path = RUNS,
             bounds: GABounds | None = None, progress: bool = False) -> Convergence:
    """The seed-doubling rule for one reading and variant, then the polish of its best.

    Parameters
    ----------
    reading : str
        The reading's name (for the file names of the runs).
    variant : {"equal", "free"}
        The GA variant (:func:`~ndva_study.studies.across_readings.variant_setup`).
    scenario : Scenario
        The reading's scenario.
    saved : sequence of SeedRecord, optional
        Seeds ``0 .. n - 1`` already run (:func:`saved_seeds`); ``n`` is then the first
        set. Without them, seeds ``0 .. n_start - 1`` are run too.
    n_start : int
        The first set's seeds when nothing is saved.
    pop_size, n_gen : int
        Population and generations of each GA run.
    cap : int
        The most seeds.
    tolerance : float
        Relative improvement of one doubling below which the best has converged (-).
    folder : str or pathlib.Path
        Where each run is saved, and found again by a resumed run; a saved run of other
        GA settings or another scenario is stale, and run again.
    bounds : GABounds, optional
        The box before the variant pins the mass; default ``data/ga_bounds.toml``.
    progress : bool
        Print a line per GA run and per doubling.

    Returns
    -------
    Convergence

    Raises
    ------
    DataError
        If no seed of the final set is feasible.
    """
    s, b = variant_setup(scenario, variant, bounds)
    saved = list(saved or [])
    if [r.seed for r in saved] != list(range(len(saved))):
        raise ValueError(f"saved: expected seeds 0 .. n - 1, got {[r.seed for r in saved]}")
    records: dict[int, SeedRecord] = {r.seed: r for r in saved}

    def one(seed: int) -> SeedRecord:
        if seed not in records:
            records[seed] = seed_record(reading, variant, scenario, seed, pop_size=pop_size,
                                        n_gen=n_gen, folder=folder, bounds=bounds,
                                        progress=progress)[0]
        return records[seed]

    def run(seeds: range) -> list[float]:
        out = [one(k).fitness for k in seeds]
        if progress:
            best = min(records.values(), key=lambda r: (r.fitness, r.seed))
            print(f"{reading} {variant}: seeds 0-{seeds[-1]}: best {1e6 * best.fitness:.3f} "
                  f"um (seed {best.seed})", flush=True)
        return out

    doubling = doubling_rule(run, len(saved) or n_start, cap, tolerance)
    final = [records[k] for k in range(doubling.n_seeds)]
    best = min(final, key=lambda r: (r.fitness, r.seed))
    if not math.isfinite(best.fitness):
        raise DataError(f"reading {reading!r}, {variant}-mass GA: no feasible seed in "
                        f"{doubling.n_seeds}")
    n_first = len(saved) or n_start
    first = min(final[:n_first], key=lambda r: (r.fitness, r.seed))
    p = polish(best.X, s, b)
    r_of = design_to_genes([first.X, best.X], s)[:, 1]
    return Convergence(reading=reading, variant=variant, doubling=doubling,
                       records=tuple(final), first=n_first, polished=p,
                       first_best_r=float(r_of[0]), best_r=float(r_of[1]),
                       polished_r=p.genes[1])


def convergence_task(reading: str = "reference", variant: str = "equal", seed: int = 5,
                     pop_size: int = 50, n_gen: int = 50, cap: int = CAP,
                     tolerance: float = TOLERANCE, runs_dir: str = "", results_dir: str = "",
                     results_path: str = "") -> dict[str, Any]:
    """One sweep task: one extra seed of one reading and variant, if the rule asks for it.

    The reading's saved seeds (:func:`saved_seeds`, from its result file) are the first
    set; the doubling rule is followed on them and on the extra runs saved in ``runs_dir``
    (:func:`seed_needed`; an earlier seed not saved yet is run here and saved, as
    :func:`converge` would). The seed's GA runs (:func:`seed_record`) only if the rule asks
    for it; otherwise the task returns at once.

    Parameters
    ----------
    reading : str
        A reading of ``data/readings.toml``.
    variant : {"equal", "free"}
        The GA variant.
    seed : int
        The GA's seed; one of the saved first set is never run (not needed).
    pop_size, n_gen : int
        Population and generations; the saved seeds must have used them.
    cap : int
        The most seeds.
    tolerance : float
        Relative improvement of one doubling below which the best has converged (-).
    runs_dir : str
        Where the extra runs are saved; empty: :data:`RUNS`.
    results_dir : str
        The readings' result files; empty: ``data/results/readings/``.
    results_path : str
        Where the scalars go, as JSON: ``needed``, ``fitness`` (Eq. (12), m; None when not
        needed or infeasible), ``ran`` (run here rather than found saved), ``ran_seeds``
        (the GA runs made here, earlier seeds included), ``wall_time_s`` (s); empty: write
        none.

    Returns
    -------
    dict
        The scalars.

    Raises
    ------
    DataError
        If the reading's result file does not hold this reading's seeds at these settings
        (:func:`saved_seeds`).
    """
    from ..readings import reading_scenario

    t0 = time.perf_counter()
    scenario = reading_scenario(reading)
    result = read_reading_result(Path(results_dir or READINGS_RESULTS) / f"{reading}.json")
    saved = saved_seeds(result, variant, scenario, pop_size, n_gen)
    folder = runs_dir or RUNS
    ran: list[int] = []

    def record(k: int) -> SeedRecord:
        if k < len(saved):
            return saved[k]
        rec, now = seed_record(reading, variant, scenario, k, pop_size=pop_size,
                               n_gen=n_gen, folder=folder)
        if now:
            ran.append(k)
        return rec

    k = int(seed)
    needed = k >= len(saved) and seed_needed(lambda j: record(j).fitness, k, len(saved),
                                             cap, tolerance)
    f = record(k).fitness if needed else math.nan
    out = {"needed": bool(needed), "fitness": f if math.isfinite(f) else None,
           "ran": k in ran, "ran_seeds": len(ran),
           "wall_time_s": round(time.perf_counter() - t0, 3)}
    if results_path:
        write_json_atomic(results_path, out)
    return out


def convergence_table(readings: Iterable[str] | None = None, *, folder: str | Path = RUNS,
                      results: str | Path = READINGS_RESULTS,
                      progress: bool = False) -> pd.DataFrame:
    """:func:`converge` for every reading and variant: ``seed_convergence.csv``'s table.

    Parameters
    ----------
    readings : iterable of str, optional
        Reading names; default all of ``data/readings.toml``, in file order.
    folder : str or pathlib.Path
        Where the extra GA runs are saved (:func:`converge`).
    results : str or pathlib.Path
        Where the readings' result files (their five saved seeds) are.
    progress : bool
        Print progress.

    Returns
    -------
    pandas.DataFrame
        :data:`COLUMNS`: per reading and variant ``n_seeds``, ``converged``, ``gain_pct``
        (the last doubling's improvement, %), the best seed and its Eq. (12)
        (``best_eq12_um``, µm), the polished one (µm) and the polish's gain (%), the seeds'
        median, min and max Eq. (12) (µm), the feasible seeds, the best of the first five
        seeds and its Eq. (12) (µm), the tuning ratio ``r`` (-) of that seed, of the best
        and of the polished design, the polished ``m2`` (kg), ``a1`` (N/m), ``a3``
        (N/m³), ``a5`` (N/m⁵), its active bounds, the polish's steady states
        and whether its simplex met its tolerances within the budget.
    """
    from ..readings import load_readings, reading_scenario

    names = list(load_readings()) if readings is None else list(readings)
    rows = []
    for name in names:
        result = read_reading_result(Path(results) / f"{name}.json")
        scenario = reading_scenario(name)
        for variant in VARIANTS:
            t0 = time.perf_counter()
            c = converge(name, variant, scenario,
                         saved=saved_seeds(result, variant, scenario),
                         pop_size=int(result.settings["pop_size"]),
                         n_gen=int(result.settings["n_gen"]), folder=folder,
                         progress=progress)
            row = c.row()
            rows.append(row)
            if progress:
                print(f"{name} {variant}: {row['n_seeds']} seeds, "
                      f"{'converged' if row['converged'] else 'not converged'} "
                      f"(last doubling {row['gain_pct']:.2f} %), best "
                      f"{row['best_eq12_um']:.3f} um (seed {row['best_seed']}, r = "
                      f"{row['best_r']:.3f}), polished {row['polished_eq12_um']:.3f} um "
                      f"(r = {row['polished_r']:.3f}), {time.perf_counter() - t0:.0f} s",
                      flush=True)
    return pd.DataFrame(rows, columns=list(COLUMNS))


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.studies.seed_convergence [READING ...] [--output PATH]``.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0; the table (default ``data/results/seed_convergence.csv``) is written
        atomically.
    """
    p = argparse.ArgumentParser(prog="python -m ndva_study.studies.seed_convergence",
                                description=__doc__.splitlines()[0])
    p.add_argument("readings", nargs="*", help="the readings (default: all)")
    p.add_argument("--output", type=Path, default=SEED_CONVERGENCE)
    p.add_argument("--runs-dir", type=Path, default=RUNS,
                   help="where the extra GA runs are saved and resumed from")
    a = p.parse_args(argv)
    t0 = time.perf_counter()
    table = convergence_table(a.readings or None, folder=a.runs_dir, progress=True)
    write_text_atomic(a.output, table.to_csv(index=False, float_format="%.10g",
                                             lineterminator="\n"))
    print(f"wrote {a.output} ({len(table)} rows, {time.perf_counter() - t0:.0f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
