"""Where the study's files are: the repository and its data, results and figures, once.

Every path is absolute, computed from this file's place in the source tree (the package
is installed in editable mode, so the tree is the repository). Studies, notebooks and
tests find files through these names rather than through ``__file__`` arithmetic.
"""

from __future__ import annotations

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
    "SWEEPS",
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
