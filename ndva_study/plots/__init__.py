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

from .paper import attenuation_plot, force_displacement_plot, spectrum_plot, time_history_plot
from .readings import VERDICT_COLORS, verdict_matrix_plot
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
]
