"""The periodic response in the frequency domain: harmonic balance with AFT.

An independent route to the solution of :func:`ndva_study.periodic.solve_periodic`, with
no time stepping: the displacements are truncated Fourier series of the rotor frequency,
the linear terms of Eq. (10)–(11) are exact in the frequency domain, and the absorber's
spring and damper force, Eq. (5)–(8), is evaluated on time samples of one period and
projected back (alternating frequency–time).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import root

from ..frf import receptance_2dof
from ..model import Absorber
from ..scenario import Scenario
from ._system import build_system, checked_steps, shoot, shooting_absorber
from .shooting import PeriodicSolution, linear_guess, periodic_orbit

__all__ = [
    "solve_harmonic_balance",
]

def _hb_matrices(H: int, M: int, Omega: float) -> tuple[NDArray, NDArray, NDArray]:
    """Real Fourier basis ``[1, cos kΩt, sin kΩt]`` on M samples: E (M, 2H+1), P = E⁺, D."""
    tau = 2.0 * np.pi * np.arange(M) / M
    k = np.arange(1, H + 1)
    E = np.hstack([np.ones((M, 1)), np.cos(np.outer(tau, k)), np.sin(np.outer(tau, k))])
    P = E.T * (2.0 / M)
    P[0] *= 0.5
    D = np.zeros((2 * H + 1, 2 * H + 1))
    D[k, H + k] = k * Omega
    D[H + k, k] = -k * Omega
    return E, P, D


def solve_harmonic_balance(scenario: Scenario, absorber: str | Absorber | None = "nonlinear",
                           start: PeriodicSolution | None = None, *, H: int | None = None,
                           n_samples: int | None = None, tol: float = 1e-9,
                           steps_per_period: int | None = None) -> PeriodicSolution:
    """The T-periodic response by harmonic balance with alternating frequency–time (AFT).

    An independent route to the solution of :func:`solve_periodic`, with no time stepping:
    x1 and the stroke ``x_rel = x2 - x1`` (Eq. (1)) are truncated Fourier series of H
    harmonics of the rotor frequency. The linear terms of Eq. (10)–(11) are exact in the
    frequency domain; the spring and damper force ``F_s + F_d`` of Eq. (5)–(8) is evaluated
    on ``n_samples`` time samples of one period and projected back (AFT), and its Jacobian
    likewise. The 2(2H+1) real equations are solved by :func:`scipy.optimize.root`
    (MINPACK ``hybrj``) with that analytic Jacobian.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation and the rotor frequency.
    absorber : {"linear", "nonlinear"} or Absorber
        Configuration of :func:`ndva_study.model.absorber_for`; ``"none"`` is refused.
    start : PeriodicSolution, optional
        Initial guess (its orbit is projected on the basis); default the exact response of
        the linearised system (:func:`linear_guess`), which may converge elsewhere for a
        strongly nonlinear response.
    H : int, optional
        Harmonics retained; default ``3 × max(harmonic order)`` (33 for Eq. (9)), which
        holds the products the x⁵ term makes of the forced harmonics.
    n_samples : int, optional
        Time samples per period; default the power of two at or above ``2 (6H + 1)``:
        ``6H + 1`` avoids aliasing for x⁵, and the twice as many cover the damper's
        ``sqrt(k_eff)`` (not a polynomial).
    tol : float
        Tolerance on the largest equation residual relative to the largest force ``F0``.
    steps_per_period : int, optional
        RK4 steps of the one-period shot from the harmonic-balance state that gives the
        Floquet multipliers (the monodromy matrix); default ``scenario.settings.steps_per_period``.

    Returns
    -------
    PeriodicSolution
        ``iterations`` counts residual evaluations; ``residual`` is the relative force
        residual; ``floquet`` and ``stable`` come from the monodromy matrix at ``y0``.

    Raises
    ------
    ValueError
        For an absorber of ``"none"``, an ``H`` below the highest forced harmonic, an
        ``n_samples`` below ``6H + 1`` or a bad ``steps_per_period``.
    """
    ab = shooting_absorber(scenario, absorber)
    hmax = int(scenario.system.harmonics.max())
    H = 3 * hmax if H is None else H
    if isinstance(H, bool) or not isinstance(H, int | np.integer) or hmax > H:
        raise ValueError(f"H: expected a whole number >= {hmax} (the highest forced "
                         f"harmonic), got {H!r}")
    need = 6 * H + 1
    M = 2 ** math.ceil(math.log2(2 * need)) if n_samples is None else n_samples
    if isinstance(M, bool) or not isinstance(M, int | np.integer) or need > M:
        raise ValueError(f"n_samples: expected a whole number >= 6H+1 = {need}, got {M!r}")
    N = checked_steps(scenario, steps_per_period)
    s = scenario
    Om = 2.0 * np.pi * s.system.f_rot
    E, P, D = _hb_matrices(H, int(M), Om)
    n = 2 * H + 1
    D2 = D @ D
    L1 = s.system.k1 * np.eye(n) + s.system.c1 * D + s.system.m1 * D2
    L2 = ab.m2 * D2
    f = np.zeros(n)
    f[s.system.harmonics] = s.system.F0
    cz = 2.0 * ab.zeta2 * math.sqrt(ab.m2)
    ED = E @ D

    def forces(cr):
        xr, vr = E @ cr, ED @ cr
        xr2 = xr * xr
        ke = ab.a1 + xr2 * (3.0 * ab.a3 + 5.0 * ab.a5 * xr2)
        sk = np.sqrt(np.maximum(ke, 0.0))
        G = xr * (ab.a1 + xr2 * (ab.a3 + ab.a5 * xr2)) + cz * sk * vr
        dke = xr * (6.0 * ab.a3 + 20.0 * ab.a5 * xr2)
        gx = ke + np.divide(cz * vr * dke, 2.0 * sk, out=np.zeros_like(sk), where=sk > 0)
        gv = cz * sk
        return G, gx, gv, xr

    X = max(abs(linear_guess(s, ab)[2] - linear_guess(s, ab)[0]), 1e-12)
    Fs = float(np.max(s.system.F0))

    def fun(u):
        c1, cr = u[:n] * X, u[n:] * X
        G, gx, gv, _ = forces(cr)
        PG = P @ G
        R = np.r_[L1 @ c1 - PG - f, L2 @ (c1 + cr) + PG] / Fs
        dPG = P @ (gx[:, None] * E + gv[:, None] * ED)
        J = np.block([[L1, -dPG], [L2, L2 + dPG]]) * (X / Fs)
        return R, J

    if start is None:
        w = 2.0 * np.pi * s.system.f
        c2 = 2.0 * ab.zeta2 * math.sqrt(ab.m2 * ab.a1)
        sy = s.system
        X1 = sy.F0 * receptance_2dof(w, sy.m1, sy.k1, sy.c1, ab.m2, ab.a1, c2)
        z2 = ab.a1 + 1j * c2 * w
        XR = X1 * z2 / (z2 - ab.m2 * w**2) - X1
        u0 = np.zeros(2 * n)
        h = s.system.harmonics
        u0[h], u0[H + h] = X1.real / X, -X1.imag / X
        u0[n + h], u0[n + H + h] = XR.real / X, -XR.imag / X
    else:
        _, Y = periodic_orbit(s, ab, start)
        idx = np.rint(np.arange(M) / M * start.steps_per_period).astype(int)
        u0 = np.r_[P @ Y[idx, 0], P @ (Y[idx, 2] - Y[idx, 0])] / X
    sol = root(fun, u0, jac=True, method="hybr", options={"xtol": 1e-13})
    R, _ = fun(sol.x)
    res = float(np.max(np.abs(R)))
    c1, cr = sol.x[:n] * X, sol.x[n:] * X
    _, _, _, xr = forces(cr)
    v1 = D @ c1
    y0 = np.array([E[0] @ c1, E[0] @ v1, E[0] @ (c1 + cr), E[0] @ (v1 + D @ cr)])
    h = s.system.harmonics
    amps = np.hypot(c1[h], c1[H + h])
    samps = np.hypot(cr[h], cr[H + h])
    converged = bool(res <= tol and np.all(np.isfinite(sol.x)))
    if np.all(np.isfinite(y0)):
        sysN = build_system(s, ab, N)
        shot = shoot(sysN, np.ascontiguousarray(y0))
        lam = np.linalg.eigvals(shot.monodromy) if shot.ok else np.full(4, np.nan + 0j)
    else:
        lam = np.full(4, np.nan + 0j)
    lam = lam[np.argsort(-np.abs(lam), kind="stable")]
    why = " ".join(sol.message.split())
    msg = "converged" if converged else (
        f"harmonic balance not converged: {why} (residual {res:.3g} > tol {tol:.3g})")
    return PeriodicSolution(y0=y0, amplitudes=amps, stroke=float(np.max(np.abs(xr))),
                            stroke_amplitudes=samps, floquet=lam,
                            stable=bool(converged and np.all(np.abs(lam) < 1.0)),
                            residual=res, iterations=int(sol.nfev), converged=converged,
                            period=1.0 / s.system.f_rot, steps_per_period=N, message=msg)
