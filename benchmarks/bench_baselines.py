"""The fast steady state against the strongest alternatives a scipy user would write.

All on the same candidates (seeded random NDVAs on the reference scenario whose steady
state the fast path finds T-periodic), on one core each, at equal accuracy:

* **truth**: per candidate, ``solve_ivp`` DOP853 at rtol 1e-11 from rest over the fast
  path's duration for that candidate; the x1 amplitudes from the FFT of the last rotor
  period. Every method's accuracy is its largest relative amplitude error against this.
* **fast**: :func:`ndva_study.steady_state_batch` on all candidates in one call, numba
  limited to 1 thread (the 2-thread time is its own line).
* **stacked DOP853**: one ``solve_ivp`` DOP853 call on the stacked system of every
  candidate (a vectorised right-hand side of Eq. (10)–(11), state ``4 n``) from rest over
  the longest of the fast path's durations, the tolerance chosen as the loosest of a
  ladder whose error is no larger than the fast path's.
* **NumPy RK4**: the classic fourth-order Runge–Kutta vectorised over the candidates, at
  the fast path's step (``T / steps_per_period``), over the longest duration.
* **per-candidate DOP853**: a Python loop of ``solve_ivp`` DOP853 at the stacked run's
  tolerance, each candidate over its own duration (a few candidates: it is slow).

Costs are compared per candidate-period (seconds per candidate per simulated rotor
period), since the baselines integrate every candidate for the longest duration while the
fast path stops each at its own; the ratio of the strongest baseline to the fast path on 1
thread is the headline.
"""

from __future__ import annotations

import math
import statistics
import time

import numba
import numpy as np
from scipy.integrate import solve_ivp

from ndva_study import (
    Absorber,
    harmonic_amplitudes,
    load_scenario,
    reference_scenario_path,
    steady_state_batch,
)
from ndva_study.model import equations_of_motion
from ndva_study.simulate import random_candidates
from ndva_study.status import Status

SEED = 20261
TRUTH_RTOL = 1e-11
RTOL_LADDER = (1e-3, 3e-4, 1e-4, 3e-5, 1e-5, 3e-6, 1e-6)
#: The lead the fast path must keep over the strongest alternative, per core (issue 18).
SPEEDUP_TARGET = 25.0


def _last_period_amplitudes(scenario, x_last: np.ndarray) -> np.ndarray:
    N = x_last.shape[-1]
    return harmonic_amplitudes(x_last, 1.0 / (scenario.system.f_rot * N), scenario.system.f)


def truth(scenario, row: np.ndarray, n_periods: int) -> np.ndarray:
    """x1 amplitudes from DOP853 at rtol 1e-11, from rest over ``n_periods`` periods."""
    T, N = 1.0 / scenario.system.f_rot, scenario.settings.steps_per_period
    t_eval = (n_periods - 1) * T + np.arange(N) * (T / N)
    sol = solve_ivp(equations_of_motion(scenario.system, Absorber(*row)), (0.0, n_periods * T),
                    np.zeros(4), method="DOP853", rtol=TRUTH_RTOL, atol=1e-16, t_eval=t_eval)
    if not sol.success:
        raise RuntimeError(f"DOP853 failed for {row.tolist()}: {sol.message}")
    return _last_period_amplitudes(scenario, sol.y[0])


def stacked_rhs(scenario, P: np.ndarray):
    """Vectorised Eq. (10)–(11) for rows ``P = (m2, zeta2, a1, a3, a5)``: ``y`` is
    ``(x1, v1, x2, v2)`` of every candidate, stacked."""
    m1, k1, c1 = scenario.system.m1, scenario.system.k1, scenario.system.c1
    w, F0 = 2.0 * np.pi * np.asarray(scenario.system.f), np.asarray(scenario.system.F0)
    m2, z, a1, a3, a5 = (P[:, j] for j in range(5))
    n = P.shape[0]

    def rhs(t, y):
        x1, v1, x2, v2 = y[:n], y[n:2 * n], y[2 * n:3 * n], y[3 * n:]
        xr, vr = x2 - x1, v2 - v1
        xr2 = xr * xr
        Fs = xr * (a1 + xr2 * (a3 + a5 * xr2))
        ke = a1 + xr2 * (3.0 * a3 + 5.0 * a5 * xr2)
        Fd = 2.0 * z * np.sqrt(m2 * ke) * vr
        F = float(np.sum(F0 * np.cos(w * t)))
        return np.concatenate([v1, (F - c1 * v1 - k1 * x1 + Fd + Fs) / m1, v2, -(Fd + Fs) / m2])

    return rhs


def stacked_dop853(scenario, P: np.ndarray, n_periods: int, rtol: float) -> np.ndarray:
    """Amplitudes (n, n_harmonics) of every row from one stacked DOP853 run."""
    T, N = 1.0 / scenario.system.f_rot, scenario.settings.steps_per_period
    t_eval = (n_periods - 1) * T + np.arange(N) * (T / N)
    n = P.shape[0]
    sol = solve_ivp(stacked_rhs(scenario, P), (0.0, n_periods * T), np.zeros(4 * n),
                    method="DOP853", rtol=rtol, atol=rtol * 1e-6, t_eval=t_eval)
    if not sol.success:
        raise RuntimeError(f"stacked DOP853 failed: {sol.message}")
    return np.array([_last_period_amplitudes(scenario, sol.y[i]) for i in range(n)])


def numpy_rk4(scenario, P: np.ndarray, n_periods: int) -> np.ndarray:
    """Amplitudes (n, n_harmonics): RK4 vectorised over rows, at the fast path's step."""
    T, N = 1.0 / scenario.system.f_rot, scenario.settings.steps_per_period
    h = T / N
    f = stacked_rhs(scenario, P)
    y = np.zeros(4 * P.shape[0])
    n = P.shape[0]
    last = np.empty((n, N))
    total = n_periods * N
    for k in range(total):
        t = k * h
        if k >= total - N:
            last[:, k - (total - N)] = y[:n]
        k1 = f(t, y)
        k2 = f(t + 0.5 * h, y + 0.5 * h * k1)
        k3 = f(t + 0.5 * h, y + 0.5 * h * k2)
        k4 = f(t + h, y + h * k3)
        y = y + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    return np.array([_last_period_amplitudes(scenario, last[i]) for i in range(n)])


def loop_dop853(scenario, row: np.ndarray, n_periods: int, rtol: float) -> np.ndarray:
    """One candidate's amplitudes from its own DOP853 run (the per-candidate loop)."""
    T, N = 1.0 / scenario.system.f_rot, scenario.settings.steps_per_period
    t_eval = (n_periods - 1) * T + np.arange(N) * (T / N)
    sol = solve_ivp(equations_of_motion(scenario.system, Absorber(*row)), (0.0, n_periods * T),
                    np.zeros(4), method="DOP853", rtol=rtol, atol=rtol * 1e-6, t_eval=t_eval)
    return _last_period_amplitudes(scenario, sol.y[0])


def _error(A: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(A - ref) / ref))


def _timed(fn, repeats: int = 1):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def run(quick: bool = False) -> dict:
    """Measure every method on the same candidates; see the module docstring.

    Parameters
    ----------
    quick : bool
        4 candidates, 1 with a truth, 1 in the loop, RK4 on 2: a smoke run.

    Returns
    -------
    dict
        Per method: seconds per candidate-period, error against the truth, threads; the
        ratios against the fast path on 1 thread; ``strongest`` and ``speedup``.
    """
    n_draw, n_keep, n_truth, n_loop = (16, 4, 1, 1) if quick else (160, 64, 12, 4)
    s = load_scenario(reference_scenario_path())
    P = random_candidates(s, n_draw, SEED)
    threads = numba.get_num_threads()
    first = steady_state_batch(s, P)
    keep = np.flatnonzero(first.status == Status.OK)[:n_keep]
    P = P[keep]
    periods = (first.settle_periods + first.windows * s.settings.window_periods)[keep].astype(int)
    n_max = int(periods.max())
    cand_periods = float(periods.sum())

    ref = np.array([truth(s, P[i], int(periods[i])) for i in range(n_truth)])

    numba.set_num_threads(1)
    try:
        t1, fast = _timed(lambda: steady_state_batch(s, P), repeats=3)
    finally:
        numba.set_num_threads(threads)
    t2, _ = _timed(lambda: steady_state_batch(s, P), repeats=3)
    fast_err = _error(fast.amplitudes[:n_truth], ref)
    methods = {
        "fast": {"s_per_candidate_period": t1 / cand_periods, "error": fast_err,
                 "threads": 1, "candidate_periods": cand_periods},
        "fast_2_threads": {"s_per_candidate_period": t2 / cand_periods, "error": fast_err,
                           "threads": threads, "candidate_periods": cand_periods},
    }

    ladder = []
    chosen = None
    for rtol in RTOL_LADDER:
        t, A = _timed(lambda rtol=rtol: stacked_dop853(s, P, n_max, rtol))
        err = _error(A[:n_truth], ref)
        ladder.append({"rtol": rtol, "error": err, "s": t})
        if err <= fast_err:
            chosen = {"rtol": rtol, "error": err, "s": t}
            break
    if chosen is None:  # even the tightest rung is less accurate: keep the tightest
        chosen = ladder[-1]
    base = P.shape[0] * n_max
    methods["stacked_dop853"] = {"s_per_candidate_period": chosen["s"] / base,
                                 "error": chosen["error"], "rtol": chosen["rtol"],
                                 "threads": 1, "candidate_periods": base, "ladder": ladder}

    n_rk4 = min(P.shape[0], 2 if quick else 32)
    t, A = _timed(lambda: numpy_rk4(s, P[:n_rk4], n_max))
    methods["numpy_rk4"] = {"s_per_candidate_period": t / (n_rk4 * n_max),
                            "error": _error(A[:n_truth], ref), "threads": 1,
                            "candidate_periods": n_rk4 * n_max}

    loop_t, loop_err = [], []
    for i in range(n_loop):
        t, A = _timed(lambda i=i: loop_dop853(s, P[i], int(periods[i]), chosen["rtol"]))
        loop_t.append(t)
        loop_err.append(_error(A[None, :], ref[i:i + 1]) if i < n_truth else math.nan)
    methods["loop_dop853"] = {"s_per_candidate_period": sum(loop_t) / float(periods[:n_loop].sum()),
                              "error": float(np.nanmax(loop_err)), "rtol": chosen["rtol"],
                              "threads": 1, "candidate_periods": float(periods[:n_loop].sum())}

    fast_cost = methods["fast"]["s_per_candidate_period"]
    for m in methods.values():
        m["ratio_to_fast"] = m["s_per_candidate_period"] / fast_cost
    baselines = ("stacked_dop853", "numpy_rk4", "loop_dop853")
    strongest = min(baselines, key=lambda k: methods[k]["s_per_candidate_period"])
    return {"scenario": s.name, "seed": SEED, "n_candidates": int(P.shape[0]),
            "n_truth": n_truth, "truth": f"solve_ivp DOP853 rtol {TRUTH_RTOL:g}, per candidate",
            "steps_per_period": s.settings.steps_per_period, "longest_periods": n_max,
            "methods": methods, "strongest": strongest,
            "speedup": methods[strongest]["ratio_to_fast"], "target": SPEEDUP_TARGET,
            "meets_target": bool(methods[strongest]["ratio_to_fast"] >= SPEEDUP_TARGET),
            "two_thread_scaling": (methods["fast"]["s_per_candidate_period"]
                                   / methods["fast_2_threads"]["s_per_candidate_period"])}


def report(r: dict) -> str:
    """A readable summary of :func:`run`'s result."""
    lines = [f"  {r['n_candidates']} T-periodic candidates (seed {r['seed']}), truth: "
             f"{r['truth']} on {r['n_truth']}; baselines run {r['longest_periods']} periods"]
    for name, m in r["methods"].items():
        extra = f", rtol {m['rtol']:g}" if "rtol" in m else ""
        lines.append(f"  {name:16s} {1e6 * m['s_per_candidate_period']:9.2f} us per "
                     f"candidate-period, error {m['error']:.1e}, {m['threads']} thread(s){extra}"
                     f" -> {m['ratio_to_fast']:.1f}x the fast path")
    lines.append(f"  SPEED-UP against the strongest ({r['strongest']}), 1 thread each: "
                 f"{r['speedup']:.1f}x; 2-thread scaling of the fast path "
                 f"{r['two_thread_scaling']:.2f}x")
    return "\n".join(lines)
