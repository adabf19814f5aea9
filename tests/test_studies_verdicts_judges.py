"""The judges (ndva_study.studies.verdicts.judges) follow their stated thresholds: every
judge on a hand-built Evidence whose right verdict, margin and uncertainty are known by
hand, with the thresholds of data/claims.toml; and "undecided" where a choice without
physics (the median seed, the whole-record measurement, the box edge) moves the value
across a threshold."""

from __future__ import annotations

import dataclasses
import math
from types import MappingProxyType

import pytest
from verdicts_evidence import A1, A3, A5, DVA, MU, T1, col, evidence, seed

from ndva_study.studies import verdicts


@pytest.fixture(scope="module")
def claims():
    return verdicts.load_claims()


def _judge(ev, claim):
    return verdicts.JUDGES[claim.id](ev, claim)


def _with(claim, **thresholds):
    return dataclasses.replace(claim, thresholds=MappingProxyType({**claim.thresholds,
                                                                   **thresholds}))


def test_t1_mu_is_an_input_with_the_free_mass_ratio_beside_it(ref, claims):
    c = claims["T1-mu"]
    m1 = ref.system.m1

    def ev(*factors):
        return evidence(ref, {}, [seed("free", k, m2=f * MU * m1) for k, f in
                                   enumerate(factors)])

    for factors in ((1.0, 1.0, 1.0), (1.05, 1.08, 3.0), (0.2, 2.0, 3.0)):
        v = _judge(ev(*factors), c)
        assert v.verdict == "not checkable" and math.isnan(v.margin)
    v = _judge(ev(1.0, 1.08, 1.2), c)
    assert v.ours.startswith(f"{MU:g}")
    assert v.free_mass.startswith(f"{1.08 * MU:.3f} ({MU:.3f}..{1.2 * MU:.3f})")
    assert _judge(evidence(ref, {}), c).free_mass == ""                 # no free-mass seeds


def test_table1_inputs_are_not_checkable(ref, claims):
    ev = evidence(ref, {})
    r = _judge(ev, claims["T1-r"])
    assert r.verdict == "not checkable" and r.ours == f"{ref.dva.omega / ref.system.omega_n:.3f}"
    z = _judge(ev, claims["T1-zeta"])
    assert z.verdict == "not checkable" and z.ours == f"{ref.system.zeta1:g} / {ref.ndva.zeta2:g}"


def _a1_seeds(ref, *factors, bounds=()):
    """Equal-mass seeds with a1 = factor x Table 1's, the first the best."""
    return evidence(ref, {}, [seed("equal", k, a1=f * A1, bounds=bounds if k == 0 else ())
                               for k, f in enumerate(factors)])


def test_t1_a1_judges_the_best_seed_with_the_median_as_its_uncertainty(ref, claims):
    c = claims["T1-a1"]
    # Best 3 % off, median 4 %: reproduced, 2 % inside the 5 %, the median 1 % closer.
    v = _judge(_a1_seeds(ref, 1.03, 1.04, 1.5), c)
    assert v.verdict == "reproduced"
    assert (v.margin, v.uncertainty) == (pytest.approx(2.0), pytest.approx(1.0))
    assert v.spread == f"{1.03 * A1:.3g} / {1.04 * A1:.3g} / {1.5 * A1:.3g} N/m"
    assert "best design" in v.ours
    # The best seed tuned like Table 1, the median 30 % off: the seed flips it.
    v = _judge(_a1_seeds(ref, 1.03, 1.3, 1.3), c)
    assert v.verdict == "undecided" and v.reason.startswith("Undecided")
    assert (v.margin, v.uncertainty) == (pytest.approx(2.0), pytest.approx(27.0))
    # All 30 % off: not reproduced, 5 % beyond the 25 %, no seed closer.
    v = _judge(_a1_seeds(ref, 1.3, 1.3, 1.3), c)
    assert v.verdict == "not reproduced"
    assert (v.margin, v.uncertainty) == (pytest.approx(-5.0), pytest.approx(0.0))
    assert _judge(_a1_seeds(ref, 1.03, 1.04, 1.05), _with(c, close=0.01)).verdict == "partly"
    assert _judge(evidence(ref, {}), c).verdict == "not checkable"


def test_t1_a1_at_the_box_edge_is_judged_against_the_edge(ref, claims):
    c = claims["T1-a1"]
    # At r = upper with a1 30 % above Table 1's: past the edge it only grows, away.
    v = _judge(_a1_seeds(ref, 1.3, 1.3, bounds=["r = upper (1.3)"]), c)
    assert v.verdict == "not reproduced" and "upper edge of the GA's box in r" in v.reason
    assert (v.margin, v.uncertainty) == (pytest.approx(-5.0), pytest.approx(0.0))
    # At r = upper 10 % below Table 1's: Table 1's a1 lies past the edge.
    v = _judge(_a1_seeds(ref, 0.9, 0.9, bounds=["r = upper (1.3)"]), c)
    assert v.verdict == "undecided"
    # The same seed inside the box: partly, 15 % inside the 25 %.
    v = _judge(_a1_seeds(ref, 0.9, 0.9), c)
    assert v.verdict == "partly" and v.margin == pytest.approx(-5.0)


def _a3_seeds(ref, a3, stroke, bounds=(), n=1):
    return evidence(ref, {}, [seed("equal", k, a3=a3, stroke=stroke,
                                     bounds=bounds if k == 0 else ()) for k in range(n)])


def test_t1_a3_is_not_checkable_when_the_cubic_force_does_nothing_at_the_stroke(ref, claims):
    c = claims["T1-a3"]
    a3 = 1.02 * A3

    def ev(*strokes):   # seed k is the k-th best
        return evidence(ref, {}, [seed("equal", k, a3=a3, stroke=x)
                                   for k, x in enumerate(strokes)])

    def stroke(effect):   # |a3| x^2 / a1 = effect
        return math.sqrt(effect * A1 / abs(a3))

    v = _judge(ev(stroke(0.02), stroke(0.9), stroke(0.9)), c)   # the best: 2 % of a1 x
    assert v.verdict == "not checkable" and "2.0 %" in v.reason and math.isnan(v.margin)
    v = _judge(ev(stroke(0.06), stroke(0.01), stroke(0.01)), c)
    assert v.verdict == "reproduced" and v.margin == pytest.approx(8.0)   # 10 - 2 %
    # With the threshold of the file replaced, the same evidence gets a real verdict.
    loose = _with(c, effect=0.01)
    assert _judge(ev(stroke(0.02), stroke(0.9)), loose).verdict == "reproduced"
    assert _judge(ev(stroke(0.02), stroke(0.9)), _with(loose, close=0.01)).verdict == "partly"
    far = evidence(ref, {}, [seed("equal", 0, a3=3.0 * A3, stroke=stroke(0.5))])
    assert _judge(far, c).verdict == "not reproduced"


def test_t1_a3_at_the_box_edge_is_judged_against_the_edge_not_left_unchecked(ref, claims):
    c = claims["T1-a3"]
    edge = ["log_x3 = upper (1)"]
    tiny = 1e-5                    # a stroke at which the cubic force does nothing
    # The reference's case: at the upper edge |a3| is 6.4 % of Table 1's, and the box
    # stops it only from shrinking further: 93.6 % off, 43.6 % beyond the 50 %.
    v = _judge(_a3_seeds(ref, 0.064 * A3, tiny, edge, n=3), c)
    assert v.verdict == "not reproduced"
    assert (v.margin, v.uncertainty) == (pytest.approx(-43.6), pytest.approx(0.0))
    assert "upper edge of the GA's box in log_x3" in v.reason
    # Table 1's cubic force at its own stroke (3 mm here): 8.1e9 x 9e-6 / 2.21e5 = 33 %.
    assert "Table 1's term adds 33 % of the linear force at its own 3.0 mm stroke" in v.reason
    # The same seed inside the box does nothing at its stroke: not checkable.
    assert _judge(_a3_seeds(ref, 0.064 * A3, tiny, n=3), c).verdict == "not checkable"
    # At the upper edge with |a3| three times Table 1's, Table 1's lies past the edge, in
    # the direction the search was going: undecided, not "not reproduced".
    v = _judge(_a3_seeds(ref, 3.0 * A3, tiny, edge), c)
    assert v.verdict == "undecided"
    assert (v.margin, v.uncertainty) == (pytest.approx(-150.0), pytest.approx(200.0))
    # At the lower edge the box stops |a3| from growing: Table 1's, 5 times larger, lies
    # within the ten times probed past it.
    v = _judge(_a3_seeds(ref, 0.2 * A3, tiny, ["log_x3 = lower (-1)"]), c)
    assert v.verdict == "undecided" and "lower edge" in v.reason


def test_t1_a5_weighs_the_quintic_force_by_the_fourth_power(ref, claims):
    c = claims["T1-a5"]

    def stroke(effect):   # a5 x^4 / a1 = effect
        return (effect * A1 / A5) ** 0.25

    small = evidence(ref, {}, [seed("equal", 0, a5=1.3 * A5, stroke=stroke(0.04 / 1.3))])
    assert _judge(small, c).verdict == "not checkable"
    large = evidence(ref, {}, [seed("equal", 0, a5=1.3 * A5, stroke=stroke(0.06 / 1.3))])
    v = _judge(large, c)
    assert v.verdict == "partly" and abs(v.margin) == pytest.approx(20.0)   # +30 %
    # At the upper edge in log_x5 an a5 twice Table 1's could still shrink onto it.
    edge = evidence(ref, {}, [seed("equal", 0, a5=2.0 * A5, stroke=stroke(0.06 / 2.0),
                                     bounds=["log_x5 = upper (1)"])])
    assert _judge(edge, c).verdict == "undecided"


def _dva(ref, claims, exact, record):
    return _judge(evidence(ref, {}, measures={"dva_exact": exact, "record_dva_bpf": record}),
                  claims["R-dva-bpf"])


def test_r_dva_bpf_compares_the_exact_value_with_67_1(ref, claims):
    got = {x: _dva(ref, claims, x, x).verdict for x in (66.0, 69.0, 60.0, 78.0, 50.0)}
    assert got == {66.0: "reproduced", 69.0: "reproduced", 60.0: "partly", 78.0: "not reproduced",
                   50.0: "not reproduced"}
    c = _with(claims["R-dva-bpf"], close=0.5)
    assert _judge(evidence(ref, {}, measures={"dva_exact": 66.0, "record_dva_bpf": 66.0}), c
                  ).verdict == "partly"


def test_r_dva_bpf_is_undecided_where_the_papers_measurement_crosses_a_threshold(ref, claims):
    # paper_consistent: partly by 0.1 point, and the record would be reproduced.
    v = _dva(ref, claims, 69.2, 67.9)
    assert v.verdict == "undecided"
    assert (v.margin, v.uncertainty) == (pytest.approx(-0.1), pytest.approx(1.3))
    assert v.reason.startswith("Undecided: 0.1 points from its threshold")
    # The reference: 5.1 points beyond the 10, and the record is further off still.
    v = _dva(ref, claims, 52.0, 43.7)
    assert v.verdict == "not reproduced"
    assert (v.margin, v.uncertainty) == (pytest.approx(-5.1), pytest.approx(0.0))


@pytest.mark.parametrize(("ndva", "dva", "verdict"), [
    (55.0, 67.0, "reproduced"),        # within 2 points, below the DVA
    (56.0, 50.0, "partly"),            # within 2 points, above the DVA
    (60.0, 67.0, "partly"),            # within 10 points, below the DVA
    (60.0, 55.0, "not reproduced"),    # within 10 points, above the DVA
    (40.0, 67.0, "not reproduced"),    # 15 points off
])
def test_r_ndva_bpf_needs_the_papers_order(ref, claims, ndva, dva, verdict):
    # The whole record measures the same: nothing without physics moves it.
    ev = evidence(ref, {T1: col({4: ndva})}, measures={
        "dva_exact": dva, "record_dva_bpf": dva, "record_ndva_bpf": ndva})
    assert _judge(ev, claims["R-ndva-bpf"]).verdict == verdict


def test_r_ndva_bpf_is_undecided_where_the_record_flips_it(ref, claims):
    # Reproduced in the steady state by 1.6 points; the record (15.8 %) is 39.6 off.
    ev = evidence(ref, {T1: col({4: 55.0})}, measures={
        "dva_exact": 67.0, "record_dva_bpf": 43.7, "record_ndva_bpf": 15.8})
    v = _judge(ev, claims["R-ndva-bpf"])
    assert v.verdict == "undecided"
    assert (v.margin, v.uncertainty) == (pytest.approx(1.6), pytest.approx(39.2))


def test_r_ndva_bpf_names_the_forces_that_reach_55_4(ref, claims):
    c = claims["R-ndva-bpf"]
    same = {"record_ndva_bpf": 55.0, "record_dva_bpf": 67.0, "dva_exact": 67.0}
    v = _judge(evidence(ref, {T1: col({4: 55.0})}, measures=same, crossings=(80.9, 139.4)), c)
    assert "reached at F_BPF = 81 N and 139 N" in v.reason
    v = _judge(evidence(ref, {T1: col({4: 55.0})}, measures=same), c)
    assert "no force level reaches 55.4 %" in v.reason
    assert _judge(evidence(ref, {T1: col({4: 56.0})}, measures={**same,
                                                                 "record_ndva_bpf": 56.0}),
                  _with(c, close=0.5)).verdict == "partly"


def test_r_ndva_next_takes_the_better_neighbour_and_the_best_seed(ref, claims):
    c = claims["R-ndva-next"]

    def ev(t1, *ga, record=None):
        seeds = [seed("equal", k) for k in range(len(ga))]
        att = {T1: col(t1), **{name: col(g) for (name, _), g in zip(seeds, ga, strict=True)}}
        rec = _neighbour(t1) if record is None else record
        return evidence(ref, att, seeds, measures={"record_ndva_neighbour": rec})

    assert _judge(ev({3: 66.0, 5: 10.0}), c).verdict == "reproduced"     # 67 - 2
    assert _judge(ev({3: 10.0, 5: 66.0}), c).verdict == "reproduced"
    assert _judge(ev({4: 90.0, 6: 90.0}), c).verdict == "not reproduced"  # not a neighbour
    v = _judge(ev({3: 50.0}, {5: 70.0}, {3: 66.0}, {3: 20.0}), c)         # the best: 70 %
    assert v.verdict == "partly" and v.margin == pytest.approx(5.0)
    assert v.uncertainty == pytest.approx(4.0)                           # median seed 66 %
    assert _judge(ev({3: 66.0}), _with(c, close=0.5)).verdict == "not reproduced"
    assert _judge(ev({3: 66.0}), c).free_mass == ""                      # no free-mass seeds
    # ratio_048: the best seed is tuned to the BPF (5.1 % next to it), the median to
    # 5/rev (79.9 %): the seed flips the verdict.
    v = _judge(ev({3: 4.5}, {3: 5.1}, {5: 79.9}, {5: 79.9}, record=4.2), c)
    assert v.verdict == "undecided"
    assert (v.margin, v.uncertainty) == (pytest.approx(-59.9), pytest.approx(74.8))
    # paper_consistent: the whole record gives the Table 1 NDVA 66 %, the steady state 4.8.
    v = _judge(ev({3: 4.8}, {3: -1.2}, record=66.0), c)
    assert v.verdict == "undecided" and v.margin == pytest.approx(-60.2)


def _neighbour(att):
    return max(att.get(3, 0.0), att.get(5, 0.0))


def test_f5_follows_its_threshold_with_its_margin(ref, claims):
    f5 = claims["F5"]
    for ratio, verdict, margin in ((1.1, "reproduced", 0.05), (0.9, "reproduced", 0.05),
                                   (1.2, "not reproduced", -0.05)):
        v = _judge(evidence(ref, {}, measures={"peak_ratio": ratio}), f5)
        assert v.verdict == verdict and v.margin == pytest.approx(margin)
        assert math.isnan(v.uncertainty)          # nothing in the evidence moves it
    assert _judge(evidence(ref, {}, measures={"peak_ratio": 1.1}), _with(f5, close=0.05)
                  ).verdict == "not reproduced"


def test_f6_takes_the_larger_side_of_the_bpf(ref, claims):
    f6 = claims["F6"]

    def ev(below, above):
        return evidence(ref, {}, measures={"side_ratio_below": below,
                                            "side_ratio_above": above,
                                            "side_ratio": max(below, above)})

    v = _judge(ev(1.2, 2.5), f6)                  # only above the BPF: still beside it
    assert v.verdict == "reproduced" and v.margin == pytest.approx(0.5)
    assert "1.2 x the DVA's below it" in v.ours and "2.5 x above it" in v.ours
    assert "0.4 % of the NDVA's tallest line" in v.ours
    assert _judge(ev(2.0, 1.0), f6).verdict == "not reproduced"          # strictly above
    assert _judge(ev(2.5, 1.0), _with(f6, close=3.0)).verdict == "not reproduced"


def test_c1_needs_both_ndvas_to_beat_the_dva_by_the_lead(ref, claims):
    c = claims["C1"]
    dva = col({3: 30.0, 4: 60.0, 5: 30.0})                               # mean 40 around

    def ev(t1, *ga):
        seeds = [seed("equal", k) for k in range(len(ga))]
        att = {DVA: dva, T1: col(t1),
               **{name: col(g) for (name, _), g in zip(seeds, ga, strict=True)}}
        return evidence(ref, att, seeds)

    beats = {3: 33.0, 4: 60.0, 5: 31.5}                                   # mean 41.5
    on_lead = {3: 33.0, 4: 60.0, 5: 30.0}                                 # mean 41 = 40 + 1
    assert _judge(ev(beats, beats, beats), c).verdict == "reproduced"
    assert _judge(ev(beats, on_lead, on_lead, on_lead), c).verdict == "partly"
    assert _judge(ev(on_lead, beats, beats), c).verdict == "partly"
    assert _judge(ev(on_lead, on_lead, on_lead), c).verdict == "not reproduced"
    # The best seed on the lead, the median beyond it: the seed decides, undecided.
    assert _judge(ev(beats, on_lead, beats, beats), c).verdict == "undecided"
    assert _judge(ev(beats, beats), _with(c, lead=2.0)).verdict == "not reproduced"
    assert _judge(ev(on_lead, on_lead), _with(c, lead=0.5)).verdict == "reproduced"
    v = _judge(ev(beats, beats, on_lead, beats), c)
    assert v.spread == "41.0 / 41.5 / 41.5 %"
    # ratio_052: the best seed misses the lead by 0.264 points, the median beats it by 0.02.
    best = {3: 30.0, 4: 60.0, 5: 32.208}                                  # mean 40.736
    median = {3: 30.0, 4: 60.0, 5: 33.06}                                 # mean 41.02
    v = _judge(ev({4: 30.0}, best, median, beats), c)
    assert v.verdict == "undecided"
    assert (v.margin, v.uncertainty) == (pytest.approx(-0.264), pytest.approx(0.284))
    # Harmonics away from the BPF and its neighbours do not count.
    assert _judge(ev({1: 99.0, 8: 99.0}, {1: 99.0}), c).verdict == "not reproduced"


def test_c2_asks_for_a_superset_of_the_dvas_harmonics_with_the_bpf(ref, claims):
    c = claims["C2"]

    def ev(dva, t1, *ga):
        seeds = [seed("equal", k) for k in range(len(ga))]
        att = {DVA: col(dva), T1: col(t1),
               **{name: col(g) for (name, _), g in zip(seeds, ga, strict=True)}}
        return evidence(ref, att, seeds)

    only_bpf = {4: 60.0, 3: 10.0, 5: 9.0}                 # 10 % itself is not "above 10 %"
    three = {3: 20.0, 4: 40.0, 5: 15.0}
    v = _judge(ev(only_bpf, three), c)
    assert v.verdict == "reproduced"
    assert v.margin == pytest.approx(0.0)       # the DVA at 3/rev sits on the 10 % itself
    assert _judge(ev(only_bpf, {4: 60.0}, three), c).verdict == "reproduced"   # the GA's
    assert _judge(ev(only_bpf, {4: 60.0}), c).verdict == "partly"            # NDVA no wider
    assert _judge(ev({3: 60.0}, three), c).verdict == "partly"               # DVA off the BPF
    assert _judge(ev(only_bpf, three), _with(c, effective=30.0)).verdict == "partly"
    # The reference: the DVA is effective at 4 and 8/rev, the GA at {6, 7, 8}, more
    # harmonics but without the BPF: not wider. Counting would have said "partly".
    dva48 = {4: 60.0, 8: 50.0}
    v = _judge(ev(dva48, dva48, {6: 20.0, 7: 20.0, 8: 30.0}), c)
    assert v.verdict == "not reproduced"
    assert "equal-mass GA (best design) [6, 7, 8]" in v.ours
    # With the BPF kept, the same GA set is wider than the DVA's: partly (the DVA also at
    # 8/rev); by 10 points, the smallest of 4/rev's 20 % and 6/rev's 20 % over 10.
    v = _judge(ev(dva48, dva48, {4: 20.0, 6: 20.0, 7: 20.0, 8: 30.0}), c)
    assert v.verdict == "partly"
    # Two harmonics, neither the BPF: more than the DVA's one, but not a superset.
    assert _judge(ev(only_bpf, {3: 20.0, 5: 20.0}), c).verdict == "partly"
    # The best seed adds 5/rev by 2 points; the median adds nothing: undecided.
    v = _judge(ev({4: 60.0}, {4: 60.0}, {4: 50.0, 5: 12.0}, {4: 50.0}, {4: 50.0}), c)
    assert v.verdict == "undecided"
    assert (v.margin, v.uncertainty) == (pytest.approx(2.0), pytest.approx(12.0))
    v = _judge(ev(only_bpf, {4: 60.0}, {4: 50.0}, {2: 20.0, 3: 20.0, 4: 50.0, 5: 20.0,
                                                   6: 20.0}, three), c)
    assert v.spread == "1 / 3 / 5 harmonics"


def test_c3_judges_the_harmonics_up_to_half_the_bpf_order(ref, claims):
    c = claims["C3"]

    def ev(dva, t1, *ga, scenario=ref):
        seeds = [seed("equal", k) for k in range(len(ga))]
        att = {DVA: col(dva), T1: col(t1),
               **{name: col(g) for (name, _), g in zip(seeds, ga, strict=True)}}
        return evidence(scenario, att, seeds, record={DVA: col({1: -30.0}), T1: col()})

    v = _judge(ev({1: 5.0, 3: 50.0}, {2: -8.0}, {1: 3.0}, {2: 4.0}, {1: 20.0}), c)
    assert v.verdict == "reproduced"
    assert v.margin == pytest.approx(2.0) and math.isnan(v.uncertainty)   # Table 1's 8 %
    assert _judge(ev({1: 5.0}, {2: -12.0}, {1: 3.0}), c).verdict == "partly"   # |-12| > 10
    assert _judge(ev({1: 11.0}, {2: -12.0}, {1: 30.0}), c).verdict == "not reproduced"
    assert _judge(ev({1: 5.0}, {2: -8.0}, {1: 3.0}), _with(c, effective=6.0)
                  ).verdict == "partly"
    # The best seed 3 %, the median 12 %: the seed flips it.
    v = _judge(ev({1: 1.0}, {2: -1.0}, {1: 3.0}, {1: 12.0}, {1: 12.0}), c)
    assert v.verdict == "undecided"
    assert (v.margin, v.uncertainty) == (pytest.approx(7.0), pytest.approx(9.0))
    v = _judge(ev({1: 5.0}, {2: -8.0}, {1: 3.0}), c)
    assert "at 1, 2/rev" in v.ours and "whole-record measurement 30.0 %" in v.ours
    # With 3 blades only 1/rev is below half the BPF order.
    s3 = ref.with_values(f=ref.system.f * 4.0 / 3.0, n_blades=3)
    v = _judge(ev({1: 5.0, 2: 50.0}, {2: 50.0}, {2: 50.0}, scenario=s3), c)
    assert v.verdict == "reproduced" and "at 1/rev" in v.ours


def test_c4_is_advice_and_reports_the_largest_amplification(ref, claims):
    seeds = [seed("equal", 0), seed("equal", 1)]
    ev = evidence(ref, {T1: col({9: -45.0}), "equal seed0": col({10: -20.0}),
                         "equal seed1": col({2: -30.0})}, seeds)
    v = _judge(ev, claims["C4"])
    assert v.verdict == "not checkable" and "Table 1 NDVA -45.0 %" in v.ours
    assert "-20.0 % (best design; seeds -30.0..-20.0)" in v.ours
    assert v.spread == "-30.0 / -25.0 / -20.0 %"


def test_without_free_mass_seeds_no_claim_shows_a_free_mass_number(ref, claims):
    # Verdict.free_mass: "" where it does not apply; without free-mass seeds it applies
    # nowhere (C1 and R-ndva-next already leave it empty).
    ev = evidence(ref, {}, [seed("equal", 0)])
    shown = {v.id: v.free_mass for v in verdicts.judge(ev, claims) if v.free_mass}
    assert shown == {}
