"""Sweep, Pareto and optimiser figures are built from the studies' tables."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from ndva_study import plots as P
from ndva_study.studies import optimisers, pareto, robustness


def test_plots_return_figures(rotor, force, front, ref):
    import matplotlib.pyplot as plt
    from matplotlib.figure import Figure

    per = {"DVA": robustness.periodic_rotor_sweep(ref, "linear", [0.99, 1.0], direction="both")}
    figs = [P.rotor_speed_plot(rotor, periodic=per), P.force_level_plot(force),
            P.pareto_plot(front, pareto.place_designs(front, {"DVA": "linear"}),
                          pareto.linear_family(front, r=[0.9, 1.0, 1.1]))]
    comp = optimisers.OptimiserComparison(
        pd.DataFrame({"optimiser": ["GA", "GA", "DE"], "seed": [0, 1, 0],
                      "best_fitness": [3e-5, 4e-5, 3.5e-5], "n_evals": [10, 10, 10],
                      "feasible": True}),
        pd.DataFrame({"optimiser": ["GA"] * 4 + ["DE"] * 2, "seed": [0, 0, 1, 1, 0, 0],
                      "n_evals": [1, 2, 1, 2, 1, 2],
                      "best": [np.inf, 5e-5, 6e-5, 4e-5, 4e-5, 3.5e-5]}), {})
    figs.append(P.optimiser_comparison_plot(comp, reference_fitness=2.9e-5))
    assert [len(f.axes) for f in figs] == [2, 3, 1, 2]
    for f in figs:
        assert isinstance(f, Figure)
        plt.close(f)
    with pytest.raises(ValueError, match="panels"):
        P.sweep_plot(rotor, ("stroke",))
