"""The fast steady state against the machine's floor: a bare loop of the same RK4 step.

The floor is what the right-hand side of Eq. (10)–(11) and its RK4 step cost alone: a
minimal numba loop that steps the same candidates side by side in lanes with the kernels'
own :func:`ndva_study._kernels.rk4_step` (so bit for bit the fast path's arithmetic), and
nothing else — no windows, no DFT, no twins, no checks. It is measured on 1 thread in
nanoseconds per lane-step.

The fast path (:func:`ndva_study._kernels.steady_batch` on 1 thread) is measured on a GA's
own workload: every batch that a GA run (the reference scenario, seed 0, population 50 over
50 generations) hands to it, replayed in order, with the kernel's counts of its lane-steps.
A *useful* lane-step is one of a row's own run; twin runs (the sensitivity check of a
nonlinear absorber), idle lanes padding the vector and the replay of a stopping row's last
period are the fast path's overhead. The ratio of the fast path's nanoseconds per useful
lane-step to the floor's per lane-step is the figure the issue sets a target for: within
2x. The floor runs on the same rows (those the fast path found ``OK``, whose states stay
bounded), at each batch's steps per period, in blocks of the kernel's ``LANES`` lanes.

Runs of the two are interleaved and the median of ``repeats`` is taken: the machine is
shared, and a ratio of medians taken side by side is what survives its noise. Both are
timed in wall time and in the calling thread's CPU time (on 1 thread numba runs the work
on the caller); the ratio is taken on CPU time, which other processes' load inflates
least (time spent descheduled does not count).
"""

from __future__ import annotations

import math
import statistics
import time

import numba
import numpy as np
from numba import njit

from ndva_study import _kernels, load_scenario, reference_scenario_path, steady
from ndva_study.design import run_ga
from ndva_study.status import Status

#: The issue's target: the fast path within this factor of the floor per useful lane-step.
FLOOR_FACTOR = 2.0
GA_SEED = 0
#: Periods of the floor loop per block of rows.
FLOOR_PERIODS = 16


@njit(cache=True, error_model="numpy")
def floor_loop(S, Q, Fh, N, dt, m1, c1, k1, n_periods):
    """Step lanes ``S`` (4, n) with absorbers ``Q`` (5, n) through ``n_periods`` rotor periods.

    Nothing but the step of Eq. (10)–(11): ``Q`` holds ``m2, 2 zeta2 sqrt(m2), a1, a3, a5``
    per lane, ``Fh`` the force on the half-step grid (:func:`ndva_study.simulate.force_table`).
    """
    n = S.shape[1]
    two_n = 2 * N
    for _ in range(n_periods):
        for k in range(N):
            j = 2 * k
            Fa, Fm, Fb = Fh[j], Fh[j + 1], Fh[(j + 2) % two_n]
            for l in range(n):
                y1, u1, y2, u2, _ke = _kernels.rk4_step(
                    S[0, l], S[1, l], S[2, l], S[3, l], Fa, Fm, Fb, dt, m1, c1, k1,
                    Q[0, l], Q[1, l], Q[2, l], Q[3, l], Q[4, l], True)
                S[0, l], S[1, l], S[2, l], S[3, l] = y1, u1, y2, u2


def ga_workload(scenario, pop_size: int, n_gen: int) -> list[tuple]:
    """The argument tuples of every compiled steady-state call one GA run makes, in order.

    The calls are taken from :mod:`ndva_study.steady`'s reference to the kernel for the
    length of the run, then the reference is put back.
    """
    calls = []
    kernel = steady.steady_batch

    def recording(*args):
        calls.append(args)
        return kernel(*args)

    steady.steady_batch = recording
    try:
        run_ga(scenario, seed=GA_SEED, pop_size=pop_size, n_gen=n_gen, verbose=False)
    finally:
        steady.steady_batch = kernel
    return calls


def _fast(calls: list[tuple]) -> tuple[float, float, np.ndarray, list[np.ndarray]]:
    """Every call on one pool (1 thread): wall and CPU seconds, summed work counts,
    statuses."""
    work = np.zeros((1, 5), dtype=np.int64)
    statuses = []
    t0, c0 = time.perf_counter(), time.thread_time()
    for args in calls:
        statuses.append(_kernels.steady_batch(*args[:-2], 1, work)[1])
    return time.perf_counter() - t0, time.thread_time() - c0, work[0], statuses


def _floor_blocks(calls: list[tuple], statuses: list[np.ndarray]) -> list[tuple]:
    """The rows the fast path found OK, grouped by steps per period into blocks of lanes."""
    consts: dict[int, tuple] = {}
    rows_by_n: dict[int, list[np.ndarray]] = {}
    for args, st in zip(calls, statuses, strict=True):
        m1, c1, k1, P, Fh, N, dt = args[0], args[1], args[2], args[3], args[5], args[8], args[9]
        consts[N] = (m1, c1, k1, Fh, dt)
        rows_by_n.setdefault(N, []).append(P[st == Status.OK])
    blocks = []
    for N in sorted(consts):
        m1, c1, k1, Fh, dt = consts[N]
        rows = np.vstack(rows_by_n[N])
        for lo in range(0, rows.shape[0], _kernels.LANES):
            R = rows[lo:lo + _kernels.LANES]
            if R.shape[0] < 4:      # too few for one vector: not the floor
                continue
            Q = np.empty((5, R.shape[0]))
            Q[0], Q[1] = R[:, 0], 2.0 * R[:, 1] * np.sqrt(R[:, 0])
            Q[2:] = R[:, 2:].T
            blocks.append((Q, Fh, N, dt, m1, c1, k1))
    return blocks


def _floor(blocks: list[tuple], n_periods: int) -> tuple[float, float, int]:
    """Every block through ``n_periods`` periods: wall and CPU seconds, lane-steps."""
    steps = 0
    t0, c0 = time.perf_counter(), time.thread_time()
    for Q, Fh, N, dt, m1, c1, k1 in blocks:
        floor_loop(np.zeros((4, Q.shape[1])), Q, Fh, N, dt, m1, c1, k1, n_periods)
        steps += Q.shape[1] * N * n_periods
    return time.perf_counter() - t0, time.thread_time() - c0, steps


def run(quick: bool = False) -> dict:
    """Measure the fast path and the floor on one GA's workload; see the module docstring.

    Parameters
    ----------
    quick : bool
        A population of 10 over 3 generations, 1 repeat: a smoke run.

    Returns
    -------
    dict
        ``fast_ns_per_useful_lane_step``, ``fast_ns_per_lane_step`` (every lane stepped),
        ``floor_ns_per_lane_step``, their ratio ``ratio_to_floor`` and whether it meets
        ``target_factor``; the work counts and their shares; the workload's size.
    """
    pop, n_gen, repeats = (10, 3, 1) if quick else (50, 50, 5)
    s = load_scenario(reference_scenario_path())
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        calls = ga_workload(s, pop, n_gen)
        statuses = _fast(calls)[3]                    # warm-up, and the rows for the floor
        blocks = _floor_blocks(calls, statuses)
        _floor(blocks, 1)
        fast_t, fast_c, floor_t, floor_c = [], [], [], []
        floor_steps = 0
        for _ in range(repeats):
            t, c, w, _ = _fast(calls)
            fast_t.append(t)
            fast_c.append(c)
            t, c, floor_steps = _floor(blocks, FLOOR_PERIODS)
            floor_t.append(t)
            floor_c.append(c)
    finally:
        numba.set_num_threads(threads)
    useful, twin, pad, replay, periods = (int(x) for x in w)
    stepped = useful + twin + pad
    fast_s = statistics.median(fast_c)
    floor_ns = 1e9 * statistics.median(floor_c) / floor_steps
    fast_ns = 1e9 * fast_s / useful
    ratio = fast_ns / floor_ns
    wall_ratio = ((statistics.median(fast_t) / useful)
                  / (statistics.median(floor_t) / floor_steps))
    return {"scenario": s.name, "ga_seed": GA_SEED, "ga_pop_size": pop, "ga_n_gen": n_gen,
            "threads": 1, "repeats": repeats, "n_calls": len(calls),
            "n_rows": int(sum(a[3].shape[0] for a in calls)),
            "fast_cpu_s": fast_s, "fast_cpu_s_all": fast_c, "fast_wall_s_all": fast_t,
            "useful_lane_steps": useful, "twin_lane_steps": twin, "pad_lane_steps": pad,
            "replay_lane_steps": replay, "periods": periods,
            "useful_share": useful / stepped, "twin_share": twin / stepped,
            "pad_share": pad / stepped,
            "fast_ns_per_useful_lane_step": fast_ns,
            "fast_ns_per_lane_step": 1e9 * fast_s / stepped,
            "floor_rows": int(sum(b[0].shape[1] for b in blocks)),
            "floor_periods": FLOOR_PERIODS, "floor_lane_steps": floor_steps,
            "floor_ns_per_lane_step": floor_ns, "floor_cpu_s_all": floor_c,
            "floor_wall_s_all": floor_t,
            "ratio_to_floor": ratio, "ratio_to_floor_wall": wall_ratio,
            "target_factor": FLOOR_FACTOR,
            "meets_floor_target": bool(math.isfinite(ratio) and ratio <= FLOOR_FACTOR)}


def report(r: dict) -> str:
    """A readable summary of :func:`run`'s result."""
    return "\n".join([
        f"  workload: GA {r['ga_pop_size']}x{r['ga_n_gen']} (seed {r['ga_seed']}), "
        f"{r['n_calls']} calls, {r['n_rows']} rows, 1 thread, median of {r['repeats']}",
        f"  fast path {r['fast_cpu_s']:.3f} s CPU: {r['fast_ns_per_useful_lane_step']:.2f} ns per "
        f"useful lane-step ({r['fast_ns_per_lane_step']:.2f} per lane stepped; lanes "
        f"{100 * r['useful_share']:.0f} % useful, {100 * r['twin_share']:.0f} % twins, "
        f"{100 * r['pad_share']:.0f} % padding; {r['replay_lane_steps']} replayed)",
        f"  floor (bare RK4 loop, {r['floor_rows']} OK rows x {r['floor_periods']} periods): "
        f"{r['floor_ns_per_lane_step']:.2f} ns per lane-step",
        f"  fast path / floor: {r['ratio_to_floor']:.2f}x on CPU time "
        f"({r['ratio_to_floor_wall']:.2f}x on wall time; target <= {r['target_factor']:g}x: "
        f"{'met' if r['meets_floor_target'] else 'MISSED'})",
    ])
