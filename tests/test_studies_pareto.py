"""The NSGA-II trade-off (ndva_study.studies.pareto): determinism, dominance, the front on
DOP853, the linear family against the exact DVA, the gap on constructed points."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ndva_study import design as O
from ndva_study.frf import linear_amplitudes
from ndva_study.model import Absorber
from ndva_study.periodic import solve_periodic
from ndva_study.spectrum import attenuation_ratio
from ndva_study.status import Status
from ndva_study.studies import pareto
from ndva_study.studies.replication import dva_bpf_attenuation_exact


def test_nsga2_is_deterministic_under_a_seed(cheap, front):
    again = pareto.pareto_front(cheap, pop_size=12, n_gen=4, seed=3, max_windows=None)
    pd.testing.assert_frame_equal(front.front, again.front)
    assert front.n_evals == again.n_evals <= 12 * 4


def test_nsga2_front_is_feasible_and_non_dominated(front):
    fr = front.front
    assert len(fr) >= 2
    assert fr["feasible"].all() and (fr["status"] == Status.OK.label).all()
    bounds = O.load_bounds()
    assert bounds.contains(fr[list(O.GENES)].to_numpy()).all()
    F = fr[["att_bpf", "att_mean_other"]].to_numpy()
    for i in range(len(F)):
        for j in range(len(F)):
            dominates = np.all(F[j] >= F[i]) and np.any(F[j] > F[i])
            assert not dominates, (i, j)


def test_the_ends_of_the_front_hold_on_dop853_against_the_exact_primary(front,
                                                                         dop853_periodic):
    # Independent of the fast path on both sides: each end design's periodic orbit on
    # solve_ivp's DOP853 (rtol 1e-10; Newton on its one-period map, stable), the primary
    # alone from the exact FRF.
    s = front.scenario
    A0 = linear_amplitudes(s, None)
    b = s.system.bpf_index
    for _, row in front.front.iloc[[0, -1]].iterrows():
        ab = Absorber.from_design_row(row[["m2", "a1", "a3", "a5"]], s.ndva.zeta2)
        guess = solve_periodic(s, ab, steps_per_period=2 * s.settings.steps_per_period)
        assert guess.converged, guess.message
        orbit = dop853_periodic(s, ab, guess.y0)
        assert orbit.residual <= 1e-9 and np.max(np.abs(orbit.multipliers)) < 1.0
        att = attenuation_ratio(orbit.amplitudes, A0)
        assert att[b] == pytest.approx(row.att_bpf, abs=0.05)
        assert np.mean(np.delete(att, b)) == pytest.approx(row.att_mean_other, abs=0.05)


def test_linear_family_at_the_bpf_tuning_is_the_exact_dva(ref, front):
    # The family in the full reference procedure (the cheap one is not settled enough for
    # a 0.5 % comparison), against the exact primary-alone amplitudes.
    full = pareto.ParetoResult(front=front.front, evaluated=front.evaluated,
                               A0=linear_amplitudes(ref, None), n_evals=0,
                          wall_time=0.0, settings={}, scenario=ref)
    fam = pareto.linear_family(full, r=[0.9, 1.0, 1.1], mu=[ref.mu])
    for r, att in zip(fam["r"], fam["att_bpf"], strict=True):
        m2 = ref.ndva.m2
        dva = Absorber(m2, ref.ndva.zeta2, m2 * (2 * math.pi * ref.system.BPF * r) ** 2)
        exact = attenuation_ratio(linear_amplitudes(ref, dva),
                                  linear_amplitudes(ref, None))[ref.system.bpf_index]
        assert att == pytest.approx(exact, rel=5e-3), r
    assert fam.loc[fam["r"] == 1.0, "att_bpf"].iloc[0] == pytest.approx(
        dva_bpf_attenuation_exact(ref), rel=5e-3)
    placed = pareto.place_designs(full, {"DVA": "linear"})  # k2 = a1 of r = 1 to 7 digits
    assert placed["att_bpf"].iloc[0] == pytest.approx(
        fam.loc[fam["r"] == 1.0, "att_bpf"].iloc[0], rel=1e-5)


def test_pareto_gap_on_constructed_points():
    front = pd.DataFrame({"att_bpf": [60.0, 10.0], "att_mean_other": [5.0, 15.0]})
    pts = pd.DataFrame({"att_bpf": [57.0, 10.0, 70.0, 8.0],
                        "att_mean_other": [4.0, 15.0, 1.0, 10.0]})
    np.testing.assert_allclose(pareto.pareto_gap(front, pts), [1.0, 0.0, -10.0, 2.0])


def test_dominates_by_hand():
    placed = pd.DataFrame({"design": ["DVA", "T1", "GA", "tie", "none"],
                           "att_bpf": [52.05, 18.19, -3.68, 52.05, math.nan],
                           "att_mean_other": [5.75, 5.14, 8.63, 5.75, 9.0]})
    assert pareto.dominates(placed, "DVA", "T1")       # better on both
    assert not pareto.dominates(placed, "T1", "DVA")
    assert not pareto.dominates(placed, "DVA", "GA")   # a trade-off: neither dominates
    assert not pareto.dominates(placed, "GA", "DVA")
    assert pareto.dominates(placed, "DVA", "tie") and pareto.dominates(placed, "tie", "DVA")
    assert not pareto.dominates(placed, "none", "T1")  # no measurement: no dominance
    assert not pareto.dominates(placed, "DVA", "none")
    assert pareto.dominates(placed.set_index("design"), "DVA", "T1")
    with pytest.raises(ValueError, match=r"b: expected one of the designs .* got 'X'"):
        pareto.dominates(placed, "DVA", "X")
