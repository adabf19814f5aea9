"""The paper-consistent search (ndva_study.studies.consistency): whole rotor periods, the
record window, the constraints against hand-made truths (a 2-DOF receptance, the old
reading that broke Conclusion 3, a force past the plausibility bound), the optimality gap
against Eq. (12) of hand-made neighbours, and the committed result."""

from __future__ import annotations

import dataclasses
import json
import math
import tomllib

import numpy as np
import pytest

from ndva_study import readings
from ndva_study.design import (
    design_to_genes,
    fitness,
    genes_to_design,
    load_bounds,
)
from ndva_study.design.comparison import DVA, TABLE1_NDVA, compare_designs
from ndva_study.paper import table1_absorber
from ndva_study.paths import DATA, RESULTS
from ndva_study.scenario import scenario_from_dict
from ndva_study.studies import consistency as C
from ndva_study.studies.replication import paper_measures, paper_records

A1, A3, A5 = 2.21e5, -8.1e9, 2.45e14        # Table 1, written out here
PAPER = {"dva_bpf": 67.1, "ndva_bpf": 55.4, "ndva_neighbour": 67.0}
SAVED = RESULTS / "paper_consistent.json"
PRIOR = tomllib.loads((DATA / "prior.toml").read_text(encoding="utf-8"))
CLAIMS = tomllib.loads((DATA / "claims.toml").read_text(encoding="utf-8"))
G0 = 9.80665


def _scenario(x):
    reading = C.reading_of(x)
    return scenario_from_dict(readings.scenario_document(reading), origin=reading.name)


def _saved():
    assert SAVED.is_file(), f"{SAVED} is missing: run `make readings`"
    return json.loads(SAVED.read_text(encoding="utf-8"))


def test_the_space_is_the_priors_blade_counts_and_whole_record_periods():
    assert C.blades() == tuple(PRIOR["unknowns"]["n_blades"]["values"])
    rp = PRIOR["unknowns"]["record_periods"]
    assert C.record_periods() == (rp["low"], rp["high"])
    assert C.CONVENTIONS == ("ratio", "primary", "loss_factor")


@pytest.mark.parametrize("ib", range(5))
@pytest.mark.parametrize(("ic", "zeta2"), [(0, 0.005), (1, 0.005 / 0.49), (2, 0.0025)])
def test_a_point_is_a_reading_with_the_bpf_on_17_2_hz_and_a_whole_period_record(ib, ic, zeta2):
    n = (3, 4, 5, 6, 7)[ib]
    logF, r2, logro, r = 2.5, 0.7, -1.3, 0.49
    s = _scenario([logF, r2, logro, 40.3, r, ib + 0.2, ic - 0.3])   # integers are rounded
    assert s.system.n_blades == n and pytest.approx(17.2, rel=1e-12) == s.system.BPF
    assert s.system.f == pytest.approx(np.arange(1, 12) * 17.2 / n, rel=1e-12)
    # 40 whole rotor periods of 17.2 / n Hz.
    assert s.settings.t_end == pytest.approx(40 * n / 17.2, rel=1e-12)
    assert s.settings.t_end * s.system.f_rot == pytest.approx(40.0, abs=1e-9)
    h = s.system.harmonics
    F = 10.0**logF
    assert s.system.F0[h == n][0] == pytest.approx(F, rel=1e-12)
    if 2 * n <= 11:
        assert s.system.F0[h == 2 * n][0] == pytest.approx(r2 * F, rel=1e-12)
    other = (h != n) & (h != 2 * n)
    assert np.all(s.system.F0[other] == pytest.approx(10.0**logro * F, rel=1e-12))
    assert s.dva.omega / s.system.omega_n == pytest.approx(r, rel=1e-12)
    assert s.ndva.m2 == pytest.approx(A1 / (2 * math.pi * 17.2) ** 2, rel=1e-12)
    assert s.ndva.zeta2 == pytest.approx(zeta2, rel=1e-12)
    assert set(C.reading_of([logF, r2, logro, 40, r, ib, ic]).changes) <= set(readings.CHANGES)


@pytest.mark.parametrize(("ib", "periods", "expected"), [
    (1, 52, (50, 51, 52, 53, 54)),      # 4.3 Hz: 0.5 s is 2.15 periods
    (0, 30, (28, 29, 30, 31, 32)),      # 5.73 Hz: 2.87 periods
    (2, 20, (19, 20, 21)),              # 3.44 Hz: 1.72 periods
    (4, 90, (89, 90, 91)),              # 2.46 Hz: 1.23 periods
])
def test_the_record_window_is_every_whole_period_count_within_half_a_second(
        ib, periods, expected):
    s = _scenario([2.5, 0.7, -1.3, periods, 0.49, ib, 0])
    window = C.record_window(s)
    assert window == expected
    T = 1.0 / s.system.f_rot
    assert all(abs(p * T - s.settings.t_end) <= 0.5 for p in window)
    assert abs((window[0] - 1) * T - s.settings.t_end) > 0.5
    assert abs((window[-1] + 1) * T - s.settings.t_end) > 0.5


def test_a_record_of_part_of_a_period_has_no_window(reference):
    s = dataclasses.replace(reference, settings=dataclasses.replace(
        reference.settings, t_end=reference.settings.t_end + 0.05))
    with pytest.raises(ValueError, match="whole number of periods"):
        C.record_window(s)


def _dva_attenuation_by_hand(s):
    """Steady-state attenuation (%) of the DVA from the 2-DOF receptance, written out."""
    m1, k1, c1 = s.system.m1, s.system.k1, s.system.c1
    m2, k2 = s.dva.m2, s.dva.a1
    c2 = 2.0 * s.dva.zeta2 * math.sqrt(k2 * m2)
    w = 2.0 * math.pi * s.system.f
    z2 = k2 - m2 * w**2 + 1j * w * c2
    X1 = z2 / ((k1 + k2 - m1 * w**2 + 1j * w * (c1 + c2)) * z2 - (k2 + 1j * w * c2) ** 2)
    X0 = 1.0 / (k1 - m1 * w**2 + 1j * w * c1)
    return 100.0 * (1.0 - np.abs(X1) / np.abs(X0))


@pytest.fixture(scope="module")
def old_reading():
    """The reading the search gave before issue 19: 9.27 s, 0.215 N off the BPF; here on
    40 whole periods (9.30 s), where it still breaks Conclusion 3 in the record."""
    return [2.1435530745736595, 1.2741731942253414, -2.8106846621970116, 40, 0.4678765, 1, 2]


def test_a_reading_that_breaks_conclusion_3_is_rejected(old_reading):
    a = C.assess(old_reading)
    s = _scenario(old_reading)
    # The paper's measurement at 1/rev and 2/rev, by the record path of compare_designs
    # (its own simulation of the scenario's record): far beyond 10 % at the low harmonics.
    t1 = table1_absorber(s)
    rec = compare_designs(s, {DVA: [s.ndva.m2, s.dva.a1, 0.0, 0.0],
                              TABLE1_NDVA: [t1.m2, t1.a1, t1.a3, t1.a5]},
                          measurement="record").attenuation.set_index("harmonic")
    low = max(abs(rec.loc[h, d]) for h in (1, 2) for d in (DVA, TABLE1_NDVA))
    assert low > 50.0                   # 58.5 %: Conclusion 3 allows 10
    assert a.passed["C3 record"] is False and a.margins["C3 record"] <= 10.0 - low + 1e-6
    assert not a.feasible and a.objective >= 1000.0 and math.isnan(a.gap)
    assert a.violation > 0.0


def test_the_dva_only_at_the_bpf_and_c3_steady_follow_the_2dof_receptance(old_reading):
    a = C.assess(old_reading)
    s = _scenario(old_reading)
    att = _dva_attenuation_by_hand(s)
    b = s.system.bpf_index
    only = min(att[b] - 10.0, np.min(10.0 - np.delete(att, b)))
    assert a.margins["C2 DVA steady"] == pytest.approx(only, abs=1e-3)
    assert a.passed["C2 DVA steady"] == bool(att[b] > 10 and np.all(np.delete(att, b) <= 10))
    # C3 in the steady state: the DVA alone is already a lower bound on the worst.
    assert 10.0 - a.margins["C3 steady"] >= np.max(np.abs(att[:2])) - 1e-3


def test_a_bare_section_past_the_bound_is_implausible():
    x = [math.log10(5000.0), 0.5, -1.0, 40, 0.5, 1, 0]
    s = _scenario(x)
    # The bare primary's steady state at every harmonic, by hand, in g.
    w = 2.0 * math.pi * s.system.f
    X0 = s.system.F0 / np.abs(s.system.k1 - s.system.m1 * w**2 + 1j * w * s.system.c1)
    peak = float(np.max(w**2 * X0 / G0))
    limit = PRIOR["plausibility"]["limit_g"]
    assert peak > limit
    a = C.assess(x)
    assert a.bare_peak_g == pytest.approx(peak, rel=1e-9)
    assert a.passed["plausible"] is False
    assert a.margins["plausible"] == pytest.approx(limit - peak, rel=1e-9)
    assert not a.feasible


def test_the_robust_residual_is_the_worst_record_of_the_window(old_reading):
    a = C.assess(old_reading)
    s = _scenario(old_reading)
    # Each record of the window simulated on its own, from rest, by paper_measures.
    dev = {}
    for p in C.record_window(s):
        m = paper_measures(s, t_end=p / s.system.f_rot)
        dev[p] = max(abs(m[k] - PAPER[k]) for k in PAPER)
        for k in PAPER:
            assert a.measures[str(p)][k] == pytest.approx(m[k], abs=1e-6)
    assert a.residual == pytest.approx(max(dev.values()), abs=1e-6)
    assert C.paper_residual(s)[0] == pytest.approx(max(dev.values()), abs=1e-9)


def test_f6_is_the_side_ratio_of_each_record(old_reading):
    from ndva_study.spectrum import amplitude_spectrum
    from ndva_study.studies.verdicts import side_ratios

    s = _scenario(old_reading)
    a = C.assess(old_reading)
    worst = math.inf
    for p in C.record_window(s):
        r = paper_records(s, table1_absorber(s), p / s.system.f_rot)
        freq, dva = amplitude_spectrum(r.x_dva[:-1], s.dt)
        _, ndva = amplitude_spectrum(r.x_ndva[:-1], s.dt)
        worst = min(worst, side_ratios(s, freq, ndva, dva)["side_ratio"])
    assert a.margins["F6 record"] == pytest.approx(worst - 2.0, rel=1e-6)
    assert a.passed["F6 record"] == (worst > 2.0)


def test_each_record_of_the_window_is_its_own_simulation_bit_for_bit(old_reading):
    # The one long record's first p periods against p periods simulated on their own,
    # from rest (paper_measures), and their spectra one by one: the same bits.
    a = C.assess(old_reading)
    s = _scenario(old_reading)
    for p in C.record_window(s):
        assert a.measures[str(p)] == paper_measures(s, t_end=p / s.system.f_rot)


def test_the_steady_constraints_are_compare_designs_columns_bit_for_bit(old_reading):
    a = C.assess(old_reading)
    s = _scenario(old_reading)
    t1 = table1_absorber(s)
    att = compare_designs(s, {DVA: [s.ndva.m2, s.dva.a1, 0.0, 0.0],
                              TABLE1_NDVA: [t1.m2, t1.a1, t1.a3, t1.a5]}).attenuation
    dva, ndva = att[DVA].to_numpy(dtype=float), att[TABLE1_NDVA].to_numpy(dtype=float)
    b, low = s.system.bpf_index, s.system.harmonics <= s.system.n_blades // 2
    # C2's DVA half and C3 as the claims state them, on the comparison's own columns.
    assert a.margins["C2 DVA steady"] == min(dva[b] - 10.0, np.min(10.0 - np.delete(dva, b)))
    assert a.margins["C3 steady"] == 10.0 - max(np.max(np.abs(dva[low])),
                                                np.max(np.abs(ndva[low])))


def _gap_by_hand(s, bounds, step=0.02):
    t1 = [s.ndva.m2, A1, A3, A5]
    g0 = design_to_genes([t1], s)[0]
    span = bounds.xu - bounds.xl
    # The spring genes only (r, log_x3, log_x5): the mass stays the paper's.
    G = [g0 + sign * step * span[j] * np.eye(4)[j] for j in (1, 2, 3) for sign in (1.0, -1.0)]
    X = genes_to_design(np.array(G), s, bounds.a3_sign)
    back = design_to_genes(X, s)
    for k, g in enumerate(G):
        np.testing.assert_allclose(back[k], g, rtol=1e-12, atol=1e-12)
    return fitness([t1], s)[0], fitness(X, s)


def test_optimality_gap_is_the_best_neighbours_gain_on_eq_12(reference):
    bounds = load_bounds()
    I0, In = _gap_by_hand(reference, bounds)
    assert np.isfinite(I0) and np.isfinite(In).any()
    gap = C.optimality_gap(reference)
    assert gap == pytest.approx(max(0.0, (I0 - np.min(In)) / I0), rel=1e-12, abs=1e-15)
    assert gap > 0.0       # the Table 1 NDVA is no local optimum in the reference reading


def test_a_table1_ndva_without_a_valid_value_has_gap_one(reference):
    # Table 1's min k_eff is 0.455 a1: a margin of 0.9 rejects it before any simulation.
    strict = dataclasses.replace(load_bounds(), k_eff_margin=0.9)
    assert C.optimality_gap(reference, strict) == 1.0


@pytest.fixture(scope="module")
def tiny():
    return C.search(seeds=(0, 1), maxiter=1, popsize=2)


def test_a_tiny_search_keeps_every_reading_and_says_whether_one_exists(tiny):
    assert isinstance(tiny, C.ConsistencyResult)
    assert [r["seed"] for r in tiny.runs] == [0, 1]
    for run in tiny.runs:
        assert run["n_evals"] == 2 * 7 * 2         # popsize x unknowns, initial + 1 generation
        x = run["x"]
        assert float(x[3]).is_integer() and x[5] in range(5) and x[6] in range(3)
        a = C.assess(x)
        assert run["objective"] == pytest.approx(a.objective, rel=1e-12)
        assert run["residual"] == pytest.approx(a.residual, rel=1e-12)
    assert tiny.n_evals == 3 * 28                   # two seeds and the diagnostic run
    assert tiny.best["objective"] == min(r["objective"] for r in tiny.runs)
    # Existence is the three conditions, nothing else.
    b = tiny.best
    assert tiny.exists == bool(b["feasible"] and b["residual"] <= 2.0
                               and b["gap"] is not None and b["gap"] <= 0.005)
    assert tiny.tolerance == CLAIMS["R-dva-bpf"]["close"]
    line = C.verdict_line(tiny)
    assert line.startswith("A paper-consistent reading exists" if tiny.exists else
                           "No paper-consistent reading exists")
    # The diagnostic run minimises the residual alone: at least as close as the best.
    assert tiny.free is not None and tiny.free["residual"] <= max(r["residual"]
                                                                  for r in tiny.runs) + 1e3
    assert set(tiny.binding) == set(C.CONSTRAINTS)


def test_the_committed_result_reassesses_to_its_numbers():
    doc = _saved()
    best = doc["best"]
    a = C.assess(best["x"])
    assert a.residual == pytest.approx(best["residual"], rel=1e-9)
    assert a.objective == pytest.approx(best["objective"], rel=1e-9)
    assert a.passed == best["passed"]
    for k, v in best["margins"].items():
        assert a.margins[k] == pytest.approx(v, rel=1e-9, abs=1e-9)
    # Its record is whole rotor periods, and every record of its window is in the result.
    s = _scenario(best["x"])
    assert float(best["x"][3]).is_integer()
    assert s.settings.t_end * s.system.f_rot == pytest.approx(best["x"][3], abs=1e-9)
    assert sorted(map(int, best["by_record"])) == list(C.record_window(s))
    assert best["residual"] == pytest.approx(max(
        max(abs(m[k] - PAPER[k]) for k in PAPER) for m in best["by_record"].values()))
    # Whether it exists follows from its numbers, and the verdict says so.
    exists = bool(best["feasible"] and best["residual"] <= doc["tolerance"]
                  and best["gap"] is not None and best["gap"] <= C.GAP_TOLERANCE)
    assert doc["exists"] == exists
    assert doc["verdict"].startswith("A paper-consistent reading exists" if exists else
                                     "No paper-consistent reading exists")


def test_the_committed_near_optimal_set_is_within_its_band():
    doc = _saved()
    near = doc["near_optimal"]
    assert near["count"] >= len(near["members"])
    if doc["best"]["feasible"]:
        assert near["objective_max"] == pytest.approx(doc["best"]["objective"] + C.NEAR)
        assert near["count"] >= 1                   # the best is in its own set
        for m in near["members"]:
            assert m["objective"] <= near["objective_max"] + 1e-12
            # A feasible reading's objective is its residual plus 100 points per unit gap.
            assert m["objective"] == pytest.approx(m["residual"] + 100.0 * m["gap"])
        if near["members"]:
            xs = np.array([m["x"] for m in near["members"]])
            assert near["ranges"]["record_periods"][0] <= xs[:, 3].min()
            assert xs[:, 3].max() <= near["ranges"]["record_periods"][1]


def test_the_committed_result_is_the_reading_its_point_gives_with_the_default_settings():
    doc = _saved()
    reading = C.reading_of(doc["best"]["x"])
    assert set(doc["changes"]) == set(reading.changes)
    for k, ch in reading.changes.items():
        assert doc["changes"][k] == {"value": ch.value, "reason": ch.reason}, k
    st = doc["settings"]
    assert st["seeds"] == list(C.SEEDS) and [r["seed"] for r in doc["runs"]] == list(C.SEEDS)
    assert st["maxiter"] == C.MAXITER and st["popsize"] == C.POPSIZE and st["weight"] == 1.0
    assert st["blades"] == list(C.blades()) and st["conventions"] == list(C.CONVENTIONS)
    assert st["bpf_Hz"] == 17.2 and st["limit_g"] == PRIOR["plausibility"]["limit_g"]
    assert doc["best"] == min(doc["runs"], key=lambda r: r["objective"])
    # The readings file reads this result as its paper_consistent reading.
    assert dict(readings.load_readings()["paper_consistent"].changes) == dict(reading.changes)


def test_agreement_compares_every_unknown_of_the_seeds():
    x = [2.0, 1.2, -1.9, 40.0, 0.4987, 1.0, 2.0]
    doc = {"best": {"x": x}, "runs": [{"x": x}, {"x": [*x[:3], 47.0, x[4], 1.0, 0.0]}],
           "settings": {"ranges": {"log10_F_bpf": [1.7, 3.7], "r_2bpf": [0.0, 1.5],
                                   "log10_r_other": [-3.0, 0.0], "record_periods": [20, 90],
                                   "frequency_ratio": [0.45, 0.55]}}}
    got = C.agreement(doc)
    assert list(got) == list(C.NAMES)
    assert got["record_periods"] is True          # 7 periods of a 70-period range
    assert got["damping_convention"] is False and got["n_blades"] is True
    doc["runs"][1]["x"][3] = 48.0
    assert C.agreement(doc)["record_periods"] is False
