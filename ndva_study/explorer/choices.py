"""What the explorer offers to choose: the readings of the paper and the absorbers.

The readings are the scenario files of ``data/scenarios``; the absorbers are the DVA, the
paper's Table 1 NDVA, our saved GA designs and one typed in, each with the reading's ζ2.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

from ..design import DVA, TABLE1_NDVA, read_ga_result
from ..model import Absorber
from ..paper import table1_absorber
from ..paths import RESULTS, SCENARIOS
from ..scenario import Scenario
from .fields import ABSORBER_KEYS

__all__ = [
    "DVA",
    "RESULTS_DIR",
    "SCENARIOS_DIR",
    "TABLE1_NDVA",
    "TYPED_IN",
    "absorber_choices",
    "absorber_of",
    "ga_designs",
    "scenario_files",
]

SCENARIOS_DIR = SCENARIOS
RESULTS_DIR = RESULTS

#: The menu's last entry: the absorber of the fields m2, a1, a3, a5.
TYPED_IN = "typed in (m2, a1, a3, a5)"


def scenario_files(folder: str | Path = SCENARIOS_DIR) -> dict[str, Path]:
    """The readings of the paper: every ``*.toml`` in ``folder``, by file stem, sorted.

    Parameters
    ----------
    folder : str or pathlib.Path
        Where the scenario files are (default ``data/scenarios``).

    Raises
    ------
    ValueError
        If ``folder`` holds no scenario file.
    """
    files = {p.stem: p for p in sorted(Path(folder).glob("*.toml"))}
    if not files:
        raise ValueError(f"scenarios folder: expected *.toml files in {str(folder)!r}, "
                         f"found none")
    return files


def ga_designs(folder: str | Path = RESULTS_DIR) -> dict[str, Path]:
    """The saved GA designs ``ga_*_best.json`` in ``folder``, labelled ``GA NDVA (NAME)``.

    Parameters
    ----------
    folder : str or pathlib.Path
        Where the GA result files are (default ``data/results``).
    """
    return {f"GA NDVA ({p.stem[len('ga_'):-len('_best')]})": p
            for p in sorted(Path(folder).glob("ga_*_best.json"))}


def absorber_choices(folder: str | Path = RESULTS_DIR) -> list[str]:
    """Labels of every absorber the explorer offers, in the order of its menu.

    Parameters
    ----------
    folder : str or pathlib.Path
        Where the GA result files are (default ``data/results``).
    """
    return [DVA, TABLE1_NDVA, *ga_designs(folder), TYPED_IN]


def absorber_of(choice: str, scenario: Scenario, typed: Mapping[str, float] | None = None,
                results_dir: str | Path = RESULTS_DIR) -> Absorber:
    """The absorber named ``choice`` in ``scenario``, with the scenario's ζ2.

    Parameters
    ----------
    choice : str
        :data:`DVA` (``a1 = k2``, Eq. (4)), :data:`TABLE1_NDVA`, a label of
        :func:`ga_designs`, or :data:`TYPED_IN`.
    scenario : Scenario
        Gives m2 and k2 of the DVA and the Table 1 NDVA, and ζ2 of every absorber.
    typed : mapping, optional
        ``m2, a1, a3, a5`` (kg, N/m, N/m³, N/m⁵) for :data:`TYPED_IN`.
    results_dir : str or Path
        Where the GA designs are.

    Raises
    ------
    ValueError
        For an unknown choice, or :data:`TYPED_IN` without all four values.
    ScenarioError
        For values that are no physical absorber (the message names the field).
    """
    if choice == DVA:
        return Absorber(scenario.ndva.m2, scenario.ndva.zeta2, scenario.dva.a1)
    if choice == TABLE1_NDVA:
        return table1_absorber(scenario)
    if choice == TYPED_IN:
        missing = [k for k in ABSORBER_KEYS if typed is None or k not in typed]
        if missing:
            raise ValueError(f"absorber: {TYPED_IN} needs m2, a1, a3 and a5; missing "
                             f"{missing}")
        assert typed is not None
        return Absorber.from_design_row([typed[k] for k in ABSORBER_KEYS], scenario.ndva.zeta2)
    designs = ga_designs(results_dir)
    if choice in designs:
        return Absorber.from_design_row(read_ga_result(designs[choice]).best_X,
                                        scenario.ndva.zeta2)
    raise ValueError(f"absorber: unknown choice {choice!r}; expected one of "
                     f"{absorber_choices(results_dir)}")
