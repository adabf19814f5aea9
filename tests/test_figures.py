"""Figures: deterministic files, the paper's normalisations, clear errors."""

from __future__ import annotations

import hashlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

from ndva_study import plots as figures
from ndva_study.paper import table1_absorber
from ndva_study.simulate import TimeHistory


def _digest(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_saving_twice_gives_byte_identical_vector_files(tmp_path, reference):
    figures.use_style()
    hashes = []
    for run in ("a", "b"):
        fig = figures.force_displacement_plot(reference, {"NDVA": table1_absorber(reference)})
        paths = figures.save_figure(fig, "fig4", tmp_path / run)
        plt.close(fig)
        assert sorted(p.suffix for p in paths) == [".pdf", ".png", ".svg"]
        hashes.append({p.suffix: _digest(p) for p in paths})
    assert hashes[0] == hashes[1]
    svg = (tmp_path / "a" / "fig4.svg").read_text()
    assert "<dc:date>" not in svg  # no timestamp in the metadata
    assert b"CreationDate" not in (tmp_path / "a" / "fig4.pdf").read_bytes()


def test_empty_folder_writes_nothing_and_bad_format_is_named(tmp_path, reference):
    fig = plt.figure()
    assert figures.save_figure(fig, "x", "") == []
    with pytest.raises(ValueError, match="formats: unknown format 'bmp'"):
        figures.save_figure(fig, "x", tmp_path, formats=("bmp",))
    plt.close(fig)


def test_fig5_normalises_by_the_reference_records_maximum(reference):
    t = np.linspace(0.0, 1.0, 101)
    h_dva = TimeHistory(t, 2e-3 * np.sin(20 * t), None)
    h_other = TimeHistory(t, 1e-3 * np.sin(20 * t), None)
    fig = figures.time_history_plot(reference, {"DVA": h_dva, "other": h_other}, "DVA")
    lines = [ax.get_lines()[0] for ax in fig.axes]
    assert np.max(np.abs(lines[0].get_ydata())) == pytest.approx(1.0, rel=1e-3)
    assert np.max(np.abs(lines[1].get_ydata())) == pytest.approx(0.5, rel=1e-3)
    # Time on the axis is omega_n t (Sec. 4).
    assert lines[0].get_xdata()[-1] == pytest.approx(reference.omega_n * 1.0)
    plt.close(fig)


def test_fig7_labels_each_bar_with_its_percentage(reference):
    att = np.linspace(-10.0, 60.0, reference.f.size)
    fig = figures.attenuation_plot(reference, {"DVA": att})
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts == [f"{v:.1f}%" for v in att]
    plt.close(fig)
