"""Saving figures (ndva_study.plots.style): byte-identical reruns, no file for an empty folder."""

from __future__ import annotations

import hashlib

import matplotlib.pyplot as plt
import pytest

from ndva_study import plots
from ndva_study.paper import table1_absorber


def _digest(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_saving_twice_gives_byte_identical_vector_files(tmp_path, reference):
    plots.use_style()
    hashes = []
    for run in ("a", "b"):
        fig = plots.force_displacement_plot(reference, {"NDVA": table1_absorber(reference)})
        paths = plots.save_figure(fig, "fig4", tmp_path / run)
        plt.close(fig)
        assert sorted(p.suffix for p in paths) == [".pdf", ".png", ".svg"]
        hashes.append({p.suffix: _digest(p) for p in paths})
    assert hashes[0] == hashes[1]
    svg = (tmp_path / "a" / "fig4.svg").read_text()
    assert "<dc:date>" not in svg  # no timestamp in the metadata
    assert b"CreationDate" not in (tmp_path / "a" / "fig4.pdf").read_bytes()


def test_empty_folder_writes_nothing_and_bad_format_is_named(tmp_path, reference):
    fig = plt.figure()
    assert plots.save_figure(fig, "x", "") == []
    with pytest.raises(ValueError, match="formats: unknown format 'bmp'"):
        plots.save_figure(fig, "x", tmp_path, formats=("bmp",))
    plt.close(fig)
