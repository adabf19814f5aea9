"""The verdicts of the claims that need the GA over readings sampled from the prior.

The claims about the optimised NDVA (:data:`GA_CLAIMS`: Table 1's a1, a3 and a5, the
Conclusions 1 and 2, and Conclusion 3 with the GA's part) are judged in the first
:data:`GA_READINGS` plausible readings of the same seeded sample as the claims that need no
GA (:func:`~ndva_study.studies.prior.sample_readings` with
:data:`~ndva_study.studies.sampled_verdicts.SAMPLED_SEED`: a smaller sample is the start of
a larger, so these readings are a subset of its 2000). In each, the equal-mass GA
(:func:`~ndva_study.studies.reading_ga.ga_run`, 50 × 50; the free-mass GA is only
shown beside the verdicts, and is not run here) runs with the seed rule of
:mod:`~ndva_study.studies.seed_convergence`: seeds 0-4, then doubled (5-9, 10-19) until one
doubling improves the best Eq. (12) by less than 0.5 %, at most :data:`CAP` seeds. The
best seed is polished and the claims judged on it, the seeds' spread beside it
(:func:`~ndva_study.studies.best_design.polished_evidence`,
:func:`~ndva_study.studies.verdicts.judge`), as the study judges every reading
(measurement ``both``), and each of C1, C2 and C3 also by the steady state alone and by
the paper's whole-record FFT from rest alone (``steady``, ``record``;
:func:`~ndva_study.studies.verdicts.judge_measurements`, on the best design's own record).
Over the ``n`` readings, each verdict's share (E5), the bootstrap
interval of P(reproduced) (E6) and the driver (E7) are those of
:func:`~ndva_study.studies.sampled_verdicts.sampled_table`.

The GA runs are a sweep (``data/sweeps/ensemble_ga.toml``): one task per reading × seed
(:func:`ga_seed_task`), seeds slowest, so that every reading's first stages are done before
a later stage is asked for. A task of a later stage runs only if the doubling rule asks for
its seed given the earlier seeds' saved results
(:func:`~ndva_study.studies.seed_convergence.seed_needed`, shared with the study's own
readings; a missing earlier seed is run there); otherwise it returns at once. Each run is
written atomically to ``build/sweeps/ensemble_ga/ga/`` and found again by a rerun. ``python -m
ndva_study.studies.ga_ensemble`` is the join: per reading the doubling rule on the saved
runs (a missing one is run locally), the polish and the verdicts, kept per reading in
:data:`CHECKPOINT` (resumable); then the table, whose rows follow the sampled rows of
``data/results/verdict_probability.csv`` (those are copied byte for byte).

Cap: :data:`CAP` = 20 seeds, not 40. The study's readings never needed more than 20
(``data/results/seed_convergence.csv``: 26 of 30 stopped at 10 seeds, 4 at 20, all
converged), and a cap of 40 would let a hundred readings cost up to 4000 GA runs where 20
bounds them at 2000; a reading that reaches the cap unconverged is counted and reported
(:attr:`GAVerdicts.n_capped`). In the committed run none did: 97 of the 100 readings
stopped at 10 seeds, 3 at 20.

Measured from scratch in ``make figures`` on a fresh clone (25 December 2026, 2 quiet
cores): the 1030 GA runs in 1599 s as local processes (2), the join in 115 s. On a
loopback Dask cluster of 2 one-thread workers, with other jobs keeping the machine at a
load of 2 to 6, the runs took 83 min.
"""

from __future__ import annotations

import argparse
import functools
import io
import math
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Any

import pandas as pd

from ..design.ga import GAResult, optimiser_scenario, read_ga_result, write_ga_result
from ..design.genes import design_to_genes
from ..errors import DataError
from ..io import to_jsonable, write_json_atomic, write_text_atomic
from ..paths import BUILD, SWEEPS, ga_result
from ..scenario import Scenario
from .best_design import polished_evidence
from .prior import PRIOR, UNKNOWNS, ReadingSample, load_prior, sample_readings
from .reading_ga import ga_run, variant_setup
from .sampled_verdicts import (
    SAMPLED_CLAIMS,
    SAMPLED_COLUMNS,
    SAMPLED_SEED,
    VERDICT_PROBABILITY,
    Judged,
    sampled_csv,
    sampled_table,
    summary_frame,
)
from .seed_convergence import TOLERANCE, Doubling, doubling_rule, seed_needed
from .verdicts import judge, judge_measurements, load_claims

__all__ = [
    "CAP",
    "CHECKPOINT",
    "GA_CLAIMS",
    "GA_READINGS",
    "N_START",
    "RUNS",
    "SPEC",
    "VARIANT",
    "GAVerdicts",
    "ReadingVerdicts",
    "ga_columns",
    "ga_readings",
    "ga_seed_task",
    "ga_table_rows",
    "ga_verdicts",
    "judge_reading",
    "main",
    "merged_csv",
    "saved_or_run",
    "split_table",
]

#: The claims judged on the equal-mass GA's best design, each by the study's measurement.
GA_CLAIMS: tuple[str, ...] = ("T1-a1", "T1-a3", "T1-a5", "C1", "C2", "C3")
#: Readings of the GA ensemble: the first of the sampled readings.
GA_READINGS = 100
#: The GA variant the verdicts rest on (the paper's equal absorber mass).
VARIANT = "equal"
#: Seeds of the first set, and the most seeds per reading.
N_START, CAP = 5, 20
#: Where the sweep's GA runs are saved, one file per reading and seed.
RUNS = BUILD / "sweeps" / "ensemble_ga" / "ga"
#: The sweep of the GA runs.
SPEC = SWEEPS / "ensemble_ga.toml"
#: Where the join keeps each finished reading, to resume after an interruption.
CHECKPOINT = BUILD / "ensemble" / "ga_verdicts.csv"


@functools.lru_cache(maxsize=4)
def ga_readings(n: int = GA_READINGS, seed: int = SAMPLED_SEED, prior: str = "") -> ReadingSample:
    """The first ``n`` plausible readings of the seeded sample (cached per process).

    Parameters
    ----------
    n : int
        Accepted readings.
    seed : int
        The sample's seed (the claims that need no GA use the same).
    prior : str
        The prior file; empty: ``data/prior.toml``.

    Returns
    -------
    ReadingSample
    """
    return sample_readings(load_prior(prior or PRIOR), int(n), int(seed))


def ga_columns(claims: Mapping | None = None) -> list[str]:
    """The outcome columns of the GA claims: ``"<claim>|both"``, then by each measurement.

    Parameters
    ----------
    claims : mapping of str to Claim, optional
        Default :func:`~ndva_study.studies.verdicts.load_claims`; each claim of
        :data:`GA_CLAIMS` is judged combined (``both``) and by each of its
        ``measurements`` alone.

    Returns
    -------
    list of str
        ``"T1-a1|both"``, ..., ``"C1|both"``, ``"C1|steady"``, ``"C1|record"``, ...
    """
    claims = load_claims() if claims is None else claims
    return [f"{cid}|{m}" for cid in GA_CLAIMS
            for m in (Judged.BOTH.value, *(x.value for x in claims[cid].measurements))]


def _valid(run: GAResult, scenario: Scenario, seed: int, pop_size: int, n_gen: int) -> bool:
    """A saved run is this reading's, seed and budget, in this variant's box.

    The reading by its numbers, not its name: ``sample00012`` of another sample (seed,
    prior) is another reading.
    """
    s, bounds = variant_setup(scenario, VARIANT)
    st = run.settings
    if ((run.scenario_name, int(run.seed), st.get("pop_size"), st.get("n_gen"))
            != (scenario.name, int(seed), int(pop_size), int(n_gen))
            or st.get("bounds") != to_jsonable(bounds.as_dict())):
        return False
    # run_ga records the scenario its candidates were measured in, the optimiser's.
    o = optimiser_scenario(s)
    saved = st.get("scenario", {})
    return bool(saved) and all(to_jsonable(o.value(k)) == to_jsonable(v)
                               for k, v in saved.items())


def saved_or_run(scenario: Scenario, seed: int, pop_size: int = 50, n_gen: int = 50,
                 folder: str | Path = RUNS) -> tuple[GAResult, bool]:
    """One equal-mass GA run of a reading: the saved one, or run now and saved atomically.

    Parameters
    ----------
    scenario : Scenario
        The reading.
    seed : int
        The GA's seed.
    pop_size, n_gen : int
        Population and generations.
    folder : str or pathlib.Path
        Where the runs are saved (:func:`ndva_study.paths.ga_result`); a saved run of
        another scenario, seed, budget or box is run again.

    Returns
    -------
    (GAResult, bool)
        The run, and whether it ran now.
    """
    path = ga_result(scenario.name, VARIANT, int(seed), folder)
    if path.is_file():
        run = read_ga_result(path)
        if _valid(run, scenario, seed, pop_size, n_gen):
            return run, False
    run = ga_run(scenario, VARIANT, int(seed), pop_size, n_gen)
    Path(folder).mkdir(parents=True, exist_ok=True)
    write_ga_result(run, path)
    return run, True


def _fitness(run: GAResult) -> float:
    """Eq. (12) of a run's best design (m), ``inf`` when it found no feasible design."""
    f = float(run.best_fitness)
    return f if run.best_feasible and math.isfinite(f) else math.inf


def ga_seed_task(block: int = 0, offset: int = 0, seed: int = 0, block_size: int = 10,
                 n_readings: int = GA_READINGS, sample_seed: int = SAMPLED_SEED,
                 prior: str = "", pop_size: int = 50, n_gen: int = 50,
                 n_start: int = N_START, cap: int = CAP, tolerance: float = TOLERANCE,
                 ga_dir: str = "", results_path: str = "") -> dict[str, Any]:
    """One sweep task: one seed of one sampled reading's equal-mass GA, if the rule asks.

    The reading is ``block * block_size + offset`` (0-based, among the ``n_readings``
    accepted). The sweep runs block by block, in a block seed by seed: the readings of a
    block are finished together, so that an interrupted sweep leaves whole readings
    (the first ones of the sample, not a biased part), and a later stage of a reading
    starts a block's worth of tasks after its earlier stage.

    Parameters
    ----------
    block, offset, block_size : int
        The reading's block, its place in the block, and the readings per block.
    seed : int
        The GA's seed.
    n_readings, sample_seed : int
        The sample (:func:`ga_readings`).
    prior : str
        The prior file; empty: ``data/prior.toml``.
    pop_size, n_gen : int
        Population and generations.
    n_start, cap : int
        The seed rule's first set and cap
        (:func:`~ndva_study.studies.seed_convergence.seed_needed`).
    tolerance : float
        The seed rule's tolerance (-).
    ga_dir : str
        Where the runs are saved; empty: :data:`RUNS`.
    results_path : str
        Where the scalars go, as JSON: ``name``, ``needed``, ``fitness`` (Eq. (12), m;
        None when not needed or infeasible), ``ran`` (run here rather than found saved,
        earlier seeds it had to run included: ``ran_seeds``), ``wall_time_s`` (s).

    Returns
    -------
    dict
        The scalars.

    Raises
    ------
    DataError
        For a reading index outside the sample.
    """
    sample = ga_readings(int(n_readings), int(sample_seed), prior)
    reading = int(block) * int(block_size) + int(offset)
    if not (0 <= int(offset) < int(block_size) and 0 <= reading < len(sample.scenarios)):
        raise DataError(f"reading = block * block_size + offset = {reading!r} (offset "
                        f"{offset!r}); expected an index 0 .. {len(sample.scenarios) - 1} of "
                        f"the sample, offset below block_size = {block_size!r}")
    s = sample.scenarios[reading]
    folder = ga_dir or RUNS
    t0 = time.perf_counter()
    ran: list[int] = []

    def fitness(k: int) -> float:
        run, now = saved_or_run(s, k, pop_size, n_gen, folder)
        if now:
            ran.append(k)
        return _fitness(run)

    needed = seed_needed(fitness, int(seed), n_start, cap, tolerance)
    f = fitness(int(seed)) if needed else math.nan
    out = {"name": s.name, "needed": needed,
           "fitness": f if math.isfinite(f) else None, "ran": int(seed) in ran,
           "ran_seeds": len(ran), "wall_time_s": round(time.perf_counter() - t0, 3)}
    if results_path:
        write_json_atomic(results_path, out)
    return out


@dataclass(frozen=True, kw_only=True)
class ReadingVerdicts:
    """One sampled reading's GA claims: the seed rule's course and the verdicts.

    Attributes
    ----------
    name : str
        The reading (``sample00012``).
    doubling : Doubling
        The seed rule's stages.
    best_eq12, polished_eq12 : float
        Eq. (12) of the best seed and of the polished design (m).
    polished_r : float
        The polished design's tuning ratio ``r`` (-).
    outcomes : mapping of str to str
        Per column of :func:`ga_columns` (``"<claim>|<measurement>"``) the verdict's text.
    """

    name: str
    doubling: Doubling
    best_eq12: float
    polished_eq12: float
    polished_r: float
    outcomes: Mapping[str, str]

    def row(self) -> dict[str, Any]:
        """The checkpoint's row: the course (Eq. (12) in µm) and the outcomes."""
        return {"name": self.name, "n_seeds": self.doubling.n_seeds,
                "converged": self.doubling.converged,
                "gain_pct": 100.0 * self.doubling.gain,
                "best_eq12_um": 1e6 * self.best_eq12,
                "polished_eq12_um": 1e6 * self.polished_eq12,
                "polished_r": self.polished_r, **self.outcomes}


def judge_reading(scenario: Scenario, runs: Sequence[GAResult],
                  claims: Mapping | None = None) -> tuple[dict[str, str], dict[str, Any]]:
    """The GA claims in one reading, on its equal-mass runs' best seed polished.

    Parameters
    ----------
    scenario : Scenario
        The reading.
    runs : sequence of GAResult
        The equal-mass GA's runs of the final seed set.
    claims : mapping of str to Claim, optional
        Default :func:`~ndva_study.studies.verdicts.load_claims`.

    Returns
    -------
    (dict, dict)
        Per column of :func:`ga_columns` (``"<claim>|<measurement>"``) the verdict's text,
        and the polished design (:func:`~ndva_study.studies.best_design.polish_best`'s
        record).

    Raises
    ------
    DataError
        If no run has a design the GA measured ``ok``.
    """
    claims = load_claims() if claims is None else claims
    ev, polished = polished_evidence(scenario, {VARIANT: list(runs)})
    if VARIANT not in polished:
        raise DataError(f"reading {scenario.name!r}: no equal-mass GA seed of "
                        f"{len(runs)} is ok; expected at least one to judge on")
    wanted = {cid: claims[cid] for cid in GA_CLAIMS}
    out = {f"{v.id}|{Judged.BOTH.value}": str(v.verdict) for v in judge(ev, wanted)}
    for cid, by in judge_measurements(ev, wanted).items():
        out.update({f"{cid}|{m.value}": str(v.verdict) for m, v in by.items()})
    return {c: out[c] for c in ga_columns(claims)}, polished[VARIANT]


def _one_reading(scenario: Scenario, pop_size: int, n_gen: int, n_start: int, cap: int,
                 tolerance: float, folder: str | Path, claims: Mapping) -> ReadingVerdicts:
    runs: dict[int, GAResult] = {}

    def run(seeds: range) -> list[float]:
        for k in seeds:
            runs[k] = saved_or_run(scenario, k, pop_size, n_gen, folder)[0]
        return [_fitness(runs[k]) for k in seeds]

    d = doubling_rule(run, n_start, cap, tolerance)
    final = [runs[k] for k in range(d.n_seeds)]
    outcomes, p = judge_reading(scenario, final, claims)
    s, _ = variant_setup(scenario, VARIANT)
    r = float(design_to_genes([p["X"]], s)[0, 1])
    return ReadingVerdicts(name=scenario.name, doubling=d, best_eq12=min(d.fitness),
                           polished_eq12=float(p["fitness"]), polished_r=r,
                           outcomes=MappingProxyType(outcomes))


@dataclass(frozen=True, eq=False)
class GAVerdicts:
    """The GA claims over sampled readings: the table, and every reading's course.

    Attributes
    ----------
    table : pandas.DataFrame
        :data:`~ndva_study.studies.sampled_verdicts.SAMPLED_COLUMNS`, a row per claim.
    readings : pandas.DataFrame
        Per reading (index its name): the unknowns, ``n_seeds``, ``converged``,
        ``gain_pct``, ``best_eq12_um``, ``polished_eq12_um``, ``polished_r`` and the
        outcomes.
    sample : ReadingSample
        The draws.
    """

    table: pd.DataFrame
    readings: pd.DataFrame
    sample: ReadingSample

    @property
    def n_capped(self) -> int:
        """Readings whose seeds reached the cap without converging."""
        return int((~self.readings["converged"].astype(bool)).sum())

    def summary(self) -> str:
        """The printed summary: seeds per reading, the cap, and the table.

        Returns
        -------
        str
        """
        r = self.readings
        counts = r["n_seeds"].value_counts().sort_index()
        out = summary_frame(self.table, not_checkable=True)
        head = (f"{len(r)} plausible readings of {len(self.sample.draws)} drawn; seeds per "
                "reading: " + ", ".join(f"{n}: {c}" for n, c in counts.items())
                + f"; {self.n_capped} reached the cap unconverged")
        return head + "\n" + out.to_string(index=False)


def _read_checkpoint(path: Path, names: Sequence[str], columns: Sequence[str]
                     ) -> dict[str, dict[str, Any]]:
    """The checkpoint's rows of these readings that hold every outcome column."""
    if not path.is_file():
        return {}
    done = pd.read_csv(path, keep_default_na=False, dtype={"name": str})
    if not set(columns) <= set(done.columns):
        return {}
    return {str(row["name"]): row for row in done.to_dict("records")
            if str(row["name"]) in names and all(row[c] for c in columns)}


def ga_verdicts(n: int = GA_READINGS, seed: int = SAMPLED_SEED, *, prior: str = "",
                pop_size: int = 50, n_gen: int = 50, n_start: int = N_START, cap: int = CAP,
                tolerance: float = TOLERANCE, folder: str | Path = RUNS,
                checkpoint: str | Path | None = CHECKPOINT, n_boot: int = 2000,
                progress: bool = True) -> GAVerdicts:
    """The join: the seed rule, the polish and the GA claims in each of ``n`` readings.

    Parameters
    ----------
    n : int
        Readings (the first ``n`` accepted of the sample).
    seed : int
        The sample's seed, and the bootstrap's.
    prior : str
        The prior file; empty: ``data/prior.toml``.
    pop_size, n_gen : int
        Population and generations of each GA run.
    n_start, cap : int
        The seed rule's first set and cap.
    tolerance : float
        The seed rule's tolerance (-).
    folder : str or pathlib.Path
        Where the GA runs are saved (by the sweep); a missing one is run here.
    checkpoint : str or pathlib.Path, optional
        A CSV of the finished readings, written after each (atomically) and resumed from;
        a row whose seed count or best Eq. (12) the saved runs no longer give is redone.
        None keeps nothing.
    n_boot : int
        Bootstrap resamples (E6).
    progress : bool
        Print a line per reading.

    Returns
    -------
    GAVerdicts
    """
    sample = ga_readings(int(n), int(seed), prior)
    claims = load_claims()
    names = [s.name for s in sample.scenarios]
    cols = ga_columns(claims)
    path = Path(checkpoint) if checkpoint is not None else None
    done = _read_checkpoint(path, names, cols) if path is not None else {}
    rows: dict[str, dict[str, Any]] = {}
    for k, s in enumerate(sample.scenarios):
        t0 = time.perf_counter()
        old = done.get(s.name)
        if old is not None and _still_valid(old, s, pop_size, n_gen, folder):
            rows[s.name] = old
            continue
        rows[s.name] = _one_reading(s, pop_size, n_gen, n_start, cap, tolerance, folder,
                                    claims).row()
        if path is not None:
            path.parent.mkdir(parents=True, exist_ok=True)
            write_text_atomic(path, pd.DataFrame(list(rows.values())).to_csv(
                index=False, lineterminator="\n", float_format="%.10g"))
        if progress:
            r = rows[s.name]
            print(f"{k + 1}/{len(names)} {s.name}: {r['n_seeds']} seeds"
                  f"{'' if r['converged'] else ' (cap, not converged)'}, polished "
                  f"{r['polished_eq12_um']:.3f} um (r = {r['polished_r']:.3f}); "
                  f"{time.perf_counter() - t0:.0f} s", flush=True)
    readings = pd.DataFrame([rows[k] for k in names]).set_index("name")
    drawn = sample.draws.set_index("name").loc[names]
    values = drawn[list(UNKNOWNS)]
    table = sampled_table(values, readings[cols], len(sample.draws), n_boot, seed,
                          statements={cid: c.statement for cid, c in claims.items()})
    return GAVerdicts(table, pd.concat([values, readings], axis=1).rename_axis("name"),
                      sample)


def _still_valid(row: Mapping[str, Any], scenario: Scenario, pop_size: int, n_gen: int,
                 folder: str | Path) -> bool:
    """A checkpoint row holds while every run of its seed set is saved and gives its best."""
    best = math.inf
    for k in range(int(row["n_seeds"])):
        path = ga_result(scenario.name, VARIANT, k, folder)
        if not path.is_file():
            return False
        run = read_ga_result(path)
        if not _valid(run, scenario, k, pop_size, n_gen):
            return False
        best = min(best, _fitness(run))
    return math.isclose(1e6 * best, float(row["best_eq12_um"]), rel_tol=1e-9)


def split_table(table: pd.DataFrame) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The rows of ``verdict_probability.csv`` that need no GA, and the GA claims' rows.

    The sampled rows are the first row of each claim and measurement of
    :data:`~ndva_study.studies.sampled_verdicts.SAMPLED_CLAIMS`; every other row (C3 has
    one of each, its ``both`` row after the sampled rows with the GA) is a GA row.

    Parameters
    ----------
    table : pandas.DataFrame
        The file read (:data:`SAMPLED_COLUMNS`).

    Returns
    -------
    (pandas.DataFrame, pandas.DataFrame)
    """
    pairs = {(c, m.value) for c, ms in SAMPLED_CLAIMS.items() for m in ms}
    key = list(zip(table["claim"], table["measurement"], strict=True))
    first = ~pd.Series(key, index=table.index).duplicated()
    sampled = first & pd.Series([k in pairs for k in key], index=table.index)
    return table[sampled], table[~sampled]


def ga_table_rows(table: pd.DataFrame) -> str:
    """The GA claims' rows as ``verdict_probability.csv`` writes them, no header.

    Parameters
    ----------
    table : pandas.DataFrame
        :attr:`GAVerdicts.table`.

    Returns
    -------
    str
        CSV lines (:func:`~ndva_study.studies.sampled_verdicts.sampled_csv`'s format).
    """
    return sampled_csv(table).split("\n", 1)[1]


def merged_csv(current: str, ga: pd.DataFrame) -> str:
    """``verdict_probability.csv`` with its sampled rows as they are and the GA rows after.

    Parameters
    ----------
    current : str
        The file's text now (the sampled rows, with or without GA rows).
    ga : pandas.DataFrame
        :attr:`GAVerdicts.table`.

    Returns
    -------
    str
        The header and the sampled rows' lines byte for byte, then :func:`ga_table_rows`.

    Raises
    ------
    DataError
        If the file's columns are not :data:`SAMPLED_COLUMNS`, or it has no sampled rows.
    """
    lines = current.splitlines(keepends=True)
    table = pd.read_csv(io.StringIO(current), keep_default_na=False)
    if list(table.columns) != list(SAMPLED_COLUMNS):
        raise DataError(f"verdict_probability.csv: columns {list(table.columns)}; expected "
                        f"{list(SAMPLED_COLUMNS)}")
    if len(lines) != len(table) + 1:   # one line per row: no statement spans lines
        raise DataError(f"verdict_probability.csv: {len(lines)} lines for {len(table)} rows; "
                        "expected one line per row and the header")
    sampled, _ = split_table(table)
    if sampled.empty:
        raise DataError("verdict_probability.csv: no rows of the claims that need no GA; "
                        "expected them first (run `python -m ndva_study.studies.ensemble "
                        "--sampled`)")
    kept = [lines[0]] + [lines[i + 1] for i in sampled.index]
    return "".join(kept) + ga_table_rows(ga)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.studies.ga_ensemble``: the GA claims over sampled readings.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0; the GA rows are written after the sampled rows of ``--out`` (default
        ``data/results/verdict_probability.csv``), atomically.
    """
    p = argparse.ArgumentParser(prog="python -m ndva_study.studies.ga_ensemble",
                                description=__doc__.splitlines()[0])
    p.add_argument("--n", type=int, default=GA_READINGS, help="readings")
    p.add_argument("--seed", type=int, default=SAMPLED_SEED, help="the sample's seed")
    p.add_argument("--cap", type=int, default=CAP, help="the most seeds per reading")
    p.add_argument("--runs-dir", type=Path, default=RUNS, help="the sweep's GA runs")
    p.add_argument("--checkpoint", type=Path, default=CHECKPOINT)
    p.add_argument("--out", type=Path, default=VERDICT_PROBABILITY)
    a = p.parse_args(argv)
    t0 = time.perf_counter()
    result = ga_verdicts(a.n, a.seed, cap=a.cap, folder=a.runs_dir, checkpoint=a.checkpoint)
    text = merged_csv(a.out.read_text(encoding="utf-8"), result.table)
    write_text_atomic(a.out, text)
    print(result.summary())
    print(f"wrote {a.out} ({len(result.table)} GA rows, {time.perf_counter() - t0:.0f} s)",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
