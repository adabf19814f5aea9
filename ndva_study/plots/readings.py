"""Figures across the readings of the paper: the verdict matrix."""

from __future__ import annotations

from collections.abc import Mapping

import pandas as pd
from matplotlib.colors import ListedColormap
from matplotlib.figure import Figure
from matplotlib.patches import Patch

from ..studies.verdicts import Outcome

__all__ = ["VERDICT_COLORS", "verdict_matrix_plot"]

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
