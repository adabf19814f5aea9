"""The reading most consistent with the paper, found by search, or the statement that none is.

What the paper leaves out — the force profile, the damping convention, the record length,
Table 1's frequency ratio within its rounding and the blade count — is searched for the
values under which

(a) the paper's three percentages (the DVA's 67.1 % and the NDVA's 55.4 % at the BPF,
    the NDVA's 67 % next to it), measured the paper's way from a record started at rest,
    come closest, *robustly*: the residual (:func:`assess`) is the largest distance, in
    percentage points, of any of the three from the paper's over every record of whole
    rotor periods within ``t_end ± 0.5 s`` (:func:`record_window`). The largest, not the
    mean, because a reading "holds over record lengths" only if every record the paper
    might have taken fits; a mean would let one record's leakage spike pass behind
    good neighbours;
(b) the Table 1 NDVA is a local optimum of the paper's own objective, Eq. (12) with the
    equal weights of Eq. (13), within the GA's kind of bounds: no design one step away in
    any gene scores better by more than a little (:func:`optimality_gap`); and
(c) the paper's qualitative claims hold, as *constraints* (:func:`assess`): Conclusion 3
    (neither absorber, the DVA and the Table 1 NDVA, changes a harmonic up to half the
    BPF order by 10 % or more, ``data/claims.toml`` [C3]), Conclusion 2's DVA half (the DVA
    is effective, above 10 %, at the BPF alone, [C2]), both in the steady state and in the
    paper's measurement at every record of the window, Fig. 6 (the NDVA's whole-record
    spectrum beside the BPF at least twice the DVA's, [F6]) at every record of the window,
    and plausibility: the bare section at or below the prior's bound
    (``data/prior.toml`` [plausibility], :func:`ndva_study.studies.prior.bare_peak_g`).
    The conditions are the verdicts' own (:class:`~ndva_study.studies.verdicts.Condition`
    with the claims' thresholds); a reading that breaks one ranks behind every reading
    that keeps them all (rejection), by how far it breaks them.

The record length is a whole number of rotor periods (an integer unknown, its range the
prior's ``record_periods``), so every harmonic sits on an FFT bin. The search is scipy's
differential evolution, the blade count, the damping convention and the record's periods
as integer variables, run from several seeds (:func:`search`). Every evaluated reading is
kept, so that the result reports the *near-optimal set* (every reading that meets the
constraints with an objective within :data:`NEAR` points of the best, with its unknowns'
ranges) besides the seeds' bests: where the seeds disagree, that set is the answer, not
one point of it.
Whether a paper-consistent reading *exists* is stated (:attr:`ConsistencyResult.exists`):
one that meets every constraint, whose residual is within the claims' own "reproduced"
band (``close`` of [R-dva-bpf], 2 points) and whose optimality gap is at most
:data:`GAP_TOLERANCE`. The best reading found becomes the ``paper_consistent`` reading of
``data/readings.toml`` either way, flagged when it does not match.

The default run took 233 s on 2 processes of 2 quiet cores (``make readings`` runs it on
every core; ``make figures`` on a fresh clone, 25 December 2026): short enough not to need
resuming, so it has none; a run stopped part-way leaves the previous result file
untouched (it is written atomically at the end).
"""

from __future__ import annotations

import argparse
import contextlib
import functools
import math
import multiprocessing
import sys
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import differential_evolution

from ..design.ga import optimiser_scenario
from ..design.genes import GENES, GABounds, design_to_genes, genes_to_design, load_bounds
from ..design.objective import evaluate
from ..errors import DataError
from ..io import read_toml
from ..paper import REPORTED, TABLE1, table1_absorber
from ..paths import REFERENCE_SCENARIO
from ..portable import exp10
from ..readings import CONVENTIONS, Change, Reading, scenario_document
from ..scenario import Scenario, scenario_from_dict
from ..simulate import candidate_params
from ..spectrum import amplitude_spectrum, attenuation_ratio
from ..steady import steady_state_batch
from .prior import Prior, bare_peak_g, load_prior
from .replication import neighbour_indices, paper_records
from .verdicts import Claim, Condition, load_claims, side_ratios

__all__ = [
    "CONSTRAINTS",
    "CONVENTIONS",
    "GAP_TOLERANCE",
    "HALF_WINDOW_S",
    "NEAR",
    "SPRING_GENES",
    "UNKNOWNS",
    "Assessment",
    "ConsistencyResult",
    "agreement",
    "assess",
    "blades",
    "optimality_gap",
    "paper_residual",
    "reading_of",
    "record_periods",
    "record_window",
    "search",
    "summary_text",
]

#: The continuous unknowns and their ranges: log10 of the BPF force (N), the force at twice
#: the BPF over it (-), log10 of the force at every other harmonic over it (-), and Table
#: 1's frequency ratio within its printed rounding (-). In a point of the search they are
#: followed by the record's rotor periods (:func:`record_periods`), the index of the blade
#: count (:func:`blades`) and of the damping convention (:data:`CONVENTIONS`).
UNKNOWNS = MappingProxyType({
    "log10_F_bpf": (math.log10(50.0), math.log10(5000.0)),
    "r_2bpf": (0.0, 1.5),
    "log10_r_other": (-3.0, 0.0),
    "frequency_ratio": (0.45, 0.55),
})
#: The names of a point's entries, in order.
NAMES = ("log10_F_bpf", "r_2bpf", "log10_r_other", "record_periods", "frequency_ratio",
         "n_blades", "damping_convention")
#: Half the span of record lengths the fit must hold over (s): issue 19's t_end ± 0.5 s,
#: taken in whole rotor periods.
HALF_WINDOW_S = 0.5
#: The constraints, each a condition of the verdicts' kind; the names of
#: :attr:`Assessment.margins`.
CONSTRAINTS = ("C3 steady", "C3 record", "C2 DVA steady", "C2 DVA record", "F6 record",
               "plausible")
#: Largest optimality gap (-) of a reading that exists: a neighbour one gene step away may
#: beat the Table 1 NDVA on Eq. (12) by at most this fraction, the seed-doubling rule's
#: tolerance for "converged" (issue 19, item 1).
GAP_TOLERANCE = 0.005
#: The near-optimal set: every evaluated reading that meets the constraints with an
#: objective (residual plus gap term) within this many percentage points of the best one's.
NEAR = 1.0
#: The blade-passing frequency every candidate keeps (Hz): it fixes the absorber mass that
#: Table 1's a1 implies (with m2 derived from a1 the BPF only rescales time).
_BPF = 17.2
#: The search's default budget: seeds, generations after the first, population per unknown.
SEEDS = (0, 1, 2)
MAXITER = 40
POPSIZE = 12
#: A gene step of this fraction of its range defines the neighbours of the Table 1 NDVA.
_STEP = 0.02
#: Added to the objective of a reading that breaks a constraint (points): more than any
#: feasible reading's residual plus gap term, so every feasible reading ranks first.
_REJECTED = 1000.0
#: The residual of a reading whose records do not reach their end (points).
_FAILED = 1000.0
#: How many of the near-optimal set's members the result lists (best first).
_LISTED = 25


@functools.lru_cache(maxsize=1)
def _prior() -> Prior:
    return load_prior()


@functools.lru_cache(maxsize=1)
def _claims() -> Mapping[str, Claim]:
    return MappingProxyType(load_claims())


@functools.lru_cache(maxsize=1)
def _reference() -> Mapping[str, Any]:
    # Parsed once per process, not once per evaluated reading (a tenth of an evaluation's
    # time); scenario_document copies it deeply before changing anything.
    return MappingProxyType(read_toml(REFERENCE_SCENARIO, DataError, "scenario file"))


@functools.lru_cache(maxsize=1)
def _bounds() -> GABounds:
    return load_bounds()


def blades() -> tuple[int, ...]:
    """The blade counts searched: the prior's (``data/prior.toml`` [unknowns.n_blades])."""
    return tuple(int(v) for v in _prior().unknowns["n_blades"].values)


def record_periods() -> tuple[int, int]:
    """The record lengths searched, in whole rotor periods: the prior's ``record_periods``."""
    u = _prior().unknowns["record_periods"]
    return int(u.low), int(u.high)


def _ranges() -> list[tuple[float, float]]:
    c = list(UNKNOWNS.values())
    return [c[0], c[1], c[2], record_periods(), c[3],
            (0, len(blades()) - 1), (0, len(CONVENTIONS) - 1)]


def reading_of(x: Sequence[float]) -> Reading:
    """The reading of one point of the search space.

    Parameters
    ----------
    x : sequence of float
        In the order of :data:`NAMES`: the first three :data:`UNKNOWNS`, the record's
        whole rotor periods (rounded), Table 1's frequency ratio, then indices (rounded)
        into :func:`blades` and :data:`CONVENTIONS`.

    Returns
    -------
    Reading
        The reading ``paper_consistent`` with these values; its record is
        ``periods / f_rot`` s.
    """
    logF, r2, logro, periods, r, ib, ic = (float(v) for v in x)
    n = blades()[int(round(ib))]
    periods = int(round(periods))
    f_rot = _BPF / n
    h = np.arange(1, 12)
    # exp10, not libm's pow, whose last bit follows the CPU; correctly rounded, so one call
    # for both gives each the bits it would have alone.
    F_bpf, r_other = (float(v) for v in exp10(np.array([logF, logro])))
    F0 = np.full(h.size, r_other * F_bpf)
    F0[h == n] = F_bpf
    F0[h == 2 * n] = r2 * F_bpf
    why = "found by the consistency search (ndva_study.studies.consistency)"
    conv = CONVENTIONS[int(round(ic))]
    changes = {
        "n_blades": Change(n, f"{n} blades, {why}"),
        "f_rot": Change(f_rot, f"BPF {_BPF:g} Hz kept on {n} blades, {why}"),
        "frequency_ratio": Change(r, f"Table 1's 0.5 read as {r:.4f}, {why}"),
        "damping_convention": Change(conv, f"damping convention '{conv}', {why}"),
        "F0": Change([float(v) for v in F0],
                     f"{F_bpf:.4g} N at the BPF, "
                     + (f"{r2:.3g} of it at twice the BPF, " if 2 * n <= h[-1] else
                        f"no harmonic at twice the BPF ({2 * n}/rev is above {h[-1]}/rev), ")
                     + f"{r_other:.3g} of it elsewhere, {why}"),
        "t_end": Change(periods / f_rot,
                        f"record of {periods} whole rotor periods ({periods / f_rot:.4g} s), "
                        f"the fit holding over every whole number of periods within "
                        f"{HALF_WINDOW_S:g} s of it, {why}"),
    }
    statement = ("The unreported quantities chosen so that the paper's three percentages, "
                 "measured its way over every record within 0.5 s of its own, come "
                 "closest while the Table 1 NDVA is a local optimum of Eq. (12), the "
                 "paper's Conclusions 2 (its DVA half) and 3 and Fig. 6 hold and the bare "
                 "section is plausible.")
    return Reading("paper_consistent", statement, MappingProxyType(changes))


def _scenario(reading: Reading) -> Scenario:
    return scenario_from_dict(scenario_document(reading, _reference()), origin=reading.name)


def record_window(scenario: Scenario) -> tuple[int, ...]:
    """The record lengths the fit must hold over, in whole rotor periods.

    Every whole number of periods ``p >= 1`` with ``|p - P| / f_rot <= 0.5 s``
    (:data:`HALF_WINDOW_S`), ``P`` the scenario's record in periods.

    Parameters
    ----------
    scenario : Scenario
        Its record (``settings.t_end``) must be a whole number of rotor periods.

    Returns
    -------
    tuple of int
        Increasing; the scenario's own record among them.

    Raises
    ------
    ValueError
        When the record is not a whole number of periods (within 1e-6 of one).
    """
    f_rot = scenario.system.f_rot
    P = scenario.settings.t_end * f_rot
    if abs(P - round(P)) > 1e-6:
        raise ValueError(f"t_end = {scenario.settings.t_end!r} s is {P:.6g} rotor periods of "
                         f"{f_rot:g} Hz; expected a whole number of periods")
    P, k = int(round(P)), int(math.floor(HALF_WINDOW_S * f_rot + 1e-9))
    return tuple(p for p in range(P - k, P + k + 1) if p >= 1)


@dataclass(frozen=True, kw_only=True)
class Assessment:
    """One reading judged: its robust residual, its constraints, its gap, its objective.

    Attributes
    ----------
    x : tuple of float
        The point (:data:`NAMES`), integer entries rounded.
    residual : float
        The largest distance (percentage points) of any of the paper's three percentages
        from ours over the record window; :data:`_FAILED` when a record fails.
    measures : dict
        By record length in periods (str): the three percentages (%).
    worst : dict
        The three percentages (%) of the record at which the residual is reached.
    margins : dict
        Per constraint (:data:`CONSTRAINTS`): its margin at its worst record, positive
        on the passing side (points for C2 and C3, the ratio's excess over 2 for F6, g
        for plausibility).
    passed : dict
        Per constraint, whether it holds at every record of the window.
    feasible : bool
        Whether every constraint holds.
    violation : float
        The sum over the broken constraints of ``-margin / scale`` (-), the scale the
        threshold (10 points, 2, the g bound); 0 when feasible.
    gap : float
        :func:`optimality_gap`; NaN when not feasible (not computed).
    objective : float
        ``residual + 100 gap`` when feasible, else ``1000 + residual + 100 violation``.
    bare_peak_g : float
        The bare section's largest harmonic acceleration (g).
    """

    x: tuple[float, ...]
    residual: float
    measures: dict[str, dict[str, float]]
    worst: dict[str, float]
    margins: dict[str, float]
    passed: dict[str, bool]
    feasible: bool
    violation: float
    gap: float
    objective: float
    bare_peak_g: float

    def document(self) -> dict[str, Any]:
        """As a JSON-ready dict (NaN as None)."""
        def clean(v: float) -> float | None:
            return float(v) if math.isfinite(v) else None
        return {"x": list(self.x), "residual": clean(self.residual),
                "measures": self.worst, "by_record": self.measures,
                "margins": {k: clean(v) for k, v in self.margins.items()},
                "passed": dict(self.passed), "feasible": self.feasible,
                "violation": self.violation, "gap": clean(self.gap),
                "objective": self.objective, "bare_peak_g": self.bare_peak_g}


def _three(scenario: Scenario, att_dva: NDArray, att_t1: NDArray) -> dict[str, float]:
    b = scenario.system.bpf_index
    return {"dva_bpf": float(att_dva[b]), "ndva_bpf": float(att_t1[b]),
            "ndva_neighbour": float(max(att_t1[i] for i in neighbour_indices(scenario)))}


def _deviation(m: Mapping[str, float]) -> float:
    d = max(abs(m[k] - REPORTED[k]) for k in ("dva_bpf", "ndva_bpf", "ndva_neighbour"))
    return float(d) if math.isfinite(d) else _FAILED


def _c3(scenario: Scenario, atts: Sequence[NDArray], limit: float) -> Condition:
    """C3's conditions on the DVA and the Table 1 NDVA as one: the larger |attenuation| at
    the harmonics up to half the BPF order below ``limit`` (as the C3 judge)."""
    h = scenario.system.harmonics
    low = h <= scenario.system.n_blades // 2
    return Condition.at_most(max(float(np.max(np.abs(a[low]))) for a in atts), limit,
                             strict=True)


def _steady_attenuations(scenario: Scenario, t1: Any) -> tuple[NDArray, NDArray]:
    """The steady-state attenuation ratios (%) of the DVA and the Table 1 NDVA ``t1``.

    :func:`ndva_study.design.comparison.compare_designs`'s columns for these two designs,
    the same calls without its tables (a fifth of an evaluation's time).
    """
    X = np.array([[scenario.ndva.m2, scenario.dva.a1, 0.0, 0.0],
                  [t1.m2, t1.a1, t1.a3, t1.a5]], dtype=float)
    ev = evaluate(X, scenario, None, "steady", not_converged="keep", not_periodic="keep")
    A0 = steady_state_batch(scenario, candidate_params(X[:1], scenario.ndva.zeta2),
                            has_absorber=False).amplitudes[0]
    return attenuation_ratio(ev.amplitudes[0], A0), attenuation_ratio(ev.amplitudes[1], A0)


def _dva_only(scenario: Scenario, att_dva: NDArray, limit: float) -> Condition:
    """C2's DVA half, as the C2 judge states it: above ``limit`` at the BPF, at most it
    at every other harmonic."""
    b = scenario.system.bpf_index
    others = np.delete(att_dva, b)
    margin = min(float(att_dva[b]) - limit, float(np.min(limit - others)))
    return Condition(margin, bool(att_dva[b] > limit and np.all(others <= limit)))


def _worst(conditions: Sequence[Condition]) -> Condition:
    """The condition of the least margin, failed if any fails."""
    c = min(conditions, key=lambda t: t.margin if math.isfinite(t.margin) else -math.inf)
    return Condition(c.margin, all(t.passed for t in conditions))


def assess(x: Sequence[float], weight: float = 1.0) -> Assessment:
    """Judge one point of the search space (module docstring, (a)–(c)).

    One simulation from rest of the bare primary, the DVA and the Table 1 NDVA over the
    longest record of the window serves every record of it: each is the record's first
    ``p`` periods, as the paper's measurement from rest would read it.

    Parameters
    ----------
    x : sequence of float
        A point, as :func:`reading_of` reads it.
    weight : float
        Points of objective one per cent of optimality gap is worth.

    Returns
    -------
    Assessment
    """
    x = tuple(float(round(v)) if j >= 3 and j != 4 else float(v) for j, v in enumerate(x))
    s = _scenario(reading_of(x))
    claims = _claims()
    c3_limit = claims["C3"].thresholds["effective"]
    c2_limit = claims["C2"].thresholds["effective"]
    f6_close = claims["F6"].thresholds["close"]
    limit_g = _prior().limit_g
    peak_g, _ = bare_peak_g(s)
    cond: dict[str, Condition] = {"plausible": Condition.at_most(peak_g, limit_g)}
    scale = {"C3 steady": c3_limit, "C3 record": c3_limit, "C2 DVA steady": c2_limit,
             "C2 DVA record": c2_limit, "F6 record": f6_close, "plausible": limit_g}

    t1 = table1_absorber(s)
    window = record_window(s)
    spp = s.settings.steps_per_period
    rec = paper_records(s, t1, window[-1] / s.system.f_rot)
    measures: dict[str, dict[str, float]] = {}
    residual, worst = _FAILED, {}
    if rec.ok and rec.x_none.size > window[-1] * spp:
        dev, c3r, c2r, f6r = [], [], [], []
        for p in window:
            n = p * spp
            # One call per record: a 2-D transform of the three (a strided slice) takes
            # longer than the three contiguous ones.
            spectra = [amplitude_spectrum(v[:n], s.dt) for v in
                       (rec.x_none, rec.x_dva, rec.x_ndva)]
            freq = spectra[0][0]
            # Whole periods: the k-th harmonic is exactly the (k p)-th bin.
            bins = np.rint(s.system.f / freq[1]).astype(np.int64)
            A0, A1, A2 = (amp[bins] for _, amp in spectra)
            att_dva, att_t1 = attenuation_ratio(A1, A0), attenuation_ratio(A2, A0)
            m = _three(s, att_dva, att_t1)
            measures[str(p)] = m
            dev.append(_deviation(m))
            c3r.append(_c3(s, (att_dva, att_t1), c3_limit))
            c2r.append(_dva_only(s, att_dva, c2_limit))
            side = side_ratios(s, freq, spectra[2][1], spectra[1][1])
            f6r.append(Condition.at_least(side["side_ratio"], f6_close, strict=True))
        k = int(np.argmax(dev))
        residual, worst = float(dev[k]), measures[str(window[k])]
        cond.update({"C3 record": _worst(c3r), "C2 DVA record": _worst(c2r),
                     "F6 record": _worst(f6r)})
    else:
        for key in ("C3 record", "C2 DVA record", "F6 record"):
            cond[key] = Condition(math.nan, False)
    steady = _steady_attenuations(s, t1)
    cond["C3 steady"] = _c3(s, steady, c3_limit)
    cond["C2 DVA steady"] = _dva_only(s, steady[0], c2_limit)

    margins = {k: float(cond[k].margin) for k in CONSTRAINTS}
    passed = {k: bool(cond[k].passed) for k in CONSTRAINTS}
    feasible = all(passed.values())
    # A broken condition counts at least a little, even on its threshold; one that cannot
    # be measured counts as broken by its whole scale.
    violation = float(sum(
        (max(0.0, -margins[k]) if math.isfinite(margins[k]) else scale[k]) / scale[k] + 1e-6
        for k in CONSTRAINTS if not passed[k]))
    gap = optimality_gap(s) if feasible else math.nan
    objective = (residual + weight * 100.0 * gap if feasible
                 else _REJECTED + residual + 100.0 * violation)
    return Assessment(x=x, residual=residual, measures=measures, worst=worst,
                      margins=margins, passed=passed, feasible=feasible,
                      violation=violation if not feasible else 0.0, gap=gap,
                      objective=float(objective), bare_peak_g=float(peak_g))


def paper_residual(scenario: Scenario) -> tuple[float, dict[str, float]]:
    """The largest distance (percentage points) of the paper's three percentages from ours,
    over the record window of a scenario (:func:`record_window`).

    Ours are measured the paper's way: the FFT of x1 over the whole record from rest, no
    window, for each record of whole rotor periods within 0.5 s of the scenario's.

    Parameters
    ----------
    scenario : Scenario
        A reading's scenario whose record is whole rotor periods.

    Returns
    -------
    (float, dict)
        The residual, and the three percentages (%) at the record that reaches it.
    """
    from .replication import paper_measures

    worst, out = -1.0, {}
    for p in record_window(scenario):
        m = paper_measures(scenario, table1_absorber(scenario),
                           t_end=p / scenario.system.f_rot)
        d = _deviation(m)
        if d > worst:
            worst, out = d, m
    return worst, out


#: The genes of the spring (``r, log_x3, log_x5``): the ones the paper's GA optimised.
SPRING_GENES = tuple(j for j, g in enumerate(GENES) if g != "mu")


def optimality_gap(scenario: Scenario, bounds: GABounds | None = None,
                   step: float = _STEP) -> float:
    """How much a spring one gene step from the Table 1 NDVA's improves on it (-).

    ``max(0, (I_T1 - min I_neighbour) / I_T1)`` with ``I`` Eq. (12) at equal weights and
    the neighbours the six designs ``step`` of each spring gene's range away, up and down
    (``r, log_x3, log_x5`` of :mod:`ndva_study.design.genes`). The mass stays the paper's,
    as in its GA: Eq. (12) has no mass penalty, so a heavier neighbour would always win and
    say nothing about the spring. Zero means the Table 1 NDVA is a local optimum at that
    resolution; a Table 1 NDVA without a steady state gives 1.

    Parameters
    ----------
    scenario : Scenario
        The reading's scenario.
    bounds : GABounds, optional
        The gene box whose ranges set the step; default ``data/ga_bounds.toml``.
    step : float
        The step as a fraction of each gene's range.
    """
    bounds = _bounds() if bounds is None else bounds
    t1 = [scenario.ndva.m2, TABLE1["a1"], TABLE1["a3"], TABLE1["a5"]]
    g0 = design_to_genes([t1], scenario)[0]
    span = bounds.xu - bounds.xl
    G = np.vstack([g0] + [g0 + sign * step * span[j] * np.eye(4)[j]
                          for j in SPRING_GENES for sign in (1.0, -1.0)])
    X = np.vstack([t1, genes_to_design(G[1:], scenario, bounds.a3_sign)])
    # Neighbours are judged as the GA judges its candidates (run_ga).
    I = evaluate(X, optimiser_scenario(scenario), k_eff_margin=bounds.k_eff_margin).fitness
    if not math.isfinite(I[0]):
        return 1.0
    return float(max(0.0, (I[0] - np.min(I[1:])) / I[0]))


def _assess_column(args: tuple[NDArray, float]) -> Assessment:
    return assess(args[0], args[1])


class _Evaluator:
    """The vectorised objective of one search: evaluates a population (in a pool, if
    any) and keeps every assessment, in the order scipy asked for them."""

    def __init__(self, weight: float, pool_map: Any = map, constrained: bool = True) -> None:
        self.weight, self.map, self.constrained, self.seen = weight, pool_map, constrained, []

    def __call__(self, X: NDArray) -> NDArray:
        X = np.atleast_2d(np.asarray(X, dtype=float).T)       # scipy gives (N, S)
        out = list(self.map(_assess_column, [(x, self.weight) for x in X]))
        self.seen.extend(out)
        return np.array([self.key(a) for a in out])

    def key(self, a: Assessment) -> float:
        """What the search minimises: the objective, or, without the constraints, the
        residual alone (the diagnostic run of :func:`search`)."""
        return a.objective if self.constrained else a.residual


@dataclass(frozen=True, kw_only=True)
class ConsistencyResult:
    """The best reading the search found, per seed, the near-optimal set, and whether a
    paper-consistent reading exists.

    Attributes
    ----------
    best : dict
        The best assessment (:meth:`Assessment.document`) over the seeds, with its
        ``seed`` and ``n_evals``.
    runs : list of dict
        The same for the best point of each seed.
    exists : bool
        Whether the best meets every constraint with a residual of at most ``tolerance``
        and a gap of at most :data:`GAP_TOLERANCE`.
    tolerance : float
        The residual (percentage points) within which the paper's numbers count as
        matched: ``close`` of ``data/claims.toml`` [R-dva-bpf].
    near_optimal : dict
        ``count``, ``objective_max`` (the best objective plus :data:`NEAR`),
        ``residual_range`` (points), ``ranges`` per unknown (``[min, max]``, in
        the unknowns' own units; the blade counts and conventions as sorted lists, the
        record also in s as ``t_end_s``), and ``members``, the best :data:`_LISTED` of the
        set (their point, residual, gap and objective). Over every evaluated reading of
        every run; empty when the best breaks a constraint.
    n_feasible : int
        Evaluated readings, over every seed, that meet every constraint.
    n_evals : int
        Evaluated readings, over every seed.
    unique : bool
        Whether every seed found the same blade count and convention, and continuous
        unknowns and periods within 10 % of their ranges of the best.
    on_bounds : list of str
        The unknowns (but the indices) at which the best point sits within 1 % of a range
        end.
    free : dict or None
        The diagnostic run without the constraints (:func:`search`): its best, as
        ``best``, with ``broken``, the constraints it breaks.
    binding : dict
        Per constraint, the least residual (points) among the evaluated readings (every
        run, the diagnostic one among them) that meet all the other constraints; None
        without one. A value near the best's says that dropping that constraint alone
        would not have found a closer reading among those evaluated (the runs were not
        steered toward such readings, so it is an indication, not a bound).
    settings : dict
        ``weight``, ``maxiter``, ``popsize``, ``seeds``, the ranges, constraints and
        tolerances.
    """

    best: dict[str, Any]
    runs: list[dict[str, Any]]
    exists: bool
    tolerance: float
    near_optimal: dict[str, Any]
    n_feasible: int
    n_evals: int
    unique: bool
    on_bounds: list[str]
    free: dict[str, Any] | None = None
    binding: dict[str, float | None] = field(default_factory=dict)
    settings: dict[str, Any] = field(default_factory=dict)

    def reading(self) -> Reading:
        """The best point as the ``paper_consistent`` reading."""
        return reading_of(self.best["x"])


def _near_set(seen: Sequence[Assessment], best_objective: float) -> dict[str, Any]:
    """The near-optimal set of the evaluated readings (:data:`NEAR`): every distinct one
    that meets the constraints with an objective within :data:`NEAR` of the best's."""
    members = sorted({a.x: a for a in seen if a.feasible
                      and a.objective <= best_objective + NEAR}.values(),
                     key=lambda a: a.objective)
    top = best_objective + NEAR if math.isfinite(best_objective) else None
    if not members:
        return {"count": 0, "objective_max": top, "ranges": {}, "residual_range": [],
                "members": []}
    X = np.array([a.x for a in members])
    bl = blades()
    ranges: dict[str, Any] = {
        "F_bpf_N": [float(exp10(X[:, 0].min())), float(exp10(X[:, 0].max()))],
        "r_2bpf": [float(X[:, 1].min()), float(X[:, 1].max())],
        "r_other": [float(exp10(X[:, 2].min())), float(exp10(X[:, 2].max()))],
        "record_periods": [int(X[:, 3].min()), int(X[:, 3].max())],
        "t_end_s": [float(min(x[3] * bl[int(x[5])] / _BPF for x in X)),
                    float(max(x[3] * bl[int(x[5])] / _BPF for x in X))],
        "frequency_ratio": [float(X[:, 4].min()), float(X[:, 4].max())],
        "n_blades": sorted({bl[int(v)] for v in X[:, 5]}),
        "damping_convention": sorted({CONVENTIONS[int(v)] for v in X[:, 6]}),
    }
    return {"count": len(members), "objective_max": top, "ranges": ranges,
            "residual_range": [min(a.residual for a in members),
                               max(a.residual for a in members)],
            "members": [{"x": list(a.x), "residual": a.residual, "gap": a.gap,
                         "objective": a.objective}
                        for a in members[:_LISTED]]}


def _run(seed: int, maxiter: int, popsize: int, weight: float, pool_map: Any,
         constrained: bool) -> tuple[Assessment, list[Assessment]]:
    """One differential evolution, its populations evaluated by ``pool_map``: its best
    assessment (by what it minimised) and every assessment it made."""
    integrality = [False, False, False, True, False, True, True]
    ev = _Evaluator(weight, pool_map, constrained)
    differential_evolution(ev, _ranges(), seed=int(seed), maxiter=int(maxiter),
                           popsize=int(popsize), tol=0.0, polish=False,
                           integrality=integrality, init="latinhypercube",
                           updating="deferred", vectorized=True)
    return min(ev.seen, key=ev.key), ev.seen


def _binding(seen: Sequence[Assessment]) -> dict[str, float | None]:
    """Per constraint, the least residual (points) among the evaluated readings that meet
    every other constraint (None without one): how far dropping it alone would get."""
    out: dict[str, float | None] = {}
    for k in CONSTRAINTS:
        r = [a.residual for a in seen if all(ok for j, ok in a.passed.items() if j != k)]
        out[k] = float(min(r)) if r else None
    return out


def search(seeds: Sequence[int] = SEEDS, maxiter: int = MAXITER, popsize: int = POPSIZE,
           weight: float = 1.0, workers: int = 1, progress: bool = False,
           diagnostic: bool = True) -> ConsistencyResult:
    """Differential evolution for the most paper-consistent reading (module docstring).

    The objective is the robust residual (points) plus ``weight`` points for every per
    cent by which a neighbour of the Table 1 NDVA beats it on Eq. (12), for a reading that
    meets the constraints; a reading that does not ranks behind all of those
    (:func:`assess`).

    Parameters
    ----------
    seeds : sequence of int
        One search per seed.
    maxiter : int
        Generations of each search after the first.
    popsize : int
        Population of each search, per unknown (scipy's multiplier).
    weight : float
        Points of residual one per cent of optimality gap is worth.
    workers : int
        Processes evaluating each generation (the whole population is handed over at
        once, with deferred updating, so the result does not depend on their number).
    progress : bool
        Print each seed's best as it finishes.
    diagnostic : bool
        Also run the first seed, for half the generations, without the constraints and
        the optimality gap, on the residual alone: how close the paper's numbers can be
        fitted at all in whole periods, and which constraints that fit breaks
        (:attr:`ConsistencyResult.free`).

    Returns
    -------
    ConsistencyResult
    """
    runs, seen = [], []
    free = None
    # One pool for every run: each spawned worker pays its imports and compiled-code
    # loading (seconds) once per search, not once per seed.
    with multiprocessing.get_context("spawn").Pool(int(workers)) if workers > 1 \
            else contextlib.nullcontext() as pool:
        pool_map = pool.map if pool is not None else map
        for seed in seeds:
            best, evaluated = _run(seed, maxiter, popsize, weight, pool_map, constrained=True)
            seen.extend(evaluated)
            runs.append({"seed": int(seed), **best.document(), "n_evals": len(evaluated)})
            if progress:
                print(f"seed {seed}: residual {best.residual:.2f} points, feasible "
                      f"{best.feasible}, gap {100 * best.gap:.2f} %, {len(evaluated)} "
                      f"evaluations ({sum(a.feasible for a in evaluated)} feasible)",
                      flush=True)
        if diagnostic:
            fbest, evaluated = _run(seeds[0], max(1, maxiter // 2), popsize, weight,
                                    pool_map, constrained=False)
            seen.extend(evaluated)
            free = {"seed": int(seeds[0]), **fbest.document(), "n_evals": len(evaluated),
                    "broken": [k for k, ok in fbest.passed.items() if not ok]}
            if progress:
                print(f"without the constraints (seed {seeds[0]}): residual "
                      f"{fbest.residual:.2f} points, breaking "
                      f"{', '.join(free['broken']) or 'none'}", flush=True)
    ranges = _ranges()
    best = min(runs, key=lambda r: r["objective"])
    tolerance = float(_claims()["R-dva-bpf"].thresholds["close"])
    exists = bool(best["feasible"] and best["residual"] <= tolerance
                  and best["gap"] is not None and best["gap"] <= GAP_TOLERANCE)
    span = np.array([hi - lo for lo, hi in ranges], dtype=float)
    lo = np.array([r[0] for r in ranges], dtype=float)
    hi = np.array([r[1] for r in ranges], dtype=float)
    xb = np.array(best["x"])
    unique = all(
        np.all(np.array(r["x"][5:]) == xb[5:])
        and np.all(np.abs(np.array(r["x"][:5]) - xb[:5]) <= 0.1 * span[:5]) for r in runs)
    on_bounds = [NAMES[j] for j in range(5)
                 if xb[j] <= lo[j] + 0.01 * span[j] or xb[j] >= hi[j] - 0.01 * span[j]]
    settings = {"weight": weight, "maxiter": maxiter, "popsize": popsize,
                "seeds": list(seeds), "names": list(NAMES),
                "ranges": {k: list(v) for k, v in zip(NAMES[:5], ranges[:5], strict=True)},
                "blades": list(blades()), "conventions": list(CONVENTIONS),
                "bpf_Hz": _BPF, "gene_step": _STEP, "half_window_s": HALF_WINDOW_S,
                "residual": "largest |ours - paper| of the three percentages over the "
                            "record window (points)",
                "constraints": list(CONSTRAINTS), "gap_tolerance": GAP_TOLERANCE,
                "near": NEAR, "limit_g": _prior().limit_g}
    return ConsistencyResult(best=best, runs=runs, exists=exists, tolerance=tolerance,
                             near_optimal=_near_set(seen, float(best["objective"])
                                                    if best["feasible"] else math.inf),
                             n_feasible=int(sum(a.feasible for a in seen)),
                             n_evals=len(seen), unique=bool(unique), on_bounds=on_bounds,
                             free=free, binding=_binding(seen), settings=settings)


def agreement(doc: Mapping[str, Any], rel: float = 0.1) -> dict[str, bool]:
    """Per unknown, whether every seed's best point agrees with the best one.

    Continuous unknowns and the record's periods agree within ``rel`` of their range, the
    blade count and the convention exactly.

    Parameters
    ----------
    doc : mapping
        A document of :func:`result_document` (its ``runs``, ``best`` and ``settings``).
    rel : float
        Tolerance, as a fraction of each ranged unknown's range (-).

    Returns
    -------
    dict of str to bool
        By unknown, in the order of :data:`NAMES`.
    """
    ranges = doc["settings"]["ranges"]
    xb = doc["best"]["x"]
    out = {}
    for j, name in enumerate(NAMES):
        if name in ranges:
            lo, hi = ranges[name]
            out[name] = all(abs(r["x"][j] - xb[j]) <= rel * (hi - lo) for r in doc["runs"])
        else:
            out[name] = all(round(r["x"][j]) == round(xb[j]) for r in doc["runs"])
    return out


def result_document(result: ConsistencyResult) -> dict[str, Any]:
    """The search's result as the JSON document ``data/results/paper_consistent.json``.

    Besides the result's fields it holds ``statement`` and ``changes`` (each with ``value``
    and ``reason``), which :func:`ndva_study.readings.load_readings` reads as the
    ``paper_consistent`` reading, and ``verdict``, the sentence :func:`main` prints.

    Parameters
    ----------
    result : ConsistencyResult
        From :func:`search`.

    Notes
    -----
    No wall time: a rerun must give the same file.
    """
    reading = result.reading()
    return {
        "statement": reading.statement,
        "changes": {k: {"value": c.value, "reason": c.reason}
                    for k, c in reading.changes.items()},
        "exists": result.exists, "verdict": verdict_line(result),
        "tolerance": result.tolerance,
        "best": result.best, "runs": result.runs, "unique": result.unique,
        "near_optimal": result.near_optimal, "n_feasible": result.n_feasible,
        "n_evals": result.n_evals, "free": result.free, "binding": result.binding,
        "on_bounds": result.on_bounds, "settings": result.settings,
    }


def verdict_line(result: ConsistencyResult) -> str:
    """Whether a paper-consistent reading exists, in one sentence.

    Parameters
    ----------
    result : ConsistencyResult
        From :func:`search`.
    """
    b = result.best
    broken = [k for k, ok in b["passed"].items() if not ok]
    if result.exists:
        return (f"A paper-consistent reading exists: every constraint holds and the paper's "
                f"three percentages are within {b['residual']:.2f} points (at most "
                f"{result.tolerance:g}) over every record within {HALF_WINDOW_S:g} s.")
    why = (f"the best reading breaks {', '.join(broken)}" if broken else
           f"the best reading that meets the constraints misses the paper's three "
           f"percentages by {b['residual']:.2f} points (more than {result.tolerance:g})"
           if b["residual"] > result.tolerance else
           f"the best reading's optimality gap is {100 * b['gap']:.2f} % (more than "
           f"{100 * GAP_TOLERANCE:g} %)")
    return (f"No paper-consistent reading exists in the searched space: {why}; "
            f"paper_consistent is the best constrained reading found, and it does not "
            f"match the paper.")


def summary_text(doc: Mapping[str, Any]) -> str:
    """What the search found, in Markdown: whether a paper-consistent reading exists, how far
    the best reading is from the paper's numbers, the near-optimal set and the fit without
    the constraints.

    Parameters
    ----------
    doc : mapping
        A document of :func:`result_document` (``data/results/paper_consistent.json``).

    Returns
    -------
    str
        A bold headline, then sentences.
    """
    b, st = doc["best"], doc["settings"]
    m = b["measures"]
    res = [r["residual"] for r in doc["runs"]]
    head = ("**A paper-consistent reading exists.**" if doc["exists"] else
            "**No paper-consistent reading exists.**")
    out = [head,
           f"Searched with the record in whole rotor periods and the fit held over every "
           f"record within {st['half_window_s']:g} s, with Conclusion 3, the DVA's half of "
           f"Conclusion 2, Fig. 6 and the bare section's {st['limit_g']:g} g bound as "
           f"constraints, the best reading "
           + ("is within" if doc["exists"] else "misses")
           + " the paper's three percentages " + ("" if doc["exists"] else "by ")
           + f"**{b['residual']:.2f} points** at its worst record ({m['dva_bpf']:.1f}, "
           f"{m['ndva_bpf']:.1f} and {m['ndva_neighbour']:.1f} % against "
           f"{REPORTED['dva_bpf']:g}, {REPORTED['ndva_bpf']:g} and "
           f"{REPORTED['ndva_neighbour']:g}; its {len(res)} seeds {min(res):.2f} to "
           f"{max(res):.2f} points; a match needs {doc['tolerance']:g})"
           + (f", and a spring one gene step from the Table 1 NDVA's beats it on Eq. (12) "
              f"by {100 * b['gap']:.1f} %." if b["gap"] is not None else ".")]
    near = doc["near_optimal"]
    if near["count"]:
        g = near["ranges"]
        out.append(f"The {near['count']} evaluated readings within {st['near']:g} point of "
                   f"the best have {' or '.join(map(str, g['n_blades']))} blades, the "
                   f"absorber's damping read as "
                   f"{' or '.join(c.replace('_', ' ') for c in g['damping_convention'])}, "
                   f"{g['F_bpf_N'][0]:.0f}–{g['F_bpf_N'][1]:.0f} N at the BPF, Table 1's "
                   f"0.5 read as {g['frequency_ratio'][0]:.3f}–{g['frequency_ratio'][1]:.3f} "
                   f"and records of {g['record_periods'][0]}–{g['record_periods'][1]} "
                   f"periods.")
    free = doc.get("free")
    if free:
        out.append(f"Without the constraints a whole-period fit comes within "
                   f"{free['residual']:.2f} points, but it breaks "
                   f"{_constraint_words(free['broken'])} (its bare section "
                   f"{free['bare_peak_g']:.1f} g).")
    return " ".join(out)


#: Each constraint of :data:`CONSTRAINTS` in words: the claim, and the measurement.
_WORDS = MappingProxyType({
    "C3 steady": ("Conclusion 3", "the steady state"),
    "C3 record": ("Conclusion 3", "the record"),
    "C2 DVA steady": ("the DVA's half of Conclusion 2", "the steady state"),
    "C2 DVA record": ("the DVA's half of Conclusion 2", "the record"),
    "F6 record": ("Fig. 6", ""),
    "plausible": ("the plausibility bound", ""),
})


def _constraint_words(names: Sequence[str]) -> str:
    """Broken constraints in words, each claim once with its measurements."""
    by: dict[str, list[str]] = {}
    for k in names:
        claim, where = _WORDS[k]
        by.setdefault(claim, []).append(where)
    parts = [claim + (f" (in {' and '.join(w for w in ws if w)})" if any(ws) else "")
             for claim, ws in by.items()]
    if not parts:
        return "none of them"
    return parts[0] if len(parts) == 1 else ", ".join(parts[:-1]) + " and " + parts[-1]


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.studies.consistency [--out PATH]``: run the search, save it.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0.
    """
    from ..io import write_json_atomic
    from ..paths import RESULTS

    p = argparse.ArgumentParser(prog="python -m ndva_study.studies.consistency",
                                description="Search the reading most consistent with the "
                                            "paper and write it as JSON.")
    p.add_argument("--out", default=str(RESULTS / "paper_consistent.json"))
    p.add_argument("--seeds", type=int, nargs="+", default=list(SEEDS))
    p.add_argument("--maxiter", type=int, default=MAXITER)
    p.add_argument("--popsize", type=int, default=POPSIZE)
    p.add_argument("--workers", type=int, default=1)
    a = p.parse_args(argv)
    t0 = time.perf_counter()
    result = search(a.seeds, a.maxiter, a.popsize, workers=a.workers, progress=True)
    wall = time.perf_counter() - t0
    doc = result_document(result)
    write_json_atomic(a.out, doc)
    b = result.best
    print(f"best: residual {b['residual']:.2f} points, feasible {b['feasible']}, "
          f"{result.n_feasible} of {result.n_evals} evaluated readings feasible, "
          f"near-optimal set {result.near_optimal['count']}, unique {result.unique}, "
          f"on bounds {result.on_bounds or 'none'}, in {wall:.0f} s; wrote {a.out}",
          file=sys.stderr)
    print(doc["verdict"], file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
