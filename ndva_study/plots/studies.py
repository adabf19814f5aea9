"""Figures of the study's own questions: tuning, the GA, the replication, periodic
branches, the Pareto front and the optimisers."""

from __future__ import annotations

from collections.abc import Mapping
from typing import TYPE_CHECKING

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter, NullLocator
from numpy.typing import NDArray

from ..frf import linear_amplitudes, receptance
from ..model import Absorber
from ..scenario import Scenario
from .style import COLORS, LINESTYLES

if TYPE_CHECKING:
    from ..studies.optimisers import OptimiserComparison
    from ..studies.pareto import ParetoResult

__all__ = [
    "frf_plot",
    "ga_convergence_plot",
    "measurement_sensitivity_plot",
    "optimiser_comparison_plot",
    "pareto_plot",
    "periodic_branches_plot",
    "table1_force_plot",
]


def frf_plot(scenario: Scenario, absorbers: Mapping[str, str | Absorber | None],
             ratio_max: float = 1.6, n: int = 4000) -> Figure:
    """Exact ``|X1 k1 / F|`` over ω/ω_n for linear configurations, with the f_i marked.

    Shows where the excitation harmonics fall on the primary's and the DVA's frequency
    response: in the reference reading of Table 1 the primary's resonance sits on 2 BPF.
    Every curve has its own colour (:data:`~ndva_study.plots.style.COLORS`); a curve
    within 5 % of an earlier one at every frequency (e.g. Den Hartog's and the numerical
    H∞ optimum) is drawn dashed on top of it, so both stay visible.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the ``f_i`` and the BPF.
    absorbers : mapping of str to str, Absorber or None
        Linear configurations by legend label (``"none"``, ``"linear"``, a linear
        :class:`~ndva_study.model.Absorber`), as for :func:`ndva_study.frf.receptance`.
    ratio_max : float
        Upper end of the axis ``ω/ω_n`` (-); the lower end is 0.02.
    n : int
        Number of frequencies plotted.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ValueError
        For a nonlinear absorber, which has no frequency response.
    """
    r = np.linspace(0.02, ratio_max, n)
    w = r * scenario.system.omega_n
    curves = {lab: np.abs(receptance(scenario, ab, w)) * scenario.system.k1
              for lab, ab in absorbers.items()}
    styles = _coincidence_styles(list(curves.values()))
    fig, ax = plt.subplots(figsize=(7.0, 3.0))
    for i, ((lab, y), ls) in enumerate(zip(curves.items(), styles, strict=True)):
        ax.semilogy(r, y, lw=1.2 if ls == LINESTYLES[0] else 1.0, ls=ls,
                    color=COLORS[i % len(COLORS)], label=lab, zorder=2 + 0.01 * i)
    for h, fi in zip(scenario.system.harmonics, scenario.system.f, strict=True):
        x = 2.0 * np.pi * fi / scenario.system.omega_n
        ax.axvline(x, color="0.3" if h == scenario.system.n_blades else "0.75", lw=0.6, ls=":",
                   zorder=1)
        ax.annotate(f"{h}", (x, 1.0), xycoords=("data", "axes fraction"), ha="center",
                    va="bottom", fontsize=6)
    ax.set_xlabel("$\\omega / \\omega_n$  (dotted: rotor harmonics, per rev)")
    ax.set_ylabel("$|X_1 k_1 / F|$")
    ax.legend(loc="upper left")
    fig.tight_layout()
    return fig


def _coincidence_styles(curves: list[NDArray], rtol: float = 0.05) -> list:
    """A line style per curve: solid, or the next of :data:`LINESTYLES` for a curve within
    ``rtol`` of an earlier one everywhere (drawn later, so the earlier shows through)."""
    styles: list = []
    for i, y in enumerate(curves):
        level = 0
        for j in range(i):
            with np.errstate(divide="ignore", invalid="ignore"):
                d = np.abs(np.log(np.asarray(y, dtype=float) / np.asarray(curves[j], dtype=float)))
            if np.all(np.isfinite(d)) and float(np.max(d)) < np.log1p(rtol):
                level = max(level, LINESTYLES.index(styles[j]) + 1)
        styles.append(LINESTYLES[level % len(LINESTYLES)])
    return styles


def ga_convergence_plot(histories: Mapping[str, Mapping[str, NDArray]]) -> Figure:
    """Best (solid) and population-mean (dotted) Eq. (12) per generation, one colour a run.

    Parameters
    ----------
    histories : mapping of str to mapping
        :attr:`ndva_study.design.ga.GAResult.history` dicts by legend label (keys
        ``n_gen``, ``best``, ``mean``; fitness in m, plotted in µm).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(7.0, 3.0))
    colors = COLORS if len(histories) <= len(COLORS) else plt.get_cmap("tab10").colors
    for i, (label, h) in enumerate(histories.items()):
        c = colors[i % len(colors)]
        ax.plot(h["n_gen"], 1e6 * np.asarray(h["best"]), color=c, lw=1.0, label=label)
        ax.plot(h["n_gen"], 1e6 * np.asarray(h["mean"]), color=c, lw=0.6, ls=":")
    ax.set_yscale("log")
    ax.set_xlabel("generation")
    ax.set_ylabel("Eq. (12) $I$ (µm)")
    ax.set_title("best (solid) and population mean (dotted)", loc="left", fontsize=8)
    ax.legend(ncol=min(len(histories), 5), fontsize=7)
    fig.tight_layout()
    return fig


def measurement_sensitivity_plot(table, paper: Mapping[str, float]) -> Figure:
    """The paper's three percentages against record length, per window and transient choice.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`ndva_study.studies.replication.measurement_sensitivity`; its exact row
        (``record_s`` infinite), if present, is drawn as a line on the DVA panel.
    paper : mapping of str to float
        The reported values (%) under the keys ``dva_bpf``, ``ndva_bpf`` and
        ``ndva_neighbour`` (:data:`ndva_study.paper.REPORTED`), drawn dotted.

    Returns
    -------
    matplotlib.figure.Figure
    """
    keys = [("dva_bpf", "DVA at the BPF"), ("ndva_bpf", "Table 1 NDVA at the BPF"),
            ("ndva_neighbour", "Table 1 NDVA, best neighbour")]
    finite = table[np.isfinite(table.record_s)]
    fig, axes = plt.subplots(1, 3, figsize=(7.5, 2.8), sharey=True)
    styles = {("included", "boxcar"): ("k", "-"), ("included", "hann"): ("k", "--"),
              ("skipped", "boxcar"): (COLORS[0], "-"), ("skipped", "hann"): (COLORS[0], "--")}
    for ax, (key, title) in zip(axes, keys, strict=True):
        for (tr, w), (c, ls) in styles.items():
            sub = finite[(finite.transient == tr) & (finite.window == w)]
            ax.semilogx(sub.record_s, sub[key], color=c, ls=ls, marker="o", ms=3,
                        label=f"{w}, transient {tr}")
        ax.axhline(paper[key], color=COLORS[1], lw=1.0, ls=":", label="paper")
        ax.set_title(title, fontsize=8)
        ax.set_xlabel("record length (s)")
        lengths = sorted(set(finite.record_s))
        ax.xaxis.set_minor_formatter(mpl.ticker.NullFormatter())
        ax.set_xticks(lengths, [f"{v:g}" for v in lengths])
    exact = table[~np.isfinite(table.record_s)]
    if len(exact):
        axes[0].axhline(float(exact.dva_bpf.iloc[0]), color=COLORS[2], lw=1.0,
                        label="exact steady state")
    axes[0].set_ylabel("attenuation (%)")
    axes[0].legend(fontsize=6, loc="lower right")
    fig.tight_layout()
    return fig


def table1_force_plot(scan, paper_ndva: float, dva_exact: float) -> Figure:
    """Table 1 NDVA steady-state attenuation at the BPF and neighbours against F_BPF.

    Parameters
    ----------
    scan : pandas.DataFrame
        From :func:`ndva_study.studies.replication.table1_force_scan`.
    paper_ndva : float
        The paper's NDVA attenuation at the BPF (%), drawn dotted.
    dva_exact : float
        The linear DVA's exact attenuation at the BPF (%)
        (:func:`ndva_study.studies.replication.dva_bpf_attenuation_exact`).

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(7.0, 3.0))
    ax.semilogx(scan.F_bpf, scan.bpf, "o-", ms=3, color=COLORS[1], label="Table 1 NDVA, BPF")
    ax.semilogx(scan.F_bpf, scan.below, "-", lw=0.8, color="0.5", label="harmonic below")
    ax.semilogx(scan.F_bpf, scan.above, "--", lw=0.8, color="0.5", label="harmonic above")
    ax.axhline(paper_ndva, color=COLORS[1], ls=":", lw=1.0, label="paper, NDVA at BPF")
    ax.axhline(dva_exact, color=COLORS[0], lw=1.0, label="linear DVA at BPF (any force)")
    ax.set_xlabel("force amplitude at the BPF, $F_{0,BPF}$ (N)")
    ax.set_ylabel("steady-state attenuation (%)")
    ax.legend(fontsize=7)
    fig.tight_layout()
    return fig


def _relative_bpf(scenario: Scenario, factors: NDArray, amp_bpf: NDArray) -> NDArray:
    """BPF amplitude over the primary alone's at the same rotor speed (exact FRF)."""
    b = scenario.system.bpf_index
    alone = np.array([linear_amplitudes(scenario.with_rotor_speed(f), None)[b]
                      for f in factors])
    return np.asarray(amp_bpf) / alone


def periodic_branches_plot(scenario: Scenario, branches: Mapping[str, object],
                      continuation=None) -> Figure:
    """Periodic solutions against rotor speed: branches (solid stable, dashed unstable),
    folds, and the run-up / run-down of a continuation.

    The y axis is the BPF amplitude of x1 over the primary alone's at the same speed, so
    1 means no attenuation and values above 1 an amplification.

    Parameters
    ----------
    scenario : Scenario
        The nominal scenario (factor 1), for the primary alone's exact amplitudes.
    branches : mapping of str to Branch
        :class:`ndva_study.periodic.Branch` traces by legend label.
    continuation : pandas.DataFrame, optional
        A :func:`ndva_study.periodic.natural_continuation` table (``direction`` up/down),
        drawn as open triangles.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(7.0, 3.4))
    for i, (label, br) in enumerate(branches.items()):
        pts = br.points
        y = _relative_bpf(scenario, pts.factor.to_numpy(), pts.amp_bpf.to_numpy())
        x = pts.factor.to_numpy()
        stable = pts.stable.to_numpy(dtype=bool)
        color = COLORS[(i + 1) % len(COLORS)]
        for flag, ls in ((True, "-"), (False, "--")):
            yy = np.where(stable == flag, y, np.nan)
            # Join each segment to its neighbour so the curve has no gaps at a change.
            edge = np.flatnonzero(np.diff(stable.astype(int)) != 0)
            yy[edge + (1 if flag else 0)] = y[edge + (1 if flag else 0)]
            ax.plot(x, yy, ls, color=color, lw=1.0,
                    label=f"{label} ({'stable' if flag else 'unstable'})")
    if continuation is not None:
        for direction, marker in (("up", "^"), ("down", "v")):
            c = continuation[continuation.direction == direction]
            y = _relative_bpf(scenario, c.factor.to_numpy(), c.amp_bpf.to_numpy())
            ax.plot(c.factor, y, marker, ms=3, mfc="none", mew=0.6, color="k", alpha=0.7,
                    ls="none", label=f"run-{direction}")
    ax.axhline(1.0, color="0.5", lw=0.6)
    ax.set_yscale("log")
    ax.set_xlabel("rotor speed / nominal")
    ax.set_ylabel("$A_{BPF}$ / primary alone's")
    ax.legend(fontsize=6.5, ncol=2)
    fig.tight_layout()
    return fig



def pareto_plot(pareto: ParetoResult, designs: pd.DataFrame | None = None,
                family: pd.DataFrame | None = None) -> Figure:
    """The front (attenuation at the BPF vs mean attenuation elsewhere) and named designs.

    The grey cloud is every feasible candidate NSGA-II evaluated.

    Parameters
    ----------
    pareto : ParetoResult
        From :func:`ndva_study.studies.pareto.pareto_front`.
    designs : pandas.DataFrame, optional
        From :func:`ndva_study.studies.pareto.place_designs`: markers with labels and
        their gap to the front.
    family : pandas.DataFrame, optional
        From :func:`ndva_study.studies.pareto.linear_family`: one line per mass ratio.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig, ax = plt.subplots(figsize=(9.0, 4.2))
    ev = pareto.evaluated[pareto.evaluated["feasible"]]
    ax.plot(ev["att_mean_other"], ev["att_bpf"], ".", color="0.8", ms=2,
            label="evaluated (feasible)")
    fr = pareto.front.sort_values("att_bpf", kind="stable")
    ax.plot(fr["att_mean_other"], fr["att_bpf"], "o-", color="k", ms=3, lw=1.0,
            label=f"NSGA-II front ({len(fr)} designs)")
    if family is not None:
        for j, (m, g) in enumerate(family.groupby("mu", sort=True)):
            g = g[g["valid"]].sort_values("r", kind="stable")
            ax.plot(g["att_mean_other"], g["att_bpf"], ("x", "+", "1")[j % 3],
                    color=("0.35", "0.6", "0.5")[j % 3], ms=4, mew=0.8,
                    label=f"linear absorbers, mu = {m:.3g}, r = {g['r'].min():.2g}-"
                          f"{g['r'].max():.2g}")
    if designs is not None:
        markers = ("s", "D", "^", "v", "P", "X")
        for i, row in enumerate(designs.itertuples(index=False)):
            ax.plot(row.att_mean_other, row.att_bpf, markers[i % len(markers)],
                    color=COLORS[i % len(COLORS)], ms=7, mec="k", mew=0.5,
                    label=f"{row.design} (gap {row.gap:.1f} pp)")
    ax.set_xlabel("mean attenuation over the other harmonics (%)")
    ax.set_ylabel("attenuation at the BPF (%)")
    shown = [fr] + ([designs] if designs is not None else [])
    x = np.concatenate([d["att_mean_other"].to_numpy(dtype=float) for d in shown])
    y = np.concatenate([d["att_bpf"].to_numpy(dtype=float) for d in shown])
    if np.any(np.isfinite(x)):
        ax.set_xlim(np.nanmin(x) - 4.0, np.nanmax(x) + 3.0)
        ax.set_ylim(min(np.nanmin(y) - 10.0, -20.0), max(np.nanmax(y) + 8.0, 20.0))
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))
    ax.set_title(f"NSGA-II, {pareto.settings.get('pop_size')} x {pareto.settings.get('n_gen')}"
                 f" = {pareto.n_evals} evaluations; gap: ε-indicator to the front", loc="left",
                 fontsize=8)
    fig.tight_layout()
    return fig


_LOG_MANTISSAS = ((1.0,), (1.0, 2.0, 5.0), (1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 7.0),
                  (1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0))


def _readable_log_y(ax, min_ticks: int = 4, min_ratio: float = 3.0) -> None:
    """A log y axis with at least ``min_ticks`` labelled values in view (the coarsest of
    1-2-5-like sequences that gives them), or a linear axis for a range narrower than a
    factor ``min_ratio``."""
    ax.autoscale_view()
    lo, hi = sorted(ax.get_ylim())
    if not (lo > 0 and np.isfinite(hi)) or hi / lo < min_ratio:
        ax.set_yscale("linear")
        return
    ax.set_yscale("log")
    ax.set_ylim(lo, hi)
    decades = np.arange(np.floor(np.log10(lo)), np.ceil(np.log10(hi)) + 1)
    for mantissas in _LOG_MANTISSAS:
        ticks = [m * 10.0 ** d for d in decades for m in mantissas]
        ticks = [t for t in ticks if lo <= t <= hi]
        if len(ticks) >= min_ticks:
            break
    ax.yaxis.set_major_locator(FixedLocator(ticks))
    ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.3g}"))
    ax.yaxis.set_minor_locator(NullLocator())
    ax.yaxis.set_minor_formatter(NullFormatter())


def optimiser_comparison_plot(comparison: OptimiserComparison,
                              reference_fitness: float | None = None) -> Figure:
    """Best Eq. (12) per run (strip plot with medians) and best-so-far vs evaluations.

    The best-so-far panel is on a log axis with at least four labelled values (a linear
    axis if its range is narrower than a factor 3).

    Parameters
    ----------
    comparison : OptimiserComparison
        From :func:`ndva_study.studies.optimisers.compare_optimisers`.
    reference_fitness : float, optional
        An Eq. (12) value (m) drawn dashed on both panels, e.g. our 50 × 50 GA optimum.

    Returns
    -------
    matplotlib.figure.Figure
    """
    runs = comparison.runs
    names = list(dict.fromkeys(runs["optimiser"]))
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(8.0, 3.4), gridspec_kw={"width_ratios": [1, 1.4]})
    rng = np.random.default_rng(0)  # jitter only
    for i, name in enumerate(names):
        y = 1e6 * runs.loc[runs["optimiser"] == name, "best_fitness"].to_numpy(dtype=float)
        ax.plot(i + rng.uniform(-0.12, 0.12, y.size), y, "o", color=COLORS[i % len(COLORS)],
                ms=4, alpha=0.8)
        ax.plot([i - 0.25, i + 0.25], [np.nanmedian(y)] * 2, "k-", lw=1.5)
        t = comparison.traces[comparison.traces["optimiser"] == name]
        piv = t.pivot_table(index="n_evals", columns="seed", values="best", aggfunc="last")
        piv = 1e6 * piv.replace([np.inf], np.nan)
        bx.plot(piv.index, piv.median(axis=1), color=COLORS[i % len(COLORS)], lw=1.2,
                label=f"{name} (median)")
        bx.fill_between(piv.index, piv.min(axis=1), piv.max(axis=1),
                        color=COLORS[i % len(COLORS)], alpha=0.15, lw=0)
    for a in (ax, bx):
        if reference_fitness is not None:
            a.axhline(1e6 * reference_fitness, color="k", ls="--", lw=0.8)
    _readable_log_y(bx)
    ax.set_xticks(range(len(names)), names)
    ax.set_ylabel("best Eq. (12) I (µm)")
    n = int(runs["n_evals"].max())
    ax.set_title(f"{runs['seed'].nunique()} seeds, <= {n} evaluations each", loc="left",
                 fontsize=8)
    bx.set_xlabel("evaluations")
    bx.set_ylabel("best so far (µm)")
    bx.legend(fontsize=7)
    bx.set_title("median and range over seeds" + (
        "; dashed: GA reference optimum" if reference_fitness is not None else ""),
        loc="left", fontsize=8)
    fig.tight_layout()
    return fig
