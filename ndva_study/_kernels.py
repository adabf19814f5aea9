"""Compiled fixed-step integrators of Eq. (10)–(11) for batches of absorbers.

Classic fourth-order Runge–Kutta with ``dt = T / N`` (T the fundamental period): the
excitation Eq. (9) is then periodic in the step index, so it is tabulated once on the
half-step grid and no cosine is evaluated inside the loop. The steady-state kernel takes
the DFT of x1 at the harmonics over the last period of each analysis window instead of
keeping the time history, so its memory does not grow with the simulated duration, and it
steps many runs side by side in lanes that the compiler vectorises (see
:func:`_steady_pool`), each lane bit for bit the scalar step. The rule that turns windows
into a verdict (:func:`window_change`, :func:`return_residual`, :func:`window_status`) is
shared with the reference path of :mod:`ndva_study.steady`. The module is private to the
package: :mod:`ndva_study.simulate` (time histories) and :mod:`ndva_study.steady` (the
steady state, with the Python face of the window rule) are its public faces, and the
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
MERGED = 1e-3

# Largest omega*dt of any linearised mode that a run accepts. Undamped, RK4 multiplies an
# oscillation's amplitude per step by |R(i w dt)| = sqrt(1 - (w dt)^6/72 + (w dt)^8/576):
# at w dt = 0.35 that is 1.3e-5 per step, 2.3e-4 per period of the mode (18 steps).
OMEGA_DT_LIMIT = 0.35


@njit(cache=True, inline="always")
def k_eff(xr, a1, a3, a5):
    """Tangent stiffness ``a1 + 3 a3 x² + 5 a5 x⁴`` (N/m) at stroke ``xr`` (m), Eq. (8).

    The kernels' one form of :func:`ndva_study.model.k_eff`: the same operations in the
    same order, so the two agree to the bit (tests/test_model.py holds them to it).
    """
    xr2 = xr * xr
    return a1 + xr2 * (3.0 * a3 + 5.0 * a5 * xr2)


@njit(cache=True, inline="always")
def _accel(x1, v1, x2, v2, F, m1, c1, k1, m2, cz, a1, a3, a5, has_abs):
    """Accelerations of Eq. (10)–(11); ``cz = 2 zeta2 sqrt(m2)`` so c_eff = cz sqrt(k_eff)."""
    if not has_abs:
        return (F - c1 * v1 - k1 * x1) / m1, 0.0, a1
    xr = x2 - x1
    vr = v2 - v1
    xr2 = xr * xr
    fs = xr * (a1 + xr2 * (a3 + a5 * xr2))
    ke = k_eff(xr, a1, a3, a5)
    fd = cz * math.sqrt(ke) * vr if ke > 0.0 else 0.0
    return (F - c1 * v1 - k1 * x1 + fs + fd) / m1, -(fs + fd) / m2, ke


@njit(cache=True, inline="always")
def rk4_step(x1, v1, x2, v2, Fa, Fm, Fb, dt, m1, c1, k1, m2, cz, a1, a3, a5, has_abs):
    """One classic RK4 step of Eq. (10)–(11) from ``(x1, ẋ1, x2, ẋ2)``.

    ``Fa``, ``Fm``, ``Fb`` are the force at the start, the middle and the end of the step;
    ``cz = 2 zeta2 sqrt(m2)``. Returns the new state and k_eff at the start (Eq. (8)).
    Shared with the variational flows of :mod:`ndva_study.periodic._kernels`, so that
    both integrate the same map.
    """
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


# -- the steady-state kernel: a pool of lanes stepped together ------------------------------
#
# Every row is integrated from rest, and every decision of the steady-state rule falls on
# a rotor-period boundary, so rows that start at a period boundary stay in phase: one step
# index, one excitation sample, for all of them. A pool therefore keeps up to ``lanes`` runs
# (rows, and the twins of the nonlinear ones) in structure-of-arrays state and steps them
# all in one inner loop that LLVM vectorises across lanes (on x86-64 with AVX2, 4 doubles
# per instruction). Each lane's arithmetic is the scalar step's, operation for operation and
# without contraction into fused multiply-adds, so a row's results are the same bit for bit
# whatever lane, pool or thread it ran on.
#
# What the inner loop does besides the step is kept to running maxima and one sticky flag
# per lane; everything else waits for the period's end:
# * a run that finishes frees its lane at the period boundary, where the busy lanes are
#   moved together (compacted) and the next rows take the free lanes at the end, so the
#   only idle lanes stepped are those that pad the last vector (:data:`_VECTOR`);
# * a lane's state lives in two places: what the step reads and writes (the state, the
#   absorber, the running stroke and k_eff maximum: hot, per lane, moved by the
#   compaction) and the row's bookkeeping (windows, DFT sums, verdict measures: per slot,
#   never moved);
# * the failure tests (k_eff <= 0, diverged) only raise a lane's flag, and the
#   under-resolved one is read off the running k_eff maximum at the period's end; a
#   main lane with either up at the period's end is stepped again through that period
#   alone from its saved start (:func:`_replay`), with the tests in their scalar order, to
#   find the step where the row stopped and what it measured there. The tests are exact,
#   so the replay runs only for a row that stops.

_FREE = -1

# Lanes of one vector instruction (AVX2: 4 doubles). The lane loop runs over a multiple of
# it, the busy lanes padded with idle ones: a lane of the loop's scalar remainder costs about
# four vector lanes (45 against 13 ns per lane-step on the benchmark's machine). Speed only:
# a lane's arithmetic is the same in the vector body and in the remainder.
_VECTOR = 4

# Lanes per pool. With the busy lanes compacted, no lane idles at a pool's tail, so a pool
# may hold many rows at once (32 nonlinear ones, two lanes a row: most of a GA population
# per thread); on the GA's workload 64 was no slower than 32 or 128, within the noise of
# the shared machine.
LANES = 64


@njit(cache=True)
def _start_period(s, lane, q, S, n_settle, M, window, in_window, dft, re, im, ymax, ya):
    """Slot s's bookkeeping before its period q: a new window, its last (DFT) period.

    ``lane`` is the lane of the slot's main run, whose state starts the DFT period. A new
    window's stroke is reset by the caller (the stroke is the lane's).
    Returns whether a new window starts.
    """
    if q < n_settle[s]:
        return False
    in_window[s] = 1
    r = (q - n_settle[s]) % M
    new = r == 0
    if new:
        window[s] += 1
        re[s, :] = 0.0
        im[s, :] = 0.0
        ymax[s, :] = 0.0
    dft[s] = r == M - 1
    if dft[s]:
        ya[s, 0], ya[s, 1], ya[s, 2], ya[s, 3] = S[0, lane], S[1, lane], S[2, lane], S[3, lane]
    return new


@njit(cache=True)
def _finish(s, code, wd, stroke, row, window, residual, change, growth, status, windows,
            stroke_out, wdt_out, residual_out, change_out, growth_out):
    """Write slot s's verdict ``code`` and its measures into its row's outputs."""
    i = row[s]
    status[i], windows[i], stroke_out[i], wdt_out[i] = code, window[s] + 1, stroke, wd
    residual_out[i], change_out[i], growth_out[i] = residual[s], change[s], growth[s]


@njit(cache=True, inline="always")
def _step_flags(ke, y1, y2, ke_max, ke_lim, xmax):
    """The scalar order of the failure tests after one step: under-resolved (a new largest
    k_eff past the limit), k_eff <= 0, diverged; 0 for none."""
    if ke > ke_max and ke > ke_lim:
        return UNDER_RESOLVED
    if ke <= 0.0:
        return NEGATIVE_STIFFNESS
    if abs(y1) < xmax and abs(y2) < xmax:
        return 0
    return DIVERGED


@njit(cache=True)
def _replay(l, S0, stroke0, ke_max0, counted, Fh, N, dt, m1, c1, k1, Q, has_abs, ke_lim,
            xmax):
    """Step lane l alone through the period from its saved start, as the scalar loop does.

    Returns the failure code of the first step that fails (0 if none does), k_eff at the
    start of that step and the stroke up to it (the stroke counts only when ``counted``,
    inside a window).
    """
    x1, v1, x2, v2 = S0[0, l], S0[1, l], S0[2, l], S0[3, l]
    stroke = stroke0[l] if counted else 0.0
    km = ke_max0[l]
    two_n = 2 * N
    for k in range(N):
        j = 2 * k
        xr = abs(x2 - x1)
        if counted and xr > stroke:
            stroke = xr
        x1, v1, x2, v2, ke = rk4_step(x1, v1, x2, v2, Fh[j], Fh[j + 1], Fh[(j + 2) % two_n],
                                      dt, m1, c1, k1, Q[0, l], Q[1, l], Q[2, l], Q[3, l],
                                      Q[4, l], has_abs)
        code = _step_flags(ke, x1, x2, km, ke_lim, xmax)
        if code != 0:
            return code, ke, stroke
        if ke > km:
            km = ke
    return 0, 0.0, stroke


@njit(cache=True, inline="always")
def _step_lanes(nv, S, Q, stroke, ke_max, flag, Fa, Fm, Fb, dt, m1, c1, k1, xmax, has_abs):
    """One RK4 step of lanes ``0:nv``, with the running stroke and k_eff maximum and the
    sticky failure flag (see the section's comment)."""
    for l in range(nv):
        x1, v1, x2, v2 = S[0, l], S[1, l], S[2, l], S[3, l]
        # Counted whether or not the lane is in a window: the stroke is reset when a
        # window starts, and _finish reports 0 before the first.
        # Stored every step, not under an ``if``: a conditional store is a masked store
        # in the vector loop, slow on x86.
        xr = abs(x2 - x1)
        s = stroke[l]
        stroke[l] = xr if xr > s else s
        y1, u1, y2, u2, ke = rk4_step(x1, v1, x2, v2, Fa, Fm, Fb, dt, m1, c1, k1, Q[0, l],
                                      Q[1, l], Q[2, l], Q[3, l], Q[4, l], has_abs)
        S[0, l], S[1, l], S[2, l], S[3, l] = y1, u1, y2, u2
        km = ke_max[l]
        ke_max[l] = ke if ke > km else km
        # Without branches (an ``or`` chain keeps the loop from vectorising well). The
        # under-resolved test (k_eff past ``thr``) needs no place here: the running maximum
        # passes ``thr`` at the period's end exactly when some step's k_eff did (a NaN
        # passes neither), and that test there made the GA's workload 6 % faster.
        flag[l] |= ((ke <= 0.0) | (not abs(y1) < xmax) | (not abs(y2) < xmax))


@njit(cache=True, error_model="numpy")
def _steady_pool(m1, c1, k1, P, has_abs, Fh, N, dt, n_settle_rows, M, max_windows, rtol, atol,
                 periodic_tol, delta, growth_limit, stop_sensitive, harm, cos_t, sin_t, xmax,
                 lo, hi, lanes, amps, status, windows, stroke_out, wdt_out, residual_out,
                 change_out, growth_out, work):
    """Rows ``lo:hi`` of P through one pool of ``lanes`` lanes (at least 2).

    Per row: settle for ``n_settle_rows[i]`` periods, then windows of M periods until
    :func:`window_status` decides. Each window ends with one period over which the complex
    DFT of x1 at the harmonics, the state at both ends and the range of every state variable
    are taken. A twin run, started with the absorber displaced by ``delta`` (m), goes
    alongside a nonlinear absorber until the two merge or their separation at a period
    boundary exceeds ``growth_limit`` times ``delta``: the start-up transient is then
    chaotic, and a response the windows find T-periodic is ``SENSITIVE`` instead of ``OK``
    (one that is not periodic keeps that verdict, a property of the attractor it reached).
    With ``stop_sensitive`` the row stops at the separation with ``SENSITIVE``: for a caller
    that rejects every response but ``OK`` the rest of the run cannot change its fate.
    Writes, per row i: the x1 amplitude at each harmonic of the last window's last period
    (``amps[i]``), the status, the windows used, the largest |x_rel| in the last window, the
    largest omega*dt, the return residual and the change of the last window, and the largest
    growth of the twin's separation. ``error_model="numpy"`` drops the zero-divisor checks
    that would keep the lane loop scalar (m1, m2 and delta are validated positive). Every
    row ends at the latest with its window ``max_windows - 1``, where :func:`window_status`
    always decides. Adds to ``work`` (int64, 5 entries) the lane-steps of main runs, of
    twins, of idle padding lanes and of replays, and the periods stepped.
    """
    if lanes < 2:
        # A nonlinear row needs a lane for its twin: with one lane it would never start.
        raise ValueError("lanes: expected at least 2")
    nh = harm.shape[0]
    # Hot, per lane (moved by the compaction): state, absorber, running stroke and k_eff
    # maximum, the flag's k_eff threshold, the flag, the slot the lane serves; room for
    # the padding to a whole vector.
    cap = (lanes + _VECTOR - 1) // _VECTOR * _VECTOR
    S = np.zeros((4, cap))                   # x1, x1', x2, x2' of every lane
    S0 = np.zeros((4, cap))                  # ... at the period's start, for _replay
    Q = np.zeros((5, cap))                   # m2, 2 zeta2 sqrt(m2), a1, a3, a5
    stroke = np.zeros(cap)
    stroke0 = np.zeros(cap)
    ke_max = np.zeros(cap)
    ke_max0 = np.zeros(cap)
    thr = np.full(cap, math.inf)
    flag = np.zeros(cap, dtype=np.int64)
    slot_of = np.full(cap, _FREE, dtype=np.int64)
    # Per slot (a row in flight; never moved).
    main = np.full(lanes, _FREE, dtype=np.int64)     # the slot's main lane, _FREE if unused
    twin = np.full(lanes, _FREE, dtype=np.int64)     # its twin's lane, _FREE if none
    row = np.full(lanes, -1, dtype=np.int64)
    period = np.zeros(lanes, dtype=np.int64)
    n_settle = np.zeros(lanes, dtype=np.int64)
    window = np.full(lanes, -1, dtype=np.int64)
    in_window = np.zeros(lanes, dtype=np.int64)
    dft = np.zeros(lanes, dtype=np.int64)
    ke_lim = np.full(lanes, math.inf)
    residual = np.full(lanes, math.inf)
    change = np.full(lanes, math.inf)
    change_prev = np.full(lanes, math.inf)
    residual_first = np.full(lanes, math.inf)
    growth = np.ones(lanes)
    re = np.zeros((lanes, nh))
    im = np.zeros((lanes, nh))
    prev_re = np.full((lanes, nh), np.nan)
    prev_im = np.full((lanes, nh), np.nan)
    ya = np.zeros((lanes, 4))
    yb = np.zeros((lanes, 4))
    ymax = np.zeros((lanes, 4))
    cs = np.zeros(nh)
    sn = np.zeros(nh)
    # The DFT's table index (harm[h] k) % N, stepped with k by additions.
    hm = np.empty(nh, dtype=np.int64)
    for h in range(nh):
        hm[h] = harm[h] % N
    idx = np.zeros(nh, dtype=np.int64)
    dl = np.zeros(lanes, dtype=np.int64)     # (lane, slot) of this period's DFT runs
    ds = np.zeros(lanes, dtype=np.int64)
    two_n = 2 * N
    w_linear = math.sqrt(k1 / m1) * dt
    nxt = lo
    while True:
        # -- a period boundary: the busy lanes move together, the next rows take the rest
        nl = 0
        for l in range(lanes):
            s = slot_of[l]
            if s == _FREE:
                continue
            if l != nl:
                for c in range(4):
                    S[c, nl] = S[c, l]
                for c in range(5):
                    Q[c, nl] = Q[c, l]
                stroke[nl], ke_max[nl], thr[nl] = stroke[l], ke_max[l], thr[l]
                slot_of[nl] = s
                slot_of[l] = _FREE
                if main[s] == l:
                    main[s] = nl
                else:
                    twin[s] = nl
            nl += 1
        s = 0
        while nxt < hi:
            i = nxt
            m2, zeta2, a1, a3, a5 = P[i, 0], P[i, 1], P[i, 2], P[i, 3], P[i, 4]
            # A linear system's separation obeys the unforced linear equations and can only
            # decay, so only a nonlinear absorber needs a twin.
            paired = has_abs and (a3 != 0.0 or a5 != 0.0)
            if nl + (2 if paired else 1) > lanes:
                break
            while main[s] != _FREE:
                s += 1
            nxt += 1
            cz = 2.0 * zeta2 * math.sqrt(m2) if has_abs else 0.0
            l = nl
            t = nl + 1 if paired else _FREE
            nl += 2 if paired else 1
            for lane in (l, t):
                if lane >= 0:
                    Q[0, lane], Q[1, lane], Q[2, lane], Q[3, lane], Q[4, lane] = m2, cz, a1, a3, a5
                    S[0, lane] = S[1, lane] = S[2, lane] = S[3, lane] = 0.0
                    stroke[lane] = 0.0
                    ke_max[lane] = a1
                    thr[lane] = math.inf
                    slot_of[lane] = s
            main[s], twin[s], row[s] = l, t, i
            # Past this tangent stiffness the fastest linearised mode is under-resolved by
            # dt: stop at once, the caller reruns the row with a finer step.
            lim = (((OMEGA_DT_LIMIT / dt) ** 2 - k1 / m1) / (1.0 / m1 + 1.0 / m2)
                   if has_abs else math.inf)
            ke_lim[s] = lim
            # The first k_eff past both a1 and the limit is a new largest one (every earlier
            # one was at most their maximum), so the flag's single comparison is the test's
            # exact first hit; a NaN limit never fires, in both. A row whose maximum passed
            # ``thr`` stops at that period's end, so a running row's maximum starts each
            # period at most ``thr``, and the maximum's test at the end is the step's.
            thr[l] = a1 if lim <= a1 else lim
            period[s] = 0
            n_settle[s] = n_settle_rows[i]
            window[s] = -1
            in_window[s] = 0
            dft[s] = 0
            residual[s] = change[s] = change_prev[s] = residual_first[s] = math.inf
            growth[s] = 1.0
            prev_re[s, :] = np.nan
            prev_im[s, :] = np.nan
            if _start_period(s, l, 0, S, n_settle, M, window, in_window, dft, re, im, ymax, ya):
                stroke[l] = 0.0
            if t >= 0:
                S[2, t] = delta
        if nl == 0:
            return
        # Idle lanes up to a whole vector, in a state that stays bounded (the primary
        # alone, driven), whose flags nobody reads.
        nv = (nl + _VECTOR - 1) // _VECTOR * _VECTOR
        for l in range(nl, nv):
            S[0, l] = S[1, l] = S[2, l] = S[3, l] = 0.0
            Q[0, l] = 1.0
            Q[1, l] = Q[2, l] = Q[3, l] = Q[4, l] = 0.0
            stroke[l] = ke_max[l] = 0.0
            thr[l] = math.inf
        n_dft = 0
        n_main = 0
        for l in range(nl):
            S0[0, l], S0[1, l], S0[2, l], S0[3, l] = S[0, l], S[1, l], S[2, l], S[3, l]
            stroke0[l] = stroke[l]
            ke_max0[l] = ke_max[l]
            flag[l] = 0
            s = slot_of[l]
            if main[s] == l:
                n_main += 1
                if dft[s]:
                    dl[n_dft] = l
                    ds[n_dft] = s
                    n_dft += 1
        work[0] += n_main * N
        work[1] += (nl - n_main) * N
        work[2] += (nv - nl) * N
        work[4] += 1
        # -- one rotor period, every lane in step ---------------------------------------
        idx[:] = 0
        for k in range(N):
            if n_dft > 0:
                # The DFT of x1 at the harmonics over a window's last period.
                for h in range(nh):
                    cs[h] = cos_t[idx[h]]
                    sn[h] = sin_t[idx[h]]
                    idx[h] += hm[h]
                    if idx[h] >= N:
                        idx[h] -= N
                for d in range(n_dft):
                    l = dl[d]
                    s = ds[d]
                    x1 = S[0, l]
                    for h in range(nh):
                        re[s, h] += x1 * cs[h]
                        im[s, h] -= x1 * sn[h]
                    for c in range(4):
                        ymax[s, c] = max(ymax[s, c], abs(S[c, l]))
            j = 2 * k
            Fa, Fm, Fb = Fh[j], Fh[j + 1], Fh[(j + 2) % two_n]
            # With or without an absorber as a constant of each copy of the loop: a flag
            # read in the loop costs a third more per lane-step.
            if has_abs:
                _step_lanes(nv, S, Q, stroke, ke_max, flag, Fa, Fm, Fb, dt, m1, c1, k1,
                            xmax, True)
            else:
                _step_lanes(nv, S, Q, stroke, ke_max, flag, Fa, Fm, Fb, dt, m1, c1, k1,
                            xmax, False)
        # -- the end of the period, for every row still running -------------------------
        for s in range(lanes):
            l = main[s]
            if l == _FREE:
                continue
            code = -1
            wd = w_linear
            t = twin[s]
            if flag[l] or ke_max[l] > thr[l]:
                # A twin's or a finished row's flag and maximum are never read.
                code, ke, st = _replay(l, S0, stroke0, ke_max0, in_window[s] != 0, Fh, N, dt,
                                       m1, c1, k1, Q, has_abs, ke_lim[s], xmax)
                work[3] += N
                if code != 0:
                    wd = 0.0
                    if code == UNDER_RESOLVED:
                        wd = math.sqrt(ke * (1.0 / m1 + 1.0 / Q[0, l]) + k1 / m1) * dt
                    _finish(s, code, wd, st, row, window, residual, change, growth, status,
                            windows, stroke_out, wdt_out, residual_out, change_out, growth_out)
                    slot_of[l] = _FREE
                    if t >= 0:
                        slot_of[t] = _FREE
                    main[s] = twin[s] = _FREE
                    continue
                code = -1
            if t >= 0:
                sep = max(abs(S[0, l] - S[0, t]), abs(S[2, l] - S[2, t])) / delta
                if sep > growth[s]:
                    growth[s] = sep
                if sep > growth_limit and stop_sensitive:
                    code = SENSITIVE
                elif sep > growth_limit or sep < MERGED:
                    # Either verdict on the transient is final: chaotic, or merged for good.
                    slot_of[t] = _FREE
                    twin[s] = _FREE
            i = row[s]
            q = period[s]
            if code < 0 and dft[s]:
                # The end of an analysis window.
                yb[s, 0], yb[s, 1], yb[s, 2], yb[s, 3] = S[0, l], S[1, l], S[2, l], S[3, l]
                scale = 2.0 / N
                for h in range(nh):
                    re[s, h] *= scale
                    im[s, h] *= scale
                    amps[i, h] = math.hypot(re[s, h], im[s, h])
                residual[s] = return_residual(ya[s], yb[s], ymax[s])
                change_prev[s] = change[s]
                change[s] = window_change(re[s], im[s], prev_re[s], prev_im[s], rtol, atol)
                if window[s] == 0:
                    residual_first[s] = residual[s]
                prev_re[s, :] = re[s]
                prev_im[s, :] = im[s]
                verdict = window_status(window[s], change[s], change_prev[s], residual[s],
                                        residual_first[s], periodic_tol, max_windows)
                if verdict >= 0:
                    if has_abs:
                        wd = math.sqrt(ke_max[l] * (1.0 / m1 + 1.0 / Q[0, l]) + k1 / m1) * dt
                    if wd > OMEGA_DT_LIMIT:
                        code = UNDER_RESOLVED
                    elif verdict == OK and growth[s] > growth_limit:
                        code = SENSITIVE
                    else:
                        code = verdict
            if code >= 0:
                _finish(s, code, wd, stroke[l] if in_window[s] else 0.0, row, window,
                        residual, change, growth, status, windows, stroke_out, wdt_out,
                        residual_out, change_out, growth_out)
                slot_of[l] = _FREE
                t = twin[s]
                if t >= 0:
                    slot_of[t] = _FREE
                main[s] = twin[s] = _FREE
                continue
            period[s] = q + 1
            if _start_period(s, l, q + 1, S, n_settle, M, window, in_window, dft, re, im,
                             ymax, ya):
                stroke[l] = 0.0


@njit(cache=True, parallel=True)
def steady_batch(m1, c1, k1, P, has_abs, Fh, cos_t, sin_t, N, dt, n_settle, M, max_windows,
                 rtol, atol,
                 periodic_tol, delta, growth_limit, stop_sensitive, harm, xmax, n_pools, work):
    """Steady-state x1 amplitudes for a batch of absorbers.

    ``P`` has rows ``(m2, zeta2, a1, a3, a5)``; ``n_settle`` the settling periods per row;
    ``cos_t``, ``sin_t`` the DFT's ``cos(2π k / N)``, ``sin(2π k / N)`` (computed outside,
    correctly rounded: a libm cosine here would follow the CPU).
    The rows are split into ``n_pools`` contiguous blocks (one per thread, say), each run
    by a pool of up to :data:`LANES` lanes (:func:`_steady_pool`); the results do not
    depend on the split. Returns amplitudes (n, n_harm), status (n,), windows (n,),
    stroke (n,), omega*dt (n,), return residual (n,), last window change (n,), twin
    growth (n,). Adds to ``work`` (int64, shape (n_pools, 5), at least as many rows as
    pools) each pool's lane-steps of main runs (the useful ones), of twins, of idle lanes
    padding the vector, of replays of a stopping row's last period, and its periods
    stepped: what the benchmark's floor comparison counts (benchmarks/bench_floor.py).
    """
    n = P.shape[0]
    nh = harm.shape[0]
    n_pools = max(1, min(n_pools, n))
    if work.shape[0] < n_pools or work.shape[1] < 5:
        raise ValueError("work: expected at least n_pools rows of 5 counts")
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
    for g in prange(n_pools):
        lo = g * n // n_pools
        hi = (g + 1) * n // n_pools
        # A row and its twin need two lanes; a small pool needs no more than its rows do.
        lanes = max(2, min(LANES, 2 * (hi - lo)))
        _steady_pool(m1, c1, k1, P, has_abs, Fh, N, dt, n_settle, M, max_windows, rtol, atol,
                     periodic_tol, delta, growth_limit, stop_sensitive, harm, cos_t, sin_t,
                     xmax, lo, hi, lanes, amps, status, windows, stroke, wdt, residual, change,
                     growth, work[g])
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
            x1, v1, x2, v2, ke = rk4_step(x1, v1, x2, v2, Fh[j], Fh[j + 1],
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
