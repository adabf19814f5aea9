"""Where the study's files are: the repository and its data, results and figures, once.

Every path is absolute, computed from this file's place in the source tree (the package
is installed in editable mode, so the tree is the repository). Studies, notebooks and
tests find files through these names rather than through ``__file__`` arithmetic.
"""

from __future__ import annotations

import numbers
import re
from enum import StrEnum
from pathlib import Path

__all__ = [
    "BOUNDS",
    "BUILD",
    "CLAIMS",
    "DATA",
    "FIGURES",
    "NOTEBOOKS",
    "PAPER",
    "READINGS",
    "READINGS_RESULTS",
    "README",
    "REFERENCE_SCENARIO",
    "REJECTED_DESIGNS",
    "RESULTS",
    "ROOT",
    "SCENARIOS",
    "SEED_CONVERGENCE",
    "SWEEPS",
    "GAFile",
    "ga_result",
    "ga_seed_results",
    "repo_relative",
]

#: The repository root.
ROOT = Path(__file__).resolve().parent.parent
#: Inputs of the study: scenarios, bounds, sweeps, the paper's numbers.
DATA = ROOT / "data"
#: Scenario files, one per reading of the paper (``data/scenarios/*.toml``).
SCENARIOS = DATA / "scenarios"
#: The reference reading.
REFERENCE_SCENARIO = SCENARIOS / "reference.toml"
#: Readings of the paper studied side by side (the scenario files above, listed with
#: what each assumes).
READINGS = DATA / "readings.toml"
#: The GA's genes and bounds.
BOUNDS = DATA / "ga_bounds.toml"
#: What the paper reports: Table 1, its percentages, its claims.
PAPER = DATA / "paper.toml"
#: How each claim is judged: metric, thresholds, wording.
CLAIMS = DATA / "claims.toml"
#: Designs once reported and later rejected, with why.
REJECTED_DESIGNS = DATA / "rejected_designs.toml"
#: Sweep specifications (``data/sweeps/*.toml``).
SWEEPS = DATA / "sweeps"
#: Results the notebooks save (GA runs, tables), committed.
RESULTS = DATA / "results"
#: The whole chain per reading of the paper (``make readings``), one JSON per reading.
READINGS_RESULTS = RESULTS / "readings"
#: Per reading and GA variant, the seed-doubling rule and the best polished design
#: (``make convergence``), which the GA claims are judged on.
SEED_CONVERGENCE = RESULTS / "seed_convergence.csv"
#: The README, whose findings table is generated from the results.
README = ROOT / "README.md"
#: Figures the notebooks save (PNG, SVG, PDF), committed.
FIGURES = ROOT / "figures"
#: The study's notebooks.
NOTEBOOKS = ROOT / "notebooks"
#: Everything regenerated and not committed (sweeps, benchmarks, the report).
BUILD = ROOT / "build"


def repo_relative(path: str | Path) -> str:
    """``path`` relative to the repository root when inside it, else absolute.

    Result files record paths this way, so that they do not depend on where the clone
    lives.

    Parameters
    ----------
    path : str or pathlib.Path
        The path, resolved first (so relative paths are taken from the working folder).

    Returns
    -------
    str
        A POSIX path relative to :data:`ROOT`, or the resolved absolute path.
    """
    p = Path(path).resolve()
    try:
        return p.relative_to(ROOT).as_posix()
    except ValueError:
        return str(p)


class GAFile(StrEnum):
    """The files of a set of GA runs other than one seed's result (:func:`ga_result`).

    ``BEST`` the best seed's result (lowest feasible Eq. (12)), ``SUMMARY`` the spread
    over the seeds (:func:`ndva_study.design.ga.write_ga_summary` writes both);
    ``RUNS`` one CSV row per seed, ``TABLE1`` the CSV of the Table 1 comparison's
    attenuation (%) and ``COMPARISON`` the whole comparison as JSON, all three from
    ``python -m ndva_study.design``.
    """

    BEST = "best"
    SUMMARY = "summary"
    RUNS = "runs"
    TABLE1 = "table1"
    COMPARISON = "comparison"

    @property
    def suffix(self) -> str:
        """The file's extension: ``".csv"`` for the tables, ``".json"`` otherwise."""
        return ".csv" if self in (GAFile.RUNS, GAFile.TABLE1) else ".json"


#: The GA variant that carries no tag in file names: the paper's equal absorber mass.
_UNTAGGED = "equal"
_NAME = re.compile(r"[a-z0-9]+(?:_[a-z0-9]+)*")


def _stem(reading: str, variant: str) -> str:
    # A reading is named by its scenario file, whatever its stem; a variant is a word the
    # study chooses, kept plain so that a file name splits back into reading and variant.
    if not isinstance(reading, str) or not reading or any(c in reading for c in "/\\\0"):
        raise ValueError("reading: expected a scenario name, non-empty and without path "
                         f"separators, got {reading!r}")
    if not isinstance(variant, str) or not _NAME.fullmatch(variant):
        raise ValueError("variant: expected lowercase words of letters and digits joined by "
                         f"single underscores, like 'free' or 'relative', got {variant!r}")
    return f"ga_{reading}" if variant == _UNTAGGED else f"ga_{reading}_{variant}"


def ga_result(reading: str, variant: str, which: int | GAFile | str,
              folder: str | Path = RESULTS) -> Path:
    """The file of a set of GA runs: one seed's result, the best one, the summary.

    The one place that spells these names: ``ga_<reading><tag>_seed<n>.json``,
    ``..._best.json``, ``..._summary.json`` (and the CLI's ``..._runs.csv``,
    ``..._table1.csv``, ``..._comparison.json``), where ``<tag>`` is empty for the
    ``"equal"`` variant (the paper's equal absorber mass) and ``_<variant>`` otherwise.

    Parameters
    ----------
    reading : str
        The reading's (scenario's) name, e.g. ``"reference"``.
    variant : str
        The GA variant, e.g. ``"equal"``, ``"free"`` (mass free) or ``"relative"``
        (relative weights of Eq. (12)).
    which : int or GAFile or str
        A seed (a whole number >= 0), or a :class:`GAFile` (or its value, ``"best"``,
        ``"summary"``, ...).
    folder : str or pathlib.Path
        The folder of the files; default :data:`RESULTS`.

    Returns
    -------
    pathlib.Path
        ``folder / name``.

    Raises
    ------
    ValueError
        If ``reading`` is empty or holds a path separator, ``variant`` is not a
        lowercase name, or ``which`` is neither a seed nor a :class:`GAFile`.

    Examples
    --------
    >>> ga_result("reference", "equal", 3).name
    'ga_reference_seed3.json'
    >>> ga_result("reference", "free", GAFile.BEST).name
    'ga_reference_free_best.json'
    >>> ga_result("reference", "relative", "summary").name
    'ga_reference_relative_summary.json'
    """
    stem = _stem(reading, variant)
    if isinstance(which, numbers.Integral) and not isinstance(which, bool):
        if which < 0:
            raise ValueError(f"which: expected a seed >= 0 or one of "
                             f"{[f.value for f in GAFile]}, got {which!r}")
        return Path(folder) / f"{stem}_seed{int(which)}.json"
    try:
        kind = GAFile(which)
    except ValueError:
        raise ValueError(f"which: expected a seed (a whole number >= 0) or one of "
                         f"{[f.value for f in GAFile]}, got {which!r}") from None
    return Path(folder) / f"{stem}_{kind.value}{kind.suffix}"


def ga_seed_results(reading: str, variant: str, folder: str | Path = RESULTS) -> list[Path]:
    """Every seed's result file of one GA variant in ``folder``, in seed order.

    Parameters
    ----------
    reading, variant : str
        As for :func:`ga_result`.
    folder : str or pathlib.Path
        The folder of the files; default :data:`RESULTS`.

    Returns
    -------
    list of pathlib.Path
        The files ``ga_result(reading, variant, seed, folder)`` that exist, by seed.
    """
    stem = _stem(reading, variant)
    pattern = re.compile(re.escape(stem) + r"_seed([0-9]+)\.json")
    found = [(int(m.group(1)), p) for p in Path(folder).glob(f"{stem}_seed*.json")
             if (m := pattern.fullmatch(p.name))]
    return [p for _, p in sorted(found)]
