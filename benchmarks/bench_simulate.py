"""The fast batched steady state against the straightforward approach (issue 2, item 8).

For one seeded set of random candidate NDVAs on the reference scenario:

* **straightforward**: per candidate, ``scipy.integrate.solve_ivp`` (RK45, rtol 1e-6,
  atol 1e-9) of Eq. (10)–(11) from rest over the same duration the fast path integrated
  for that candidate (its settle time plus its analysis windows, two when it converged at
  once), sampled on the last window's grid; then the FFT of that last window of whole
  rotor periods (:func:`ndva_study.harmonic_amplitudes`). A Python loop, one candidate at
  a time, over the first candidates the fast path found converged (one it reports "not
  converged" has no periodic steady state to agree on).
* **fast**: :func:`ndva_study.steady_state_batch` on all candidates in one call
  (compiled fixed-step RK4, the DFT of each window's last period, per-harmonic
  convergence and the one-period return test, parallel over the cores), timed after a
  warm-up call so that numba's compilation is excluded; the compile time is measured
  separately in a fresh process with an empty numba cache.

The cost of the steady-state checks is reported as where the fast path's integration
goes: periods of settling, periods of analysis windows, and the share of all periods that
the third window takes, which the contraction estimate asks for beyond the two windows a
bare agreement test needs, on the rows that are steady states (the others were never
accepted and ran to ``max_windows`` before the checks too). The DFT, which costs about
half a step, now covers one period of each window instead of all of it.

Reported: seconds per candidate and per simulated rotor period of each, their ratio per
period (the loop's candidates are steady states, shorter runs than the batch's average
row) and per candidate, the largest relative difference of
any harmonic amplitude between the two over the shared candidates, and the peak memory of
the fast path (tracemalloc, and the growth of the process's peak resident set) for n and
10 n candidates, which stays bounded because no time history is kept.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
import tracemalloc

import numpy as np
from scipy.integrate import solve_ivp

from ndva_study import Absorber, harmonic_amplitudes, load_scenario, paths, reference_scenario_path
from ndva_study._kernels import LANES
from ndva_study.model import equations_of_motion
from ndva_study.simulate import random_candidates
from ndva_study.steady import steady_state_batch

SEED = 20260
RTOL, ATOL = 1e-6, 1e-9
ROOT = paths.ROOT


def straightforward(scenario, row: np.ndarray, n_periods: int) -> tuple[np.ndarray, int]:
    """solve_ivp RK45 from rest over ``n_periods`` rotor periods, FFT of the last window.

    Returns the x1 amplitudes at each f_i and the number of right-hand-side evaluations.
    """
    T = 1.0 / scenario.system.f_rot
    N, M = scenario.settings.steps_per_period, scenario.settings.window_periods
    t_end = n_periods * T
    t_eval = (n_periods - M) * T + np.arange(M * N + 1) * (T / N)
    t_eval[-1] = t_end
    sol = solve_ivp(equations_of_motion(scenario.system, Absorber(*row)), (0.0, t_end), np.zeros(4),
                    method="RK45", rtol=RTOL, atol=ATOL, t_eval=t_eval)
    if not sol.success:
        raise RuntimeError(f"solve_ivp failed for {row.tolist()}: {sol.message}")
    return harmonic_amplitudes(sol.y[0, :-1], T / N, scenario.system.f), int(sol.nfev)


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return time.perf_counter() - t0, out


def _peak_rss_growth(fn) -> int | None:
    """Growth (bytes) of the process's peak resident set while ``fn`` runs (Linux only)."""
    def kb(field: str) -> int:
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith(field):
                    return int(line.split()[1])
        raise OSError(field)

    try:
        with open("/proc/self/clear_refs", "w", encoding="ascii") as fh:
            fh.write("5")  # reset VmHWM to the current resident set
        before = kb("VmRSS:")
    except OSError:
        fn()
        return None
    fn()
    return (kb("VmHWM:") - before) * 1024


def memory(scenario, P: np.ndarray) -> dict:
    """Peak memory of one ``steady_state_batch`` call on the rows P."""
    tracemalloc.start()
    tracemalloc.reset_peak()
    steady_state_batch(scenario, P)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss = _peak_rss_growth(lambda: steady_state_batch(scenario, P))
    return {"n": int(P.shape[0]), "tracemalloc_peak_bytes": int(peak),
            "peak_rss_growth_bytes": rss}


_COLD = """
import json, time
import numpy as np
from ndva_study import load_scenario, reference_scenario_path
from ndva_study.steady import steady_state_batch
s = load_scenario(reference_scenario_path())
P = np.array([[s.ndva.m2, s.ndva.zeta2, s.ndva.a1, s.ndva.a3, s.ndva.a5]])
t0 = time.perf_counter(); steady_state_batch(s, P); t1 = time.perf_counter()
steady_state_batch(s, P); t2 = time.perf_counter()
print(json.dumps({"first_call_s": t1 - t0, "second_call_s": t2 - t1}))
"""


def cold_compile() -> dict:
    """First call of the fast path in a fresh process with an empty numba cache."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache)
        out = subprocess.run([sys.executable, "-c", _COLD], env=env, cwd=ROOT, check=True,
                             capture_output=True, text=True)
    res = json.loads(out.stdout.strip().splitlines()[-1])
    res["compile_s"] = res["first_call_s"] - res["second_call_s"]
    return res


def run(quick: bool = False) -> dict:
    """Time the straightforward loop and the fast batch; see the module docstring.

    Parameters
    ----------
    quick : bool
        2 loop candidates, 32 batched, memory at 16 and 160, no cold compile.

    Returns
    -------
    dict
        ``straightforward_s_per_candidate``, ``fast_s_per_candidate``, ``speedup``,
        ``max_rel_diff`` and the details listed in :func:`report`.
    """
    n_loop, n_fast, n_mem, repeats = (2, 32, 16, 1) if quick else (8, 256, 200, 3)
    s = load_scenario(reference_scenario_path())
    P = random_candidates(s, n_fast, SEED)

    t_first, _ = _timed(lambda: steady_state_batch(s, P[:1]))  # compile or cache load
    fast_times = []
    for _ in range(repeats):
        t, batch = _timed(lambda: steady_state_batch(s, P))
        fast_times.append(t)
    t_fast = statistics.median(fast_times)

    periods = batch.settle_periods + batch.windows * s.settings.window_periods
    # Compare where a steady state exists: a row the fast path reports "not periodic" or
    # "not converged" has no T-periodic response, whose last-window amplitudes no two
    # integrators share.
    shared = np.flatnonzero(batch.converged)[:n_loop]
    loop_times, loop_nfev, diffs = [], [], []
    for i in shared:
        t, (amps, nfev) = _timed(lambda i=i: straightforward(s, P[i], int(periods[i])))
        loop_times.append(t)
        loop_nfev.append(nfev)
        diffs.append(np.max(np.abs(amps - batch.amplitudes[i]) / batch.amplitudes[i]))
    t_loop = float(np.mean(loop_times))
    t_loop_per_period = float(np.sum(loop_times)) / float(np.sum(periods[shared]))

    mem_n = memory(s, P[:n_mem] if n_mem <= n_fast else random_candidates(s, n_mem, SEED))
    mem_10n = memory(s, random_candidates(s, 10 * n_mem, SEED))
    steps = int(np.mean(periods)) * s.settings.steps_per_period

    out = {
        "scenario": s.name,
        "seed": SEED,
        "straightforward": (f"solve_ivp RK45 rtol={RTOL:g} atol={ATOL:g} from rest over the "
                            "fast path's duration (settle + its windows), loop over candidates, "
                            "then harmonic_amplitudes (FFT) of the last window"),
        "fast": ("steady_state_batch on all candidates in one call (numba RK4, "
                 f"{s.settings.steps_per_period} steps/period, DFT of each window's last period, "
                 "per-harmonic convergence and one-period return test), after a warm-up call"),
        "n_straightforward": int(shared.size),
        "straightforward_rows": shared.tolist(),
        "n_fast": n_fast,
        "lanes": LANES,
        "straightforward_rtol": RTOL,
        "straightforward_atol": ATOL,
        "straightforward_s_per_candidate": t_loop,
        "straightforward_s_each": loop_times,
        "straightforward_nfev_mean": float(np.mean(loop_nfev)),
        "fast_s_per_candidate": t_fast / n_fast,
        "fast_batch_s": t_fast,
        "fast_repeats_s": fast_times,
        # Like for like: the loop's candidates are steady states, which settle and converge
        # sooner than the batch's average row (that includes rows run to max_windows), so
        # the ratio is taken per simulated rotor period; the raw per-candidate ratio is kept.
        "straightforward_s_per_period": t_loop_per_period,
        "fast_s_per_period": t_fast / float(np.sum(periods)),
        "speedup": t_loop_per_period / (t_fast / float(np.sum(periods))),
        "speedup_per_candidate": t_loop / (t_fast / n_fast),
        "straightforward_periods_mean": float(np.mean(periods[shared])),
        "fast_periods_mean": float(np.mean(periods)),
        "max_rel_diff": float(np.max(diffs)),
        "rel_diff_each": [float(d) for d in diffs],
        "simulated_s_mean": float(np.mean(periods)) / s.system.f_rot,
        "settle_periods_mean": float(np.mean(batch.settle_periods)),
        "window_periods_mean": float(np.mean(batch.windows * s.settings.window_periods)),
        "windows_mean": float(np.mean(batch.windows)),
        "check_share_of_periods": float(np.sum(batch.converged) * s.settings.window_periods
                                        / np.sum(periods)),
        "status_counts": {str(k): int(v) for k, v in
                          zip(*np.unique(batch.status, return_counts=True), strict=True)},
        "first_call_in_process_s": t_first,
        "memory": {"n": mem_n, "10n": mem_10n,
                   "time_history_bytes_at_10n": 10 * n_mem * steps * 2 * 8,
                   "ratio_tracemalloc_10n_over_n": (mem_10n["tracemalloc_peak_bytes"]
                                                    / max(mem_n["tracemalloc_peak_bytes"], 1)),
                   "tracemalloc_bytes_per_extra_candidate": (
                       (mem_10n["tracemalloc_peak_bytes"] - mem_n["tracemalloc_peak_bytes"])
                       / (9 * n_mem))},
        "targets": {"speedup_min": 1000.0, "max_rel_diff": 1e-3},
    }
    out["meets_speed_target"] = bool(out["speedup"] >= 1000.0)
    out["meets_accuracy_target"] = bool(out["max_rel_diff"] < 1e-3)
    out["meets_target"] = out["meets_speed_target"] and out["meets_accuracy_target"]
    out["cold_compile"] = None if quick else cold_compile()
    return out


def report(r: dict) -> str:
    """A readable summary of :func:`run`'s result."""
    m = r["memory"]

    def mb(x):
        return "n/a" if x is None else f"{x / 2**20:.2f} MB"

    cold = r.get("cold_compile")
    lines = [
        f"  straightforward: {r['straightforward']}",
        f"  fast:            {r['fast']}",
        f"  candidates: {r['n_fast']} in the batch (seed {r['seed']}), status counts "
        f"{r['status_counts']} (0 ok, 1 not converged, 5 not periodic, 6 sensitive); the loop "
        f"runs the first "
        f"{r['n_straightforward']} converged ones; mean simulated duration "
        f"{r['simulated_s_mean']:.1f} s",
        f"  where the fast path integrates: {r['settle_periods_mean']:.0f} periods of settling "
        f"and {r['window_periods_mean']:.0f} of analysis windows per candidate (mean "
        f"{r['windows_mean']:.2f} windows); the third window of the steady states, which "
        f"the contraction test adds (the checks' cost): {100 * r['check_share_of_periods']:.1f}"
        " % of all periods",
        f"  straightforward: {r['straightforward_s_per_candidate']:.3g} s per candidate "
        f"({r['straightforward_nfev_mean']:.0f} rhs evaluations)",
        f"  fast batched:    {1e3 * r['fast_s_per_candidate']:.3g} ms per candidate "
        f"(batch of {r['n_fast']}: {r['fast_batch_s']:.3g} s, median of "
        f"{len(r['fast_repeats_s'])})",
        f"  per simulated rotor period: {1e3 * r['straightforward_s_per_period']:.3g} ms "
        f"against {1e6 * r['fast_s_per_period']:.3g} us (the loop's steady states take "
        f"{r['straightforward_periods_mean']:.0f} periods, the batch's rows "
        f"{r['fast_periods_mean']:.0f} on average)",
        f"  SPEED-UP: {r['speedup']:.0f}x per simulated period (target >= 1000x) -> "
        f"{'MEETS' if r['meets_speed_target'] else 'MISSES'} the target; "
        f"{r['speedup_per_candidate']:.0f}x per candidate",
        f"  largest relative amplitude difference: {r['max_rel_diff']:.2e} "
        f"(target < 1e-3) -> {'MEETS' if r['meets_accuracy_target'] else 'MISSES'} the target",
        f"  first call in this process (numba cache load, if not yet loaded): "
        f"{r['first_call_in_process_s']:.2f} s"
        + ("" if not cold else
           f"; cold compile (empty cache, fresh process): {cold['compile_s']:.1f} s"),
        f"  peak memory (tracemalloc) for n = {m['n']['n']}: "
        f"{mb(m['n']['tracemalloc_peak_bytes'])}, for 10n = {m['10n']['n']}: "
        f"{mb(m['10n']['tracemalloc_peak_bytes'])} "
        f"(x{m['ratio_tracemalloc_10n_over_n']:.1f}, "
        f"{m['tracemalloc_bytes_per_extra_candidate']:.0f} B per extra candidate); peak RSS growth "
        f"{mb(m['n']['peak_rss_growth_bytes'])} / {mb(m['10n']['peak_rss_growth_bytes'])}; "
        f"storing the time histories of 10n would take {mb(m['time_history_bytes_at_10n'])}",
    ]
    return "\n".join(lines)
