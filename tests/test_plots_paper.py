"""Figures 4–7 (ndva_study.plots.paper): the paper's normalisation, labelled bars."""

from __future__ import annotations

import re

import matplotlib.colors as mcolors
import matplotlib.pyplot as plt
import numpy as np
import pytest

from ndva_study import Absorber, plots
from ndva_study.model import spring_force
from ndva_study.paper import table1_absorber
from ndva_study.simulate import TimeHistory


def test_fig5_normalises_by_the_reference_records_maximum(reference):
    t = np.linspace(0.0, 1.0, 101)
    h_dva = TimeHistory(t=t, x1=2e-3 * np.sin(20 * t), x2=None)
    h_other = TimeHistory(t=t, x1=1e-3 * np.sin(20 * t), x2=None)
    fig = plots.time_history_plot(reference, {"DVA": h_dva, "other": h_other}, "DVA")
    panels = [ax for ax in fig.axes if ax.get_lines()]
    lines = [ax.get_lines()[0] for ax in panels]
    assert np.max(np.abs(lines[0].get_ydata())) == pytest.approx(1.0, rel=1e-3)
    assert np.max(np.abs(lines[1].get_ydata())) == pytest.approx(0.5, rel=1e-3)
    # Time on the axis is omega_n t (Sec. 4), and in seconds on the axis above it.
    assert lines[0].get_xdata()[-1] == pytest.approx(reference.system.omega_n * 1.0)
    (seconds,) = [ax for ax in panels[0].child_axes if ax.get_xlabel() == "$t$ (s)"]
    fig.canvas.draw()
    lo, hi = panels[0].get_xlim()
    np.testing.assert_allclose(seconds.get_xlim(), (lo / reference.system.omega_n,
                                                    hi / reference.system.omega_n), rtol=1e-12)
    plt.close(fig)


def test_fig7_labels_each_bar_with_its_percentage(reference):
    att = np.linspace(-10.0, 60.0, reference.system.f.size)
    fig = plots.attenuation_plot(reference, {"DVA": att})
    texts = [t.get_text() for t in fig.axes[0].texts]
    assert texts == [f"{v:.1f}%" for v in att]
    plt.close(fig)


# -- Fig. 4 ------------------------------------------------------------------------------

def _ga_like(ref):
    """A spring like our GA optimum: hardens within a millimetre, barely softens."""
    return Absorber(34.4, ref.ndva.zeta2, 6.79e5, -3.13e9, 2.48e18)


def _stroke_where_nonlinear_part_equals_linear(ab) -> float:
    """Independently of the plot: first stroke on a fine grid where |F / (a1 x) - 1| >= 1."""
    x = np.geomspace(1e-7, 1e-1, 200_001)
    dev = np.abs(spring_force(x, ab.a1, ab.a3, ab.a5) / (ab.a1 * x) - 1.0)
    return float(x[np.argmax(dev >= 1.0)])


def _curves(ax):
    by = {ln.get_label(): ln for ln in ax.get_lines()}
    solid = next(ln for lab, ln in by.items() if lab.startswith("$F_s"))
    return solid, by.get("$a_1 x$")


def _x_ref_mm(ax) -> float:
    m = re.search(r"x_\{ref\}\$ = ([0-9.eE+-]+) mm", ax.get_xlabel())
    assert m, ax.get_xlabel()
    return float(m.group(1))


@pytest.mark.parametrize("order", [("GA", "Table 1"), ("Table 1", "GA")])
def test_fig4_shows_each_ndva_at_its_own_characteristic_stroke(reference, order):
    springs = {"GA": _ga_like(reference), "Table 1": table1_absorber(reference)}
    ndvas = {k: springs[k] for k in order}
    fig = plots.force_displacement_plot(reference, ndvas)
    assert len(fig.axes) == 1 + len(ndvas)  # panel (a) is the linear spring, then one each
    assert fig.axes[0].get_title(loc="left").startswith("(a)")
    for ax, (label, ab) in zip(fig.axes[1:], ndvas.items(), strict=True):
        assert label in ax.get_title(loc="left")
        x_c = _stroke_where_nonlinear_part_equals_linear(ab)
        assert _x_ref_mm(ax) == pytest.approx(1e3 * x_c, rel=2e-3)
        solid, dashed = _curves(ax)
        u = solid.get_xdata()
        assert u.min() <= -1.0 and u.max() >= 1.0          # spans +-x_ref
        assert ax.get_xlim()[1] >= 1.0
        # The spring's nonlinearity is visible: the curve leaves its dashed linear part by
        # as much as the linear part itself at the panel's edge.
        gap = np.max(np.abs(solid.get_ydata() - dashed.get_ydata()))
        assert gap >= 0.9 * np.max(np.abs(dashed.get_ydata()))
        assert dashed.get_linestyle() == "--"
    plt.close(fig)


def test_fig4_table1_panel_shows_the_softening(reference):
    fig = plots.force_displacement_plot(reference, {"Table 1": table1_absorber(reference)})
    ax = fig.axes[1]
    solid, dashed = _curves(ax)
    u, y, y_lin = solid.get_xdata(), solid.get_ydata(), dashed.get_ydata()
    inner = (u > 0.05) & (u < 0.75)
    assert np.all(y[inner] < y_lin[inner])          # softer than a1 x ...
    assert y[-1] > 1.5 * y_lin[-1]                  # ... then harder
    softest = [ln for ln in ax.get_lines() if ln.get_label().startswith("softest")]
    assert softest and "0.45" in softest[0].get_label()
    assert _x_ref_mm(fig.axes[0]) == pytest.approx(5.0)
    plt.close(fig)


def _band(ax) -> tuple[float, float]:
    (patch,) = ax.patches
    x0, x1 = ax.transData.inverted().transform(patch.get_extents())[:, 0]
    return x0, x1


def test_fig4_marks_the_steady_state_strokes(reference):
    ndvas = {"GA": _ga_like(reference), "Table 1": table1_absorber(reference)}
    strokes = {"DVA": 4.4e-3, "GA": 0.52e-3, "Table 1": 20e-3}  # Table 1: beyond x_ref
    fig = plots.force_displacement_plot(reference, ndvas, strokes=strokes)
    for ax, label in zip(fig.axes, strokes, strict=True):
        x_ref = 1e-3 * _x_ref_mm(ax)
        lo, hi = _band(ax)
        assert lo == pytest.approx(-strokes[label] / x_ref, rel=1e-2)
        assert hi == pytest.approx(strokes[label] / x_ref, rel=1e-2)
        assert ax.get_xlim()[1] > strokes[label] / x_ref  # the used part is in view
        assert any(f"{1e3 * strokes[label]:.2f} mm" in t.get_text()
                   for t in ax.get_legend().get_texts())
    plt.close(fig)
    # Without strokes, no band.
    fig = plots.force_displacement_plot(reference, ndvas, strokes={"GA": float("nan")})
    assert all(not ax.patches for ax in fig.axes)
    plt.close(fig)


def test_fig4_x_ref_of_the_caller(reference):
    ndvas = {"GA": _ga_like(reference), "Table 1": table1_absorber(reference)}
    fig = plots.force_displacement_plot(reference, ndvas, x_ref=2e-3)
    assert [_x_ref_mm(ax) for ax in fig.axes] == pytest.approx([2.0, 2.0, 2.0])
    plt.close(fig)
    fig = plots.force_displacement_plot(reference, ndvas, x_ref={"GA": 1e-3})
    assert [_x_ref_mm(ax) for ax in fig.axes][:2] == pytest.approx([5.0, 1.0])
    plt.close(fig)


# -- Fig. 7 ------------------------------------------------------------------------------

# Values from the review: a large negative bar (-103 %), small negative ones (-5.5 %, -8.2 %)
# next to the tick labels, a bar near 100 %, and tick marks just beyond bar ends.
_ATT = {"DVA": [-0.1, -0.5, -2.1, 52.0, 5.9, 5.4, 8.0, 52.6, -6.9, -3.0, -1.8],
        "NDVA (GA)": [-0.3, -0.9, -1.6, -7.4, -103.0, 34.1, 37.9, 99.5, -31.3, -16.4, -15.1],
        "NDVA (Table 1)": [-0.1, -0.5, -2.3, 18.2, 4.6, 4.5, 7.0, 49.2, -5.5, -8.2, 0.0]}
_MARKS = {"DVA": [-21, -21, -22, 44, -17, -17, -13, 49, -33, -28, -27],
          "NDVA (GA)": [-30, -30, -31, -8.5, -47, 14, 12, 100.5, -47, -20, -118]}


def _bar_label_texts(ax):
    return [t for t in ax.texts if t.get_text().endswith("%") or t.get_text() == "n/a"]


def _overlap(a, b) -> bool:
    return a.x0 < b.x1 and b.x0 < a.x1 and a.y0 < b.y1 and b.y0 < a.y1


@pytest.mark.parametrize("panels", [["NDVA (Table 1)"], ["DVA", "NDVA (GA)", "NDVA (Table 1)"]])
@pytest.mark.parametrize("with_marks", [False, True])
def test_fig7_labels_lie_inside_the_axes_clear_of_ticks_and_tick_marks(reference, panels,
                                                                        with_marks):
    att = {k: np.array(_ATT[k]) for k in panels}
    marks = {k: np.array(v) for k, v in _MARKS.items() if k in panels} if with_marks else None
    fig = plots.attenuation_plot(reference, att, markers=marks)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    tick_boxes = [t.get_window_extent(renderer) for ax in fig.axes
                  for t in ax.get_xticklabels() + ax.get_yticklabels()
                  if t.get_visible() and t.get_text()]
    assert tick_boxes
    for ax, label in zip(fig.axes, panels, strict=True):
        box = ax.get_window_extent(renderer)
        texts = _bar_label_texts(ax)
        assert [t.get_text() for t in texts] == [f"{v:.1f}%" for v in att[label]]
        lines = [ln for ln in ax.get_lines() if ln.get_marker() == "_"]
        mark_px = []
        for ln in lines:
            xy = ax.transData.transform(np.column_stack([ln.get_xdata(), ln.get_ydata()]))
            half_w = 0.5 * ln.get_markersize() * fig.dpi / 72
            half_h = 0.5 * ln.get_markeredgewidth() * fig.dpi / 72
            mark_px += [(x - half_w, y - half_h, x + half_w, y + half_h) for x, y in xy]
        # every tick mark of the second measurement is in view
        assert all(box.y0 <= y0 and y1 <= box.y1 for _, y0, _, y1 in mark_px)
        for t in texts:
            bb = t.get_window_extent(renderer)
            # inside the axes with 3 px (at 100 dpi) to spare: not clipped, and clear of
            # every tick label ...
            assert box.y0 + 3.0 <= bb.y0 and bb.y1 <= box.y1 - 3.0, t.get_text()
            assert box.x0 <= bb.x0 and bb.x1 <= box.x1, t.get_text()
            for tb in tick_boxes:
                assert not _overlap(bb, tb), (t.get_text(), tb)
            # ... and clear of the tick marks of the second measurement.
            for x0, y0, x1, y1 in mark_px:
                assert not (bb.x0 < x1 and x0 < bb.x1 and bb.y0 < y1 and y0 < bb.y1), \
                    t.get_text()
    plt.close(fig)


def test_fig7_labels_stay_next_to_their_bars(reference):
    att = {k: np.array(v) for k, v in _ATT.items()}
    fig = plots.attenuation_plot(reference, att)
    fig.canvas.draw()
    for ax, a in zip(fig.axes, att.values(), strict=True):
        for t, v in zip(_bar_label_texts(ax), a, strict=True):
            bb = t.get_window_extent()
            end = ax.transData.transform((0.0, v))[1]
            gap = bb.y0 - end if v >= 0 else end - bb.y1
            assert 0.0 <= gap <= 6.0, (t.get_text(), gap)  # pixels, beyond the bar's end
    plt.close(fig)


def test_fig7_every_panel_explains_the_grey_bpf_bar(reference):
    att = {k: np.array(v) for k, v in _ATT.items()}
    fig = plots.attenuation_plot(reference, att, markers={"DVA": np.array(_MARKS["DVA"])})
    for ax in fig.axes:
        bars = list(ax.patches)
        grey = bars[reference.system.bpf_index].get_facecolor()
        assert all(b.get_facecolor() != grey for i, b in enumerate(bars)
                   if i != reference.system.bpf_index)
        legend = ax.get_legend()
        assert legend is not None
        entries = dict(zip([t.get_text() for t in legend.get_texts()], legend.legend_handles,
                           strict=True))
        (bpf,) = [k for k in entries if k.startswith("BPF")]
        assert f"{reference.system.harmonics[reference.system.bpf_index]}/rev" in bpf
        assert entries[bpf].get_facecolor() == grey
    assert "whole-record FFT" in [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    plt.close(fig)


# -- Fig. 6 ------------------------------------------------------------------------------

def _spectra(reference, peak_at_bpf: float):
    """Synthetic spectra with a peak at every f_i, the largest (``peak_at_bpf``) at the BPF."""
    fr = np.linspace(0.0, 60.0, 6001)
    base = 1e-4 * np.ones_like(fr)
    out = {}
    for j, lab in enumerate(("DVA", "NDVA")):
        amp = base.copy()
        for k, fi in enumerate(reference.system.f):
            amp[np.argmin(np.abs(fr - fi))] = (peak_at_bpf if k == reference.system.bpf_index
                                               else 1e-2) * (1 + j)
        out[lab] = (fr, amp)
    return out


@pytest.mark.parametrize("peak_at_bpf", [1e-2, 1.0])
def test_fig6_bpf_is_marked_in_every_panel_without_hiding_data(reference, peak_at_bpf):
    fig = plots.spectrum_plot(reference, _spectra(reference, peak_at_bpf), norm=1.0)
    fig.canvas.draw()
    x_bpf = 2.0 * np.pi * reference.system.BPF / reference.system.omega_n
    for ax in fig.axes:
        data = max(ax.get_lines(), key=lambda ln: len(ln.get_xdata()))
        xy = ax.transData.transform(np.column_stack([data.get_xdata(), data.get_ydata()]))
        data_top = xy[:, 1].max()
        # Labelled in every panel, above all the data.
        (label,) = [t for t in ax.texts if t.get_text() == "BPF"]
        assert label.get_window_extent().y0 > data_top
        assert label.get_window_extent().y1 <= ax.get_window_extent().y1 + 1.0
        # The marker is a triangle at the BPF, above all the data.
        (tri,) = [ln for ln in ax.get_lines() if ln.get_marker() == "v"]
        tx, ty = tri.get_transform().transform((tri.get_xdata()[0], tri.get_ydata()[0]))
        assert tx == pytest.approx(ax.transData.transform((x_bpf, 1.0))[0], abs=0.5)
        assert ty - 0.5 * tri.get_markersize() * fig.dpi / 72 > data_top
        # Any line through the BPF is drawn behind the data, and light.
        for ln in ax.get_lines():
            if ln is data or ln is tri:
                continue
            if np.allclose(ln.get_xdata(), x_bpf):
                assert ln.get_zorder() < data.get_zorder()
                assert np.mean(mcolors.to_rgb(ln.get_color())) >= 0.6
    plt.close(fig)
