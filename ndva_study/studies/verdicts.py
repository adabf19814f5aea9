"""The verdict on each of the paper's statements, with the reason."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from ..paper import REPORTED, TABLE1, table1_absorber
from ..scenario import Scenario
from ..spectrum import amplitude_spectrum
from .replication import (
    CalibrationResult,
    _neighbours,
    _records,
    calibrate,
    crossings,
    dva_bpf_attenuation_exact,
    dva_damping_for_attenuation,
    measurement_sensitivity,
    table1_force_scan,
)

__all__ = [
    "VERDICTS",
    "replication_table",
    "verdict_for",
]

VERDICTS = ("reproduced", "partly", "not reproduced", "not checkable")


def verdict_for(paper: float, ours: float, close: float = 2.0, near: float = 10.0) -> str:
    """Verdict on a percentage: within ``close`` points reproduced, within ``near`` partly."""
    if not np.isfinite(ours):
        return "not checkable"
    gap = abs(ours - paper)
    return "reproduced" if gap <= close else "partly" if gap <= near else "not reproduced"


def _row(claim_id: str, claim: str, paper: str, ours: str, verdict: str,
         reason: str) -> dict[str, str]:
    if verdict not in VERDICTS:
        raise ValueError(f"verdict: {verdict!r}; expected one of {VERDICTS}")
    return {"id": claim_id, "claim": claim, "paper": paper, "ours": ours, "verdict": verdict,
            "reason": reason}


def replication_table(scenario: Scenario, ga_X: Sequence[float],
                      ga_relative_X: Sequence[float] | None = None,
                      calibration: CalibrationResult | None = None,
                      ga_spread: Mapping[str, Mapping[str, float]] | None = None,
                      effective: float = 10.0) -> pd.DataFrame:
    """One row per quantitative statement and conclusion of the paper, with our verdict.

    Parameters
    ----------
    scenario : Scenario
        The study's scenario (the reference one for the report).
    ga_X : sequence of 4 floats
        Our GA optimum ``(m2, a1, a3, a5)`` of Eq. (12) with the paper's equal weights.
    ga_relative_X : sequence of 4 floats, optional
        Our GA optimum with relative weights (:func:`ndva_study.design.objective.normalised_weights`);
        the conclusions are then judged for both, "partly" when only one bears them out.
    calibration : CalibrationResult, optional
        From :func:`calibrate`; computed when not given.
    ga_spread : mapping, optional
        ``{"a1": {"min": ..., "max": ...}, ...}`` over GA seeds, quoted in the reasons.
    effective : float
        Attenuation (%) above which an absorber counts as effective at a harmonic.

    Returns
    -------
    pandas.DataFrame
        Columns id, claim, paper, ours, verdict (one of :data:`VERDICTS`), reason.
    """
    from ..design.comparison import compare_designs

    s = scenario
    b = s.bpf_index
    nbrs = _neighbours(s)
    low = [i for i, h in enumerate(s.harmonics) if h <= s.n_blades // 2]
    t1 = table1_absorber(s)
    m2, a1, a3, a5 = (float(v) for v in ga_X)
    designs = {"DVA": [s.m2, s.k2, 0.0, 0.0], "GA": [m2, a1, a3, a5],
               "T1": [t1.m2, t1.a1, t1.a3, t1.a5]}
    if ga_relative_X is not None:
        designs["GArel"] = [float(v) for v in ga_relative_X]
    st = compare_designs(s, designs).attenuation
    gas = [k for k in ("GA", "GArel") if k in designs]
    ga_names = {"GA": "GA NDVA", "GArel": "GA NDVA (relative weights)"}

    def judged(flags: list[bool]) -> str:
        return "reproduced" if all(flags) else "partly" if any(flags) else "not reproduced"

    calibration = calibrate(s) if calibration is None else calibration
    best = calibration.best
    sens = measurement_sensitivity(s)
    rec = sens[sens.record_s.isin([s.t_end]) & (sens.transient == "included")]
    rec_box = rec[rec.window == "boxcar"].iloc[0]
    exact_dva = dva_bpf_attenuation_exact(s)
    scan = table1_force_scan(s)
    ndva_forces = crossings(scan.F_bpf, scan.bpf, REPORTED["ndva_bpf"])
    at_ref = float(st["T1"].iloc[b])
    ndva_verdict = (verdict_for(REPORTED["ndva_bpf"], at_ref)
                    if verdict_for(REPORTED["ndva_bpf"], at_ref) == "reproduced"
                    else "partly" if ndva_forces else "not reproduced")
    zeta_needed = dva_damping_for_attenuation(s)
    spread = ""
    if ga_spread:
        spread = "; over GA seeds " + ", ".join(
            f"{k} {v['min']:.3g}..{v['max']:.3g}" for k, v in ga_spread.items()
            if k in ("m2", "a1", "a3", "a5") and v)
    calib = (f"best calibration (F_BPF {best.F_bpf:g} N, 2BPF ratio {best.r_2bpf:g}, others "
             f"{best.r_other:g}, {best.record_s:g} s, {best.window}) gives "
             f"{best.dva_bpf:.1f} / {best.ndva_bpf:.1f} / {best.ndva_neighbour:.1f} %, "
             f"RMS residual {best.residual:.1f} points, "
             f"{'unique' if calibration.unique else 'not unique'}")
    rows = [
        _row("T1-mu", "Mass ratio m2/m1", "0.055", f"{m2 / s.m1:.3f} (GA)",
             verdict_for(5.5, 100 * m2 / s.m1, 0.2, 1.0),
             "m2 is a GA variable in the paper but Table 1 lists 0.055 for both absorbers; we "
             f"use 0.055 for the DVA and Table 1 NDVA and let our GA choose it{spread}. Eq. (12) "
             "has no mass penalty, so the GA favours heavier absorbers within its bounds."),
        _row("T1-r", "Frequency ratio omega_DVA/omega_n", "0.5",
             f"{s.omega_dva / s.omega_n:.3f}", "not checkable",
             "An input: with the DVA tuned to the BPF it fixes omega_n = 2 BPF, which puts the "
             "primary's resonance on the 8/rev harmonic in our reading."),
        _row("T1-zeta", "Damping ratio (primary and DVA)", "0.005",
             f"{s.zeta1:g} / {s.zeta2:g}", "not checkable", "An input, used as given."),
        _row("T1-a1", "Optimised a1 (NDVA)", "2.21e5 N/m", f"{a1:.3g} N/m",
             verdict_for(0.0, 100 * (a1 / TABLE1['a1'] - 1), 5.0, 25.0),
             "Our m2 is derived from Table 1's a1 (sqrt(a1/m2) = BPF), so Table 1's a1 is tuned "
             f"by construction; our GA's small-amplitude frequency sqrt(a1/m2) is "
             f"{np.sqrt(a1 / m2) / (2 * np.pi * s.BPF):.3f} BPF."),
        _row("T1-a3", "Optimised a3 (NDVA)", "-8.1e9 N/m^3", f"{a3:.3g} N/m^3",
             verdict_for(0.0, 100 * (a3 / TABLE1['a3'] - 1), 10.0, 50.0),
             "The GA optimum depends on the unreported force amplitudes (the stroke sets how "
             "much a3 and a5 matter) and on the GA bounds; compare fitness, not coefficients."),
        _row("T1-a5", "Optimised a5 (NDVA)", "2.45e14 N/m^5", f"{a5:.3g} N/m^5",
             verdict_for(0.0, 100 * (a5 / TABLE1['a5'] - 1), 10.0, 50.0),
             "As for a3."),
        _row("R-dva-bpf", "DVA attenuation at the BPF", "67.1 %",
             f"{exact_dva:.1f} % (steady state, exact FRF); {rec_box.dva_bpf:.1f} % "
             f"(whole {s.t_end:g} s record)",
             verdict_for(REPORTED["dva_bpf"], exact_dva),
             "The steady-state value depends only on Table 1's ratios and damping, not on the "
             f"unreported forces: 67.1 % would need zeta2 = {zeta_needed:.4f} instead of "
             f"{s.zeta2:g}. Whole-record FFTs from rest move it by tens of points with record "
             f"length and window; {calib}."),
        _row("R-ndva-bpf", "NDVA (Table 1) attenuation at the BPF", "55.4 %",
             f"{st['T1'].iloc[b]:.1f} % (steady state, F_BPF = {s.F0[b]:g} N)",
             ndva_verdict,
             "Depends on the force level, which the paper does not give: the Table 1 spring "
             "softens over the stroke the BPF force drives; at vanishing force it is the "
             f"linear DVA ({exact_dva:.1f} %), it peaks at {scan.bpf.max():.1f} % for "
             f"F_BPF = {scan.F_bpf[scan.bpf.idxmax()]:.0f} N and falls beyond. " + (
                 "The paper's 55.4 % is reached in the steady state at F_BPF = " +
                 " and ".join(f"{v:.0f} N" for v in ndva_forces) +
                 " (the DVA's value does not depend on the force)."
                 if ndva_forces else "No force level reaches 55.4 %.")),
        _row("R-ndva-next", "NDVA attenuation at the harmonic next to the BPF", "up to 67 %",
             ", ".join(f"{max(st[k].iloc[i] for i in nbrs):.1f} % ({name})" for k, name in
                       (("T1", "Table 1"), *((g, ga_names[g]) for g in gas))),
             "reproduced" if max(st["T1"].iloc[i] for i in nbrs) >= REPORTED["ndva_neighbour"] - 2
             else "partly" if any(max(st[g].iloc[i] for i in nbrs) >= REPORTED["ndva_neighbour"] - 2
                                  for g in gas) else "not reproduced",
             "The Table 1 NDVA does not notch the BPF's neighbours in the steady state; an NDVA "
             "optimised for it can (relative weights put the absorber's effective frequency "
             "on a neighbour), at the price of the BPF. Whole-record FFT values there are "
             "dominated by leakage of the transient."),
    ]
    r = _records(s, t1, s.t_end)
    peak_ratio = float(np.max(np.abs(r.x_ndva)) / np.max(np.abs(r.x_dva)))
    freq, spec_dva = amplitude_spectrum(r.x_dva[:-1], s.dt)
    _, spec_t1 = amplitude_spectrum(r.x_ndva[:-1], s.dt)
    # Between the BPF's lower neighbour and the BPF, away from both harmonic bins.
    band = (freq > s.f[b - 1] + 0.1 * s.f_rot) & (freq < s.f[b] - 0.1 * s.f_rot)
    ratio_band = spec_t1[band] / spec_dva[band]
    side = float(np.max(ratio_band))
    f_side = float(freq[band][np.argmax(ratio_band)])
    rows += [
        _row("F5", "Fig. 5: no significant reduction of the overall amplitude in the time "
             "history", "yes", f"max|x1| over the {s.t_end:g} s record: Table 1 NDVA / DVA = "
             f"{peak_ratio:.2f}", "reproduced" if abs(peak_ratio - 1.0) < 0.15 else
             "not reproduced",
             "The record's envelope is set by the 8/rev response and the start-up transient, "
             "which neither absorber changes much."),
        _row("F6", "Fig. 6: the NDVA spectrum rises just beside the BPF", "yes",
             f"whole-record FFT between {s.f[b - 1]:.1f} and {s.f[b]:.1f} Hz: Table 1 NDVA up "
             f"to {side:.1f} x the DVA's (at {f_side:.1f} Hz)", "reproduced" if side > 2.0 else
             "not reproduced",
             "The softening spring's own free oscillation, below the BPF, rings through the "
             "record from rest: a transient peak between harmonics, not a harmonic response."),
    ]
    around = [b, *nbrs]
    dva_around = float(np.mean(st["DVA"].iloc[around]))
    dva_eff = [int(h) for h, v in zip(s.harmonics, st["DVA"], strict=True) if v > effective]
    eff = {g: [int(h) for h, v in zip(s.harmonics, st[g], strict=True) if v > effective]
           for g in gas}
    arounds = {g: float(np.mean(st[g].iloc[around])) for g in gas}
    worst = {k: float(st[k].min()) for k in ("DVA", "T1", *gas)}
    rows += [
        _row("C1", "Conclusion 1: the NDVA outperforms the DVA near and around its target",
             "yes", "mean over BPF and neighbours: " + ", ".join(
                 f"{ga_names[g]} {arounds[g]:.1f} %" for g in gas) + f", DVA {dva_around:.1f} %",
             judged([arounds[g] > dva_around + 1.0 for g in gas]),
             "Steady-state attenuation at the BPF and its two neighbours. With the paper's "
             "equal weights the GA spends the absorber on the primary's 8/rev resonance."),
        _row("C2", "Conclusion 2: DVA effective only at its tuned frequency; NDVA over a wider "
             "range", "yes", f"harmonics above {effective:g} %: DVA {dva_eff}, " + ", ".join(
                 f"{ga_names[g]} {eff[g]}" for g in gas),
             judged([len(eff[g]) > len(dva_eff) for g in gas]),
             "With the primary's resonance on 8/rev, the DVA also detunes that resonance, so "
             "it is not effective at its tuned frequency only."),
        _row("C3", "Conclusion 3: neither absorber helps at low frequencies", "yes",
             "largest |attenuation| at harmonics " + ", ".join(
                 str(int(s.harmonics[i])) for i in low) + "/rev: " + ", ".join(
                 f"{n} {max(abs(st[k].iloc[i]) for i in low):.1f} %" for k, n in
                 (("DVA", "DVA"), *((g, ga_names[g]) for g in gas))),
             judged([max(abs(st[k].iloc[i]) for i in low) < effective for k in ("DVA", *gas)]),
             "Far below both the absorber and the primary resonances an absorber of a few "
             "percent of the mass changes the response by a few percent at most."),
        _row("C4", "Conclusion 4: secondary peaks call for careful optimisation", "yes",
             "most amplified harmonic: " + ", ".join(
                 f"{n} {worst[k]:.1f} %" for k, n in
                 (("T1", "Table 1"), *((g, ga_names[g]) for g in gas), ("DVA", "DVA"))),
             judged([worst[g] < -1.0 for g in ("T1", *gas)]),
             "An absorber amplifies the harmonics just above its coupled resonances; the "
             "Pareto front of notebook 06 quantifies the trade-off."),
    ]
    return pd.DataFrame(rows)
