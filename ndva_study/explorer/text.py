"""The explorer's result in words: a plain-text table, the page's headline, and why not.

:func:`format_result` is the table a notebook prints, :func:`result_html` the headline
numbers of the live page, and :func:`failure_message` says, in words and never as "nan %",
why a result has no steady state to show.
"""

from __future__ import annotations

import html

from ..status import Status
from .evaluation import ExplorerResult

__all__ = ["failure_message", "format_result", "result_html"]

_FAILURES = {
    Status.DIVERGED: "the response diverged: the motion grew without bound, so there is "
                     "no steady state to show",
    Status.UNDER_RESOLVED: "the fast path cannot follow this response: at the strokes "
                           "reached the absorber's stiffness k_eff (Eq. (8)) makes it "
                           "oscillate faster than the time step resolves, even refined, "
                           "so no steady state was computed",
    Status.NEGATIVE_STIFFNESS: "the absorber's tangent stiffness k_eff (Eq. (8)) reached "
                               "zero during the run, so there is no steady state",
    Status.NOT_CONVERGED: "the response had not settled to a steady state by the end of "
                          "the run (its last windows still differ), so its attenuation "
                          "per harmonic is not defined",
    Status.NOT_PERIODIC: "the response does not repeat every rotor period (subharmonic, "
                         "quasi-periodic or chaotic motion), so its attenuation per "
                         "harmonic is not defined",
    Status.SENSITIVE: "the response repeats every rotor period in this run, but it was "
                      "reached through a chaotic start-up: a slightly different start may "
                      "end elsewhere, so it is not shown as the steady state",
    Status.SETTLING_CAPPED: "the start-up transient may not have died away: the run's "
                            "settling reached its cap and no steady state followed",
    Status.INVALID: "this is not a physical absorber",
}


def failure_message(r: ExplorerResult) -> str:
    """Why ``r`` has no attenuation to show, in words; "" for a periodic steady state.

    Parameters
    ----------
    r : ExplorerResult
        From :func:`ndva_study.explorer.compute`.
    """
    if r.periodic:
        return ""
    return f"No result: {_FAILURES[r.status]} (status: {r.status.label})."


def format_result(r: ExplorerResult) -> str:
    """A plain-text table of the result: per harmonic, then Eq. (12), stroke and status.

    Parameters
    ----------
    r : ExplorerResult
        From :func:`ndva_study.explorer.compute`.
    """
    s, ab = r.scenario, r.absorber
    lines = [f"{r.label}: m2 = {ab.m2:.3f} kg, a1 = {ab.a1:.4g} N/m, a3 = {ab.a3:.4g} N/m^3, "
             f"a5 = {ab.a5:.4g} N/m^5, zeta2 = {ab.zeta2:g}",
             f"reading {s.name!r}: f_rot = {s.system.f_rot:.3f} Hz, BPF = {s.system.BPF:.3f} Hz, "
             f"zeta1 = {s.system.zeta1:g}",
             "harmonic     f (Hz)     F0 (N)   alone (um)    with (um)   attenuation (%)"]
    for k in range(s.system.f.size):
        mark = "  <- BPF" if k == s.system.bpf_index else ""
        lines.append(f"{s.system.harmonics[k]:>5}/rev {s.system.f[k]:10.2f} {s.system.F0[k]:10.1f} "
                     f"{r.amplitudes_alone[k] * 1e6:12.4f} {r.amplitudes[k] * 1e6:12.4f} "
                     f"{r.attenuation[k]:14.1f}{mark}")
    lines.append(f"Eq. (12), equal weights: {r.fitness * 1e6:.3f} um; stroke "
                 f"{r.stroke * 1e3:.3f} mm; {r.verdict}")
    return "\n".join(lines)


def result_html(r: ExplorerResult) -> str:
    """The headline numbers as HTML (classes ``ndva-*`` for the browser tests).

    A result without a steady state gives :func:`failure_message` instead of numbers.

    Parameters
    ----------
    r : ExplorerResult
        From :func:`ndva_study.explorer.compute`.
    """
    seconds = f"<span class='ndva-seconds'>(computed in {r.seconds:.2f} s)</span>"
    if not r.periodic:
        return (f"<div class='ndva-result ndva-no-result' style='color:#b00'>"
                f"<b>{html.escape(r.label)}</b> at {r.scenario.system.f_rot:.3f} Hz rotor: "
                f"<span class='ndva-not-periodic'>{html.escape(failure_message(r))}</span> "
                f"{seconds}</div>")
    return (
        f"<div class='ndva-result'>"
        f"<b>{html.escape(r.label)}</b> at {r.scenario.system.f_rot:.3f} Hz rotor, BPF "
        f"{r.scenario.system.BPF:.2f} Hz: attenuation at the BPF "
        f"<span class='ndva-bpf-attenuation'>{r.bpf_attenuation:.1f}</span> %, "
        f"Eq. (12) <span class='ndva-fitness'>{r.fitness * 1e6:.3f}</span> µm, stroke "
        f"<span class='ndva-stroke'>{r.stroke * 1e3:.3f}</span> mm, "
        f"<span class='ndva-periodic'>periodic</span> {seconds}</div>")
