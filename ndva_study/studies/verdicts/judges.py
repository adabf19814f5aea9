"""One small judging function per claim of ``data/claims.toml``, side by side.

Each function turns one reading's :class:`~.evidence.Evidence` and its
:class:`~.outcome.Claim` into a :class:`~.outcome.Verdict`: it measures the claim's metric,
states the claim's conditions on it (:mod:`~ndva_study.studies.verdicts.rules`) and
settles them. They sit next to each other so that a reader can compare how the claims are
judged; :data:`JUDGES` maps each claim's identifier to its function.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from types import MappingProxyType

import numpy as np
import pandas as pd

from ...design.comparison import DVA, TABLE1_NDVA
from ...paper import REPORTED, TABLE1
from ..replication import neighbour_indices
from .evidence import Evidence, Spread, best_seed
from .outcome import Claim, Outcome, Verdict
from .rules import Condition, all_or_some, band, close_or_near, passes, settle

__all__ = ["JUDGES"]



# -- the measures the claims share ---------------------------------------------------------

def _at(ev: Evidence, design: str, harmonic: int) -> float:
    return float(ev.attenuation.loc[harmonic, design])


def _neighbour_best(ev: Evidence, design: str) -> float:
    s = ev.scenario
    return max(_at(ev, design, int(s.system.harmonics[i])) for i in neighbour_indices(s))


def _around(ev: Evidence, design: str) -> float:
    s = ev.scenario
    rows = [int(s.system.harmonics[i]) for i in (s.system.bpf_index, *neighbour_indices(s))]
    return float(np.mean([_at(ev, design, h) for h in rows]))


def _effective(ev: Evidence, design: str, limit: float) -> list[int]:
    return [int(h) for h, v in ev.attenuation[design].items() if v > limit]


def _low(ev: Evidence) -> list[int]:
    s = ev.scenario
    return [int(h) for h in s.system.harmonics if h <= s.system.n_blades // 2]


def _on_best(ev: Evidence, metric: Callable[[str], float]) -> tuple[float, Spread]:
    """``metric`` of the equal-mass GA's best design (NaN without seeds) and over its seeds."""
    best = best_seed(ev, "equal")
    return (metric(best) if best else math.nan), ev.over_seeds("equal", metric)


def _ga_text(value: float, spread: Spread, fmt: str = ".1f", unit: str = "") -> str:
    """The best design's number (the polished best seed), with the seeds' range."""
    if not math.isfinite(value):
        return "no seed"
    if f"{spread.min:{fmt}}" == f"{spread.max:{fmt}}":
        return f"{value:{fmt}}{unit} (best design)"
    return f"{value:{fmt}}{unit} (best design; seeds {spread.min:{fmt}}..{spread.max:{fmt}})"


def _free_mass(ev: Evidence, metric: Callable[[str], float], fmt: str = ".1f",
               unit: str = "") -> str:
    """The free-mass GA's ``metric`` over its seeds, as a verdict shows it beside; "" when
    the reading has no free-mass seeds."""
    if not ev.seeds("free"):
        return ""
    return f"{ev.over_seeds('free', metric).text(fmt, unit)} (free-mass GA)"


# -- the two ends of a judging function --------------------------------------------------------

def _verdict(c: Claim, ours: str, rule: Callable[[tuple[bool, ...]], Outcome],
             conditions: Sequence[Condition], reason: str, **extra: str) -> Verdict:
    """The verdict its rule settles on its conditions, "undecided" saying why."""
    outcome, margin, unc = settle(rule, conditions)
    if outcome is Outcome.UNDECIDED:
        reason = (f"Undecided: {abs(margin):.3g} {c.unit} from its threshold, less than the "
                  f"{unc:.3g} {c.unit} a choice without physics moves it ({c.uncertainty}). "
                  + reason)
    return Verdict(id=c.id, ours=ours, verdict=outcome, reason=reason, margin=margin,
                   uncertainty=unc, **extra)


def _not_checkable(c: Claim, ours: str, reason: str, **extra: str) -> Verdict:
    """The verdict on a claim that no threshold decides (an input, advice, no GA seed)."""
    return Verdict(id=c.id, ours=ours, verdict=Outcome.NOT_CHECKABLE, reason=reason, **extra)


# -- one function per claim ------------------------------------------------------------------

def _t1_mu(ev: Evidence, c: Claim) -> Verdict:
    # An input, like T1-r and T1-zeta: the paper chose the mass and compares both absorbers
    # at it. The free-mass GA's ratio is shown beside it, but it cannot judge the choice:
    # Eq. (12) has no mass penalty, so that GA takes the heaviest absorber its box allows.
    s = ev.scenario
    paper = TABLE1["mu"]
    return _not_checkable(
        c, f"{paper:g} (equal-mass GA, by construction)",
        "An input: Table 1 lists 0.055 for both absorbers and the paper compares them at the "
        "same mass, so the equal-mass GA keeps it. With the mass free, Eq. (12), which has no "
        "mass penalty, drives the GA to a heavier absorber, up to the bound of its box: no "
        "evidence for or against the paper's choice.",
        free_mass=_free_mass(ev, lambda d: float(ev.designs.loc[d, "m2"]) / s.system.m1, ".3f"))


def _input(ev: Evidence, c: Claim) -> Verdict:
    s = ev.scenario
    value = (f"{s.dva.omega / s.system.omega_n:.3f}" if c.id == "T1-r"
             else f"{s.system.zeta1:g} / {s.ndva.zeta2:g}")
    return _not_checkable(c, value, "An input of the reading, not a result; other values are "
                          "other readings.")


#: The gene that sets each coefficient, and whether the coefficient grows (+1) or shrinks
#: (-1) toward that gene's upper bound (data/ga_bounds.toml: a1 = m2 (2 pi BPF r)^2,
#: |a3| = a1 / x3^2, a5 = a1 / x5^4).
_GENE = {"a1": ("r", 1), "a3": ("log_x3", -1), "a5": ("log_x5", -1)}
#: How far past the box edge the coefficient is probed, as a multiple of its edge value:
#: where the box stops it from shrinking, down to zero; from growing, up to ten times.
_PAST_EDGE = {-1: 0.0, 1: 10.0}


def _edge(ev: Evidence, design: str, name: str) -> int:
    """+1 if the box stops ``name`` of ``design`` from growing, -1 from shrinking, else 0."""
    gene, grows = _GENE[name]
    for b in ev.active_bounds.get(design, ()):
        g, _, side = b.partition(" = ")
        if g == gene:
            return grows if side.startswith("upper") else -grows
    return 0


def _coefficient_claim(ev: Evidence, c: Claim, name: str, power: int) -> Verdict:
    paper = TABLE1[name]
    unit = {"a1": "N/m", "a3": "N/m^3", "a5": "N/m^5"}[name]
    d = ev.designs

    def coefficient(design: str) -> float:
        return float(d.loc[design, name])

    best = best_seed(ev, "equal")
    coef = ev.over_seeds("equal", coefficient)
    free_text = _free_mass(ev, coefficient, ".3g", " " + unit)
    spread = coef.triple(".3g", " " + unit)
    if best is None:
        return _not_checkable(c, "no equal-mass GA seed",
                              "No equal-mass GA optimum to compare with Table 1.",
                              free_mass=free_text)
    value = coefficient(best)
    ours = f"{_ga_text(value, coef, '.3g', ' ' + unit)} (equal-mass GA)"

    def effect(design: str) -> float:
        x = float(d.loc[design, "stroke"])
        return abs(coefficient(design)) * x**power / float(d.loc[design, "a1"])

    edge = _edge(ev, best, name)
    if power and not edge and not effect(best) >= c.thresholds["effect"]:
        return _not_checkable(
            c, ours,
            f"At the stroke our best equal-mass GA optimum reaches, this term adds "
            f"{100 * effect(best):.1f} % of the linear force: below "
            f"{100 * c.thresholds['effect']:g} %, it does nothing there, so its value is not "
            "determined by the optimisation.", free_mass=free_text, spread=spread)

    def gap(v: float) -> float:   # % of Table 1's value
        return 100.0 * abs(v / paper - 1.0)

    alternatives = [gap(coef.median)]
    if edge:
        # Past the edge the coefficient could lie anywhere between the edge value and the
        # probe: its far end, and the point of it nearest to Table 1's value.
        lo, hi = sorted((abs(value), _PAST_EDGE[edge] * abs(value)))
        alternatives += [gap(math.copysign(hi if edge > 0 else lo, value)),
                         gap(math.copysign(min(max(abs(paper), lo), hi), value))]
    close, near = 100.0 * c.thresholds["close"], 100.0 * c.thresholds["near"]
    conditions = band(gap(value), alternatives, close, near)
    if edge:
        gene = _GENE[name][0]
        side = "upper" if (edge == _GENE[name][1]) else "lower"
        where = ("below" if abs(value) < abs(paper) else "above")
        t1_effect = (f"; Table 1's term adds {100 * effect(TABLE1_NDVA):.0f} % of the linear "
                     f"force at its own {1e3 * float(d.loc[TABLE1_NDVA, 'stroke']):.1f} mm "
                     "stroke" if power else "")
        reason = (
            f"The best optimum sits at the {side} edge of the GA's box in {gene} "
            f"(data/ga_bounds.toml), which stops |{name}| from "
            f"{'growing' if edge > 0 else 'shrinking'} further: Eq. (12) wants it "
            f"{'larger' if edge > 0 else 'smaller'} than {abs(value):.3g} {unit}, which is "
            f"already {gap(value):.0f} % {where} Table 1's{t1_effect}. Judged against the "
            "box edge: past it the coefficient could lie anywhere from the edge value "
            f"{'up to ten times it' if edge > 0 else 'down to zero'}.")
    elif name == "a1":
        reason = ("Our m2 is derived from Table 1's a1 (sqrt(a1/m2) = BPF), so Table 1's a1 is "
                  "tuned to the BPF by construction; the GA's depends on what Eq. (12) rewards.")
    else:
        reason = ("The optimum depends on the unreported forces (the stroke sets how much the "
                  "term matters) and on the GA's bounds: compare fitness, not coefficients.")
    return _verdict(c, ours, close_or_near, conditions, reason, free_mass=free_text,
                    spread=spread)


def _dva_bpf(ev: Evidence, c: Claim) -> Verdict:
    m = ev.measures
    s = ev.scenario
    paper = REPORTED["dva_bpf"]
    conditions = band(abs(m["dva_exact"] - paper), [abs(m["record_dva_bpf"] - paper)],
                      c.thresholds["close"], c.thresholds["near"])
    return _verdict(
        c, f"{m['dva_exact']:.1f} % (steady state, exact FRF); "
           f"{m['record_dva_bpf']:.1f} % (whole {s.settings.t_end:g} s record)",
        close_or_near, conditions,
        "The steady-state value depends only on the mass ratio, the frequency ratio and the "
        "damping, not on the unreported forces: 67.1 % would need "
        f"zeta2 = {m['zeta_for_paper']:.4f} instead of {s.ndva.zeta2:g}. A whole-record FFT from "
        "rest moves it by tens of points with the record's length and window.")


def _ndva_bpf_rule(flags: tuple[bool, ...]) -> Outcome:
    close, near, order = flags
    return (Outcome.REPRODUCED if close and order else
            Outcome.PARTLY if (near and order) or close else Outcome.NOT_REPRODUCED)


def _ndva_bpf(ev: Evidence, c: Claim) -> Verdict:
    s = ev.scenario
    m = ev.measures
    ours = _at(ev, TABLE1_NDVA, s.system.n_blades)
    paper = REPORTED["ndva_bpf"]
    order = ours < m["dva_exact"]
    conditions = [*band(abs(ours - paper), [abs(m["record_ndva_bpf"] - paper)],
                        c.thresholds["close"], c.thresholds["near"]),
                  Condition.of(m["dva_exact"] - ours,
                               [m["record_dva_bpf"] - m["record_ndva_bpf"]], strict=True)]
    where = ("; the paper's 55.4 % is reached at F_BPF = " +
             " and ".join(f"{f:.0f} N" for f in ev.crossings) if ev.crossings
             else "; no force level reaches 55.4 %")
    return _verdict(
        c, f"{ours:.1f} % (steady state, F_BPF = {s.system.F0[s.system.bpf_index]:g} N); "
           f"DVA {m['dva_exact']:.1f} %; whole record {m['record_ndva_bpf']:.1f} "
           f"and {m['record_dva_bpf']:.1f} %",
        _ndva_bpf_rule, conditions,
        "Depends on the force level, which the paper does not give: the Table 1 spring "
        "softens over the stroke the BPF force drives. At vanishing force it is the DVA; it "
        f"peaks at {m['scan_peak']:.1f} % for F_BPF = {m['scan_peak_F']:.0f} N{where}. The "
        f"paper has it below the DVA's; here it is {'below' if order else 'above'}.")


def _ndva_next(ev: Evidence, c: Claim) -> Verdict:
    def neighbour(design: str) -> float:
        return _neighbour_best(ev, design)

    t1 = neighbour(TABLE1_NDVA)
    record = ev.measures["record_ndva_neighbour"]
    ga, spread = _on_best(ev, neighbour)
    goal = REPORTED["ndva_neighbour"] - c.thresholds["close"]
    conditions = [Condition.at_least(t1, goal, [record]),
                  Condition.at_least(ga, goal, [spread.median])]
    return _verdict(
        c, f"{t1:.1f} % (Table 1 NDVA; whole record {record:.1f} %), "
           f"{_ga_text(ga, spread, unit=' %')} (equal-mass GA)",
        close_or_near, conditions,
        "The Table 1 NDVA, tuned to the BPF, does not notch its neighbours in the steady "
        "state; in the paper's whole-record measurement the values there are leakage of the "
        "start-up transient.",
        free_mass=_free_mass(ev, neighbour, unit=" %"), spread=spread.triple(unit=" %"))


def _f5(ev: Evidence, c: Claim) -> Verdict:
    ratio = ev.measures["peak_ratio"]
    conditions = [Condition.at_most(abs(ratio - 1.0), c.thresholds["close"])]
    return _verdict(
        c, f"max|x1| over the {ev.scenario.settings.t_end:g} s record: Table 1 NDVA / DVA = "
           f"{ratio:.2f}",
        passes, conditions,
        "The record's envelope is set by its largest harmonic and the start-up transient, "
        "which a BPF absorber changes little.")


def _f6(ev: Evidence, c: Claim) -> Verdict:
    m = ev.measures
    s = ev.scenario
    b = s.system.bpf_index
    above = (f", {m['side_ratio_above']:.1f} x above it (to {s.system.f[b + 1]:.1f} Hz)"
             if math.isfinite(m.get("side_ratio_above", math.nan)) else "")
    conditions = [Condition.at_least(m["side_ratio"], c.thresholds["close"], strict=True)]
    return _verdict(
        c, f"whole-record FFT beside the BPF ({s.system.f[b]:.1f} Hz): Table 1 NDVA up to "
           f"{m.get('side_ratio_below', m['side_ratio']):.1f} x the DVA's below it "
           f"(from {s.system.f[b - 1]:.1f} Hz){above}; the largest, at {m['side_f']:.1f} Hz, is "
           f"{100 * m.get('side_share', math.nan):.1f} % of the NDVA's tallest line",
        passes, conditions,
        "The softening spring's own free oscillation rings through the record from rest "
        "beside the BPF: a transient between harmonics, not a harmonic response.")


def _c1(ev: Evidence, c: Claim) -> Verdict:
    def around(design: str) -> float:
        return _around(ev, design)

    dva = around(DVA)
    t1 = around(TABLE1_NDVA)
    ga, spread = _on_best(ev, around)
    lead = c.thresholds["lead"]
    conditions = [Condition.at_least(t1 - dva, lead, strict=True),
                  Condition.at_least(ga - dva, lead, [spread.median - dva], strict=True)]
    return _verdict(
        c, f"mean over the BPF and its neighbours: Table 1 NDVA {t1:.1f} %, "
           f"equal-mass GA {_ga_text(ga, spread, unit=' %')}, DVA {dva:.1f} %",
        all_or_some, conditions,
        "Steady-state attenuation at the BPF and its two neighbours. With the paper's equal "
        "weights the GA spends the absorber on the largest harmonic, wherever that is.",
        free_mass=_free_mass(ev, around, unit=" %"), spread=spread.triple(unit=" %"))


def _wider(ev: Evidence, design: str, dva_set: Sequence[int], limit: float) -> float:
    """Margin (points) by which ``design`` is effective at every harmonic of the DVA's set
    and at the BPF, and at one more: the smallest of those attenuations over ``limit``."""
    att = ev.attenuation[design]
    must = sorted({*dva_set, ev.scenario.system.n_blades})
    extra = [float(att[h]) - limit for h in att.index if int(h) not in dva_set]
    return min([float(att[h]) - limit for h in must] + [max(extra, default=-math.inf)])


def _c2(ev: Evidence, c: Claim) -> Verdict:
    limit = c.thresholds["effective"]
    bpf = ev.scenario.system.n_blades
    dva_att = ev.attenuation[DVA]
    dva = _effective(ev, DVA, limit)
    t1 = _effective(ev, TABLE1_NDVA, limit)
    best = best_seed(ev, "equal")
    ga = _effective(ev, best, limit) if best else []
    count = ev.over_seeds("equal", lambda d: len(_effective(ev, d, limit)))
    # The DVA effective at the BPF alone: above the limit there, at most the limit elsewhere.
    only = min([float(dva_att[bpf]) - limit]
               + [limit - float(v) for h, v in dva_att.items() if int(h) != bpf])
    only_bpf = Condition(only, dva == [bpf])
    # An equal-mass NDVA effective wherever the DVA is, at the BPF, and at one more harmonic.
    ga_margin, ga_spread = _on_best(ev, lambda d: _wider(ev, d, dva, limit))
    t1_margin = _wider(ev, TABLE1_NDVA, dva, limit)
    wider = Condition.of(max(t1_margin, ga_margin if math.isfinite(ga_margin) else -math.inf),
                         [max(t1_margin, ga_spread.median)], strict=True)
    return _verdict(
        c, f"harmonics above {limit:g} %: DVA {dva}, Table 1 NDVA {t1}, "
           f"equal-mass GA (best design) {ga}",
        all_or_some, [only_bpf, wider],
        "An NDVA counts as effective over a wider range only if it keeps every harmonic the "
        "DVA is effective at, the BPF among them, and adds one. Where the primary's resonance "
        "sits on a harmonic, the DVA also detunes that resonance, so it is not effective at "
        "its tuned frequency only.",
        spread=count.triple(".0f", " harmonics"))


def _c3(ev: Evidence, c: Claim) -> Verdict:
    low = _low(ev)
    limit = c.thresholds["effective"]

    def worst(table: pd.DataFrame, design: str) -> float:
        return max(abs(float(table.loc[h, design])) for h in low)

    dva, t1 = worst(ev.attenuation, DVA), worst(ev.attenuation, TABLE1_NDVA)
    ga, spread = _on_best(ev, lambda d: worst(ev.attenuation, d))
    rec = max(worst(ev.record_attenuation, DVA), worst(ev.record_attenuation, TABLE1_NDVA))
    conditions = [Condition.at_most(dva, limit, strict=True),
                  Condition.at_most(t1, limit, strict=True),
                  Condition.at_most(ga, limit, [spread.median], strict=True)]
    return _verdict(
        c, f"largest |attenuation| at {', '.join(map(str, low))}/rev: DVA {dva:.1f} %, "
           f"Table 1 NDVA {t1:.1f} %, equal-mass GA {_ga_text(ga, spread, unit=' %')}; in the "
           f"paper's whole-record measurement {rec:.1f} %",
        all_or_some, conditions,
        "Far below the absorber's and the primary's resonances an absorber of a few per cent "
        "of the mass changes the response little. Measured the paper's way, from a record "
        "started at rest, the low harmonics are swamped by leakage of the start-up transient, "
        "which is why the steady state judges this conclusion about the absorbers.",
        spread=spread.triple(unit=" %"))


def _c4(ev: Evidence, c: Claim) -> Verdict:
    t1 = float(ev.attenuation[TABLE1_NDVA].min())
    ga, spread = _on_best(ev, lambda d: float(ev.attenuation[d].min()))
    return _not_checkable(
        c, f"most amplified harmonic: Table 1 NDVA {t1:.1f} %, equal-mass GA "
           f"{_ga_text(ga, spread, unit=' %')}",
        "Advice rather than a finding: every absorber amplifies the harmonics just above its "
        "coupled resonances; the Pareto front of notebook 06 quantifies the trade-off instead.",
        spread=spread.triple(unit=" %"))


#: The judging function of each claim of ``data/claims.toml``.
JUDGES: Mapping[str, Callable[[Evidence, Claim], Verdict]] = MappingProxyType({
    "T1-mu": _t1_mu, "T1-r": _input, "T1-zeta": _input,
    "T1-a1": lambda ev, c: _coefficient_claim(ev, c, "a1", 0),
    "T1-a3": lambda ev, c: _coefficient_claim(ev, c, "a3", 2),
    "T1-a5": lambda ev, c: _coefficient_claim(ev, c, "a5", 4),
    "R-dva-bpf": _dva_bpf, "R-ndva-bpf": _ndva_bpf, "R-ndva-next": _ndva_next,
    "F5": _f5, "F6": _f6, "C1": _c1, "C2": _c2, "C3": _c3, "C4": _c4,
})
