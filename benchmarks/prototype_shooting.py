"""PROTOTYPE: the steady state by Newton shooting after a partial settle (issue 18, item 2).

Not wired into the study: nothing in ``ndva_study`` calls it. :class:`Prototype` has the
arguments and outputs of ``ndva_study._kernels.steady_batch``, so a benchmark can patch it
in as ``ndva_study.steady.steady_batch`` (fall-backs go to the real kernel).

The route, per candidate row:

1. from rest, a partial settle of ``fraction`` of the from-rest settling periods (the
   scenarios settle 8 time constants: fractions 0.25, 0.375, 0.5 are 2, 3, 4 of them), in
   lanes stepped side by side as the fast path steps them, each nonlinear row with its
   twin (the chaotic-transient check) and the fast path's sticky failure flag;
2. Newton on the one-period RK4 map ``y(T; y0) = y0``, then a Floquet check (every
   multiplier inside the unit circle) and the resolution check (omega dt <= 0.35 on the
   orbit); amplitudes from the DFT of the final period (as the kernels take it).
   Two variants: ``"newton"`` (:func:`shooting_rows`) — scalar rows in a ``prange``, the
   exact variational equations of ``ndva_study.periodic._kernels.shoot``;
   ``"chord"`` (:func:`chord_rows`) — all in lanes: the monodromy matrix by finite
   differences (the state and four perturbed copies stepped together for one period),
   retaken while the scaled return residual exceeds :data:`FD_REFRESH`, then chord
   steps of one plain period each;
3. fall-back rule: a row goes to the from-rest kernel when the partial settle raised the
   failure flag (k_eff past the resolution limit, k_eff <= 0, divergence), Newton did not
   reduce the residual or did not reach :data:`CHORD_TOL` in :data:`CHORD_MAX_ITER`
   steps, the orbit is unstable, or under-resolved. A twin that separates during the
   partial settle gives ``SENSITIVE`` at once when the caller stops at sensitivity (the
   GA does), the from-rest verdict at that same period boundary.

Findings (``NUMBA_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE python -m
benchmarks.prototype_shooting --dop853 5 --ga-fraction 0.25 --repeats 3 --out ...``,
chord variant, 25 Dec 2026 at commit c01fd6d with another helper's uncommitted
``_kernels.py`` edits in the tree, on the shared 2-core machine, load 4.5–8):

* Saved designs (the 4 GA bests and the 15 readings' 14 designs each; 245 kernel rows, 31
  of them the 1024-step reruns of rows under-resolved at 512), fraction 0.25: 169 shot,
  all 169 agree with the from-rest path (at most 1.40 of the window rule's tolerances,
  3.7e-4 relative; median 0.056); 1 sensitive at once (agrees); 75 fall back — 31 flagged
  (from rest: under-resolved), 31 Newton failed, 13 unstable (from rest: ok). At 0.5: 202
  shot, all agree, 8 Newton failed, 3 unstable, 31 flagged. No other branch, no status
  disagreement.
* A GA 50x50's workload (seed 0, 2 686 rows replayed), fraction 0.25: 1 804 shot, of which
  1 799 agree (at most 0.87 tolerances, 9.3e-5 relative) and 5 disagree in status (shot
  T-periodic and stable, from rest 2 not periodic, 2 not converged, 1 sensitive); 543
  sensitive at once, all agreeing; 339 fall back (224 flagged: under-resolved, 97 flagged:
  sensitive, 18 Newton failed). No row on another branch of the same status.
* DOP853 (rtol 1e-10, started on the RK4 orbit, 24 periods): on 4 of 5 saved designs the
  shot amplitudes are within 1.4e-6 to 6.3e-5 of DOP853, the from-rest ones within 1.2e-5
  to 6.3e-5; the fifth (the wide GA best) falls back (Newton failed).
* Speed, the GA workload replayed on 1 thread, CPU medians of 3, interleaved: from rest
  3.60 s; the prototype 1.25 s at fraction 0.25 (2.9x), 1.62 s at 0.375 (2.2x), 1.93 s at
  0.5 (1.9x), fall-backs included (an earlier, more loaded run: 2.53 s against 1.39 s,
  1.8x). Per row on average 14.3 periods of partial settle (twice, with the twin) and 11.8
  lane-periods of shooting (5 per finite-difference matrix).
* GA 50x50 with the prototype patched in, 1 thread, medians of 3: 4.63 s from rest, 2.03 s
  with shooting (2.3x; best fitness 3.55143e-5 against 3.55109e-5, same evaluations).
  Scaled to today's 2.1 s on 2 threads: about 0.9 s, short of the 0.5 s target.
* The ``"newton"`` variant (exact variational equations, scalar rows) is *slower* than the
  from-rest lanes: 0.93x, 0.85x, 0.81x at the three fractions, same counts within a few
  rows: one period of ``periodic._kernels.shoot`` costs 282 ns a step against about 16 ns
  a lane-step of the fast path, so its 2.5–3 shots a row outweigh the settling saved.
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time

import numba
import numpy as np
from numba import njit, prange

from ndva_study import _kernels, steady
from ndva_study.periodic import _kernels as pk
from ndva_study.status import Status

#: Outcome of a prototype row: a T-periodic stable orbit found by shooting, or a row handed
#: to the from-rest path (every other status is the from-rest path's).
SHOT = int(Status.OK)
SENSITIVE = int(Status.SENSITIVE)
FALLBACK = -1
# Why a row fell back (for the counts).
WHY_NONE, WHY_FLAG, WHY_TWIN, WHY_NEWTON, WHY_UNSTABLE, WHY_RESOLUTION, WHY_LINEAR = range(7)
WHY_NAMES = ("shot", "flag in the partial settle", "twin separated", "Newton failed",
             "unstable orbit", "under-resolved", "primary alone")

#: Newton's tolerance on the scaled return residual of the one-period map (-).
NEWTON_TOL = 1e-9
NEWTON_MAX_ITER = 8
#: Lanes of one pre-settle block (rows and twins together).
BLOCK = 64
#: The lane variant's tolerance on the scaled return residual, its iterations and rows per
#: block (the finite-difference period takes five lanes a row).
CHORD_TOL = 1e-8
CHORD_MAX_ITER = 8
CHORD_ROWS = 16


@njit(cache=True)
def _solve4(A, b):
    """``A x = b`` for a 4x4 ``A`` by Gaussian elimination with partial pivoting;
    returns (x, ok)."""
    M = A.copy()
    x = b.copy()
    for c in range(4):
        p = c
        for r in range(c + 1, 4):
            if abs(M[r, c]) > abs(M[p, c]):
                p = r
        if not (abs(M[p, c]) > 0.0):
            return x, False
        if p != c:
            for k in range(4):
                M[c, k], M[p, k] = M[p, k], M[c, k]
            x[c], x[p] = x[p], x[c]
        for r in range(c + 1, 4):
            f = M[r, c] / M[c, c]
            for k in range(c, 4):
                M[r, k] -= f * M[c, k]
            x[r] -= f * x[c]
    for c in range(3, -1, -1):
        s = x[c]
        for k in range(c + 1, 4):
            s -= M[c, k] * x[k]
        x[c] = s / M[c, c]
    return x, True


@njit(cache=True)
def _scaled(r, ymax):
    """The return residual's scaling (as ``_kernels.return_residual``) of a difference r."""
    sx = max(ymax[0], ymax[2], 1e-300)
    sv = max(ymax[1], ymax[3], 1e-300)
    return max(abs(r[0]) / sx, abs(r[2]) / sx, abs(r[1]) / sv, abs(r[3]) / sv)


@njit(cache=True, error_model="numpy")
def _presettle(S, Q, thr, n_per, twin_of, Fh, N, dt, m1, c1, k1, xmax, delta, growth_limit,
               out_S, out_flag, growth):
    """Lanes ``S`` (4, L) from their start through ``n_per[l]`` rotor periods, side by side.

    The lanes step together (the loop over lanes vectorises, as the fast path's pool);
    at the end of lane l's own period count its state and its sticky failure flag (the
    fast path's: k_eff past ``thr``, k_eff <= 0, |x| >= xmax) are saved. ``twin_of[l]``
    is the main lane of a twin lane (-1 for a main lane); a twin's largest separation at
    period boundaries, in units of ``delta``, up to its count goes to ``growth[main]``.
    """
    L = S.shape[1]
    flag = np.zeros(L, dtype=np.int64)
    done = np.zeros(L, dtype=np.bool_)     # a twin merged or separated: its verdict is final
    pmax = 0
    for l in range(L):
        pmax = max(pmax, n_per[l])
    two_n = 2 * N
    for p in range(pmax):
        for k in range(N):
            j = 2 * k
            Fa, Fm, Fb = Fh[j], Fh[j + 1], Fh[(j + 2) % two_n]
            for l in range(L):
                y1, u1, y2, u2, ke = _kernels.rk4_step(
                    S[0, l], S[1, l], S[2, l], S[3, l], Fa, Fm, Fb, dt, m1, c1, k1,
                    Q[0, l], Q[1, l], Q[2, l], Q[3, l], Q[4, l], True)
                S[0, l], S[1, l], S[2, l], S[3, l] = y1, u1, y2, u2
                flag[l] |= ((ke > thr[l]) | (ke <= 0.0) | (not abs(y1) < xmax)
                            | (not abs(y2) < xmax))
        for l in range(L):
            m = twin_of[l]
            if m >= 0 and p < n_per[l] and not done[l]:
                sep = max(abs(S[0, l] - S[0, m]), abs(S[2, l] - S[2, m])) / delta
                if sep > growth[m]:
                    growth[m] = sep
                done[l] = sep > growth_limit or sep < _kernels.MERGED
            if n_per[l] == p + 1:
                for c in range(4):
                    out_S[c, l] = S[c, l]
                out_flag[l] = flag[l]


@njit(cache=True)
def _newton_row(m1, c1, k1, m2, zeta2, a1, a3, a5, Fh, N, dt, y, harm, cos_t, sin_t, xmax,
                tol, max_iter):
    """Undamped Newton on ``y(T; y0) = y0`` with the variational equations' exact Jacobian.

    Returns (converged, y0, X1 (complex DFT sums), stroke, ke_max, spectral radius of the
    monodromy matrix, shots).
    """
    shots = 0
    res_prev = math.inf
    for _ in range(max_iter + 1):
        yT, Phi, X1, _xr, ymax, stroke, ke_max, ok = pk.shoot(
            m1, c1, k1, m2, zeta2, a1, a3, a5, Fh, N, dt, y, harm, cos_t, sin_t, xmax)
        shots += 1
        if not ok:
            return False, y, X1, stroke, ke_max, math.inf, shots
        res = _scaled(yT - y, ymax)
        if res <= tol:
            lam = np.linalg.eigvals(Phi[:, :4].astype(np.complex128))
            rho = 0.0
            for v in lam:
                rho = max(rho, abs(v))
            return True, y, X1, stroke, ke_max, rho, shots
        if not res < res_prev:
            # Newton that does not reduce the residual has left its basin: no line search
            # here, the row goes to the from-rest path.
            return False, y, X1, stroke, ke_max, math.inf, shots
        res_prev = res
        A = Phi[:, :4].copy()
        for i in range(4):
            A[i, i] -= 1.0
        step, good = _solve4(A, y - yT)
        if not good:
            return False, y, X1, stroke, ke_max, math.inf, shots
        y = y + step
    return False, y, X1, stroke, ke_max, math.inf, shots


@njit(cache=True, parallel=True)
def shooting_rows(m1, c1, k1, P, Fh, cos_t, sin_t, N, dt, n_pre, delta, growth_limit, harm,
                  xmax, use_twin, tol, max_iter):
    """The prototype on rows ``P`` (m2, zeta2, a1, a3, a5) with ``n_pre`` settling periods.

    Blocks of :data:`BLOCK` lanes (rows, and a twin per nonlinear row when ``use_twin``) go
    through the partial settle in lanes (:func:`_presettle`), then each row runs
    :func:`_newton_row` from the state reached. A row is ``SHOT`` when Newton converged to
    an orbit whose Floquet multipliers are all inside the unit circle, whose fastest
    linearised mode is resolved (omega dt <= OMEGA_DT_LIMIT, over the orbit) and whose
    settle raised no failure flag and no separating twin; otherwise ``FALLBACK`` with the
    reason in ``why``. Returns amps (n, nh), status, why, stroke, omega dt, spectral
    radius, shots, growth.
    """
    n = P.shape[0]
    nh = harm.shape[0]
    amps = np.full((n, nh), np.nan)
    status = np.full(n, FALLBACK, dtype=np.int64)
    why = np.zeros(n, dtype=np.int64)
    stroke = np.full(n, np.nan)
    wdt = np.full(n, np.nan)
    rho = np.full(n, np.nan)
    shots = np.zeros(n, dtype=np.int64)
    growth = np.ones(n)
    per = BLOCK // 2 if use_twin else BLOCK
    n_blocks = (n + per - 1) // per
    for b in prange(n_blocks):
        lo = b * per
        hi = min(n, lo + per)
        L = 0
        for i in range(lo, hi):
            paired = use_twin and (P[i, 3] != 0.0 or P[i, 4] != 0.0)
            L += 2 if paired else 1
        S = np.zeros((4, L))
        Q = np.zeros((5, L))
        thr = np.empty(L)
        npl = np.empty(L, dtype=np.int64)
        twin_of = np.full(L, -1, dtype=np.int64)
        lane_of = np.empty(hi - lo, dtype=np.int64)
        g = np.ones(L)
        l = 0
        for i in range(lo, hi):
            m2, zeta2, a1, a3, a5 = P[i, 0], P[i, 1], P[i, 2], P[i, 3], P[i, 4]
            lim = ((_kernels.OMEGA_DT_LIMIT / dt) ** 2 - k1 / m1) / (1.0 / m1 + 1.0 / m2)
            paired = use_twin and (a3 != 0.0 or a5 != 0.0)
            lane_of[i - lo] = l
            for t in range(2 if paired else 1):
                Q[0, l], Q[1, l], Q[2, l] = m2, 2.0 * zeta2 * math.sqrt(m2), a1
                Q[3, l], Q[4, l] = a3, a5
                thr[l] = a1 if lim <= a1 else lim
                npl[l] = max(1, n_pre[i])
                if t == 1:
                    S[2, l] = delta
                    twin_of[l] = lane_of[i - lo]
                l += 1
        out_S = np.zeros((4, L))
        out_flag = np.zeros(L, dtype=np.int64)
        _presettle(S, Q, thr, npl, twin_of, Fh, N, dt, m1, c1, k1, xmax, delta,
                   growth_limit, out_S, out_flag, g)
        for i in range(lo, hi):
            m = lane_of[i - lo]
            growth[i] = g[m]
            if out_flag[m] != 0:
                why[i] = WHY_FLAG
                continue
            if g[m] > growth_limit:
                why[i] = WHY_TWIN
                continue
            m2, zeta2, a1, a3, a5 = P[i, 0], P[i, 1], P[i, 2], P[i, 3], P[i, 4]
            ok, _y, X1, st, ke_max, r, ns = _newton_row(
                m1, c1, k1, m2, zeta2, a1, a3, a5, Fh, N, dt, out_S[:, m].copy(), harm,
                cos_t, sin_t, xmax, tol, max_iter)
            shots[i] = ns
            rho[i] = r
            if not ok:
                why[i] = WHY_NEWTON
                continue
            if not r < 1.0:
                why[i] = WHY_UNSTABLE
                continue
            w = math.sqrt(ke_max * (1.0 / m1 + 1.0 / m2) + k1 / m1) * dt
            wdt[i] = w
            if w > _kernels.OMEGA_DT_LIMIT:
                why[i] = WHY_RESOLUTION
                continue
            for h in range(nh):
                amps[i, h] = 2.0 * abs(X1[h]) / N
            stroke[i] = st
            status[i] = SHOT
    return amps, status, why, stroke, wdt, rho, shots, growth


@njit(cache=True, error_model="numpy")
def _period_lanes(S, Q, Fh, N, dt, m1, c1, k1, n, X1, ymax, ke_max, smax):
    """Lanes ``0:n`` of ``S`` through one rotor period, side by side (vectorised over lanes).

    Saves x1 at the start of every step in ``X1[k, l]`` (for a DFT afterwards, only of the
    rows that need it), the largest ``|x1|, |v1|, |x2|, |v2|`` in ``ymax`` (4, L) and the
    largest k_eff in ``ke_max`` and the largest ``|x2 - x1|`` at the steps' starts (the
    stroke, as the fast path measures it) in ``smax``.
    """
    two_n = 2 * N
    for l in range(n):
        ymax[0, l] = ymax[1, l] = ymax[2, l] = ymax[3, l] = 0.0
        ke_max[l] = Q[2, l]
        smax[l] = 0.0
    for k in range(N):
        j = 2 * k
        Fa, Fm, Fb = Fh[j], Fh[j + 1], Fh[(j + 2) % two_n]
        for l in range(n):
            x1, v1, x2, v2 = S[0, l], S[1, l], S[2, l], S[3, l]
            X1[k, l] = x1
            ymax[0, l] = max(ymax[0, l], abs(x1))
            ymax[1, l] = max(ymax[1, l], abs(v1))
            ymax[2, l] = max(ymax[2, l], abs(x2))
            ymax[3, l] = max(ymax[3, l], abs(v2))
            smax[l] = max(smax[l], abs(x2 - x1))
            y1, u1, y2, u2, ke = _kernels.rk4_step(
                x1, v1, x2, v2, Fa, Fm, Fb, dt, m1, c1, k1,
                Q[0, l], Q[1, l], Q[2, l], Q[3, l], Q[4, l], True)
            S[0, l], S[1, l], S[2, l], S[3, l] = y1, u1, y2, u2
            ke_max[l] = max(ke_max[l], ke)


#: Relative finite-difference step of the lane variant's monodromy matrix (-).
FD_STEP = 1e-6
#: Scaled return residual above which the lane variant retakes the monodromy matrix at
#: its new state (a Newton step on finite differences); below it the chord iteration
#: keeps the last matrix (-).
FD_REFRESH = 1e-4


@njit(cache=True, parallel=True)
def chord_rows(m1, c1, k1, P, Fh, cos_t, sin_t, N, dt, n_pre, delta, growth_limit, harm,
               xmax, stop_sensitive, tol, max_iter, rows_per_block):
    """The lane variant: partial settle, monodromy by finite differences, chord Newton.

    Everything runs in lanes stepped side by side (the fast path's vectorisation): the
    partial settle with the twins (:func:`_presettle`), one period of five lanes per row
    (the state and four perturbed copies, giving ``Φ(T)`` column by column to
    ``O(FD_STEP)``), then the chord iteration ``y ← y + (I - Φ)⁻¹ (y(T; y) - y)`` with
    that ``Φ``, one plain period per iteration, until the scaled return residual is at
    most ``tol``. The Floquet check is on the same ``Φ``. A twin that separates in the
    partial settle gives ``SENSITIVE`` at once when ``stop_sensitive`` (the from-rest
    kernel's verdict there, as it stops at the same period boundary); any failure flag,
    Newton failure, unstable or under-resolved orbit falls back. Same outputs as
    :func:`shooting_rows`.
    """
    n = P.shape[0]
    nh = harm.shape[0]
    amps = np.full((n, nh), np.nan)
    status = np.full(n, FALLBACK, dtype=np.int64)
    why = np.zeros(n, dtype=np.int64)
    stroke = np.full(n, np.nan)
    wdt = np.full(n, np.nan)
    rho = np.full(n, np.nan)
    shots = np.zeros(n, dtype=np.int64)
    growth = np.ones(n)
    per = rows_per_block
    n_blocks = (n + per - 1) // per
    for b in prange(n_blocks):
        lo = b * per
        hi = min(n, lo + per)
        nr = hi - lo
        L = 0
        for i in range(lo, hi):
            L += 2 if (P[i, 3] != 0.0 or P[i, 4] != 0.0) else 1
        S = np.zeros((4, L))
        Q = np.zeros((5, L))
        thr = np.empty(L)
        npl = np.empty(L, dtype=np.int64)
        twin_of = np.full(L, -1, dtype=np.int64)
        lane_of = np.empty(nr, dtype=np.int64)
        g = np.ones(L)
        l = 0
        for i in range(lo, hi):
            m2, zeta2, a1, a3, a5 = P[i, 0], P[i, 1], P[i, 2], P[i, 3], P[i, 4]
            lim = ((_kernels.OMEGA_DT_LIMIT / dt) ** 2 - k1 / m1) / (1.0 / m1 + 1.0 / m2)
            paired = a3 != 0.0 or a5 != 0.0
            lane_of[i - lo] = l
            for t in range(2 if paired else 1):
                Q[0, l], Q[1, l], Q[2, l] = m2, 2.0 * zeta2 * math.sqrt(m2), a1
                Q[3, l], Q[4, l] = a3, a5
                thr[l] = a1 if lim <= a1 else lim
                npl[l] = max(1, n_pre[i])
                if t == 1:
                    S[2, l] = delta
                    twin_of[l] = lane_of[i - lo]
                l += 1
        out_S = np.zeros((4, L))
        out_flag = np.zeros(L, dtype=np.int64)
        _presettle(S, Q, thr, npl, twin_of, Fh, N, dt, m1, c1, k1, xmax, delta,
                   growth_limit, out_S, out_flag, g)
        # The rows left for shooting, and their five lanes each.
        live = np.empty(nr, dtype=np.int64)
        nl = 0
        for i in range(lo, hi):
            m = lane_of[i - lo]
            growth[i] = g[m]
            if out_flag[m] != 0:
                why[i] = WHY_FLAG
            elif g[m] > growth_limit:
                why[i] = WHY_TWIN
                if stop_sensitive:
                    status[i] = SENSITIVE
                    wdt[i] = math.sqrt(k1 / m1) * dt
                    stroke[i] = 0.0
            else:
                live[nl] = i
                nl += 1
        if nl == 0:
            continue
        wn = math.sqrt(k1 / m1)
        S5 = np.zeros((4, 5 * nl))
        Q5 = np.zeros((5, 5 * nl))
        Y0 = np.zeros((4, nl))
        H = np.zeros((4, nl))
        for r in range(nl):
            i = live[r]
            m = lane_of[i - lo]
            # Scaled to the orbit's size, not the state's: at the period boundary (one
            # phase of Eq. (9) for every row) a position may cross zero; with the
            # primary's natural frequency wn, |x| + |v| / wn is of the size of the motion.
            sx = max(abs(out_S[0, m]), abs(out_S[2, m]),
                     (abs(out_S[1, m]) + abs(out_S[3, m])) / wn, 1e-15)
            sv = wn * sx
            for c in range(4):
                Y0[c, r] = out_S[c, m]
            H[0, r] = H[2, r] = FD_STEP * sx
            H[1, r] = H[3, r] = FD_STEP * sv
            for j in range(5):
                ln = 5 * r + j
                for c in range(5):
                    Q5[c, ln] = Q[c, m]
                for c in range(4):
                    S5[c, ln] = Y0[c, r]
                if j > 0:
                    S5[j - 1, ln] += H[j - 1, r]
        X1 = np.empty((N, 5 * nl))
        ymax = np.zeros((4, 5 * nl))
        kem = np.zeros(5 * nl)
        sm = np.zeros(5 * nl)
        _period_lanes(S5, Q5, Fh, N, dt, m1, c1, k1, 5 * nl, X1, ymax, kem, sm)
        Phi = np.zeros((nl, 4, 4))
        YT = np.zeros((4, nl))
        res = np.full(nl, math.inf)
        res_prev = np.full(nl, math.inf)
        for r in range(nl):
            for c in range(4):
                YT[c, r] = S5[c, 5 * r]
            for j in range(4):
                for c in range(4):
                    Phi[r, c, j] = (S5[c, 5 * r + j + 1] - YT[c, r]) / H[j, r]
        # The chord iteration on the main lanes; row r's lane is r in the compact arrays.
        Qc = np.zeros((5, nl))
        Xc = np.empty((N, nl))
        ymc = np.zeros((4, nl))
        kec = np.zeros(nl)
        smc = np.zeros(nl)
        idx = np.empty(nl, dtype=np.int64)     # the rows still iterating
        for r in range(nl):
            for c in range(5):
                Qc[c, r] = Q5[c, 5 * r]
            for k in range(N):
                Xc[k, r] = X1[k, 5 * r]
            for c in range(4):
                ymc[c, r] = ymax[c, 5 * r]
            kec[r] = kem[5 * r]
            smc[r] = sm[5 * r]
        done = np.zeros(nl, dtype=np.int64)    # 1 converged, 2 failed
        for r in range(nl):
            shots[live[r]] = 5     # lane-periods: the state and four perturbed copies
        need_fd = np.zeros(nl, dtype=np.int64)
        for it in range(max_iter + 1):
            ni = 0
            for r in range(nl):
                if done[r] != 0:
                    continue
                d = YT[:, r] - Y0[:, r]
                res[r] = _scaled(d, ymc[:, r])
                if res[r] <= tol:
                    done[r] = 1
                    i = live[r]
                    for h in range(nh):
                        re = 0.0
                        im = 0.0
                        for k in range(N):
                            e = (harm[h] * k) % N
                            re += Xc[k, r] * cos_t[e]
                            im -= Xc[k, r] * sin_t[e]
                        amps[i, h] = 2.0 * math.hypot(re, im) / N
                    continue
                if not (res[r] < res_prev[r]) or it == max_iter:
                    done[r] = 2
                    continue
                res_prev[r] = res[r]
                A = Phi[r].copy()
                for c in range(4):
                    A[c, c] -= 1.0
                step, good = _solve4(A, Y0[:, r] - YT[:, r])
                if not good:
                    done[r] = 2
                    continue
                for c in range(4):
                    Y0[c, r] += step[c]
                # Far from the orbit the monodromy matrix of the partial settle's state is
                # not the orbit's: take it again (finite differences, four more lanes) at
                # the new state, until the residual is small enough for the chord to
                # converge fast and for the Floquet check to hold on the orbit's matrix.
                need_fd[r] = 1 if res[r] > FD_REFRESH else 0
                idx[ni] = r
                ni += 1
            if ni == 0:
                break
            # One plain period of the rows still iterating, packed into lanes: one a row,
            # or five (the state and its perturbed copies) where the matrix is retaken.
            nlanes = 0
            for q in range(ni):
                nlanes += 5 if need_fd[idx[q]] else 1
            Sp = np.empty((4, nlanes))
            Qp = np.empty((5, nlanes))
            first = np.empty(ni, dtype=np.int64)
            ln = 0
            for q in range(ni):
                r = idx[q]
                first[q] = ln
                for j in range(5 if need_fd[r] else 1):
                    for c in range(4):
                        Sp[c, ln] = Y0[c, r]
                    if j > 0:
                        sx = max(abs(Y0[0, r]), abs(Y0[2, r]),
                                 (abs(Y0[1, r]) + abs(Y0[3, r])) / wn, 1e-15)
                        H[0, r] = H[2, r] = FD_STEP * sx
                        H[1, r] = H[3, r] = FD_STEP * wn * sx
                        Sp[j - 1, ln] += H[j - 1, r]
                    for c in range(5):
                        Qp[c, ln] = Qc[c, r]
                    ln += 1
            Xp = np.empty((N, nlanes))
            ymp = np.zeros((4, nlanes))
            kep = np.zeros(nlanes)
            smp = np.zeros(nlanes)
            _period_lanes(Sp, Qp, Fh, N, dt, m1, c1, k1, nlanes, Xp, ymp, kep, smp)
            for q in range(ni):
                r = idx[q]
                f0 = first[q]
                shots[live[r]] += 5 if need_fd[r] else 1
                for c in range(4):
                    YT[c, r] = Sp[c, f0]
                    ymc[c, r] = ymp[c, f0]
                if need_fd[r]:
                    for j in range(4):
                        for c in range(4):
                            Phi[r, c, j] = (Sp[c, f0 + j + 1] - Sp[c, f0]) / H[j, r]
                for k in range(N):
                    Xc[k, r] = Xp[k, f0]
                kec[r] = kep[f0]
                smc[r] = smp[f0]
        for r in range(nl):
            i = live[r]
            if done[r] != 1:
                why[i] = WHY_NEWTON
                amps[i, :] = np.nan
                continue
            lam = np.linalg.eigvals(Phi[r].astype(np.complex128))
            rr = 0.0
            for v in lam:
                rr = max(rr, abs(v))
            rho[i] = rr
            if not rr < 1.0:
                why[i] = WHY_UNSTABLE
                amps[i, :] = np.nan
                continue
            m2 = Qc[0, r]
            w = math.sqrt(kec[r] * (1.0 / m1 + 1.0 / m2) + k1 / m1) * dt
            wdt[i] = w
            if w > _kernels.OMEGA_DT_LIMIT:
                why[i] = WHY_RESOLUTION
                amps[i, :] = np.nan
                continue
            status[i] = SHOT
            stroke[i] = smc[r]
    return amps, status, why, stroke, wdt, rho, shots, growth


def pre_periods(n_settle: np.ndarray, fraction: float) -> np.ndarray:
    """Periods of the partial settle: ``fraction`` of the from-rest settling, at least 1."""
    return np.maximum(1, np.ceil(fraction * n_settle)).astype(np.int64)


class Prototype:
    """A drop-in for ``ndva_study.steady.steady_batch`` (same arguments, same outputs):
    shooting first, the from-rest kernel for every row that falls back.

    ``fraction`` of the settling periods is integrated before Newton (8 time constants in
    the scenarios, so 0.25 is 2 of them); ``use_twin`` runs the twin through the partial
    settle. ``counts`` accumulates why rows fell back; ``shots`` the Newton shots.
    """

    def __init__(self, fraction: float = 0.375, use_twin: bool = True,
                 kernel=_kernels.steady_batch, variant: str = "chord") -> None:
        self.variant = variant
        self.fraction = fraction
        self.use_twin = use_twin
        self.kernel = kernel
        self.why = np.zeros(len(WHY_NAMES), dtype=np.int64)
        self.shots = 0
        self.pre = 0
        self.rows = 0

    def __call__(self, m1, c1, k1, P, has_abs, Fh, cos_t, sin_t, N, dt, n_settle, M,
                 max_windows, rtol, atol, periodic_tol, delta, growth_limit, stop_sensitive,
                 harm, xmax, n_pools, work):
        n = P.shape[0]
        self.rows += n
        if not has_abs:
            self.why[WHY_LINEAR] += n
            return self.kernel(m1, c1, k1, P, has_abs, Fh, cos_t, sin_t, N, dt, n_settle, M,
                               max_windows, rtol, atol, periodic_tol, delta, growth_limit,
                               stop_sensitive, harm, xmax, n_pools, work)
        n_pre = pre_periods(n_settle, self.fraction)
        if self.variant == "chord":
            a, s, why, st, w, _, shots, g = chord_rows(
                m1, c1, k1, P, Fh, cos_t, sin_t, N, dt, n_pre, delta, growth_limit, harm,
                xmax, stop_sensitive, CHORD_TOL, CHORD_MAX_ITER, CHORD_ROWS)
        else:
            a, s, why, st, w, _, shots, g = shooting_rows(
                m1, c1, k1, P, Fh, cos_t, sin_t, N, dt, n_pre, delta, growth_limit, harm,
                xmax, self.use_twin, NEWTON_TOL, NEWTON_MAX_ITER)
        self.shots += int(shots.sum())
        self.pre += int(n_pre.sum())
        self.why += np.bincount(why, minlength=len(WHY_NAMES))
        amps = a
        status = s.copy()
        windows = np.zeros(n, dtype=np.int64)
        stroke = st
        wdt = w
        # Shot rows: the return residual is Newton's (below its tolerance), the harmonics
        # do not change; a SENSITIVE verdict of the partial settle stops before any window.
        sens = s == int(Status.SENSITIVE)
        residual = np.where(sens, np.inf, 0.0)
        change = np.where(sens, np.inf, 0.0)
        growth = g
        fb = np.flatnonzero(s == FALLBACK)
        if fb.size:
            out = self.kernel(m1, c1, k1, np.ascontiguousarray(P[fb]), has_abs, Fh, cos_t,
                              sin_t, N, dt, np.ascontiguousarray(n_settle[fb]), M,
                              max_windows, rtol, atol, periodic_tol, delta, growth_limit,
                              stop_sensitive, harm, xmax, n_pools, work)
            for arr, part in zip((amps, status, windows, stroke, wdt, residual, change,
                                  growth), out, strict=True):
                arr[fb] = part
        return amps, status, windows, stroke, wdt, residual, change, growth


# -- validation and measurement --------------------------------------------------------------

def record_calls(fn, *args, **kwargs) -> list[tuple]:
    """The argument tuples of every steady-state kernel call ``fn(*args, **kwargs)`` makes
    (as ``benchmarks.bench_floor.ga_workload`` records a GA's)."""
    calls = []
    kernel = steady.steady_batch

    def recording(*a):
        calls.append(a)
        return kernel(*a)

    steady.steady_batch = recording
    try:
        fn(*args, **kwargs)
    finally:
        steady.steady_batch = kernel
    return calls


def run_variant(args: tuple, fraction: float, variant: str, use_twin: bool = True) -> tuple:
    """:func:`chord_rows` (``variant="chord"``) or :func:`shooting_rows` (``"newton"``) on
    the rows of a ``steady_batch`` argument tuple."""
    (m1, c1, k1, P, _has, Fh, cos_t, sin_t, N, dt, n_settle, _M, _mw, _rt, _at, _pt, delta,
     growth_limit, stop_sensitive, harm, xmax, _np, _w) = args
    n_pre = pre_periods(n_settle, fraction)
    if variant == "chord":
        return chord_rows(m1, c1, k1, P, Fh, cos_t, sin_t, N, dt, n_pre, delta, growth_limit,
                          harm, xmax, stop_sensitive, CHORD_TOL, CHORD_MAX_ITER, CHORD_ROWS)
    return shooting_rows(m1, c1, k1, P, Fh, cos_t, sin_t, N, dt, n_pre, delta, growth_limit,
                         harm, xmax, use_twin, NEWTON_TOL, NEWTON_MAX_ITER)


def tolerance_units(a: np.ndarray, b: np.ndarray, rtol: float, atol: float) -> np.ndarray:
    """Per row, ``max_h |a_h - b_h| / (rtol |b_h| + atol)``: the window rule's unit (-)."""
    return np.max(np.abs(a - b) / (rtol * np.abs(b) + atol), axis=1)


#: A shot row agrees with the from-rest one when both are OK and every harmonic is within
#: this many of the window rule's tolerances (steady_rtol |A| + steady_atol): the from-rest
#: result itself is certified only to about one.
AGREE_UNITS = 3.0


def compare_calls(calls: list[tuple], fraction: float, variant: str,
                  use_twin: bool = True) -> dict:
    """Every recorded call through the from-rest kernel and the prototype (1 pool).

    Returns counts: rows, shot, fallbacks by reason, and of the shot rows those that agree
    (from-rest OK, amplitudes within :data:`AGREE_UNITS`), those where from rest is not OK
    (status disagreements, by from-rest status) and those OK but farther (another branch);
    the largest tolerance units among agreements.
    """
    out = {"rows": 0, "shot": 0, "agree": 0, "sensitive_at_once": 0,
           "sensitive_at_once_agree": 0, "other_branch": 0, "status_differs": {},
           "fallback": {}, "max_units_agree": 0.0, "max_rel_agree": 0.0, "units": []}
    for args in calls:
        if not args[4]:
            continue
        rest = _kernels.steady_batch(*args[:-2], 1, np.zeros((1, 5), dtype=np.int64))
        a, s, why, *_ = run_variant(args, fraction, variant, use_twin)
        out["rows"] += s.size
        sens = s == int(Status.SENSITIVE)
        out["sensitive_at_once"] += int(sens.sum())
        out["sensitive_at_once_agree"] += int((rest[1][sens] == int(Status.SENSITIVE)).sum())
        for w, st in zip(why[s == FALLBACK], rest[1][s == FALLBACK], strict=True):
            key = f"{WHY_NAMES[w]} (from rest: {Status(int(st)).label})"
            out["fallback"][key] = out["fallback"].get(key, 0) + 1
        shot = s == SHOT
        out["shot"] += int(shot.sum())
        ok = shot & (rest[1] == int(Status.OK))
        for st in rest[1][shot & ~ok]:
            lab = Status(int(st)).label
            out["status_differs"][lab] = out["status_differs"].get(lab, 0) + 1
        if ok.any():
            u = tolerance_units(a[ok], rest[0][ok], args[13], args[14])
            rel = np.max(np.abs(a[ok] / rest[0][ok] - 1.0), axis=1)
            good = u <= AGREE_UNITS
            out["agree"] += int(good.sum())
            out["other_branch"] += int((~good).sum())
            out["units"].extend(float(x) for x in u)
            if good.any():
                out["max_units_agree"] = max(out["max_units_agree"], float(u[good].max()))
                out["max_rel_agree"] = max(out["max_rel_agree"], float(rel[good].max()))
    u = out.pop("units")
    out["median_units"] = float(np.median(u)) if u else math.nan
    return out


def saved_designs() -> list[tuple[str, object, np.ndarray]]:
    """(label, scenario, rows P) of every saved design: the GA bests and the readings'."""
    import glob

    from ndva_study.paths import DATA
    from ndva_study.readings import reading_scenario
    from ndva_study.scenario import absorber_for

    out = []
    res = DATA / "results"
    for f in sorted(glob.glob(str(res / "ga_*_best.json"))):
        with open(f) as fh:
            d = json.load(fh)
        s = reading_scenario(d["scenario_name"])
        z = absorber_for(s, "nonlinear").zeta2
        m2, a1, a3, a5 = d["best_X"]
        out.append((f.rsplit("/", 1)[1], s, np.array([[m2, z, a1, a3, a5]])))
    for f in sorted(glob.glob(str(res / "readings" / "*.json"))):
        with open(f) as fh:
            d = json.load(fh)
        s = reading_scenario(d["name"])
        z = absorber_for(s, "nonlinear").zeta2
        P = np.array([[x["m2"], z, x["a1"], x["a3"], x["a5"]] for x in d["designs"]])
        out.append((f"readings/{d['name']}", s, P))
    return out


def validate_saved(fractions, variant: str, use_twin: bool = True) -> dict:
    """:func:`compare_calls` on the calls of every saved design's from-rest steady state
    (``stop_sensitive`` as the optimisers call it: the verdicts, not the amplitudes, of
    the sensitive ones are compared)."""
    calls = []
    for _, s, P in saved_designs():
        calls += record_calls(steady.steady_state_batch, s, P, stop_sensitive=True)
    return {f"{f:g}": compare_calls(calls, f, variant, use_twin) for f in fractions}


def against_dop853(n: int, fraction: float, periods: int = 24) -> list[dict]:
    """A few saved designs: the prototype's and the from-rest amplitudes against
    ``solve_ivp`` DOP853 at rtol 1e-10 (:func:`ndva_study.simulate.solve_reference`).

    DOP853 starts on the periodic orbit of the RK4 map (``solve_periodic`` from rest) and
    runs ``periods`` rotor periods; its last period's amplitudes are the reference (a full
    from-rest DOP853 run at this tolerance took over 10 minutes for four designs on the
    shared machine). Also reported: how much DOP853's amplitudes moved between its first
    and last period, relative (small: the orbit is the true system's attractor too).
    """
    from ndva_study.model import Absorber
    from ndva_study.periodic import solve_periodic
    from ndva_study.simulate import solve_reference

    picked = []
    for label, s, P in saved_designs():
        if label.startswith("ga_") or label == "readings/reference":
            for r in P[:4] if label == "readings/reference" else P:
                picked.append((label, s, r))
    rows = []
    for label, s, r in picked[:n]:
        ab = Absorber(r[0], r[1], r[2], r[3], r[4])
        sol = solve_periodic(s, ab)
        N, T = s.settings.steps_per_period, 1.0 / s.system.f_rot
        t = np.arange(periods * N + 1) * (T / N)
        Y = solve_reference(s, ab, t, sol.y0, "DOP853", 1e-10, 1e-15)
        harm = s.system.harmonics
        first = np.abs(np.fft.rfft(Y[0, :N])[harm]) * (2.0 / N)
        ref = np.abs(np.fft.rfft(Y[0, -N - 1:-1])[harm]) * (2.0 / N)
        calls = record_calls(steady.steady_state_batch, s, r[None, :], stop_sensitive=True)
        # The last call: the step count the from-rest path settled on (it refines a row
        # that is under-resolved at the scenario's).
        rest = _kernels.steady_batch(*calls[-1][:-2], 1, np.zeros((1, 5), dtype=np.int64))
        a, st, why, *_ = run_variant(calls[-1], fraction, "chord")
        rows.append({"design": label, "steps_per_period": int(calls[-1][8]),
                     "rest_status": Status(int(rest[1][0])).label,
                     "shot": bool(st[0] == SHOT), "why": WHY_NAMES[int(why[0])],
                     "dop853_drift": float(np.max(np.abs(first / ref - 1))),
                     "rest_vs_dop853": float(np.max(np.abs(rest[0][0] / ref - 1))),
                     "shot_vs_dop853": float(np.max(np.abs(a[0] / ref - 1))),
                     "shot_vs_rest": float(np.max(np.abs(a[0] / rest[0][0] - 1)))})
    return rows


def _time_replay(calls, proto: Prototype | None) -> float:
    """CPU seconds of the calling thread for every call on 1 pool, from rest or through
    ``proto`` (its fall-backs included)."""
    work = np.zeros((1, 5), dtype=np.int64)
    c0 = time.thread_time()
    for args in calls:
        if proto is None:
            _kernels.steady_batch(*args[:-2], 1, work)
        else:
            proto(*args[:-2], 1, work)
    return time.thread_time() - c0


def measure_workload(calls, fractions, repeats: int, variant: str) -> dict:
    """Interleaved replays of a GA's calls, 1 thread: medians of CPU seconds."""
    protos = {f: Prototype(f, variant=variant) for f in fractions}
    _time_replay(calls[:2], None)
    for p in protos.values():
        _time_replay(calls[:2], p)
    rest, by = [], {f: [] for f in fractions}
    for _ in range(repeats):
        rest.append(_time_replay(calls, None))
        for f in fractions:
            protos[f] = Prototype(f, variant=variant)
            by[f].append(_time_replay(calls, protos[f]))
    n = sum(a[3].shape[0] for a in calls)
    out = {"rows": n, "rest_cpu_s": statistics.median(rest), "rest_all": rest}
    for f in fractions:
        p = protos[f]
        out[f"{f:g}"] = {"cpu_s": statistics.median(by[f]), "all": by[f],
                         "speedup": statistics.median(rest) / statistics.median(by[f]),
                         "fallback": {WHY_NAMES[i]: int(c) for i, c in enumerate(p.why)
                                      if i != WHY_NONE and c},
                         "shots_per_row": p.shots / max(p.rows, 1),
                         "pre_periods_per_row": p.pre / max(p.rows, 1)}
    return out


def ga_wall(scenario, fraction: float, repeats: int, variant: str) -> dict:
    """GA 50x50 (seed 0) with the from-rest kernel and with the prototype patched in as
    ``steady.steady_batch``, interleaved, on the current thread count: medians of wall
    and of process CPU seconds (the CPU time is what a loaded machine inflates least)."""
    from ndva_study.design import run_ga

    kernel = steady.steady_batch
    runs: dict = {"rest": ([], []), "shooting": ([], [])}
    fits, evals = {}, {}
    for _ in range(repeats):
        for name in ("rest", "shooting"):
            if name == "shooting":
                steady.steady_batch = Prototype(fraction, variant=variant)
            try:
                t, c = time.perf_counter(), time.process_time()
                r = run_ga(scenario, seed=0, pop_size=50, n_gen=50, verbose=False)
                runs[name][0].append(time.perf_counter() - t)
                runs[name][1].append(time.process_time() - c)
            finally:
                steady.steady_batch = kernel
            fits[name] = float(r.best_fitness)
            evals[name] = int(r.n_evals)
    out = {"threads": numba.get_num_threads(), "best_fitness": fits, "n_evals": evals}
    for name, (w, c) in runs.items():
        out[f"{name}_wall_s"] = statistics.median(w)
        out[f"{name}_cpu_s"] = statistics.median(c)
        out[f"{name}_wall_all"], out[f"{name}_cpu_all"] = w, c
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--fractions", type=float, nargs="+", default=[0.25, 0.375, 0.5])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--dop853", type=int, default=4)
    ap.add_argument("--skip", nargs="*", default=[])
    ap.add_argument("--out", default="")
    ap.add_argument("--variant", choices=("chord", "newton"), default="chord")
    ap.add_argument("--ga-fraction", type=float, default=0.25)
    a = ap.parse_args(argv)
    from benchmarks.bench_floor import ga_workload
    from ndva_study import load_scenario, reference_scenario_path

    res: dict = {"threads": numba.get_num_threads(), "variant": a.variant,
                 "command": "python -m benchmarks.prototype_shooting " + " ".join(
                     sys.argv[1:] if argv is None else argv)}
    if "saved" not in a.skip:
        res["saved"] = validate_saved(a.fractions, a.variant)
        print(json.dumps(res, indent=1), flush=True)
    if "dop853" not in a.skip:
        res["dop853"] = against_dop853(a.dop853, a.ga_fraction)
        print(json.dumps(res["dop853"], indent=1), flush=True)
    s = load_scenario(reference_scenario_path())
    if "workload" not in a.skip:
        numba.set_num_threads(1)
        calls = ga_workload(s, 50, 50)
        res["ga_workload"] = {f"{f:g}": compare_calls(calls, f, a.variant)
                              for f in a.fractions}
        print(json.dumps(res["ga_workload"], indent=1), flush=True)
        res["timing"] = measure_workload(calls, a.fractions, a.repeats, a.variant)
        print(json.dumps(res["timing"], indent=1), flush=True)
    if "ga" not in a.skip:
        res["ga_wall"] = ga_wall(s, a.ga_fraction, a.repeats, a.variant)
        print(json.dumps(res["ga_wall"], indent=1), flush=True)
    if a.out:
        from ndva_study.io import write_text_atomic
        write_text_atomic(a.out, json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
