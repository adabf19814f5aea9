"""Figures 4–7 of the paper, redrawn for any absorbers.

Normalisations follow Section 4 of the paper: displacements by the maximum response of
the DVA configuration, time and frequency by the primary's natural frequency ω_n.
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.transforms import ScaledTranslation
from numpy.typing import NDArray

from ..model import Absorber, spring_force
from ..scenario import Scenario
from ..simulate import TimeHistory
from .style import COLORS

__all__ = [
    "attenuation_plot",
    "force_displacement_plot",
    "spectrum_plot",
    "time_history_plot",
]


_DEFAULT_X_REF = 5e-3  # m, for a spring without a characteristic stroke


def _characteristic_stroke(a1: float, a3: float, a5: float) -> float | None:
    """Smallest stroke (m) where the nonlinear part of Eq. (5) is as large as the linear
    part, ``|a3 x² + a5 x⁴| = a1`` (the force twice, or none, of ``a1 x``); None if never."""
    roots = []
    for sign in (-1.0, 1.0):
        for u in np.roots([a5, a3, sign * a1]) if (a3 or a5) else ():
            if abs(u.imag) <= 1e-9 * abs(u) and u.real > 0:
                roots.append(float(u.real))
    return float(np.sqrt(min(roots))) if roots else None


def _softest(ab: Absorber) -> tuple[float, float] | None:
    """Stroke (m) of the smallest tangent stiffness of Eq. (8) and that stiffness over a1,
    for a spring that softens then hardens (``a3 < 0 < a5``); else None."""
    if not ab.a3 < 0 < ab.a5:
        return None
    return float(np.sqrt(-3.0 * ab.a3 / (10.0 * ab.a5))), ab.k_eff_min / ab.a1


def force_displacement_plot(scenario: Scenario, ndvas: Mapping[str, Absorber],
                            x_ref: float | Mapping[str, float] | None = None,
                            strokes: Mapping[str, float] | None = None,
                            linear_label: str = "DVA") -> Figure:
    """Fig. 4: normalised force–displacement of (a) the linear and (b, c, ...) each
    nonlinear spring, one panel each, each at its own scale.

    As in the paper, a panel's displacement is normalised by its reference stroke
    ``x_ref`` (given in mm in its axis label) and its force by ``k2 x_ref``. By default an
    NDVA's ``x_ref`` is its characteristic stroke, the smallest stroke where the nonlinear
    part of Eq. (5) is as large as the linear part ``a1 x`` (for the Table 1 spring, which
    softens then hardens, 1.24 times ``sqrt(-a3/a5)``, where the force returns to
    ``a1 x``; for a spring that only hardens, about ``(a1/a5)^(1/4)``), so every panel
    shows its spring's nonlinearity; the linear spring's is 5 mm (as is that of an NDVA
    with ``a3 = a5 = 0``). Each NDVA's linear part ``a1 x`` is dashed, and its softest
    point (smallest tangent stiffness, Eq. (8)) marked and given in the legend, or a note
    says it does not soften visibly. With ``strokes``, a band marks the strokes the
    absorber uses in the steady state, and the axis extends to them.

    Parameters
    ----------
    scenario : Scenario
        Supplies the DVA's stiffness ``k2`` of panel (a), Eq. (4), and the force scale.
    ndvas : mapping of str to Absorber
        The nonlinear springs, one panel each, by title; not empty.
    x_ref : float or mapping of str to float, optional
        Reference stroke (m) of every panel, or by title (``linear_label`` for panel (a));
        a title not in the mapping gets the default above. The axis spans ``±x_ref``.
    strokes : mapping of str to float, optional
        Largest steady-state stroke ``|x2 - x1|`` (m) by title (``linear_label`` for panel
        (a)), e.g. ``design.compare_designs(...).summary["stroke"].to_dict()``; titles
        not in it, and NaN values, get no band.
    linear_label : str
        Title of panel (a), and its key in ``x_ref`` and ``strokes``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    springs: dict[str, Absorber] = {linear_label: Absorber(scenario.ndva.m2, scenario.ndva.zeta2,
                                                           scenario.dva.a1)}
    springs.update(ndvas)
    n = len(springs)
    fig, axes = plt.subplots(1, n, figsize=(max(7.0, 2.9 * n), 3.3))
    axes = np.atleast_1d(axes)
    for i, (ax, (label, ab)) in enumerate(zip(axes, springs.items(), strict=True)):
        linear = i == 0
        if isinstance(x_ref, Mapping) and label in x_ref:
            xr = float(x_ref[label])
        elif x_ref is not None and not isinstance(x_ref, Mapping):
            xr = float(x_ref)
        else:
            xc = None if linear else _characteristic_stroke(ab.a1, ab.a3, ab.a5)
            xr = _DEFAULT_X_REF if xc is None else xc
        stroke = None if strokes is None else strokes.get(label)
        stroke = float(stroke) if stroke is not None and np.isfinite(stroke) else None
        span = max(1.0, 1.15 * stroke / xr) if stroke else 1.0
        u = np.linspace(-span, span, 801)
        F_ref = scenario.dva.a1 * xr
        color = COLORS[i % len(COLORS)]
        if stroke:
            ax.axvspan(-stroke / xr, stroke / xr, color=color, alpha=0.12, lw=0, zorder=0,
                       label=f"steady-state stroke, ±{stroke * 1e3:.2f} mm")
        if not linear:  # the linear spring is its own linear part
            ax.plot(u, spring_force(u * xr, ab.a1) / F_ref, ls="--", color=color, lw=0.9,
                    alpha=0.8, label="$a_1 x$", zorder=2)
        ax.plot(u, spring_force(u * xr, ab.a1, ab.a3, ab.a5) / F_ref, color=color, lw=1.5,
                label="$F_s = k_2 x$, Eq. (4)" if linear else "$F_s$, Eq. (5)", zorder=3)
        ax.set_title(f"({chr(97 + i)}) {label}" + (": linear spring" if linear else ""),
                     loc="left", fontsize=9)
        if not linear:
            soft = _softest(ab)
            if soft is not None and soft[1] < 0.995 and soft[0] / xr <= span:
                xs, ratio = soft
                ax.plot([-xs / xr, xs / xr],
                        spring_force(np.array([-xs, xs]), ab.a1, ab.a3, ab.a5) / F_ref,
                        "o", ms=4, mfc="white", mec=color, mew=1.0, zorder=4,
                        label=f"softest: $k_{{eff}}$ = {ratio:.2f} $a_1$, {xs * 1e3:.2f} mm")
            elif ab.k_eff_min >= 0.995 * ab.a1:
                ax.text(0.97, 0.04, f"smallest $k_{{eff}}$ = {ab.k_eff_min / ab.a1:.3f} "
                        "$a_1$:\nno softening to see", transform=ax.transAxes, ha="right",
                        va="bottom", fontsize=7)
        ax.legend(loc="upper left", fontsize=7, handlelength=1.6)
        ax.set_xlim(-span, span)
        ax.set_xlabel(f"$x_{{rel}} / x_{{ref}}$, $x_{{ref}}$ = {xr * 1e3:.3g} mm")
        ax.set_ylabel("$F_s / (k_2 x_{ref})$")
    fig.tight_layout()
    return fig


def time_history_plot(scenario: Scenario, histories: Mapping[str, TimeHistory],
                      reference: str | None = None) -> Figure:
    """Fig. 5: x1(t) for each absorber, over ω_n t, normalised by the DVA's max ``|x1|``.

    The top panel carries the time in seconds on a second axis above it.

    Parameters
    ----------
    scenario : Scenario
        Supplies ``omega_n`` (Eq. (2)) for the time axis.
    histories : mapping of str to TimeHistory
        Records by panel label, one panel each, top to bottom.
    reference : str, optional
        Label of the record whose maximum ``|x1|`` normalises all panels; default the
        first.

    Returns
    -------
    matplotlib.figure.Figure
    """
    labels = list(histories)
    ref = histories[reference or labels[0]]
    x_max = float(np.max(np.abs(ref.x1)))
    fig, axes = plt.subplots(len(labels), 1, figsize=(7.0, 1.9 * len(labels)), sharex=True,
                             sharey=True)
    axes = np.atleast_1d(axes)
    for i, (ax, lab) in enumerate(zip(axes, labels, strict=True)):
        h = histories[lab]
        ax.plot(scenario.system.omega_n * h.t, h.x1 / x_max, lw=0.4, color=COLORS[i % len(COLORS)])
        ax.set_title(f"({chr(97 + i)}) {lab}", loc="left")
        ax.set_ylabel("$x_1 / \\max|x_1^{DVA}|$")
    axes[-1].set_xlabel("$\\omega_n t$")
    # The paper's axis is omega_n t; seconds on top, for a reader who thinks in time.
    w = scenario.system.omega_n
    seconds = axes[0].secondary_xaxis("top", functions=(lambda x: x / w, lambda t: t * w))
    seconds.set_xlabel("$t$ (s)")
    fig.tight_layout()
    return fig


def spectrum_plot(scenario: Scenario, spectra: Mapping[str, tuple[NDArray, NDArray]],
                  norm: float, f_max_ratio: float = 1.6) -> Figure:
    """Fig. 6: amplitude spectrum of x1 for each absorber, frequency over ω_n (and in Hz on
    a second axis above the top panel).

    Light dotted lines behind the spectra mark the f_i; in every panel a labelled
    triangle in a band above the data marks the BPF, so no marker covers a peak.

    Parameters
    ----------
    scenario : Scenario
        Supplies the ``f_i``, the BPF and ``omega_n`` (Eq. (2)).
    spectra : mapping of str to (ndarray, ndarray)
        ``(frequency in Hz, amplitude in m)`` by panel label, e.g. from
        :func:`ndva_study.spectrum.amplitude_spectrum`.
    norm : float
        Divisor of the amplitudes (m): the DVA's maximum ``|x1|``, as in Fig. 5.
    f_max_ratio : float
        Upper end of the axis ``2π f / ω_n`` (-).

    Returns
    -------
    matplotlib.figure.Figure
    """
    labels = list(spectra)
    fig, axes = plt.subplots(len(labels), 1, figsize=(7.0, 1.9 * len(labels)), sharex=True,
                             sharey=True)
    axes = np.atleast_1d(axes)
    to_ratio = 2.0 * np.pi / scenario.system.omega_n
    for i, (ax, lab) in enumerate(zip(axes, labels, strict=True)):
        fr, amp = spectra[lab]
        keep = fr * to_ratio <= f_max_ratio
        ax.semilogy(fr[keep] * to_ratio, amp[keep] / norm, lw=0.6,
                    color=COLORS[i % len(COLORS)], zorder=2)
        for fi in scenario.system.f:
            ax.axvline(fi * to_ratio, color="0.8", lw=0.5, ls=":", zorder=0)
        ax.set_title(f"({chr(97 + i)}) {lab}", loc="left")
        ax.set_ylabel("amplitude / max$|x_1^{DVA}|$")
    axes[-1].set_xlabel("$2\\pi f / \\omega_n$")
    axes[-1].set_xlim(0, f_max_ratio)
    hertz = axes[0].secondary_xaxis("top", functions=(lambda r: r / to_ratio,
                                                      lambda f: f * to_ratio))
    hertz.set_xlabel("$f$ (Hz)")
    # A band above the data (16 % of the log range) for the BPF's triangle and label.
    lo, hi = axes[0].get_ylim()
    axes[0].set_ylim(lo, hi * (hi / lo) ** 0.16)
    x_bpf = scenario.system.BPF * to_ratio
    for ax in axes:
        # 5 points below the top edge, in the band: x in data, y in axes coordinates.
        top = ax.get_xaxis_transform() + ScaledTranslation(0.0, -5.0 / 72.0,
                                                           fig.dpi_scale_trans)
        ax.plot([x_bpf], [1.0], "v", color="0.25", ms=5, transform=top, zorder=3)
        ax.annotate("BPF", (x_bpf, 1.0), xycoords=top, xytext=(4.0, 0.0),
                    textcoords="offset points", ha="left", va="center", fontsize=7)
    fig.tight_layout()
    return fig


_BPF_GREY = "0.3"
_LABEL_PAD = 2.0  # points between a bar's (or a tick mark's) end and its label
_MARKER_MEW = 1.2  # points, thickness of the second measurement's tick marks


def attenuation_plot(scenario: Scenario, attenuations: Mapping[str, NDArray],
                     markers: Mapping[str, NDArray] | None = None,
                     marker_label: str = "whole-record FFT") -> Figure:
    """Fig. 7: attenuation ratio (%) per harmonic for each absorber, as labelled bars.

    The BPF's bar is dark grey, with a legend entry in every panel. Each bar is labelled
    with its value beyond its end (above a positive bar, below a negative one), beyond the
    tick mark of ``markers`` too when the mark would cover it; the shared y axis extends
    until every label lies inside its panel, so none is clipped or meets a tick label.

    Parameters
    ----------
    scenario : Scenario
        Supplies the ``f_i``, their harmonic orders and the BPF.
    attenuations : mapping of str to ndarray
        Attenuation (%) per ``f_i`` by panel label; a NaN is labelled "n/a".
    markers : mapping of str to ndarray, optional
        A second measurement (%) for some of the same labels, drawn as black ticks.
    marker_label : str
        Legend entry of the ticks.

    Returns
    -------
    matplotlib.figure.Figure
    """
    labels = list(attenuations)
    fig, axes = plt.subplots(len(labels), 1, figsize=(7.0, 0.3 + 2.2 * len(labels)),
                             sharex=True, sharey=True)
    axes = np.atleast_1d(axes)
    pos = np.arange(scenario.system.f.size)
    shown = [np.asarray(v, dtype=float) for v in attenuations.values()]
    shown += [np.asarray(markers[k], dtype=float) for k in labels
              if markers is not None and k in markers]
    finite = np.concatenate([v[np.isfinite(v)] for v in shown] + [np.zeros(1)])
    bpf_order = scenario.system.harmonics[scenario.system.bpf_index]
    placed = []  # (axes, label, column, tick-mark value or NaN)
    for i, (ax, lab) in enumerate(zip(axes, labels, strict=True)):
        a = np.asarray(attenuations[lab], dtype=float)
        color = COLORS[i % len(COLORS)]
        colors = [_BPF_GREY if k == scenario.system.bpf_index else color for k in range(a.size)]
        ax.bar(pos, np.nan_to_num(a), color=colors, width=0.7, zorder=2)
        handles = [Patch(color=_BPF_GREY, label=f"BPF ({bpf_order}/rev)")]
        m = np.full(a.size, np.nan)
        if markers is not None and lab in markers:
            m = np.asarray(markers[lab], dtype=float)
            (tick,) = ax.plot(pos, m, "k_", ms=10, mew=_MARKER_MEW, zorder=3,
                              label=marker_label)
            handles.append(tick)
        for k, v in enumerate(a):
            up = not v < 0  # NaN: "n/a" above the axis
            t = ax.annotate("n/a" if np.isnan(v) else f"{v:.1f}%",
                            (k, 0.0 if np.isnan(v) else v),
                            xytext=(0.0, _LABEL_PAD if up else -_LABEL_PAD),
                            textcoords="offset points", ha="center",
                            va="bottom" if up else "top", fontsize=6.5, zorder=4)
            placed.append((ax, t, k, m[k]))
        ax.axhline(0.0, color="k", lw=0.6, zorder=2.5)
        ax.set_title(f"({chr(97 + i)}) {lab}", loc="left", fontsize=9)
        ax.set_ylabel("attenuation (%)")
        ax.legend(handles=handles, loc="lower right", bbox_to_anchor=(1.0, 1.0), ncol=2,
                  fontsize=7, borderaxespad=0.2, handlelength=1.4)
    lo, hi = min(0.0, float(finite.min())), max(100.0, float(finite.max()))
    axes[0].set_ylim(lo - 0.03 * (hi - lo), hi + 0.02 * (hi - lo))  # every bar and tick mark
    axes[-1].set_xticks(pos, [f"{h}/rev\n{fi:.1f} Hz" for h, fi in
                              zip(scenario.system.harmonics, scenario.system.f, strict=True)],
                             fontsize=7)
    fig.tight_layout()
    _fit_bar_labels(axes[0], placed)
    fig.tight_layout()
    _fit_bar_labels(axes[0], placed)
    return fig


def _fit_bar_labels(ax_y, placed, max_iter: int = 30) -> None:
    """Move labels beyond a tick mark that would cover them, and widen the shared y axis of
    ``ax_y`` until every label lies inside its axes (4 px to spare)."""
    for _ in range(max_iter):
        low = high = 0.0  # pixels by which labels stick out below / above their axes
        for ax, t, k, m in placed:
            up = t.get_va() == "bottom"
            bb = t.get_window_extent()
            if np.isfinite(m):
                ym = ax.transData.transform((k, m))[1]
                half = 0.5 * _MARKER_MEW * ax.figure.dpi / 72.0
                beyond = (m >= t.xy[1]) if up else (m <= t.xy[1])
                if beyond and bb.y0 - half - 1.0 <= ym <= bb.y1 + half + 1.0:
                    t.xy = (k, m)
                    t.xyann = (0.0, (1.0 if up else -1.0) * (_LABEL_PAD + _MARKER_MEW))
                    bb = t.get_window_extent()
            box = ax.get_window_extent()
            low = max(low, box.y0 + 4.0 - bb.y0)
            high = max(high, bb.y1 - (box.y1 - 4.0))
        if low <= 0.0 and high <= 0.0:
            return
        lo, hi = ax_y.get_ylim()
        per_px = (hi - lo) / ax_y.get_window_extent().height
        ax_y.set_ylim(lo - 1.2 * max(low, 0.0) * per_px, hi + 1.2 * max(high, 0.0) * per_px)
