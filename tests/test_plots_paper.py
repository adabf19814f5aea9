"""Figures 4–7 (ndva_study.plots.paper): the paper's normalisation, labelled bars."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

from ndva_study import plots
from ndva_study.simulate import TimeHistory


def test_fig5_normalises_by_the_reference_records_maximum(reference):
    t = np.linspace(0.0, 1.0, 101)
    h_dva = TimeHistory(t, 2e-3 * np.sin(20 * t), None)
    h_other = TimeHistory(t, 1e-3 * np.sin(20 * t), None)
    fig = plots.time_history_plot(reference, {"DVA": h_dva, "other": h_other}, "DVA")
    lines = [ax.get_lines()[0] for ax in fig.axes]
    assert np.max(np.abs(lines[0].get_ydata())) == pytest.approx(1.0, rel=1e-3)
    assert np.max(np.abs(lines[1].get_ydata())) == pytest.approx(0.5, rel=1e-3)
    # Time on the axis is omega_n t (Sec. 4).
    assert lines[0].get_xdata()[-1] == pytest.approx(reference.omega_n * 1.0)
    plt.close(fig)


def test_fig7_labels_each_bar_with_its_percentage(reference):
    att = np.linspace(-10.0, 60.0, reference.f.size)
    fig = plots.attenuation_plot(reference, {"DVA": att})
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts == [f"{v:.1f}%" for v in att]
    plt.close(fig)
