"""Fig. 7's attenuation bars of an explorer result: a matplotlib figure, or an SVG.

:func:`result_figure` draws them with :func:`ndva_study.plots.attenuation_plot`, for the
record and the report; :func:`attenuation_svg` draws the same bars, labels and BPF grey as
an SVG element that the live page sends to the browser on every change.
"""

from __future__ import annotations

import html
import math

import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

from ..plots import COLORS, attenuation_plot, use_style
from .evaluation import ExplorerResult

__all__ = ["attenuation_svg", "result_figure"]

_FIGURE_PIXELS = 700   # width of the explorer's figure in the page
_BAR_COLOR, _BPF_COLOR = COLORS[0], "#4d4d4d"   # Fig. 7's first panel and its BPF grey


def result_figure(r: ExplorerResult) -> Figure:
    """Fig. 7's attenuation bars of the result (a matplotlib Figure; close it after use).

    Parameters
    ----------
    r : ExplorerResult
        From :func:`ndva_study.explorer.compute`.
    """
    use_style()
    return attenuation_plot(r.scenario, {f"{r.label}: {r.verdict}": r.attenuation})


def _nice_ticks(lo: float, hi: float, n: int = 5) -> NDArray:
    """About ``n`` round tick values (steps of 1, 2, 2.5 or 5 × 10^k) covering [lo, hi]."""
    raw = (hi - lo) / n
    mag = 10.0 ** math.floor(math.log10(raw))
    step = next(m * mag for m in (1.0, 2.0, 2.5, 5.0, 10.0) if m * mag >= raw)
    return np.arange(math.ceil(lo / step), math.floor(hi / step) + 1) * step


def attenuation_svg(r: ExplorerResult, width: int = _FIGURE_PIXELS, height: int = 300) -> str:
    """Fig. 7's attenuation bars of the result as an SVG element, for the live page.

    The same bars, labels and BPF grey as :func:`result_figure`, drawn in the browser: a
    change of a control sends a few kilobytes of SVG instead of a rendered image, so the
    page follows it at once.

    Parameters
    ----------
    r : ExplorerResult
        From :func:`ndva_study.explorer.compute`.
    width, height : int
        Size in pixels.
    """
    s, a = r.scenario, np.asarray(r.attenuation, dtype=float)
    left, right, top, bottom = 62, 12, 44, 46
    finite = np.concatenate([a[np.isfinite(a)], np.zeros(1)])
    lo, hi = min(0.0, float(finite.min())), max(100.0, float(finite.max()))
    room = 0.1 * (hi - lo)  # the labels beyond the longest bars
    lo, hi = lo - room if lo < 0 else lo - 0.03 * (hi - lo), hi + room
    plot_w, plot_h = width - left - right, height - top - bottom
    slot = plot_w / a.size

    def y(v: float) -> float:
        return top + (hi - v) / (hi - lo) * plot_h

    out = [f"<svg xmlns='http://www.w3.org/2000/svg' width='{width}' height='{height}' "
           f"viewBox='0 0 {width} {height}' class='ndva-bars' font-family='sans-serif' "
           f"font-size='10' role='img' aria-label='attenuation per harmonic'>",
           f"<rect x='{left}' y='{top}' width='{plot_w}' height='{plot_h}' fill='none' "
           f"stroke='#999'/>"]
    for t in _nice_ticks(lo, hi):
        out.append(f"<line x1='{left - 4}' x2='{left}' y1='{y(t):.1f}' y2='{y(t):.1f}' "
                   f"stroke='#333'/><text x='{left - 6}' y='{y(t) + 3.5:.1f}' "
                   f"text-anchor='end'>{t:g}</text>")
    for k, v in enumerate(a):
        cx = left + (k + 0.5) * slot
        color = _BPF_COLOR if k == s.system.bpf_index else _BAR_COLOR
        if np.isfinite(v):
            y0, y1 = sorted((y(0.0), y(v)))
            out.append(f"<rect class='ndva-bar' x='{cx - 0.35 * slot:.1f}' y='{y0:.1f}' "
                       f"width='{0.7 * slot:.1f}' height='{y1 - y0:.1f}' fill='{color}'/>")
        up = not v < 0
        ty = y(0.0 if np.isnan(v) else v) + (-4 if up else 12)
        out.append(f"<text class='ndva-bar-label' x='{cx:.1f}' y='{ty:.1f}' "
                   f"text-anchor='middle' font-size='9'>"
                   f"{'n/a' if np.isnan(v) else f'{v:.1f}%'}</text>")
        out.append(f"<text x='{cx:.1f}' y='{top + plot_h + 14}' text-anchor='middle' "
                   f"font-size='9'>{s.system.harmonics[k]}/rev<tspan x='{cx:.1f}' dy='12'>"
                   f"{s.system.f[k]:.1f} Hz</tspan></text>")
    out.append(f"<line x1='{left}' x2='{left + plot_w}' y1='{y(0.0):.1f}' y2='{y(0.0):.1f}' "
               f"stroke='black' stroke-width='0.8'/>")
    out.append(f"<text x='14' y='{top + plot_h / 2:.0f}' text-anchor='middle' "
               f"transform='rotate(-90 14 {top + plot_h / 2:.0f})'>attenuation (%)</text>")
    out.append(f"<text class='ndva-bars-title' x='{left}' y='16' font-size='12'>"
               f"{html.escape(r.label)}: {html.escape(r.verdict)}</text>")
    lx = left + plot_w - 100
    out.append(f"<rect x='{lx}' y='26' width='12' height='10' fill='{_BPF_COLOR}'/>"
               f"<text x='{lx + 16}' y='35'>BPF ({s.system.n_blades}/rev)</text>")
    out.append("</svg>")
    return "".join(out)
