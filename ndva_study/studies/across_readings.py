"""The study's whole chain in every reading of the paper, and which conclusions survive.

A *reading* (:mod:`ndva_study.readings`) fills what the paper leaves out. For one reading,
:func:`run_reading` runs the GA at the paper's equal absorber mass (``m2/m1 = 0.055``) and
with the mass free, over several seeds; gathers the evidence for the DVA, the Table 1 NDVA
and every GA optimum (:func:`ndva_study.studies.verdicts.gather_evidence`); judges every
claim; tabulates the vibration per harmonic in µm and in g (:func:`acceleration_table`);
and states what the paper's Fig. 5 and Fig. 6 would have to show under that reading
(:func:`figure_signature`), so that a reader with the published figures can tell the
readings apart. :func:`write_reading_result` saves it as one JSON file per reading.

The GA runs may also run apart, one task per reading, variant and seed (:func:`ga_task`,
the sweep ``data/sweeps/readings_ga.toml``), each writing its :class:`GAResult`; given
their folder (``ga_dir``), :func:`run_reading` reads them instead of running the GA, and
gives the same result.

Across readings, :func:`verdict_matrix` puts the verdicts side by side,
:func:`readings_table` gives the long table of ``data/results/readings.csv``, and
:func:`robustness` says, per claim, whether its verdict holds in every reading or on which
readings it hinges.

The verdicts can be judged again from a saved result without rerunning the GA
(:func:`rejudge`, ``python -m ndva_study.studies.across_readings --rejudge``, which then
writes ``data/results/readings.csv``): the saved optima are measured again, and only the
verdicts change. Each verdict carries beside it the claim judged by each measurement
alone, the steady state and the paper's whole-record FFT from rest (the columns
:data:`~ndva_study.studies.verdicts.MEASUREMENT_COLUMNS`).
"""

from __future__ import annotations

import argparse
import dataclasses
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..errors import DataError
from ..io import to_jsonable, write_text_atomic
from ..paths import READINGS_RESULTS, SEED_CONVERGENCE
from ..scenario import Scenario
from ..spectrum import acceleration_g
from .best_design import converged_designs, polish_best, polished_evidence
from .prior import load_prior
from .reading_ga import (
    VARIANTS,
    ga_record,
    ga_run,
    ga_task,
    ga_variants,
    read_ga_runs,
    variant_setup,
)
from .reading_result import (
    ACCELERATION_COLUMNS,
    DESIGN_COLUMNS,
    READINGS_CSV,
    VERDICT_COLUMNS,
    ReadingResult,
    median_seed,
    read_reading_result,
    read_reading_results,
    reading_scalars,
    readings_table,
    robustness,
    verdict_matrix,
    write_reading_result,
)
from .verdicts import (
    DVA,
    POLISHED,
    TABLE1_NDVA,
    Evidence,
    verdict_table,
)

__all__ = [
    "ACCELERATION_COLUMNS",
    "DESIGN_COLUMNS",
    "EQUAL_GA",
    "FREE_GA",
    "PLAUSIBLE_G",
    "PRIMARY_ALONE",
    "READINGS_CSV",
    "VARIANTS",
    "VERDICT_COLUMNS",
    "ReadingResult",
    "acceleration_table",
    "converged_designs",
    "figure_signature",
    "ga_run",
    "ga_task",
    "ga_variants",
    "median_seed",
    "polish_best",
    "polished_evidence",
    "read_reading_result",
    "read_reading_results",
    "reading_scalars",
    "readings_table",
    "rejudge",
    "robustness",
    "run_reading",
    "variant_setup",
    "verdict_matrix",
    "write_reading_result",
]

#: Largest plausible acceleration (g) of the bare fuselage section at one harmonic: the
#: bound of ``data/prior.toml``'s ``[plausibility]`` (its one home, with its reason and
#: sources: cockpit N/rev vibration is of the order of 0.1 g, and specifications such as
#: MIL-H-8501A and ADS-27A-SP ask for about that or less; 0.2 g is the lax end).
PLAUSIBLE_G = load_prior().limit_g
#: The labels of the designs in the tables of this module.
PRIMARY_ALONE = "primary alone"
EQUAL_GA, FREE_GA = "GA, equal mass", "GA, free mass"


def acceleration_table(evidence: Evidence) -> pd.DataFrame:
    """The steady vibration of the primary per harmonic, in µm and in g.

    For the primary alone, the DVA, the Table 1 NDVA and the median seed (by Eq. (12)) of
    each GA variant (``"GA, equal mass"``, ``"GA, free mass"``). The acceleration
    amplitude of a harmonic of amplitude ``x`` at frequency ``f`` is ``(2 pi f)^2 x``
    (:func:`ndva_study.spectrum.acceleration_g`).

    Parameters
    ----------
    evidence : Evidence
        One reading's evidence (:func:`~ndva_study.studies.verdicts.gather_evidence`).

    Returns
    -------
    pandas.DataFrame
        Long format, one row per harmonic and design: ``harmonic`` (per rev), ``f`` (Hz),
        ``design``, ``x_um`` (µm), ``a_g`` (g).
    """
    s = evidence.scenario
    amps = evidence.amplitudes
    columns = {PRIMARY_ALONE: "none", DVA: DVA, TABLE1_NDVA: TABLE1_NDVA}
    for label, variant in ((EQUAL_GA, "equal"), (FREE_GA, "free")):
        name = median_seed(evidence, variant)
        if name is not None:
            columns[label] = name
    rows = []
    for label, col in columns.items():
        for h, f in zip(s.system.harmonics, s.system.f, strict=True):
            x = float(amps.loc[int(h), col])
            rows.append({"harmonic": int(h), "f": float(f), "design": label,
                         "x_um": 1e6 * x, "a_g": float(acceleration_g(f, x))})
    return pd.DataFrame(rows)


def figure_signature(evidence: Evidence) -> dict[str, Any]:
    """What the paper's Fig. 5 and Fig. 6 would have to show under this reading.

    The paper normalises frequency by the primary's natural frequency f_n (Section 4).
    Fig. 6 is the whole-record FFT of x1 from rest; its tallest line and the height of the
    BPF line (f/f_n = ω_DVA/ω_n) relative to it tell the readings apart. Fig. 5 is the
    record itself: the ratio of the two absorbers' largest |x1|, and how much larger the
    first quarter's largest |x1| is than the last quarter's (a start-up transient).

    Parameters
    ----------
    evidence : Evidence
        One reading's evidence.

    Returns
    -------
    dict
        ``fig6_peak_dva``, ``fig6_peak_ndva`` (f/f_n of the tallest line), their orders
        (``..._per_rev``), ``fig6_bpf_at`` (f/f_n of the BPF), ``fig6_bpf_share_dva`` (-),
        ``fig5_peak_ratio`` (-), ``fig5_decay_dva`` (-), ``bare_peak_g`` and
        ``bare_peak_per_rev`` (the bare primary's largest harmonic acceleration, g, and
        its order), ``plausible`` (that acceleration at most :data:`PLAUSIBLE_G`), and
        ``text``, the check in a sentence or three.
    """
    s = evidence.scenario
    m = evidence.measures
    fn = s.system.omega_n / (2.0 * math.pi)
    bare = acceleration_g(s.system.f, evidence.amplitudes["none"].to_numpy())
    # A reading may set two lines equal by construction (weak_8rev: 8/rev as the BPF): the
    # lowest harmonic within 1e-9 of the largest is the peak, so rounding does not pick it.
    k = int(np.flatnonzero(bare >= bare.max() * (1.0 - 1e-9))[0])
    sig = {
        "fig6_peak_dva": m["fig6_peak_dva"], "fig6_peak_ndva": m["fig6_peak_ndva"],
        "fig6_peak_dva_per_rev": m["fig6_peak_dva"] * fn / s.system.f_rot,
        "fig6_peak_ndva_per_rev": m["fig6_peak_ndva"] * fn / s.system.f_rot,
        "fig6_bpf_at": s.system.BPF / fn, "fig6_bpf_share_dva": m["fig6_bpf_share_dva"],
        "fig5_peak_ratio": m["peak_ratio"], "fig5_decay_dva": m["fig5_decay_dva"],
        "bare_peak_g": float(bare[k]), "bare_peak_per_rev": int(s.system.harmonics[k]),
        "plausible": bool(bare[k] <= PLAUSIBLE_G),
    }
    sig["text"] = (
        f"Fig. 6(a) would show its tallest line at f/f_n = {sig['fig6_peak_dva']:.2f} "
        f"({sig['fig6_peak_dva_per_rev']:.1f}/rev), the BPF line (f/f_n = "
        f"{sig['fig6_bpf_at']:.2f}) at {100 * sig['fig6_bpf_share_dva']:.0f} % of it; "
        f"Fig. 6(b) its tallest at f/f_n = {sig['fig6_peak_ndva']:.2f}. In Fig. 5 the "
        f"NDVA's largest |x1| would be {sig['fig5_peak_ratio']:.2f} times the DVA's, and "
        f"the DVA's record {sig['fig5_decay_dva']:.1f} times larger in its first quarter "
        f"than in its last. The bare section would shake at {sig['bare_peak_g']:.2g} g at "
        f"{sig['bare_peak_per_rev']}/rev"
        + ("." if sig["plausible"] else
           f", beyond the {PLAUSIBLE_G:g} g a fuselage section plausibly reaches."))
    return sig




def _scenario_numbers(s: Scenario) -> dict[str, Any]:
    return {"f_rot": s.system.f_rot, "BPF": s.system.BPF, "f_n": s.system.omega_n / (2.0 * math.pi),
            "n_blades": s.system.n_blades, "m1": s.system.m1, "m2": s.ndva.m2,
            "zeta1": s.system.zeta1,
            "zeta2": s.ndva.zeta2, "k1": s.system.k1, "k2": s.dva.a1,
            "F0": [float(v) for v in s.system.F0], "t_end": s.settings.t_end}


def run_reading(name: str, statement: str, scenario: Scenario, seeds: Sequence[int],
                pop_size: int = 50, n_gen: int = 50, progress: bool = False,
                ga_dir: str | Path = "") -> ReadingResult:
    """The whole chain in one reading: the GA variants, the evidence, every verdict.

    Parameters
    ----------
    name, statement : str
        The reading's name and what it assumes.
    scenario : Scenario
        Its scenario (:func:`ndva_study.readings.reading_scenario`).
    seeds : sequence of int
        GA seeds, for each variant.
    pop_size, n_gen : int
        Population and generations of each GA run.
    progress : bool
        Print one line per GA run.
    ga_dir : str or pathlib.Path
        A folder of the GA runs :func:`ga_task` wrote for this reading, read instead of
        running the GA (the same result); empty: run them here.

    Returns
    -------
    ReadingResult

    Raises
    ------
    DataError
        With ``ga_dir``: a run missing, or one of another scenario, seed or budget.
    """
    ga = (read_ga_runs(name, scenario, seeds, pop_size, n_gen, ga_dir) if str(ga_dir) else
          ga_variants(scenario, seeds, pop_size, n_gen, progress=progress))
    records = {v: [ga_record(r) for r in runs] for v, runs in ga.items()}
    ev, polished = polished_evidence(scenario, records)
    return ReadingResult(
        name=name, statement=statement, scenario=_scenario_numbers(scenario),
        designs=ev.designs, verdicts=verdict_table(ev), accelerations=acceleration_table(ev),
        signature=figure_signature(ev), ga=records,
        settings={"seeds": [int(s) for s in seeds], "pop_size": int(pop_size),
                  "n_gen": int(n_gen)},
        polished=polished)


def rejudge(result: ReadingResult, scenario: Scenario,
            converged: Mapping[str, Mapping[str, Any]] | None = None) -> ReadingResult:
    """The verdicts of a saved reading judged again, from its saved GA optima.

    The evidence is measured again from the saved designs (no GA run), each variant's best
    seed polished again (:func:`polish_best`); everything else the result holds must come
    out as saved, so only the verdicts change, with the polished designs where a result
    saved before them had none.

    Parameters
    ----------
    result : ReadingResult
        A saved result (:func:`read_reading_result`).
    scenario : Scenario
        Its reading's scenario (:func:`ndva_study.readings.reading_scenario`).
    converged : mapping of str to mapping, optional
        Per variant, the reading's best design after the seed doubling
        (:func:`converged_designs`): the GA claims are judged on it. Without it each
        variant's best saved seed is polished again.

    Returns
    -------
    ReadingResult
        ``result`` with new ``verdicts`` (and the new basis's ``designs`` and
        ``polished``).

    Raises
    ------
    DataError
        If the measured designs, accelerations or figure signature differ from the saved
        ones: the saved result is stale, and ``make readings`` must make it again.
    """
    ev, made = polished_evidence(scenario, result.ga, converged)
    # The designs the saved result has, but the polished ones, which a new basis may move.
    kept = [k for k in ev.designs.index if k in result.designs.index
            and not k.endswith(f" {POLISHED}")]
    fresh = {"designs": ev.designs.loc[kept, list(result.designs.columns)].reset_index(),
             "accelerations": acceleration_table(ev), "signature": figure_signature(ev)}
    saved = {"designs": result.designs.loc[kept].reset_index(),
             "accelerations": result.accelerations, "signature": result.signature}
    for key, table in fresh.items():
        # As the file holds them: a non-finite number is a JSON null either way.
        now, then = ((table, saved[key]) if isinstance(table, dict) else
                     (table.to_dict("records"),
                      saved[key][list(table.columns)].to_dict("records")))
        if to_jsonable(now) != to_jsonable(then):
            raise DataError(f"reading {result.name!r}: its {key} measured again differ from "
                            "the saved ones; expected the same (run `make readings`)")
    if to_jsonable(result.polished) == to_jsonable(made):
        return dataclasses.replace(result, verdicts=verdict_table(ev))
    if result.polished and not converged:
        raise DataError(f"reading {result.name!r}: its polished designs made again differ "
                        "from the saved ones; expected the same (run `make readings`)")
    return dataclasses.replace(result, designs=ev.designs, verdicts=verdict_table(ev),
                               polished=made)


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.studies.across_readings --rejudge [READING ...]``.

    Judges the saved readings again (:func:`rejudge`) and rewrites their verdicts in
    ``data/results/readings/<reading>.json``; no GA runs. The GA claims rest on each
    reading's best design after the seed doubling (``--converged``, default
    ``data/results/seed_convergence.csv``) where the table has the reading, else on its
    best saved seed polished. Then the long table of every reading of
    ``data/readings.toml`` (:func:`readings_table`, the rejudged and the others as saved)
    is written to ``--table`` (default :data:`READINGS_CSV`), as notebook 07 writes it.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0.
    """
    from ..readings import load_readings, reading_scenario

    p = argparse.ArgumentParser(prog="python -m ndva_study.studies.across_readings",
                                description="Judge the saved readings again, from their "
                                            "saved GA optima (no GA run).")
    p.add_argument("--rejudge", action="store_true", required=True,
                   help="rewrite the verdicts of the saved results")
    p.add_argument("readings", nargs="*", help="the readings (default: all)")
    p.add_argument("--results-dir", default=str(READINGS_RESULTS),
                   help="where <reading>.json are")
    p.add_argument("--converged", default=str(SEED_CONVERGENCE),
                   help="the seed doubling's table (make convergence); '' for none")
    p.add_argument("--table", default=str(READINGS_CSV),
                   help="where the long table of every reading goes; '' for none")
    a = p.parse_args(argv)
    defined = list(load_readings())
    names = a.readings or defined
    table = converged_designs(a.converged) if a.converged else {}
    for name, result in read_reading_results(a.results_dir, names).items():
        new = rejudge(result, reading_scenario(name), table.get(name))
        write_reading_result(new, Path(a.results_dir) / f"{name}.json")
        changed = (result.verdicts.set_index("id").verdict
                   != new.verdicts.set_index("id").verdict).sum()
        print(f"{name}: {changed} verdicts changed", flush=True)
    if a.table:
        long = readings_table(read_reading_results(a.results_dir, defined))
        write_text_atomic(a.table, long.to_csv(index=False))
        print(f"{a.table}: {len(long)} rows", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
