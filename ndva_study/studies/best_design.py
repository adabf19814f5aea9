"""The best design a reading's GA found: its best seed polished, or the seed doubling's.

The GA claims of the paper are judged on the best design by Eq. (12), not on a median
seed (issue 19): the best ``ok`` seed of a variant polished by a bounded Nelder-Mead in
the variant's own gene box (:func:`polish_best`, :mod:`ndva_study.studies.polish`), or,
once ``make convergence`` has run, the best after doubling the seeds until one doubling
gains less than 0.5 % (:func:`converged_designs`, ``data/results/seed_convergence.csv``).
:func:`polished_evidence` gathers the evidence the verdicts judge, with that design beside
the seeds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from ..design.ga import GAResult
from ..design.genes import GABounds
from ..errors import DataError
from ..paths import SEED_CONVERGENCE
from ..scenario import Scenario
from ..status import Status
from .polish import polish
from .reading_ga import VARIANTS, ga_record, variant_setup
from .verdicts import (
    POLISHED,
    Evidence,
    Optimum,
    gather_evidence,
)

__all__ = [
    "converged_designs",
    "polish_best",
    "polished_evidence",
]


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
    ``make convergence`` has run (:func:`~ndva_study.studies.across_readings.rejudge`).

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

    What the GA claims are judged on (:func:`polish_best`):
    :func:`~ndva_study.studies.across_readings.run_reading`,
    :func:`~ndva_study.studies.across_readings.rejudge` and notebook 05 all go through here.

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
    records = {v: [r if isinstance(r, Mapping) else ga_record(r) for r in ga.get(v, [])]
               for v in VARIANTS}
    converged = converged or {}
    polished = {v: p for v in VARIANTS
                if (p := _converged_or_polished(scenario, v, records[v], converged))
                is not None}
    ev = gather_evidence(scenario, _optima(records["equal"], polished.get("equal")),
                         _optima(records["free"], polished.get("free")))
    return ev, polished

