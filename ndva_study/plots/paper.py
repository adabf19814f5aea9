"""Figures 4–7 of the paper, redrawn for any absorbers.

Normalisations follow Section 4 of the paper: displacements by the maximum response of
the DVA configuration, time and frequency by the primary's natural frequency ω_n.
"""

from __future__ import annotations

from collections.abc import Mapping

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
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


def force_displacement_plot(scenario: Scenario, ndvas: Mapping[str, Absorber],
                            x_ref: float | None = None) -> Figure:
    """Fig. 4: normalised force–displacement of (a) the linear and (b) the nonlinear springs.

    Displacement is normalised by ``x_ref`` (default: 1.25 times the stroke where the
    first NDVA's spring force returns to its linear part ``a1 x``, ``sqrt(-a3/a5)``, or
    5 mm if it has no such stroke); force by ``k2 x_ref``. Each NDVA's own linear part
    ``a1 x`` is dashed for reference.

    Parameters
    ----------
    scenario : Scenario
        Supplies the DVA's stiffness ``k2`` of panel (a), Eq. (4).
    ndvas : mapping of str to Absorber
        The nonlinear springs of panel (b), by legend label; not empty.
    x_ref : float, optional
        Reference stroke (m); the plotted range is ``±x_ref``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    first = next(iter(ndvas.values()))
    if x_ref is None:
        x_ref = 1.25 * np.sqrt(-first.a3 / first.a5) if first.a3 < 0 < first.a5 else 5e-3
    x = np.linspace(-x_ref, x_ref, 401)
    F_ref = scenario.k2 * x_ref
    fig, axes = plt.subplots(1, 2, figsize=(7.0, 3.0), sharey=True)
    axes[0].plot(x / x_ref, spring_force(x, scenario.k2) / F_ref, color=COLORS[0])
    axes[0].set_title("(a) Linear spring (DVA), Eq. (4)")
    for i, (label, ab) in enumerate(ndvas.items()):
        color = COLORS[(i + 1) % len(COLORS)]
        axes[1].plot(x / x_ref, spring_force(x, ab.a1, ab.a3, ab.a5) / F_ref, color=color,
                     label=label)
        axes[1].plot(x / x_ref, spring_force(x, ab.a1) / F_ref, "--", color=color, lw=0.7,
                     alpha=0.6)
    axes[1].set_title("(b) Nonlinear spring (NDVA), Eq. (5); dashed: $a_1 x$")
    axes[1].legend(loc="upper left")
    for ax in axes:
        ax.set_xlabel(f"$x_{{rel}} / x_{{ref}}$  ($x_{{ref}}$ = {x_ref * 1e3:.2f} mm)")
    axes[0].set_ylabel("$F_s / (k_2 x_{ref})$")
    fig.tight_layout()
    return fig


def time_history_plot(scenario: Scenario, histories: Mapping[str, TimeHistory],
                      reference: str | None = None) -> Figure:
    """Fig. 5: x1(t) for each absorber, over ω_n t, normalised by the DVA's max |x1|.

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
        ax.plot(scenario.omega_n * h.t, h.x1 / x_max, lw=0.4, color=COLORS[i % len(COLORS)])
        ax.set_title(f"({chr(97 + i)}) {lab}", loc="left")
        ax.set_ylabel("$x_1 / \\max|x_1^{DVA}|$")
    axes[-1].set_xlabel("$\\omega_n t$")
    fig.tight_layout()
    return fig


def spectrum_plot(scenario: Scenario, spectra: Mapping[str, tuple[NDArray, NDArray]],
                  norm: float, f_max_ratio: float = 1.6) -> Figure:
    """Fig. 6: amplitude spectrum of x1 for each absorber, frequency over ω_n.

    Dotted lines mark the f_i; the BPF is dashed and labelled.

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
    to_ratio = 2.0 * np.pi / scenario.omega_n
    for i, (ax, lab) in enumerate(zip(axes, labels, strict=True)):
        fr, amp = spectra[lab]
        keep = fr * to_ratio <= f_max_ratio
        ax.semilogy(fr[keep] * to_ratio, amp[keep] / norm, lw=0.6,
                    color=COLORS[i % len(COLORS)])
        for fi in scenario.f:
            ax.axvline(fi * to_ratio, color="0.7", lw=0.5, ls=":", zorder=0)
        ax.axvline(scenario.BPF * to_ratio, color="0.3", lw=0.7, ls="--", zorder=0)
        ax.set_title(f"({chr(97 + i)}) {lab}", loc="left")
        ax.set_ylabel("amplitude / max$|x_1^{DVA}|$")
    axes[0].annotate("BPF", (scenario.BPF * to_ratio, 1.0), xycoords=("data", "axes fraction"),
                     ha="left", va="top", fontsize=8)
    axes[-1].set_xlabel("$2\\pi f / \\omega_n$")
    axes[-1].set_xlim(0, f_max_ratio)
    fig.tight_layout()
    return fig


def attenuation_plot(scenario: Scenario, attenuations: Mapping[str, NDArray],
                     markers: Mapping[str, NDArray] | None = None,
                     marker_label: str = "whole-record FFT") -> Figure:
    """Fig. 7: attenuation ratio (%) per harmonic for each absorber, as labelled bars.

    The BPF's bar is dark grey.

    Parameters
    ----------
    scenario : Scenario
        Supplies the ``f_i``, their harmonic orders and the BPF.
    attenuations : mapping of str to ndarray
        Attenuation (%) per ``f_i`` by panel label.
    markers : mapping of str to ndarray, optional
        A second measurement (%) for some of the same labels, drawn as black ticks.
    marker_label : str
        Legend entry of the ticks.

    Returns
    -------
    matplotlib.figure.Figure
    """
    labels = list(attenuations)
    fig, axes = plt.subplots(len(labels), 1, figsize=(7.0, 2.2 * len(labels)), sharex=True,
                             sharey=True)
    axes = np.atleast_1d(axes)
    pos = np.arange(scenario.f.size)
    lo = min(-10.0, *(float(np.min(a)) for a in attenuations.values()))
    for i, (ax, lab) in enumerate(zip(axes, labels, strict=True)):
        a = np.asarray(attenuations[lab], dtype=float)
        colors = ["0.3" if k == scenario.bpf_index else COLORS[i % len(COLORS)]
                  for k in range(a.size)]
        bars = ax.bar(pos, a, color=colors, width=0.7)
        ax.bar_label(bars, labels=[f"{v:.1f}%" for v in a], fontsize=6.5, padding=1)
        if markers is not None and lab in markers:
            ax.plot(pos, markers[lab], "k_", ms=10, mew=1.2, label=marker_label)
            ax.legend(loc="lower right", fontsize=7)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_title(f"({chr(97 + i)}) {lab}", loc="left")
        ax.set_ylabel("attenuation (%)")
        ax.set_ylim(lo - 10.0, 110.0)
    axes[-1].set_xticks(pos, [f"{h}/rev\n{fi:.1f} Hz" for h, fi in
                              zip(scenario.harmonics, scenario.f, strict=True)], fontsize=7)
    fig.tight_layout()
    return fig
