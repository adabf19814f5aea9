"""A reading's GA runs: the paper's equal absorber mass and the mass free, per seed.

Each reading of the paper (:mod:`ndva_study.readings`) is optimised by the GA of the paper
(:func:`ndva_study.design.ga.run_ga`, Eq. (12)-(13)) in two variants
(:data:`VARIANTS`): at Table 1's mass ratio ``m2/m1 = 0.055``, the paper's "same absorber
mass", and with the mass free in the box of ``data/ga_bounds.toml``
(:func:`variant_setup`). :func:`ga_run` is one run; :func:`ga_task` is one run as a
sweep's task (reading × variant × seed, ``data/sweeps/readings_ga.toml``), writing its
:class:`~ndva_study.design.ga.GAResult` where :func:`read_ga_runs` finds it again, checked
to be the reading's at the settings asked for.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from ..design.ga import GAResult, read_ga_result, run_ga, write_ga_result
from ..design.genes import GABounds, load_bounds, with_fixed_mass_ratio
from ..errors import DataError
from ..io import write_json_atomic
from ..paper import TABLE1
from ..paths import ga_result
from ..scenario import Scenario
from ..tuning import tuned_scenario

__all__ = [
    "VARIANTS",
    "ga_record",
    "ga_run",
    "ga_task",
    "ga_variants",
    "read_ga_runs",
    "variant_setup",
]


#: The GA variants of every reading: the paper's equal absorber mass, and the mass free.
VARIANTS = ("equal", "free")


def variant_setup(scenario: Scenario, variant: str, bounds: GABounds | None = None
                  ) -> tuple[Scenario, GABounds]:
    """The scenario and gene box a GA variant runs in.

    ``"equal"``: the reading's scenario with ``m2/m1`` set to Table 1's 0.055 (when it
    differs) and the mass-ratio gene pinned to it; ``"free"``: the reading's scenario and
    the whole box.

    Parameters
    ----------
    scenario : Scenario
        The reading's scenario.
    variant : {"equal", "free"}
        The GA variant.
    bounds : GABounds, optional
        Default :func:`ndva_study.design.genes.load_bounds`.

    Returns
    -------
    (Scenario, GABounds)

    Raises
    ------
    ValueError
        For a variant not in :data:`VARIANTS`.
    """
    bounds = load_bounds() if bounds is None else bounds
    if variant not in VARIANTS:
        raise ValueError(f"variant = {variant!r}: expected one of {VARIANTS}")
    if variant == "free":
        return scenario, bounds
    mu = TABLE1["mu"]
    equal_s = scenario if math.isclose(scenario.mu, mu, rel_tol=1e-9) else \
        tuned_scenario(scenario, "bpf", mu=mu)
    return equal_s, with_fixed_mass_ratio(bounds, mu)


def ga_run(scenario: Scenario, variant: str, seed: int, pop_size: int = 50, n_gen: int = 50,
           bounds: GABounds | None = None) -> GAResult:
    """One GA run of a reading: one variant, one seed (what :func:`ga_variants` runs).

    Parameters
    ----------
    scenario : Scenario
        The reading's scenario (its ``m2/m1`` is set to 0.055 for the equal-mass GA).
    variant : {"equal", "free"}
        The paper's equal absorber mass (the mass-ratio gene fixed at Table 1's 0.055), or
        the bounds' mass range (``data/ga_bounds.toml``).
    seed : int
        The GA's seed.
    pop_size, n_gen : int
        Population and generations.
    bounds : GABounds, optional
        Default :func:`ndva_study.design.genes.load_bounds`.

    Returns
    -------
    GAResult

    Raises
    ------
    ValueError
        For a variant not in :data:`VARIANTS`.
    """
    bounds = load_bounds() if bounds is None else bounds
    s, b = variant_setup(scenario, variant, bounds)
    return run_ga(s, int(seed), pop_size=pop_size, n_gen=n_gen, bounds=b, verbose=False)


def ga_variants(scenario: Scenario, seeds: Sequence[int], pop_size: int = 50,
                n_gen: int = 50, bounds: GABounds | None = None,
                progress: bool = False) -> dict[str, list[GAResult]]:
    """The GA at the paper's equal absorber mass and with the mass free, per seed.

    ``"equal"`` fixes the mass-ratio gene at Table 1's 0.055 (the paper: "for a fair
    comparison, both models use the same absorber mass"); ``"free"`` keeps the bounds'
    mass range (``data/ga_bounds.toml``).

    Parameters
    ----------
    scenario : Scenario
        The reading's scenario (its ``m2/m1`` is set to 0.055 for the equal-mass GA).
    seeds : sequence of int
        One GA run per seed and variant.
    pop_size, n_gen : int
        Population and generations of each run.
    bounds : GABounds, optional
        Default :func:`ndva_study.design.genes.load_bounds`.
    progress : bool
        Print one line per run.

    Returns
    -------
    dict
        ``{"equal": [GAResult, ...], "free": [...]}``, in seed order.
    """
    bounds = load_bounds() if bounds is None else bounds
    out: dict[str, list[GAResult]] = {}
    for variant in VARIANTS:
        out[variant] = []
        for seed in seeds:
            r = ga_run(scenario, variant, seed, pop_size, n_gen, bounds)
            out[variant].append(r)
            if progress:
                print(f"{scenario.name}: {variant}-mass GA seed {seed}: I = "
                      f"{1e6 * r.best_fitness:.2f} um ({r.best_status.label}, {r.wall_time:.1f} s)",
                      flush=True)
    return out


def ga_task(reading: str = "reference", variant: str = "equal", seed: int = 0,
            pop_size: int = 50, n_gen: int = 50, ga_dir: str = "", results_path: str = ""
            ) -> GAResult:
    """One GA run of one reading, as a sweep's task: reading × variant × seed.

    Runs :func:`ga_run` on the reading's scenario file and writes the :class:`GAResult`
    to ``ga_result(reading, variant, seed, ga_dir)``
    (:func:`ndva_study.paths.ga_result`, :func:`ndva_study.design.ga.write_ga_result`),
    where :func:`~ndva_study.studies.across_readings.run_reading` given ``ga_dir`` finds it.

    Parameters
    ----------
    reading : str
        A reading of ``data/readings.toml``.
    variant : {"equal", "free"}
        The GA variant.
    seed : int
        The GA's seed.
    pop_size, n_gen : int
        Population and generations.
    ga_dir : str
        The folder of the GA results (created if missing); empty: write none.
    results_path : str
        Where the scalars go, as JSON: ``fitness`` (Eq. (12), m), ``status`` (the best
        design's), ``wall_time_s`` (s, the GA's); empty: write none.

    Returns
    -------
    GAResult
    """
    from ..readings import reading_scenario

    r = ga_run(reading_scenario(reading), variant, seed, pop_size, n_gen)
    if ga_dir:
        Path(ga_dir).mkdir(parents=True, exist_ok=True)
        write_ga_result(r, ga_result(reading, variant, int(seed), ga_dir))
    if results_path:
        write_json_atomic(results_path, {"fitness": r.best_fitness,
                                         "status": r.best_status.label,
                                         "wall_time_s": round(r.wall_time, 3)})
    return r


def read_ga_runs(name: str, scenario: Scenario, seeds: Sequence[int], pop_size: int,
                  n_gen: int, ga_dir: str | Path) -> dict[str, list[GAResult]]:
    """The runs :func:`ga_task` wrote, checked to be this reading's at these settings.

    Parameters
    ----------
    name : str
        The reading.
    scenario : Scenario
        Its scenario: each run must name it.
    seeds : sequence of int
        The seeds, for each variant.
    pop_size, n_gen : int
        The budget each run must have had.
    ga_dir : str or pathlib.Path
        The folder :func:`ga_task` wrote to.

    Returns
    -------
    dict
        ``{"equal": [GAResult, ...], "free": [...]}``, in seed order.

    Raises
    ------
    DataError
        Naming a missing run, or one of another scenario, seed or budget.
    """
    out: dict[str, list[GAResult]] = {}
    for variant in VARIANTS:
        out[variant] = []
        for seed in seeds:
            path = ga_result(name, variant, int(seed), ga_dir)
            if not path.is_file():
                raise DataError(f"{path}: no GA result of reading {name!r}, {variant} mass, "
                                f"seed {seed}; expected one from ga_task (make readings)")
            r = read_ga_result(path)
            ran = (r.scenario_name, r.seed, r.settings.get("pop_size"),
                   r.settings.get("n_gen"))
            due = (scenario.name, int(seed), int(pop_size), int(n_gen))
            if ran != due:
                raise DataError(f"{path}: (scenario, seed, pop_size, n_gen) = {ran}; "
                                f"expected {due} (run the GA sweep again)")
            out[variant].append(r)
    return out


def ga_record(r: GAResult) -> dict[str, Any]:
    """A GA run as a reading saves it: no wall time.

    The records of
    :attr:`ReadingResult.ga <ndva_study.studies.reading_result.ReadingResult>`.

    Parameters
    ----------
    r : GAResult
        The run.

    Returns
    -------
    dict
        ``seed``, ``X`` (the best design: kg, N/m, N/m³, N/m⁵), ``fitness`` (Eq. (12), m),
        ``status`` (its label), ``active_bounds``, ``status_counts``, ``n_evals``; a rerun
        gives the same record.
    """
    return {"seed": r.seed, "X": [float(v) for v in r.best_X], "fitness": r.best_fitness,
            "status": r.best_status.label, "active_bounds": list(r.active_bounds),
            "status_counts": dict(r.status_counts), "n_evals": r.n_evals}

