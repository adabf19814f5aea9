"""Compiled fixed-step integrators of Eq. (10)–(11) for batches of absorbers.

Classic fourth-order Runge–Kutta with ``dt = T / N`` (T the fundamental period): the
excitation Eq. (9) is then periodic in the step index, so it is tabulated once on the
half-step grid and no cosine is evaluated inside the loop. The steady-state kernel takes
the DFT of x1 at the harmonics over the last period of each analysis window instead of
keeping the time history, so its memory does not grow with the simulated duration. The
rule that turns windows into a verdict (:func:`window_change`, :func:`return_residual`,
:func:`window_status`) is shared with the reference path of :mod:`ndva_study.spectrum`.
Everything here is private; :mod:`ndva_study.simulate` is the public face and the
reference path on ``solve_ivp`` is its independent check.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit, prange

from .status import Status

# The outcome codes as plain integers, which numba folds into the compiled code.
OK = int(Status.OK)
NOT_CONVERGED = int(Status.NOT_CONVERGED)
DIVERGED = int(Status.DIVERGED)
NEGATIVE_STIFFNESS = int(Status.NEGATIVE_STIFFNESS)
UNDER_RESOLVED = int(Status.UNDER_RESOLVED)
NOT_PERIODIC = int(Status.NOT_PERIODIC)
SENSITIVE = int(Status.SENSITIVE)

# A twin run whose separation from the main one falls below this fraction of the start
# perturbation has merged with it: the flow contracts there and the twin is dropped.
_MERGED = 1e-3

# Largest omega*dt of any linearised mode that a run accepts. Undamped, RK4 multiplies an
# oscillation's amplitude per step by |R(i w dt)| = sqrt(1 - (w dt)^6/72 + (w dt)^8/576):
# at w dt = 0.35 that is 1.3e-5 per step, 2.3e-4 per period of the mode (18 steps).
OMEGA_DT_LIMIT = 0.35


@njit(cache=True, inline="always")
def _accel(x1, v1, x2, v2, F, m1, c1, k1, m2, cz, a1, a3, a5, has_abs):
    """Accelerations of Eq. (10)–(11); ``cz = 2 zeta2 sqrt(m2)`` so c_eff = cz sqrt(k_eff)."""
    if not has_abs:
        return (F - c1 * v1 - k1 * x1) / m1, 0.0, a1
    xr = x2 - x1
    vr = v2 - v1
    xr2 = xr * xr
    fs = xr * (a1 + xr2 * (a3 + a5 * xr2))
    ke = a1 + xr2 * (3.0 * a3 + 5.0 * a5 * xr2)
    fd = cz * math.sqrt(ke) * vr if ke > 0.0 else 0.0
    return (F - c1 * v1 - k1 * x1 + fs + fd) / m1, -(fs + fd) / m2, ke


@njit(cache=True, inline="always")
def _rk4_step(x1, v1, x2, v2, Fa, Fm, Fb, dt, m1, c1, k1, m2, cz, a1, a3, a5, has_abs):
    h2 = 0.5 * dt
    p1, q1, ke = _accel(x1, v1, x2, v2, Fa, m1, c1, k1, m2, cz, a1, a3, a5, has_abs)
    y1, u1, y2, u2 = x1 + h2 * v1, v1 + h2 * p1, x2 + h2 * v2, v2 + h2 * q1
    p2, q2, _ = _accel(y1, u1, y2, u2, Fm, m1, c1, k1, m2, cz, a1, a3, a5, has_abs)
    z1, w1, z2, w2 = x1 + h2 * u1, v1 + h2 * p2, x2 + h2 * u2, v2 + h2 * q2
    p3, q3, _ = _accel(z1, w1, z2, w2, Fm, m1, c1, k1, m2, cz, a1, a3, a5, has_abs)
    s1, r1, s2, r2 = x1 + dt * w1, v1 + dt * p3, x2 + dt * w2, v2 + dt * q3
    p4, q4, _ = _accel(s1, r1, s2, r2, Fb, m1, c1, k1, m2, cz, a1, a3, a5, has_abs)
    d6 = dt / 6.0
    return (
        x1 + d6 * (v1 + 2.0 * u1 + 2.0 * w1 + r1),
        v1 + d6 * (p1 + 2.0 * p2 + 2.0 * p3 + p4),
        x2 + d6 * (v2 + 2.0 * u2 + 2.0 * w2 + r2),
        v2 + d6 * (q1 + 2.0 * q2 + 2.0 * q3 + q4),
        ke,
    )


# -- the steady-state rule, shared by the fast and the reference paths ----------------------

@njit(cache=True)
def window_change(re, im, prev_re, prev_im, rtol, atol):
    """Largest change of a harmonic between two windows, in units of its tolerance.

    ``re + i im`` and ``prev_re + i prev_im`` are the complex x1 coefficients (m) of one
    rotor period at each harmonic, in the phase of Eq. (9), at the ends of two successive
    windows. Returns ``max_h |X_h - X'_h| / (rtol |X_h| + atol)``: at most 1 means every
    harmonic changed by less than its tolerance; ``inf`` without a previous window.
    """
    worst = 0.0
    for h in range(re.shape[0]):
        d = math.hypot(re[h] - prev_re[h], im[h] - prev_im[h])
        if math.isnan(d):
            return math.inf
        e = d / (rtol * math.hypot(re[h], im[h]) + atol)
        if e > worst:
            worst = e
    return worst


@njit(cache=True)
def return_residual(ya, yb, ymax):
    """How far the state misses its own value one rotor period later (-).

    ``ya`` and ``yb`` are ``(x1, ẋ1, x2, ẋ2)`` at the start and the end of one period,
    ``ymax`` the largest ``|x1|, |ẋ1|, |x2|, |ẋ2|`` over it: positions are scaled by the
    larger position range, velocities by the larger velocity range. A T-periodic response
    returns to its state (residual 0); a period-doubled one misses it by the size of its
    subharmonic.
    """
    sx = max(ymax[0], ymax[2], 1e-300)
    sv = max(ymax[1], ymax[3], 1e-300)
    return max(abs(yb[0] - ya[0]) / sx, abs(yb[2] - ya[2]) / sx,
               abs(yb[1] - ya[1]) / sv, abs(yb[3] - ya[3]) / sv)


@njit(cache=True)
def window_status(w, change, change_prev, residual, residual_first, periodic_tol,
                  max_windows):
    """Verdict after analysis window ``w`` (0-based), or -1 to integrate another window.

    * ``OK``: the harmonics have converged — the latest change is within tolerance
      (``change <= 1``, see :func:`window_change`) and so is the geometric tail
      ``change q / (1 - q)`` with the contraction ``q = change / change_prev`` estimated
      from three windows — and the state returns after one period within
      ``periodic_tol`` (:func:`return_residual`).
    * ``NOT_PERIODIC``: converged harmonics but a state that does not return after one
      period (a subharmonic: a transient large enough to miss the return would still
      move the harmonics); or, at the last window, a miss of the return that has not
      shrunk to half its size at the first window, as a decaying transient's would
      (period-doubled, quasi-periodic or chaotic motion).
    * ``NOT_CONVERGED``: the last window was reached while the response still approaches.
    """
    if w >= 2 and change <= 1.0:
        if change == 0.0:
            q = 0.0
        elif change_prev > 0.0:
            q = change / change_prev
        else:
            q = math.inf
        if q < 1.0 and change * q <= 1.0 - q:
            return OK if residual <= periodic_tol else NOT_PERIODIC
    if w >= max_windows - 1:
        if residual > periodic_tol and residual > 0.5 * residual_first:
            return NOT_PERIODIC
        return NOT_CONVERGED
    return -1


@njit(cache=True)
def _steady_one(m1, c1, k1, m2, zeta2, a1, a3, a5, has_abs, Fh, N, dt, n_settle, M,
                max_windows, rtol, atol, periodic_tol, delta, growth_limit, stop_sensitive, harm,
                cos_t, sin_t, xmax, amps):
    """One absorber: settle, then windows of M periods until :func:`window_status` decides.

    Each window ends with one period over which the complex DFT of x1 at the harmonics,
    the state at both ends and the range of every state variable are taken. A twin run,
    started with the absorber displaced by ``delta`` (m), goes alongside a nonlinear
    absorber until the two merge or their separation at a period boundary exceeds
    ``growth_limit`` times ``delta``: the start-up transient is then chaotic, and a
    response the windows find T-periodic is ``SENSITIVE`` instead of ``OK`` (one that is
    not periodic keeps that verdict, a property of the attractor it reached). With
    ``stop_sensitive`` the row stops at the separation with ``SENSITIVE``: for a caller
    that rejects every response but ``OK`` the rest of the run cannot change its fate.
    Returns (status, windows used, largest |x_rel| in the last window, largest omega*dt,
    return residual of the last window, change of the last window, largest growth of the
    twin's separation); ``amps`` receives the x1 amplitude at each harmonic of the last
    window's last period.
    """
    nh = harm.shape[0]
    cz = 2.0 * zeta2 * math.sqrt(m2) if has_abs else 0.0
    wmax2 = k1 / m1
    x1 = v1 = x2 = v2 = 0.0
    ke_max = a1
    re = np.zeros(nh)
    im = np.zeros(nh)
    prev_re = np.full(nh, np.nan)
    prev_im = np.full(nh, np.nan)
    ya = np.zeros(4)
    yb = np.zeros(4)
    ymax = np.zeros(4)
    two_n = 2 * N
    stroke = 0.0
    residual = math.inf
    change = math.inf
    change_prev = math.inf
    residual_first = math.inf
    # The twin: a linear system's separation obeys the unforced linear equations and can
    # only decay, so only a nonlinear absorber needs one.
    twin = has_abs and (a3 != 0.0 or a5 != 0.0)
    t1 = u1 = u2 = 0.0
    t2 = delta
    growth = 1.0
    # Past this tangent stiffness the fastest linearised mode is under-resolved by dt:
    # stop at once, the caller reruns the row with a finer step.
    ke_lim = ((OMEGA_DT_LIMIT / dt) ** 2 - k1 / m1) / (1.0 / m1 + 1.0 / m2) if has_abs else math.inf
    last = (M - 1) * N
    settle_steps = n_settle * N
    window_steps = M * N
    total = settle_steps + max_windows * window_steps
    w = -1
    # Step counters wrapped by hand: two integer divisions per step (p % N and the
    # window's) cost as much as a fifth of the RK4 step itself.
    k = N - 1
    p_win = -1
    for p in range(total):
        k += 1
        if k == N:
            k = 0
        if p >= settle_steps:
            p_win += 1
            if p_win == window_steps:
                p_win = 0
            if p_win == 0:
                w += 1
                re[:] = 0.0
                im[:] = 0.0
                ymax[:] = 0.0
                stroke = 0.0
            if p_win >= last:
                # The window's last period: the DFT of x1 and the one-period return map.
                if p_win == last:
                    ya[0], ya[1], ya[2], ya[3] = x1, v1, x2, v2
                for h in range(nh):
                    idx = (harm[h] * k) % N
                    re[h] += x1 * cos_t[idx]
                    im[h] -= x1 * sin_t[idx]
                ymax[0] = max(ymax[0], abs(x1))
                ymax[1] = max(ymax[1], abs(v1))
                ymax[2] = max(ymax[2], abs(x2))
                ymax[3] = max(ymax[3], abs(v2))
            xr = abs(x2 - x1)
            if xr > stroke:
                stroke = xr
        j = 2 * k
        Fa, Fm, Fb = Fh[j], Fh[j + 1], Fh[(j + 2) % two_n]
        x1, v1, x2, v2, ke = _rk4_step(x1, v1, x2, v2, Fa, Fm, Fb, dt, m1, c1, k1, m2, cz,
                                       a1, a3, a5, has_abs)
        if twin:
            t1, u1, t2, u2, _ = _rk4_step(t1, u1, t2, u2, Fa, Fm, Fb, dt, m1, c1, k1, m2, cz,
                                          a1, a3, a5, has_abs)
        if ke > ke_max:
            ke_max = ke
            if ke > ke_lim:
                return (UNDER_RESOLVED, w + 1, stroke,
                        math.sqrt(ke * (1.0 / m1 + 1.0 / m2) + k1 / m1) * dt, residual, change,
                        growth)
        if ke <= 0.0:
            return NEGATIVE_STIFFNESS, w + 1, stroke, 0.0, residual, change, growth
        if not (abs(x1) < xmax and abs(x2) < xmax):
            return DIVERGED, w + 1, stroke, 0.0, residual, change, growth
        if k != N - 1:
            continue
        # -- a period boundary ----------------------------------------------------------
        if twin:
            sep = max(abs(x1 - t1), abs(x2 - t2)) / delta
            if sep > growth:
                growth = sep
            if sep > growth_limit and stop_sensitive:
                return SENSITIVE, w + 1, stroke, math.sqrt(wmax2) * dt, residual, change, growth
            if sep > growth_limit or sep < _MERGED:
                # Either verdict on the transient is final: chaotic, or merged for good.
                twin = False
        if w < 0 or p_win != window_steps - 1:
            continue
        # -- the end of an analysis window ----------------------------------------------
        yb[0], yb[1], yb[2], yb[3] = x1, v1, x2, v2
        scale = 2.0 / N
        for h in range(nh):
            re[h] *= scale
            im[h] *= scale
            amps[h] = math.hypot(re[h], im[h])
        residual = return_residual(ya, yb, ymax)
        change_prev = change
        change = window_change(re, im, prev_re, prev_im, rtol, atol)
        if w == 0:
            residual_first = residual
        prev_re[:] = re
        prev_im[:] = im
        verdict = window_status(w, change, change_prev, residual, residual_first,
                                periodic_tol, max_windows)
        if verdict >= 0:
            if has_abs:
                wmax2 = ke_max * (1.0 / m1 + 1.0 / m2) + k1 / m1
            wdt = math.sqrt(wmax2) * dt
            if wdt > OMEGA_DT_LIMIT:
                return UNDER_RESOLVED, w + 1, stroke, wdt, residual, change, growth
            if verdict == OK and growth > growth_limit:
                verdict = SENSITIVE
            return verdict, w + 1, stroke, wdt, residual, change, growth
    return NOT_CONVERGED, max_windows, stroke, math.sqrt(wmax2) * dt, residual, change, growth


@njit(cache=True, parallel=True)
def steady_batch(m1, c1, k1, P, has_abs, Fh, N, dt, n_settle, M, max_windows, rtol, atol,
                 periodic_tol, delta, growth_limit, stop_sensitive, harm, xmax):
    """Steady-state x1 amplitudes for a batch of absorbers.

    ``P`` has rows ``(m2, zeta2, a1, a3, a5)``; ``n_settle`` the settling periods per row.
    Returns amplitudes (n, n_harm), status (n,), windows (n,), stroke (n,), omega*dt (n,),
    return residual (n,), last window change (n,), twin growth (n,).
    """
    n = P.shape[0]
    nh = harm.shape[0]
    k = np.arange(N)
    cos_t = np.cos(2.0 * np.pi * k / N)
    sin_t = np.sin(2.0 * np.pi * k / N)
    # NaN, not empty: a row that stops before its first window (a chaotic start-up with
    # stop_sensitive, a divergence) never writes its amplitudes, and garbage there once
    # reached the Pareto archive as random overflowing attenuations.
    amps = np.full((n, nh), np.nan)
    status = np.empty(n, dtype=np.int64)
    windows = np.empty(n, dtype=np.int64)
    stroke = np.empty(n)
    wdt = np.empty(n)
    residual = np.empty(n)
    change = np.empty(n)
    growth = np.empty(n)
    for i in prange(n):
        s, w, st, wd, r, c, g = _steady_one(m1, c1, k1, P[i, 0], P[i, 1], P[i, 2], P[i, 3],
                                            P[i, 4], has_abs, Fh, N, dt, n_settle[i], M,
                                            max_windows, rtol, atol, periodic_tol, delta,
                                            growth_limit, stop_sensitive, harm, cos_t, sin_t,
                                            xmax, amps[i])
        status[i] = s
        windows[i] = w
        stroke[i] = st
        wdt[i] = wd
        residual[i] = r
        change[i] = c
        growth[i] = g
    return amps, status, windows, stroke, wdt, residual, change, growth


@njit(cache=True, parallel=True)
def record_batch(m1, c1, k1, P, has_abs, Fh, N, dt, n_steps, xmax):
    """Time histories from rest: x1 and x2 at ``t = 0, dt, ..., n_steps dt`` for each row of P.

    Returns x1 (n, n_steps+1), x2 (n, n_steps+1), status (n,).
    """
    n = P.shape[0]
    X1 = np.zeros((n, n_steps + 1))
    X2 = np.zeros((n, n_steps + 1))
    status = np.zeros(n, dtype=np.int64)
    two_n = 2 * N
    for i in prange(n):
        m2, zeta2, a1, a3, a5 = P[i, 0], P[i, 1], P[i, 2], P[i, 3], P[i, 4]
        cz = 2.0 * zeta2 * math.sqrt(m2) if has_abs else 0.0
        x1 = v1 = x2 = v2 = 0.0
        for p in range(n_steps):
            j = 2 * (p % N)
            x1, v1, x2, v2, ke = _rk4_step(x1, v1, x2, v2, Fh[j], Fh[j + 1],
                                           Fh[(j + 2) % two_n], dt, m1, c1, k1, m2, cz,
                                           a1, a3, a5, has_abs)
            if ke <= 0.0:
                status[i] = NEGATIVE_STIFFNESS
                break
            if not (abs(x1) < xmax and abs(x2) < xmax):
                status[i] = DIVERGED
                break
            X1[i, p + 1] = x1
            X2[i, p + 1] = x2
    return X1, X2, status
