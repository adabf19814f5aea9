"""Fig. 7's bars of an explorer result: the SVG of the page, and the matplotlib figure."""

from __future__ import annotations

import dataclasses
import re

import matplotlib.pyplot as plt
import numpy as np

from ndva_study import explorer as ex
from ndva_study.status import Status


def test_the_svg_bars_are_the_attenuations(reference):
    r = ex.compute(reference, ex.absorber_of(ex.DVA, reference))
    svg = ex.attenuation_svg(r)
    assert svg.startswith("<svg") and svg.endswith("</svg>")
    labels = re.findall(r"class='ndva-bar-label'[^>]*>([^<]*)<", svg)
    assert labels == [f"{v:.1f}%" for v in r.attenuation]
    bars = re.findall(r"<rect class='ndva-bar' [^>]*fill='([^']*)'", svg)
    assert len(bars) == reference.system.f.size
    assert [i for i, c in enumerate(bars) if c != bars[0]] == [reference.system.bpf_index]
    # Bar heights in pixels are proportional to the attenuations.
    heights = np.array([float(h) for h in re.findall(
        r"<rect class='ndva-bar' [^>]*height='([^']*)'", svg)])
    k = reference.system.bpf_index
    np.testing.assert_allclose(heights / heights[k], np.abs(r.attenuation) /
                               abs(r.attenuation[k]), atol=0.02)




def test_bars_without_a_measurement_are_labelled_not_drawn(reference):
    r = ex.compute(reference, ex.absorber_of(ex.DVA, reference), label="DVA")
    # As a diverged run reports it: no attenuation at any harmonic.
    gone = dataclasses.replace(r, status=Status.DIVERGED,
                               attenuation=np.full_like(r.attenuation, np.nan))
    svg = ex.attenuation_svg(gone)
    assert "class='ndva-bar'" not in svg
    assert re.findall(r"class='ndva-bar-label'[^>]*>([^<]*)<", svg) == \
        ["n/a"] * reference.system.f.size
    assert "DVA: NOT periodic (diverged)</text>" in svg
    assert "DVA: periodic</text>" in ex.attenuation_svg(r)


def test_the_figure_is_fig_7_of_the_result(reference):
    r = ex.compute(reference, ex.absorber_of(ex.TABLE1_NDVA, reference), label="NDVA")
    fig = ex.result_figure(r)
    try:
        (ax,) = fig.axes
        assert ax.get_title(loc="left") == "(a) NDVA: periodic"
        heights = [p.get_height() for p in ax.patches]
        np.testing.assert_allclose(heights, r.attenuation)
        labels = [t.get_text() for t in ax.texts]
        assert labels == [f"{v:.1f}%" for v in r.attenuation]
    finally:
        plt.close(fig)
