"""Exact frequency responses of the linear systems: the independent truth.

For the primary alone and the primary with the linear DVA, Eq. (10)–(11) are linear, so
the periodic steady state under Eq. (9) is the superposition of the complex frequency
response at each ``f_i``; no time integration is involved.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from .model import Absorber
from .scenario import Scenario, absorber_for

if TYPE_CHECKING:  # the steady state stands above the FRF; its option set is a hint here
    from .simulate import IntegrationMethod

__all__ = ["linear_amplitudes", "receptance", "receptance_1dof", "receptance_2dof",
           "verification_table"]


def receptance_1dof(omega: ArrayLike, m1: float, k1: float, c1: float) -> NDArray:
    """``X1/F = 1 / (k1 - m1 ω² + i c1 ω)`` (m/N) of the primary alone.

    Parameters
    ----------
    omega : array_like
        Angular frequencies (rad/s), any shape.
    m1, k1, c1 : float
        Primary mass (kg), stiffness (N/m) and damping coefficient (N s/m).

    Returns
    -------
    numpy.ndarray of complex
        The receptance (m/N), the shape of ``omega``.
    """
    w = np.asarray(omega, dtype=float)
    return 1.0 / (k1 - m1 * w**2 + 1j * c1 * w)


def receptance_2dof(omega: ArrayLike, m1: float, k1: float, c1: float, m2: float, k2: float,
                    c2: float) -> NDArray:
    """``X1/F`` (m/N) of the primary carrying a linear DVA, Eq. (4), (10)–(11).

    ``X1/F = (k2 - m2 ω² + i c2 ω) / det``, with det the determinant of the 2×2 dynamic
    stiffness matrix.

    Parameters
    ----------
    omega : array_like
        Angular frequencies (rad/s), any shape.
    m1, k1, c1 : float
        Primary mass (kg), stiffness (N/m) and damping coefficient (N s/m).
    m2, k2, c2 : float
        DVA mass (kg), stiffness (N/m) and damping coefficient (N s/m), Eq. (4).

    Returns
    -------
    numpy.ndarray of complex
        The receptance (m/N), the shape of ``omega``.
    """
    w = np.asarray(omega, dtype=float)
    z2 = k2 + 1j * c2 * w
    d11 = k1 + 1j * c1 * w - m1 * w**2 + z2
    d22 = z2 - m2 * w**2
    return d22 / (d11 * d22 - z2 * z2)


def receptance(scenario: Scenario, absorber: str | Absorber | None, omega: ArrayLike) -> NDArray:
    """Complex ``X1/F`` (m/N) of a linear configuration at angular frequencies ``omega``.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary and resolves configuration names.
    absorber : {"none", "linear"} or Absorber or None
        The configuration, as for :func:`~ndva_study.model.absorber_for`; an
        :class:`~ndva_study.model.Absorber` must be linear, and its ``a1`` is ``k2``.
    omega : array_like
        Angular frequencies (rad/s), any shape.

    Returns
    -------
    numpy.ndarray of complex
        The receptance (m/N), the shape of ``omega``.

    Raises
    ------
    ValueError
        For a nonlinear absorber (a3 or a5 non-zero), which has no frequency response.

    Examples
    --------
    At zero frequency the primary alone gives way by ``1/k1`` (m/N).

    >>> import numpy as np
    >>> from ndva_study import load_scenario, reference_scenario_path
    >>> s = load_scenario(reference_scenario_path())
    >>> H = receptance(s, None, np.array([0.0, 2 * np.pi * s.system.BPF]))
    >>> bool(np.isclose(H[0], 1 / s.system.k1, rtol=1e-12))
    True
    """
    ab = absorber_for(scenario, absorber)
    s = scenario
    if ab is None:
        return receptance_1dof(omega, s.system.m1, s.system.k1, s.system.c1)
    if not ab.is_linear:
        raise ValueError(
            f"absorber: a3={ab.a3!r}, a5={ab.a5!r}; an exact FRF exists only for a3 = a5 = 0"
        )
    c2 = 2.0 * ab.zeta2 * np.sqrt(ab.a1 * ab.m2)
    return receptance_2dof(omega, s.system.m1, s.system.k1, s.system.c1, ab.m2, ab.a1, c2)


def linear_amplitudes(scenario: Scenario, absorber: str | Absorber | None) -> NDArray:
    """Exact steady-state x1 amplitude (m) at each ``f_i``: ``F0_i |X1/F (2π f_i)|``.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary and the excitation harmonics, Eq. (9).
    absorber : {"none", "linear"} or Absorber or None
        A linear configuration, as for :func:`receptance`.

    Returns
    -------
    numpy.ndarray, shape (n_harmonics,)
        The amplitudes (m), in the order of ``scenario.system.f``.

    Raises
    ------
    ValueError
        For a nonlinear absorber.

    Examples
    --------
    The exact attenuation ratio (%) of the BPF-tuned DVA at the BPF:

    >>> from ndva_study import load_scenario, reference_scenario_path
    >>> s = load_scenario(reference_scenario_path())
    >>> dva, bare = linear_amplitudes(s, "linear"), linear_amplitudes(s, "none")
    >>> round(float(100 * (1 - dva[s.system.bpf_index] / bare[s.system.bpf_index])), 2)
    52.05
    """
    sy = scenario.system
    return sy.F0 * np.abs(receptance(scenario, absorber, 2.0 * np.pi * sy.f))


def verification_table(scenario: Scenario, configurations: tuple[str, ...] = ("none", "linear"),
                       method: IntegrationMethod = "fast") -> pd.DataFrame:
    """Time-domain steady state against the exact FRF, per configuration and harmonic.

    Columns: configuration, harmonic (per rev), f (Hz), exact and simulated x1 amplitude
    (µm), and their relative difference. A third check, ``"ndva(a3=a5=0)"``, runs the NDVA
    code path with ``a1 = k2`` and no nonlinear terms against the linear DVA's FRF.

    Parameters
    ----------
    scenario : Scenario
        The primary, the excitation Eq. (9) and the DVA of Table 1.
    configurations : tuple of str
        Linear configurations to check, ``"none"`` and/or ``"linear"``.
    method : str
        Steady-state path, ``"fast"`` (numba RK4) or ``"reference"`` (``solve_ivp``).

    Returns
    -------
    pandas.DataFrame
        ``configuration, harmonic, f_Hz, exact_um, simulated_um, rel_error``.
    """
    from .steady import steady_state_amplitudes

    rows = []
    cases = [(c, c, c) for c in configurations]
    cases.append(("ndva(a3=a5=0)", scenario.dva, "linear"))
    for label, sim_cfg, exact_cfg in cases:
        exact = linear_amplitudes(scenario, exact_cfg)
        sim = steady_state_amplitudes(scenario, sim_cfg, method=method)
        sy = scenario.system
        for h, f, e, s_ in zip(sy.harmonics, sy.f, exact, sim, strict=True):
            rows.append({"configuration": label, "harmonic": int(h), "f_Hz": float(f),
                         "exact_um": e * 1e6, "simulated_um": s_ * 1e6,
                         "rel_error": abs(s_ / e - 1.0)})
    return pd.DataFrame(rows)
