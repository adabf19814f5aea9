"""Every figure of the study, named ``*_plot``; each returns a matplotlib Figure; and the
tables a reader reads (:func:`display_table`).

* :mod:`~ndva_study.plots.style` — :func:`use_style`, :func:`save_figure` (fixed metadata);
* :mod:`~ndva_study.plots.paper` — Figures 4–7 of the paper;
* :mod:`~ndva_study.plots.studies` — tuning, the GA, the replication, periodic branches,
  the Pareto front, the optimisers;
* :mod:`~ndva_study.plots.sweeps` — metrics against a swept parameter;
* :mod:`~ndva_study.plots.readings` — the verdicts across the readings of the paper;
* :mod:`~ndva_study.plots.tables` — result tables with human headings, for notebooks.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

# Loaded on first use (PEP 562), as the package's top level: a module that needs one plot
# (the explorer's chart, a sweep's summary) does not import every study the others draw.
_HOMES = {
    "paper": ("attenuation_plot", "force_displacement_plot", "spectrum_plot",
              "time_history_plot"),
    "readings": ("VERDICT_COLORS", "verdict_matrix_plot", "verdict_probability_plot"),
    "studies": ("frf_plot", "ga_convergence_plot", "measurement_sensitivity_plot",
                "optimiser_comparison_plot", "pareto_plot", "periodic_branches_plot",
                "table1_force_plot"),
    "style": ("COLORS", "FIGURE_FORMATS", "LINESTYLES", "save_figure", "use_style"),
    "sweeps": ("force_level_plot", "rotor_speed_plot", "sweep_plot", "sweep_summary_plot"),
    "tables": ("DisplayTable", "display_table", "format_value"),
}
_HOME_OF = {name: module for module, names in _HOMES.items() for name in names}

if TYPE_CHECKING:
    from .paper import attenuation_plot, force_displacement_plot, spectrum_plot, time_history_plot
    from .readings import VERDICT_COLORS, verdict_matrix_plot, verdict_probability_plot
    from .studies import (
        frf_plot,
        ga_convergence_plot,
        measurement_sensitivity_plot,
        optimiser_comparison_plot,
        pareto_plot,
        periodic_branches_plot,
        table1_force_plot,
    )
    from .style import COLORS, FIGURE_FORMATS, LINESTYLES, save_figure, use_style
    from .sweeps import force_level_plot, rotor_speed_plot, sweep_plot, sweep_summary_plot
    from .tables import DisplayTable, display_table, format_value

__all__ = [
    "COLORS",
    "FIGURE_FORMATS",
    "LINESTYLES",
    "VERDICT_COLORS",
    "DisplayTable",
    "attenuation_plot",
    "display_table",
    "force_displacement_plot",
    "force_level_plot",
    "format_value",
    "frf_plot",
    "ga_convergence_plot",
    "measurement_sensitivity_plot",
    "optimiser_comparison_plot",
    "pareto_plot",
    "periodic_branches_plot",
    "rotor_speed_plot",
    "save_figure",
    "spectrum_plot",
    "sweep_plot",
    "sweep_summary_plot",
    "table1_force_plot",
    "time_history_plot",
    "use_style",
    "verdict_matrix_plot",
    "verdict_probability_plot",
]


def __getattr__(name: str) -> Any:
    """The public name ``name``, imported from its module on first use."""
    try:
        module = _HOME_OF[name]
    except KeyError:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(__all__))
