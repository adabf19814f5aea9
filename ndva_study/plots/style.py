"""The look every figure shares, and deterministic saving.

:func:`save_figure` writes PNG (for the README and the report), SVG and PDF (for papers)
with fixed metadata, so a rerun of the same code gives byte-identical files.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import matplotlib as mpl
from matplotlib.figure import Figure

__all__ = [
    "COLORS",
    "FIGURE_FORMATS",
    "LINESTYLES",
    "save_figure",
    "use_style",
]

FIGURE_FORMATS = ("png", "svg", "pdf")


_METADATA = {
    "png": {"Software": None},
    "svg": {"Date": None, "Creator": None},
    "pdf": {"CreationDate": None, "ModDate": None, "Creator": None, "Producer": None},
}


#: Line colours, one per curve, in order: the colour-blind-safe palette of Okabe & Ito
#: (2008) without its black and yellow (black is kept for references such as "primary
#: alone", yellow is too light on white): blue, vermillion, bluish green, reddish purple,
#: orange, sky blue. Also the default colour cycle of :func:`use_style`.
COLORS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9")

#: Line styles that tell apart curves which coincide or share a colour, in order of use:
#: solid, dashed, dotted, dash-dotted.
LINESTYLES = ("-", "--", ":", "-.")


def use_style() -> None:
    """Matplotlib settings shared by every figure of the study (Agg-safe, deterministic)."""
    mpl.rcParams.update({
        "svg.hashsalt": "ndva-study",
        "svg.fonttype": "path",
        "pdf.fonttype": 42,
        "figure.dpi": 100,
        "savefig.dpi": 150,
        "font.size": 9,
        "axes.grid": True,
        "grid.alpha": 0.3,
        "axes.spines.top": False,
        "axes.spines.right": False,
        "legend.frameon": False,
        "axes.prop_cycle": mpl.cycler(color=list(COLORS)),
    })


def save_figure(fig: Figure, name: str, figures_dir: str | Path,
                formats: Sequence[str] = FIGURE_FORMATS) -> list[Path]:
    """Save ``fig`` as ``figures_dir/name.{png,svg,pdf}`` with fixed metadata.

    Each file goes through a temporary file and a rename.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure, saved with ``bbox_inches="tight"``.
    name : str
        File stem.
    figures_dir : str or pathlib.Path
        Folder, created if missing; an empty string writes nothing (used by sweeps).
    formats : sequence of str
        Any of :data:`FIGURE_FORMATS`.

    Returns
    -------
    list of pathlib.Path
        The paths written, in the order of ``formats``.

    Raises
    ------
    ValueError
        For a format not in :data:`FIGURE_FORMATS` (the formats before it are written).
    """
    if not str(figures_dir):
        return []
    out = Path(figures_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for ext in formats:
        if ext not in _METADATA:
            raise ValueError(f"formats: unknown format {ext!r}; expected one of {FIGURE_FORMATS}")
        p = out / f"{name}.{ext}"
        # Through a temporary file and a rename, so an interrupted run leaves no torn figure.
        tmp = out / f".{name}.{ext}.tmp"
        try:
            fig.savefig(tmp, format=ext, metadata=_METADATA[ext], bbox_inches="tight")
            os.replace(tmp, p)
        finally:
            tmp.unlink(missing_ok=True)
        paths.append(p)
    return paths
