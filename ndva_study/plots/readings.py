"""Figures across the readings of the paper: the verdict matrix, and the verdicts' shares
over sampled readings."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from ..studies.verdicts import Outcome

__all__ = ["VERDICT_COLORS", "verdict_matrix_plot", "verdict_probability_plot"]

#: One colour per verdict, in the order of :data:`~ndva_study.studies.verdicts.VERDICTS`,
#: from green (reproduced) to grey (not checkable), "undecided" in sky blue, apart from the
#: scale of passing and failing; colour-blind safe (Okabe–Ito), and each cell also carries
#: its verdict's initial.
VERDICT_COLORS: dict[str, str] = {
    Outcome.REPRODUCED: "#009E73", Outcome.PARTLY: "#F0E442", Outcome.UNDECIDED: "#56B4E9",
    Outcome.NOT_REPRODUCED: "#D55E00", Outcome.NOT_CHECKABLE: "#BBBBBB"}
_INITIALS = {Outcome.REPRODUCED: "R", Outcome.PARTLY: "P", Outcome.UNDECIDED: "U",
             Outcome.NOT_REPRODUCED: "N", Outcome.NOT_CHECKABLE: "–"}


def verdict_matrix_plot(matrix: pd.DataFrame, robust: pd.Series | None = None,
                        names: Mapping[str, str] | None = None) -> Figure:
    """The verdict on every claim (rows) in every reading (columns), as coloured cells.

    Parameters
    ----------
    matrix : pandas.DataFrame
        Verdicts by claim id (index) and reading (columns), as from
        :func:`ndva_study.studies.across_readings.verdict_matrix`.
    robust : pandas.Series of bool, optional
        By claim id: the verdict is the same in every reading; such rows are marked with
        a bullet after their id.
    names : mapping of str to str, optional
        By claim id: a short name written after the id on its row, so that the figure
        reads without the claims table.

    Returns
    -------
    matplotlib.figure.Figure
        A figure outside pyplot's state; the caller saves it.

    Raises
    ------
    ValueError
        For a cell that is not one of the verdicts.
    """
    order = list(VERDICT_COLORS)
    bad = sorted({v for v in matrix.to_numpy().ravel() if v not in VERDICT_COLORS})
    if bad:
        raise ValueError(f"matrix: verdict {bad[0]!r}; expected one of {[str(v) for v in order]}")
    codes = matrix.map(order.index).to_numpy()
    n_rows, n_cols = codes.shape
    fig = Figure(figsize=(1.5 + 0.62 * n_cols, 1.4 + 0.32 * n_rows), layout="constrained")
    ax = fig.subplots()
    ax.imshow(codes, cmap=ListedColormap([VERDICT_COLORS[v] for v in order]), vmin=-0.5,
              vmax=len(order) - 0.5, aspect="auto")
    for i in range(n_rows):
        for j in range(n_cols):
            ax.text(j, i, _INITIALS[order[codes[i, j]]], ha="center", va="center", fontsize=8)
    names = names or {}
    labels = [(f"{cid} {names[cid]}" if cid in names else cid)
              + (" •" if robust is not None and bool(robust.get(cid, False)) else "")
              for cid in matrix.index]
    ax.set_yticks(range(n_rows), labels)
    ax.set_xticks(range(n_cols), list(matrix.columns), rotation=45, ha="right")
    ax.set_xticks([j + 0.5 for j in range(n_cols - 1)], minor=True)
    ax.set_yticks([i + 0.5 for i in range(n_rows - 1)], minor=True)
    ax.grid(which="minor", color="white", lw=1.5)
    ax.grid(which="major", visible=False)
    ax.tick_params(which="minor", length=0)
    ax.legend(handles=[Patch(color=VERDICT_COLORS[v], label=str(v)) for v in order],
              loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=8,
              title="• same verdict in\nevery reading" if robust is not None else None,
              title_fontsize=8)
    ax.set_title("Verdicts per reading")
    return fig


#: The columns of a verdict probability table, in the order of :data:`VERDICT_COLORS`.
_SHARES = {Outcome.REPRODUCED: "p_reproduced", Outcome.PARTLY: "p_partly",
           Outcome.UNDECIDED: "p_undecided", Outcome.NOT_REPRODUCED: "p_not_reproduced",
           Outcome.NOT_CHECKABLE: "p_not_checkable"}


def verdict_probability_plot(table: pd.DataFrame,
                             names: Mapping[str, str] | None = None,
                             title: str = "Verdicts over the sampled readings") -> Figure:
    """How often each claim holds over sampled readings: one stacked bar per claim and
    measurement, its segments the shares of the five verdicts.

    Parameters
    ----------
    table : pandas.DataFrame
        One row per claim and measurement, as
        :func:`ndva_study.studies.sampled_verdicts.sampled_verdict_probability` writes to
        ``data/results/verdict_probability.csv``: ``claim``, ``measurement``, the shares
        ``p_reproduced`` ... ``p_not_checkable`` (fractions, each row summing to 1) and the
        bootstrap interval ``p_reproduced_low``, ``p_reproduced_high``.
    names : mapping of str to str, optional
        By claim id: a short name written after the id.
    title : str
        The axes' title.

    Returns
    -------
    matplotlib.figure.Figure
        A figure outside pyplot's state; the caller saves it.

    Raises
    ------
    ValueError
        For a row whose shares do not sum to 1.
    """
    shares = table[list(_SHARES.values())].to_numpy(dtype=float)
    sums = shares.sum(axis=1)
    bad = [i for i, total in enumerate(sums) if abs(total - 1.0) > 1e-6]
    if bad:
        row = table.iloc[bad[0]]
        raise ValueError(f"table: the shares of {row['claim']} ({row['measurement']}) sum to "
                         f"{sums[bad[0]]:.6g}; expected 1")
    names = names or {}
    labels = [f"{c} {names[c]} ({m})" if c in names else f"{c} ({m})"
              for c, m in zip(table["claim"], table["measurement"], strict=True)]
    n = len(labels)
    fig = Figure(figsize=(8.0, 1.2 + 0.3 * n), layout="constrained")
    ax = fig.subplots()
    y = list(range(n))
    left = [0.0] * n
    for k, verdict in enumerate(_SHARES):
        width = 100.0 * shares[:, k]
        ax.barh(y, width, left=left, color=VERDICT_COLORS[verdict], label=str(verdict),
                height=0.7)
        left = [a + w for a, w in zip(left, width, strict=True)]
    lo = 100.0 * table["p_reproduced_low"].to_numpy(dtype=float)
    hi = 100.0 * table["p_reproduced_high"].to_numpy(dtype=float)
    ax.errorbar(100.0 * shares[:, 0], y, xerr=[100.0 * shares[:, 0] - lo,
                                                hi - 100.0 * shares[:, 0]],
                fmt="none", ecolor="black", elinewidth=1.0, capsize=2.5,
                label="95 % interval of reproduced")
    ax.set_yticks(y, labels)
    ax.invert_yaxis()
    ax.set_xlim(0.0, 100.0)
    ax.set_xlabel("share of the sampled readings (%)")
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False, fontsize=8)
    ax.set_title(title)
    return fig
