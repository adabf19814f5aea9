"""Shooting for the periodic steady state against time integration through the transient.

``run(quick)`` times, on the reference scenario's Table 1 NDVA (and the DVA):

* ``steady_state(..., method="fast")``: compiled RK4 from rest through the settling
  transient (tens of seconds simulated) and at least two analysis windows;
* ``solve_periodic`` from rest (the same transient integrated once, then Newton), from the
  linearised response (no transient at all), and warm-started from a neighbouring rotor
  speed (one step of a continuation);
* harmonic balance (AFT, H = 33, no time stepping) from the linearised response;
* a whole up-and-down rotor-speed sweep, against one ``steady_state`` per sweep point,
  and a pseudo-arclength trace of the branch through its folds;

and reports the agreement of the amplitudes (largest relative difference over the 11
harmonics). Timings are medians of repeats on a shared machine: read them as ratios.
"""

from __future__ import annotations

import json
import time

import numpy as np

from ndva_study import linear_amplitudes, load_scenario, reference_scenario_path, steady_state
from ndva_study.periodic import (
    arclength_branch,
    natural_continuation,
    solve_harmonic_balance,
    solve_periodic,
)


def _median_time(fn, repeats: int) -> tuple[float, object]:
    out = fn()  # warm-up: numba compilation and caches
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times)), out


def run(quick: bool = False) -> dict:
    """Time the periodic solver against time integration; see the module docstring.

    Parameters
    ----------
    quick : bool
        Fewer repeats and a coarser sweep (for CI).

    Returns
    -------
    dict
        Seconds per call (``*_s``), speed-ups over ``steady_state`` (``speedup_*``) and
        largest relative amplitude differences (``*_rel_diff``).
    """
    repeats = 3 if quick else 10
    s = load_scenario(reference_scenario_path())
    out: dict = {"scenario": s.name, "steps_per_period": s.settings.steps_per_period,
                 "repeats": repeats}

    t_ss, ss = _median_time(lambda: steady_state(s, "nonlinear", method="fast"), repeats)
    t_rest, p_rest = _median_time(lambda: solve_periodic(s, "nonlinear", guess="rest"),
                                  repeats)
    t_lin, p_lin = _median_time(lambda: solve_periodic(s, "nonlinear", guess="linear"),
                                repeats)
    near = solve_periodic(s.with_rotor_speed(0.995), "nonlinear", guess="rest")
    t_warm, p_warm = _median_time(lambda: solve_periodic(s, "nonlinear", near.y0), repeats)
    out.update({
        "steady_state_s": t_ss,
        "steady_state_simulated_s": (ss.t_settle
                                     + ss.windows * s.settings.window_periods / s.system.f_rot),
        "periodic_from_rest_s": t_rest,
        "periodic_from_linear_s": t_lin,
        "periodic_warm_start_s": t_warm,
        "speedup_from_rest": t_ss / t_rest,
        "speedup_from_linear": t_ss / t_lin,
        "speedup_warm_start": t_ss / t_warm,
        "newton_iterations_from_linear": p_lin.iterations,
        "newton_iterations_warm_start": p_warm.iterations,
        "ndva_rel_diff": float(np.max(np.abs(p_rest.amplitudes / ss.amplitudes - 1.0))),
        "ndva_from_linear_same_solution": bool(
            np.allclose(p_lin.amplitudes, p_rest.amplitudes, rtol=1e-6)),
    })

    t_hb, hb = _median_time(lambda: solve_harmonic_balance(s, "nonlinear"), max(1, repeats // 3))
    out.update({
        "harmonic_balance_s": t_hb,
        "harmonic_balance_evaluations": hb.iterations,
        "harmonic_balance_vs_shooting_rel_diff": float(
            np.max(np.abs(hb.amplitudes / p_rest.amplitudes - 1.0))),
        "harmonic_balance_vs_steady_state_rel_diff": float(
            np.max(np.abs(hb.amplitudes / ss.amplitudes - 1.0))),
    })

    t_ss_dva, ss_dva = _median_time(lambda: steady_state(s, "linear", method="fast"), repeats)
    t_dva, p_dva = _median_time(lambda: solve_periodic(s, "linear", guess="linear"), repeats)
    exact = linear_amplitudes(s, "linear")
    out.update({
        "dva_steady_state_s": t_ss_dva,
        "dva_periodic_s": t_dva,
        "dva_speedup": t_ss_dva / t_dva,
        "dva_periodic_vs_frf_rel_diff": float(np.max(np.abs(p_dva.amplitudes / exact - 1))),
        "dva_steady_state_vs_frf_rel_diff": float(
            np.max(np.abs(ss_dva.amplitudes / exact - 1))),
    })

    factors = np.round(np.linspace(0.9, 1.1, 21 if quick else 81), 6)
    t0 = time.perf_counter()
    df = natural_continuation(s, "nonlinear", factors, "both")
    t_sweep = time.perf_counter() - t0
    probe = factors[:: max(1, factors.size // 5)]
    t0 = time.perf_counter()
    for f in probe:
        steady_state(s.with_rotor_speed(f), "nonlinear", method="fast")
    t_ss_point = (time.perf_counter() - t0) / probe.size
    out.update({
        "sweep_points": len(df),
        "sweep_s": t_sweep,
        "sweep_per_point_s": t_sweep / len(df),
        "sweep_steady_state_per_point_s": t_ss_point,
        "sweep_speedup": t_ss_point * len(df) / t_sweep,
        "sweep_jumps": int(df["jump"].sum()),
        "sweep_all_converged": bool(df["converged"].all()),
    })
    t0 = time.perf_counter()
    b = arclength_branch(s, "nonlinear", (0.9, 1.1), start_factor=1.0, direction="down")
    out.update({
        "branch_s": time.perf_counter() - t0,
        "branch_points": len(b.points),
        "branch_folds": [round(f, 5) for f in b.folds],
    })
    return out


def report(result: dict) -> str:
    """A short human-readable summary of :func:`run`'s result."""
    r = result
    return "\n".join([
        f"NDVA, {r['scenario']} scenario ({r['steps_per_period']} RK4 steps per period):",
        f"  steady_state (fast, {r['steady_state_simulated_s']:.1f} s simulated): "
        f"{1e3 * r['steady_state_s']:.1f} ms",
        f"  shooting from rest:     {1e3 * r['periodic_from_rest_s']:.1f} ms "
        f"(x{r['speedup_from_rest']:.1f})",
        f"  shooting from linear:   {1e3 * r['periodic_from_linear_s']:.1f} ms "
        f"(x{r['speedup_from_linear']:.1f}, {r['newton_iterations_from_linear']} Newton steps)",
        f"  shooting warm start:    {1e3 * r['periodic_warm_start_s']:.1f} ms "
        f"(x{r['speedup_warm_start']:.1f}, {r['newton_iterations_warm_start']} Newton steps)",
        f"  harmonic balance (AFT): {1e3 * r['harmonic_balance_s']:.1f} ms",
        f"  agreement with steady_state: {r['ndva_rel_diff']:.1e} (shooting), "
        f"{r['harmonic_balance_vs_steady_state_rel_diff']:.1e} (harmonic balance)",
        f"DVA: shooting {1e3 * r['dva_periodic_s']:.1f} ms vs steady_state "
        f"{1e3 * r['dva_steady_state_s']:.1f} ms (x{r['dva_speedup']:.1f}); vs exact FRF "
        f"{r['dva_periodic_vs_frf_rel_diff']:.1e}",
        f"Rotor-speed sweep up and down, {r['sweep_points']} points: "
        f"{1e3 * r['sweep_per_point_s']:.1f} ms per point vs "
        f"{1e3 * r['sweep_steady_state_per_point_s']:.1f} ms per steady_state "
        f"(x{r['sweep_speedup']:.1f}); {r['sweep_jumps']} jump(s)",
        f"Arclength branch 0.9-1.1: {r['branch_points']} points in {r['branch_s']:.2f} s, "
        f"folds at {r['branch_folds']}",
    ])


if __name__ == "__main__":
    res = run(quick=True)
    print(json.dumps(res, indent=2))
    print(report(res))
