"""The best linear absorber on the paper's own objective, Eq. (12), per reading.

A linear absorber (``a3 = a5 = 0``) of the reading's mass ``m2`` and damping ratio ζ2
(``c2 = 2 ζ2 sqrt(m2 k2)``, Eq. (7) with ``k_eff = k2``) is tuned with its stiffness
``k2`` free over a wide box of tuning ratios ``r = sqrt(k2/m2) / (2π BPF)``. Eq. (12)
needs no integration for it: the steady state is the exact frequency response at each
harmonic. This is the bar an optimised NDVA has to clear to justify its nonlinearity.

Every operation is one that IEEE 754 fixes (the receptance in real arithmetic, a linear
grid, Brent's method), so the table is the same bits on every CPU.

Run ``python -m ndva_study.studies.linear_baseline`` to write
``data/results/linear_baseline.csv`` (columns ``reading, r, k2, eq12_um``).
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from numpy.typing import NDArray
from scipy.optimize import minimize_scalar

from ..design.objective import equal_weights
from ..io import write_text_atomic
from ..paths import RESULTS
from ..readings import load_readings, reading_scenario
from ..scenario import Scenario

__all__ = ["LINEAR_BASELINE_CSV", "R_BOUNDS", "LinearBaseline", "best_linear_absorber",
           "linear_baseline_table", "linear_eq12", "main"]

#: The wide box of tuning ratios searched (-), the same as the wide-box GA's.
R_BOUNDS = (0.3, 3.0)

#: Where :func:`main` writes the table.
LINEAR_BASELINE_CSV = RESULTS / "linear_baseline.csv"


def _amplitude_ratio(w: NDArray, m1: float, k1: float, c1: float, m2: float, k2: float,
                     c2: float) -> NDArray:
    """``|X1/F|`` (m/N) of the 2-DOF receptance, in real arithmetic only.

    Complex division and ``abs`` go through CPU-dispatched loops and ``hypot``; the same
    quantity from real and imaginary parts uses only ``+ − × ÷ √``.
    """
    w2 = w * w
    n_re, n_im = k2 - m2 * w2, c2 * w                      # d22 = z2 - m2 ω²
    d11_re, d11_im = k1 + k2 - m1 * w2, (c1 + c2) * w      # d11 = k1 + i c1 ω - m1 ω² + z2
    z_re, z_im = k2, c2 * w                                 # z2 = k2 + i c2 ω
    det_re = d11_re * n_re - d11_im * n_im - (z_re * z_re - z_im * z_im)
    det_im = d11_re * n_im + d11_im * n_re - 2.0 * z_re * z_im
    return np.sqrt(n_re * n_re + n_im * n_im) / np.sqrt(det_re * det_re + det_im * det_im)


def linear_eq12(scenario: Scenario, r: float | NDArray) -> NDArray:
    """Eq. (12) with the equal weights of Eq. (13) (m) of linear absorbers at ratios ``r``.

    Parameters
    ----------
    scenario : Scenario
        The reading: primary (m1, k1, c1), excitation (f_i, F0_i, BPF), absorber mass
        ``m2`` (kg) and damping ratio ``zeta2`` (-).
    r : float or ndarray
        Tuning ratios ``sqrt(k2/m2) / (2π BPF)`` (-), positive.

    Returns
    -------
    numpy.ndarray
        ``I = Σ_i A(f_i) / n`` (m), the shape of ``r``; ``A(f_i) = |X1/F|(2π f_i) F0_i``
        is the exact steady-state amplitude of the primary.
    """
    r = np.asarray(r, dtype=float)
    if np.any(~np.isfinite(r)) or np.any(r <= 0):
        raise ValueError(f"r: expected positive finite tuning ratios, got {r!r}")
    m2, z2 = scenario.ndva.m2, scenario.ndva.zeta2
    k2 = m2 * (2.0 * math.pi * scenario.system.BPF * r) ** 2
    c2 = 2.0 * z2 * np.sqrt(m2 * k2)
    w = 2.0 * math.pi * np.asarray(scenario.system.f, dtype=float)
    H = _amplitude_ratio(w[:, None], scenario.system.m1, scenario.system.k1, scenario.system.c1, m2,
                         k2.reshape(1, -1), c2.reshape(1, -1))
    A = H * np.asarray(scenario.system.F0, dtype=float)[:, None]
    I = np.sum(equal_weights(scenario)[:, None] * A, axis=0)
    return I.reshape(r.shape)


@dataclass(frozen=True, kw_only=True)
class LinearBaseline:
    """The linear absorber that minimises Eq. (12) in a box of tuning ratios.

    Attributes
    ----------
    reading : str
    r : float
        Tuning ratio of the optimum (-).
    k2 : float
        Its stiffness (N/m).
    eq12 : float
        Its Eq. (12) (m).
    m2, zeta2 : float
        The reading's absorber mass (kg) and damping ratio (-).
    r_bounds : tuple of float
        The box searched.
    on_edge : bool
        The optimum lies on the box's edge (within 1e-6 relative): the box, not the
        objective, chose it.
    grid_r, grid_eq12 : ndarray
        The grid scanned before the polish (-, m), for a plot.
    """

    reading: str
    r: float
    k2: float
    eq12: float
    m2: float
    zeta2: float
    r_bounds: tuple[float, float]
    on_edge: bool
    grid_r: NDArray
    grid_eq12: NDArray


def best_linear_absorber(scenario: Scenario, r_bounds: tuple[float, float] = R_BOUNDS,
                         n_grid: int = 541, *, reading: str | None = None) -> LinearBaseline:
    """The global minimum of Eq. (12) over linear absorbers with ``r`` in ``r_bounds``.

    A linear grid of ``n_grid`` ratios finds the best basin (Eq. (12) of a linear absorber
    has one minimum per mode it can be tuned onto), then Brent's bounded method polishes
    it between the grid point's neighbours (``xatol`` 1e-10).

    Parameters
    ----------
    scenario : Scenario
        The reading, with its absorber mass ``m2`` and damping ratio ``zeta2``.
    r_bounds : tuple of float
        ``(r_lo, r_hi)``, positive and increasing (default 0.3 to 3).
    n_grid : int
        Grid points, at least 3.
    reading : str, optional
        Name to record; default ``scenario.name``.

    Returns
    -------
    LinearBaseline

    Raises
    ------
    ValueError
        For bounds that are not positive and increasing, or ``n_grid < 3``.
    """
    lo, hi = (float(v) for v in r_bounds)
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise ValueError(f"r_bounds: expected 0 < r_lo < r_hi, got {r_bounds!r}")
    if int(n_grid) != n_grid or n_grid < 3:
        raise ValueError(f"n_grid: expected a whole number of at least 3, got {n_grid!r}")
    grid = np.linspace(lo, hi, int(n_grid))
    I = linear_eq12(scenario, grid)
    j = int(np.argmin(I))
    a, b = grid[max(j - 1, 0)], grid[min(j + 1, grid.size - 1)]
    res = minimize_scalar(lambda x: float(linear_eq12(scenario, x)), bounds=(a, b),
                          method="bounded", options={"xatol": 1e-10})
    r = float(res.x) if res.fun <= I[j] else float(grid[j])
    eq12 = float(linear_eq12(scenario, r))
    wr = 2.0 * math.pi * scenario.system.BPF * r
    k2 = scenario.ndva.m2 * (wr * wr)   # a product, not libm's pow: the same bits on every CPU
    edge = min(abs(r - lo), abs(r - hi)) <= 1e-6 * r
    return LinearBaseline(reading=reading or scenario.name, r=r, k2=k2, eq12=eq12,
                          m2=scenario.ndva.m2, zeta2=scenario.ndva.zeta2, r_bounds=(lo, hi),
                          on_edge=bool(edge), grid_r=grid, grid_eq12=I)


def linear_baseline_table(readings: Iterable[str] | None = None,
                          r_bounds: tuple[float, float] = R_BOUNDS) -> pd.DataFrame:
    """The best linear absorber of every reading, as ``linear_baseline.csv`` holds it.

    Parameters
    ----------
    readings : iterable of str, optional
        Reading names (``data/readings.toml``); default all of them, in file order.
    r_bounds : tuple of float
        The box of tuning ratios.

    Returns
    -------
    pandas.DataFrame
        Columns ``reading``, ``r`` (-), ``k2`` (N/m), ``eq12_um`` (Eq. (12), µm).
    """
    names = list(load_readings()) if readings is None else list(readings)
    rows = []
    for name in names:
        best = best_linear_absorber(reading_scenario(name), r_bounds, reading=name)
        rows.append({"reading": name, "r": best.r, "k2": best.k2, "eq12_um": 1e6 * best.eq12})
    return pd.DataFrame(rows, columns=["reading", "r", "k2", "eq12_um"])


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.studies.linear_baseline [--output PATH]``: write the table.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0; the file (default ``data/results/linear_baseline.csv``) is written atomically.
    """
    parser = argparse.ArgumentParser(prog="python -m ndva_study.studies.linear_baseline",
                                     description=__doc__.splitlines()[0])
    parser.add_argument("--output", type=Path, default=LINEAR_BASELINE_CSV)
    args = parser.parse_args(argv)
    table = linear_baseline_table()
    write_text_atomic(args.output, table.to_csv(index=False, float_format="%.10g",
                                                lineterminator="\n"))
    print(f"wrote {args.output} ({len(table)} readings)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
