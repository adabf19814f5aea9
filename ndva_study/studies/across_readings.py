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
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from ..design.ga import GAResult, read_ga_result, run_ga, write_ga_result
from ..design.genes import GABounds, load_bounds, with_fixed_mass_ratio
from ..errors import DataError
from ..io import read_json, to_jsonable, write_json_atomic, write_text_atomic
from ..paper import TABLE1
from ..paths import READINGS_RESULTS, RESULTS, SEED_CONVERGENCE, ga_result
from ..scenario import Scenario
from ..spectrum import acceleration_g
from ..status import Status
from ..tuning import tuned_scenario
from .polish import polish
from .verdicts import (
    DVA,
    MEASUREMENT_COLUMNS,
    POLISHED,
    TABLE1_NDVA,
    VERDICTS,
    Evidence,
    Optimum,
    gather_evidence,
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

#: Largest plausible acceleration (g) of the bare fuselage section at one harmonic. Cockpit
#: N/rev vibration is of the order of 0.1 g and specifications (MIL-H-8501A and its
#: successors) ask for about that or less (../STUDY_NOTES.md); ten times that at one
#: harmonic of a section without any absorber marks a reading as implausible.
PLAUSIBLE_G = 1.0
#: The long table of the verdicts in every reading (:func:`readings_table`), which
#: ``--rejudge`` and notebook 07 write.
READINGS_CSV = RESULTS / "readings.csv"
#: The GA variants of every reading: the paper's equal absorber mass, and the mass free.
VARIANTS = ("equal", "free")
#: The labels of the designs in the tables of this module.
PRIMARY_ALONE = "primary alone"
EQUAL_GA, FREE_GA = "GA, equal mass", "GA, free mass"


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
    where :func:`run_reading` given ``ga_dir`` finds it.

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


def _read_ga_runs(name: str, scenario: Scenario, seeds: Sequence[int], pop_size: int,
                  n_gen: int, ga_dir: str | Path) -> dict[str, list[GAResult]]:
    """The runs :func:`ga_task` wrote, checked to be this reading's at these settings."""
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


def median_seed(result: Evidence | ReadingResult, variant: str) -> str | None:
    """The design name of a GA variant's median seed by Eq. (12) (the lower middle one).

    Among the seeds: the polished best seed is not one.

    Parameters
    ----------
    result : Evidence or ReadingResult
        Holds ``designs`` with ``variant`` and ``fitness`` columns.
    variant : {"equal", "free"}
        The GA variant.

    Returns
    -------
    str or None
        None when the variant has no seeds.
    """
    d = result.designs
    seeds = [k for k in d.index[d["variant"] == variant] if k != f"{variant} {POLISHED}"]
    names = sorted(seeds, key=lambda k: float(d.loc[k, "fitness"]))
    return names[(len(names) - 1) // 2] if names else None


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


@dataclass(frozen=True, eq=False, kw_only=True)
class ReadingResult:
    """The whole chain in one reading.

    Attributes
    ----------
    name : str
        The reading's name (``data/readings.toml``).
    statement : str
        What it assumes.
    scenario : dict
        Its key numbers: ``f_rot``, ``BPF``, ``f_n`` (Hz), ``n_blades``, ``m1``, ``m2``
        (kg), ``k1``, ``k2`` (N/m), ``zeta1``, ``zeta2`` (-), ``F0`` (N), ``t_end`` (s).
    designs : pandas.DataFrame
        One row per design (:attr:`Evidence.designs`), indexed by design name.
    verdicts : pandas.DataFrame
        :func:`~ndva_study.studies.verdicts.verdict_table`.
    accelerations : pandas.DataFrame
        :func:`acceleration_table`.
    signature : dict
        :func:`figure_signature`.
    ga : dict
        Per variant, one record per seed: ``seed``, ``X``, ``fitness`` (m), ``status``,
        ``active_bounds``, ``status_counts``, ``n_evals`` (no wall time: a rerun
        must give the same file).
    settings : dict
        ``seeds``, ``pop_size``, ``n_gen``.
    polished : dict
        Per variant, its best seed polished (:func:`polish_best`): the design the GA
        claims are judged on, ``"<variant> polished"`` in ``designs``.
    """

    name: str
    statement: str
    scenario: dict[str, Any]
    designs: pd.DataFrame
    verdicts: pd.DataFrame
    accelerations: pd.DataFrame
    signature: dict[str, Any]
    ga: dict[str, list[dict[str, Any]]]
    settings: dict[str, Any]
    polished: dict[str, dict[str, Any]] = dataclasses.field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready document (tables as lists of records)."""
        return {"name": self.name, "statement": self.statement, "scenario": self.scenario,
                "designs": self.designs.reset_index().to_dict("records"),
                "verdicts": self.verdicts.to_dict("records"),
                "accelerations": self.accelerations.to_dict("records"),
                "signature": self.signature, "ga": self.ga, "settings": self.settings,
                "polished": self.polished}

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> ReadingResult:
        """The result of :meth:`to_dict`.

        Parameters
        ----------
        d : mapping
            A document written by :func:`write_reading_result`.

        Raises
        ------
        DataError
            Naming the first missing field.
        """
        # A result saved before the polish holds none: rejudge adds them.
        need = [f.name for f in dataclasses.fields(cls) if f.name != "polished"]
        missing = [k for k in need if k not in d]
        if missing:
            raise DataError(f"reading result {d.get('name', '?')!r}: no {missing[0]!r}")
        return cls(name=d["name"], statement=d["statement"], scenario=dict(d["scenario"]),
                   designs=_table(d["designs"], DESIGN_COLUMNS).set_index("design"),
                   verdicts=_floats(_table(d["verdicts"], VERDICT_COLUMNS),
                                    _VERDICT_NUMBERS),
                   accelerations=_table(d["accelerations"], ACCELERATION_COLUMNS),
                   signature=dict(d["signature"]), ga=dict(d["ga"]),
                   settings=dict(d["settings"]), polished=dict(d.get("polished", {})))


#: The tables' columns in their documented order (a JSON file keeps records' keys sorted).
DESIGN_COLUMNS = ("design", "m2", "a1", "a3", "a5", "fitness", "status", "stroke",
                  "k_eff_min", "variant")
VERDICT_COLUMNS = ("id", "claim", "paper", "ours", "verdict", "margin", "uncertainty", "unit",
                   "reason", "free_mass", "spread", *MEASUREMENT_COLUMNS)
ACCELERATION_COLUMNS = ("harmonic", "f", "design", "x_um", "a_g")
#: The verdicts' numeric columns: a JSON null is NaN there, even in a column of nulls only.
_VERDICT_NUMBERS = tuple(c for c in VERDICT_COLUMNS if c.startswith(("margin", "uncertainty")))


def _table(records: Sequence[Mapping[str, Any]], order: Sequence[str]) -> pd.DataFrame:
    """Records as a table, the known columns first in ``order``, any others after."""
    df = pd.DataFrame(records)
    known = [c for c in order if c in df.columns]
    return df[known + [c for c in df.columns if c not in known]]


def _floats(table: pd.DataFrame, columns: Sequence[str]) -> pd.DataFrame:
    """``table`` with those of ``columns`` it has as floats (a None, a JSON null, as NaN)."""
    return table.astype({c: float for c in columns if c in table.columns})


def _ga_record(r: GAResult) -> dict[str, Any]:
    return {"seed": r.seed, "X": [float(v) for v in r.best_X], "fitness": r.best_fitness,
            "status": r.best_status.label, "active_bounds": list(r.active_bounds),
            "status_counts": dict(r.status_counts), "n_evals": r.n_evals}


def _scenario_numbers(s: Scenario) -> dict[str, Any]:
    return {"f_rot": s.system.f_rot, "BPF": s.system.BPF, "f_n": s.system.omega_n / (2.0 * math.pi),
            "n_blades": s.system.n_blades, "m1": s.system.m1, "m2": s.ndva.m2,
            "zeta1": s.system.zeta1,
            "zeta2": s.ndva.zeta2, "k1": s.system.k1, "k2": s.dva.a1,
            "F0": [float(v) for v in s.system.F0], "t_end": s.settings.t_end}


def polish_best(scenario: Scenario, variant: str, records: Sequence[Mapping[str, Any]],
                bounds: GABounds | None = None) -> dict[str, Any] | None:
    """The best seed of a GA variant, polished in the variant's box (issue 19's basis).

    The seed with the lowest Eq. (12) among those the GA measured ``ok``, polished by
    :func:`ndva_study.studies.polish.polish` on the variant's scenario and gene box
    (:func:`variant_setup`): a bounded Nelder-Mead that keeps the design feasible and
    T-periodic and never worsens it. Deterministic, so a saved reading polishes again to
    the same design.

    Parameters
    ----------
    scenario : Scenario
        The reading's scenario.
    variant : {"equal", "free"}
        The GA variant.
    records : sequence of mapping
        The variant's GA records (:attr:`ReadingResult.ga`): ``seed``, ``X``, ``fitness``,
        ``status``.
    bounds : GABounds, optional
        Default :func:`ndva_study.design.genes.load_bounds`.

    Returns
    -------
    dict or None
        ``seed`` (the seed it started from), ``X`` (kg, N/m, N/m³, N/m⁵), ``fitness`` and
        ``start_fitness`` (Eq. (12), m, as the GA measures it), ``gain`` (-),
        ``n_evals``, ``active_bounds``, ``converged``; None when no seed is ``ok``.
    """
    ok = [r for r in records
          if Status.from_label(r["status"]) is Status.OK and math.isfinite(float(r["fitness"]))]
    if not ok:
        return None
    start = min(ok, key=lambda r: (float(r["fitness"]), int(r["seed"])))
    s, b = variant_setup(scenario, variant, bounds)
    p = polish(start["X"], s, b)
    return {"seed": int(start["seed"]), "X": [float(v) for v in p.X],
            "fitness": float(p.fitness), "start_fitness": float(p.start_fitness),
            "gain": float(p.gain), "n_evals": int(p.n_evals),
            "active_bounds": list(p.active_bounds), "converged": bool(p.converged)}


def converged_designs(path: str | Path = SEED_CONVERGENCE
                      ) -> dict[str, dict[str, dict[str, Any]]]:
    """The best polished design per reading and variant after the seed doubling.

    From ``data/results/seed_convergence.csv``
    (:mod:`~ndva_study.studies.seed_convergence`): the seeds doubled until one doubling
    improves the best Eq. (12) by less than 0.5 %, then the best of them polished. This,
    not the polish of the reading's own five seeds, is what the GA claims rest on once
    ``make convergence`` has run (:func:`rejudge`).

    Parameters
    ----------
    path : str or pathlib.Path
        The table; a missing file gives no designs.

    Returns
    -------
    dict
        ``{reading: {variant: record}}``, each record as :func:`polish_best` gives it
        (``fitness`` and ``start_fitness`` in m), with ``n_seeds`` and
        ``first_best_fitness`` (m, the best of the reading's own five seeds, which ties
        the row to the reading's saved runs).
    """
    path = Path(path)
    if not path.is_file():
        return {}
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for row in pd.read_csv(path, keep_default_na=False).to_dict("records"):
        bounds = [b for b in str(row["active_bounds"]).split("; ") if b]
        out.setdefault(str(row["reading"]), {})[str(row["variant"])] = {
            "seed": int(row["best_seed"]),
            "X": [float(row[k]) for k in ("m2", "a1", "a3", "a5")],
            "fitness": 1e-6 * float(row["polished_eq12_um"]),
            "start_fitness": 1e-6 * float(row["best_eq12_um"]),
            "gain": float(row["polish_gain_pct"]) / 100.0,
            "n_evals": int(row["polish_evals"]), "active_bounds": bounds,
            "converged": bool(row["polish_converged"]), "n_seeds": int(row["n_seeds"]),
            "first_best_fitness": 1e-6 * float(row["first_best_eq12_um"])}
    return out


def _optima(records: Sequence[Mapping[str, Any]], polished: Mapping[str, Any] | None
            ) -> list[Optimum]:
    """A variant's saved runs and its polished best seed, as the evidence takes them."""
    runs = [Optimum.of(g) for g in records]
    if polished:
        runs.append(Optimum(int(polished["seed"]), tuple(float(v) for v in polished["X"]),
                            tuple(polished["active_bounds"]), label=POLISHED))
    return runs


def _converged_or_polished(scenario: Scenario, variant: str,
                           records: Sequence[Mapping[str, Any]],
                           converged: Mapping[str, Mapping[str, Any]]) -> dict[str, Any] | None:
    """The variant's converged design, checked against its runs; else its best polished."""
    c = converged.get(variant)
    if c is None:
        return polish_best(scenario, variant, records)
    ok = [float(r["fitness"]) for r in records
          if Status.from_label(r["status"]) is Status.OK and math.isfinite(float(r["fitness"]))]
    # The table's first five seeds are this reading's own runs, or it is another's.
    if not ok or not math.isclose(min(ok), c["first_best_fitness"], rel_tol=1e-9):
        raise DataError(f"reading {scenario.name!r}, {variant}-mass GA: the seed doubling's "
                        f"best of the first seeds ({1e6 * c['first_best_fitness']:.6g} um) is "
                        f"not the saved runs' ({1e6 * min(ok, default=math.nan):.6g} um); "
                        "expected the same (run `make convergence`)")
    return dict(c)


def polished_evidence(scenario: Scenario,
                      ga: Mapping[str, Sequence[GAResult | Mapping[str, Any]]],
                      converged: Mapping[str, Mapping[str, Any]] | None = None
                      ) -> tuple[Evidence, dict[str, dict[str, Any]]]:
    """The evidence of a reading with each GA variant's best seed polished beside its seeds.

    What the GA claims are judged on (:func:`polish_best`): :func:`run_reading`,
    :func:`rejudge` and notebook 05 all go through here.

    Parameters
    ----------
    scenario : Scenario
        The reading's scenario.
    ga : mapping of str to sequence
        Per variant (``"equal"``, ``"free"``), its runs: :class:`GAResult` or saved
        records (:attr:`ReadingResult.ga`).
    converged : mapping of str to mapping, optional
        Per variant, the reading's design after the seed doubling
        (:func:`converged_designs`), used instead of polishing the best of ``ga``.

    Returns
    -------
    (Evidence, dict)
        The evidence (:func:`~ndva_study.studies.verdicts.gather_evidence`), and per
        variant with an ``ok`` seed its polished design (:func:`polish_best`).
    """
    records = {v: [r if isinstance(r, Mapping) else _ga_record(r) for r in ga.get(v, [])]
               for v in VARIANTS}
    converged = converged or {}
    polished = {v: p for v in VARIANTS
                if (p := _converged_or_polished(scenario, v, records[v], converged))
                is not None}
    ev = gather_evidence(scenario, _optima(records["equal"], polished.get("equal")),
                         _optima(records["free"], polished.get("free")))
    return ev, polished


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
    ga = (_read_ga_runs(name, scenario, seeds, pop_size, n_gen, ga_dir) if str(ga_dir) else
          ga_variants(scenario, seeds, pop_size, n_gen, progress=progress))
    records = {v: [_ga_record(r) for r in runs] for v, runs in ga.items()}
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


def write_reading_result(result: ReadingResult, path: str | Path) -> Path:
    """Write a reading's result as JSON, atomically.

    Parameters
    ----------
    result : ReadingResult
        From :func:`run_reading`.
    path : str or pathlib.Path
        The file (``data/results/readings/<name>.json``).
    """
    return write_json_atomic(path, result.to_dict())


def read_reading_result(path: str | Path) -> ReadingResult:
    """A reading's result written by :func:`write_reading_result`.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    """
    return ReadingResult.from_dict(read_json(path))


def read_reading_results(folder: str | Path, names: Iterable[str]) -> dict[str, ReadingResult]:
    """The saved results of the readings ``names``, in that order, from ``folder``.

    Parameters
    ----------
    folder : str or pathlib.Path
        Where ``<name>.json`` are.
    names : iterable of str
        The readings, in the order wanted.

    Raises
    ------
    DataError
        Naming a reading without a result file, and the command that makes it.
    """
    out = {}
    for name in names:
        path = Path(folder) / f"{name}.json"
        if not path.is_file():
            raise DataError(f"{path}: no result for reading {name!r}; expected one from "
                            "`make readings`")
        out[name] = read_reading_result(path)
    return out


def reading_scalars(result: ReadingResult) -> dict[str, Any]:
    """Flat numbers of one reading, for a sweep's summary table.

    ``n_<verdict>`` (claims with each verdict), ``fitness_<design>`` (Eq. (12), m, for
    the DVA, the Table 1 NDVA and the median seed of each GA variant), ``bare_peak_g``
    (g) and ``plausible``.

    Parameters
    ----------
    result : ReadingResult
        From :func:`run_reading`.
    """
    out: dict[str, Any] = {"reading": result.name}
    counts = result.verdicts["verdict"].value_counts()
    out.update({f"n_{v.replace(' ', '_')}": int(counts.get(v, 0)) for v in VERDICTS})
    d = result.designs
    for key, name in (("dva", DVA), ("table1", TABLE1_NDVA),
                      ("ga_equal", median_seed(result, "equal")),
                      ("ga_free", median_seed(result, "free"))):
        if name is not None:
            out[f"fitness_{key}"] = float(d.loc[name, "fitness"])
    out["bare_peak_g"] = result.signature["bare_peak_g"]
    out["plausible"] = result.signature["plausible"]
    return out


def verdict_matrix(results: Mapping[str, ReadingResult]) -> pd.DataFrame:
    """The verdict on every claim (rows, by id) in every reading (columns).

    Parameters
    ----------
    results : mapping of str to ReadingResult
        By reading name, in column order.
    """
    return pd.DataFrame({name: r.verdicts.set_index("id")["verdict"]
                         for name, r in results.items()})


def readings_table(results: Mapping[str, ReadingResult]) -> pd.DataFrame:
    """Claims × readings in long format: the table of ``data/results/readings.csv``.

    Parameters
    ----------
    results : mapping of str to ReadingResult
        By reading name.

    Returns
    -------
    pandas.DataFrame
        Columns ``claim, reading, statement, paper, ours, verdict, margin, uncertainty,
        unit, spread, free_mass``, then ``verdict_steady, margin_steady,
        uncertainty_steady, verdict_record, margin_record, uncertainty_record``
        (:data:`~ndva_study.studies.verdicts.MEASUREMENT_COLUMNS`): ``margin`` and
        ``uncertainty`` those of :class:`~ndva_study.studies.verdicts.Verdict` in ``unit``
        (NaN where they do not apply), ``spread`` min / median / max over the equal-mass
        GA's seeds of the number the verdict rests on; per measurement, the claim judged
        by it alone, ``""`` and NaN where the claim does not list it (data/claims.toml
        says why) or a result saved before these columns lacks it.
    """
    rows = []
    for name, r in results.items():
        for rec in r.verdicts.to_dict("records"):
            rows.append({"claim": rec["id"], "reading": name, "statement": rec["claim"],
                         "paper": rec["paper"], "ours": rec["ours"],
                         "verdict": rec["verdict"],
                         **{k: _number(rec.get(k)) for k in ("margin", "uncertainty")},
                         "unit": rec.get("unit") or "", "spread": rec["spread"],
                         "free_mass": rec["free_mass"],
                         **{k: (_text(rec.get(k)) if k.startswith("verdict_")
                                else _number(rec.get(k))) for k in MEASUREMENT_COLUMNS}})
    return pd.DataFrame(rows)


def _number(v: Any) -> float:
    """A saved number; a JSON null (a NaN when written) or a missing one as NaN."""
    return math.nan if v is None else float(v)


def _text(v: Any) -> str:
    """A saved text; a missing one (None, or the NaN of a table's missing cell) as ""."""
    return v if isinstance(v, str) else ""


def robustness(matrix: pd.DataFrame, reference: str = "reference") -> pd.DataFrame:
    """Per claim: does its verdict hold in every reading, or on which readings does it hinge?

    Parameters
    ----------
    matrix : pandas.DataFrame
        :func:`verdict_matrix`.
    reference : str
        The column whose verdict the others are compared with.

    Returns
    -------
    pandas.DataFrame
        Index the claim ids; ``verdict`` (the reference's), ``robust`` (the same verdict
        in every reading), ``hinges_on`` (the readings with another verdict, and theirs,
        ``"name: verdict"`` joined by ``"; "``), ``counts`` (how many readings give each
        verdict).
    """
    if reference not in matrix.columns:
        raise DataError(f"robustness: no reading {reference!r}; expected one of "
                        f"{list(matrix.columns)}")
    rows = {}
    for cid, row in matrix.iterrows():
        ref = row[reference]
        other = [f"{name}: {v}" for name, v in row.items() if v != ref]
        counts = row.value_counts()
        rows[cid] = {"verdict": ref, "robust": not other, "hinges_on": "; ".join(other),
                     "counts": ", ".join(f"{v} {n}" for v, n in counts.items())}
    return pd.DataFrame.from_dict(rows, orient="index").rename_axis("claim")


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
