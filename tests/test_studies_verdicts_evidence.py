"""The evidence (ndva_study.studies.verdicts.evidence): a number over the seeds, the best
seed by Eq. (12), the ratios of Fig. 6 beside the BPF, and the evidence as one measurement
alone sees it, on hand-built inputs."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pandas as pd
import pytest
from verdicts_evidence import DVA, T1, col, evidence, seed

from ndva_study.errors import DataError
from ndva_study.studies import verdicts
from ndva_study.studies.verdicts import Spread


def test_spread_over_seeds_ignores_nan_and_formats():
    assert Spread.of([3.0, math.nan, 1.0, 2.0]) == Spread(1.0, 2.0, 3.0)
    assert Spread.of([4.0, 1.0]) == Spread(1.0, 2.5, 4.0)
    for empty in ([], [math.nan, math.inf]):
        sp = Spread.of(empty)
        assert all(math.isnan(v) for v in (sp.min, sp.median, sp.max))
        assert sp.triple() == ""
    sp = Spread(1.0, 2.0, 3.0)
    assert sp.text() == "2.0 (1.0..3.0)"
    assert sp.text(".2f", " %") == "2.00 % (1.00..3.00)"
    assert sp.triple(unit=" %") == "1.0 / 2.0 / 3.0 %"
    assert Spread(1.01, 1.02, 1.04).text() == "1.0"      # one value at that precision
    assert Spread(5.0, 5.0, 5.0).text(".0f", " N") == "5 N"


def test_best_seed_is_the_lowest_finite_eq12(ref):
    ev = evidence(ref, {}, [seed("equal", 0, fitness=3e-5), seed("equal", 1, fitness=1e-5),
                             seed("equal", 2, fitness=math.nan), seed("free", 0)])
    assert verdicts.best_seed(ev, "equal") == "equal seed1"
    assert verdicts.best_seed(ev, "free") == "free seed0"
    assert verdicts.best_seed(evidence(ref, {}), "equal") is None


def test_the_polished_best_seed_is_the_best_design_but_not_a_seed(ref):
    _, row = seed("equal", 0, fitness=0.9e-5)
    polished = ("equal polished", row)
    ev = evidence(ref, {}, [seed("equal", 0), seed("equal", 1), polished])
    assert ev.seeds("equal") == ["equal seed0", "equal seed1"] and ev.polished("free") is None
    assert ev.polished("equal") == "equal polished"
    assert verdicts.best_seed(ev, "equal") == "equal polished"
    # A polished design no better than its seed (the polish keeps its start): the seed.
    same = ("equal polished", {**row, "fitness": 1e-5})
    ev = evidence(ref, {}, [seed("equal", 0), seed("equal", 1), same])
    assert verdicts.best_seed(ev, "equal") in ("equal seed0", "equal polished")
    assert ev.over_seeds("equal", lambda d: ev.designs.loc[d, "fitness"]).min == 1e-5
    opt = verdicts.Optimum(3, (1.0, 2.0, 0.0, 0.0), label=verdicts.POLISHED)
    assert verdicts.design_name("free", opt) == "free polished"
    assert verdicts.design_name("free", verdicts.Optimum(3, (1.0,))) == "free seed3"


def test_side_ratios_measure_both_sides_of_the_bpf_away_from_the_lines(ref):
    s = ref                               # 4.3 Hz rotor, the BPF at 17.2 Hz
    freq = np.arange(0.0, 50.0, 0.1)
    dva = np.full(freq.size, 1e-6)
    ndva = dva.copy()
    line = np.isclose(freq, 17.2)
    dva[line] = ndva[line] = 1e-3         # the BPF line itself: never counted
    ndva[np.isclose(freq, 15.0)] = 3e-6   # 3 x below the BPF
    ndva[np.isclose(freq, 19.0)] = 5e-6   # 5 x above it
    ndva[np.isclose(freq, 21.5)] = 9e-6   # on the 5/rev line: not beside the BPF
    got = verdicts.side_ratios(s, freq, ndva, dva)
    assert got["side_ratio_below"] == pytest.approx(3.0)
    assert got["side_ratio_above"] == pytest.approx(5.0)
    assert got["side_ratio"] == pytest.approx(5.0) and got["side_f"] == pytest.approx(19.0)
    assert got["side_share"] == pytest.approx(5e-6 / 1e-3)


def test_measured_by_the_steady_state_leaves_no_record_to_the_judges(ref):
    ev = evidence(ref, {DVA: col({4: 52.0}), T1: col({3: 9.0, 4: 40.0, 5: 12.0})},
                  [seed("equal", 0)], record={DVA: col({4: 43.7}), T1: col({4: 15.8})})
    got = verdicts.measured_by(ev, "steady")
    pd.testing.assert_frame_equal(got.attenuation, ev.attenuation)
    pd.testing.assert_frame_equal(got.record_attenuation, ev.attenuation)
    assert got.measures["dva_exact"] == ev.measures["dva_exact"] == 52.0
    for k in ("record_dva_bpf", "record_ndva_bpf", "record_ndva_neighbour"):
        assert math.isnan(got.measures[k])
    # What only the record has, and what no rule reads, is kept.
    assert got.measures["peak_ratio"] == 1.06 and got.measures["side_ratio"] == 2.27
    assert got.designs is ev.designs and got.amplitudes is ev.amplitudes
    assert ev.measures["record_dva_bpf"] == 43.7           # the evidence itself unchanged


def test_measured_by_the_record_reads_every_design_from_it(ref):
    rec = {DVA: col({4: 43.7}), T1: col({4: 15.8, 5: -16.4}), "equal seed0": col({1: -28.0})}
    ev = evidence(ref, {DVA: col({4: 52.0})}, [seed("equal", 0)], record=rec)
    got = verdicts.measured_by(ev, verdicts.Measured.RECORD)
    assert list(got.attenuation.columns) == list(ev.attenuation.columns)
    for name, values in rec.items():
        assert got.attenuation[name].tolist() == values
    assert got.measures["dva_exact"] == 43.7               # the DVA's record at 4/rev
    assert math.isnan(got.measures["record_ndva_bpf"])


def test_measured_by_refuses_a_missing_record_and_another_measurement(ref):
    ev = evidence(ref, {}, [seed("equal", 0)])
    short = dataclasses.replace(ev, record_attenuation=ev.record_attenuation[[DVA, T1]])
    with pytest.raises(DataError, match=r"record_attenuation: no column 'equal seed0'"):
        verdicts.measured_by(short, "record")
    verdicts.measured_by(short, "steady")                   # the steady state needs none
    with pytest.raises(DataError, match=r"measured = 'fft'; expected one of \['steady', "
                                        r"'record'\]"):
        verdicts.measured_by(ev, "fft")
