"""One reading's judged result: saved, read back, and tabulated across readings.

:class:`ReadingResult` holds what :func:`ndva_study.studies.across_readings.run_reading`
finds in one reading (its designs, verdicts, accelerations, figure signature and GA
records). :func:`write_reading_result` saves it as ``data/results/readings/<name>.json``
and :func:`read_reading_results` reads them back; across readings,
:func:`verdict_matrix` puts the verdicts side by side, :func:`readings_table` gives the
long table of ``data/results/readings.csv`` (:data:`READINGS_CSV`), and
:func:`robustness` says per claim whether its verdict holds in every reading.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from ..errors import DataError
from ..io import read_json, write_json_atomic
from ..paths import RESULTS
from .verdicts import (
    DVA,
    MEASUREMENT_COLUMNS,
    POLISHED,
    TABLE1_NDVA,
    VERDICTS,
    Evidence,
)

__all__ = [
    "DESIGN_COLUMNS",
    "READINGS_CSV",
    "ReadingResult",
    "median_seed",
    "read_reading_result",
    "read_reading_results",
    "reading_scalars",
    "readings_table",
    "robustness",
    "verdict_matrix",
    "write_reading_result",
]


#: The long table of the verdicts in every reading (:func:`readings_table`), which
#: ``--rejudge`` and notebook 07 write.
READINGS_CSV = RESULTS / "readings.csv"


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
        :func:`~ndva_study.studies.across_readings.acceleration_table`.
    signature : dict
        :func:`~ndva_study.studies.across_readings.figure_signature`.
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


def write_reading_result(result: ReadingResult, path: str | Path) -> Path:
    """Write a reading's result as JSON, atomically.

    Parameters
    ----------
    result : ReadingResult
        From :func:`~ndva_study.studies.across_readings.run_reading`.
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
        From :func:`~ndva_study.studies.across_readings.run_reading`.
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

