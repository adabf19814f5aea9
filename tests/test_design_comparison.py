"""Designs side by side (ndva_study.design.comparison): the DVA against the exact FRF, the
scalars read from the attenuation table."""

from __future__ import annotations

import numpy as np
import pytest

from ndva_study import design as O
from ndva_study.frf import linear_amplitudes
from ndva_study.model import Absorber


def test_table1_comparison_dva_matches_exact_attenuation(ref):
    c = O.evaluate_table1(ref)
    assert list(c.attenuation.columns) == ["harmonic", "F0", "Table 1 NDVA", "DVA"]
    assert len(c.attenuation) == ref.f.size
    dva = Absorber(ref.m2, ref.zeta2, ref.k2)
    exact = 100 * (1 - linear_amplitudes(ref, dva) / linear_amplitudes(ref, "none"))
    np.testing.assert_allclose(c.attenuation["DVA"], exact, atol=0.05)
    assert c.summary.loc["Table 1 NDVA", "status"] == "ok"
    assert c.summary.loc["DVA", "fitness"] == pytest.approx(
        linear_amplitudes(ref, dva).mean(), rel=1e-3)


def test_comparison_scalars_read_the_attenuation_table(reference):
    from ndva_study.frf import linear_amplitudes
    from ndva_study.spectrum import attenuation_ratio

    cmp = O.compare_designs(reference, {"DVA": [reference.m2, reference.k2, 0.0, 0.0]})
    out = O.comparison_scalars(reference, cmp, keys={"DVA": "dva"})
    exact = attenuation_ratio(linear_amplitudes(reference, "linear"),
                              linear_amplitudes(reference, "none"))
    b = reference.bpf_index
    assert out["att_bpf_dva"] == pytest.approx(exact[b], abs=0.01)
    assert out["att_mean_other_dva"] == pytest.approx(np.mean(np.delete(exact, b)), abs=0.01)
    assert out["att_neighbours_dva"] == pytest.approx((exact[b - 1] + exact[b + 1]) / 2, abs=0.01)
    assert out["fitness_dva"] == pytest.approx(np.mean(linear_amplitudes(reference, "linear")),
                                               rel=1e-3)
    assert out["fitness_none"] == pytest.approx(np.mean(linear_amplitudes(reference, "none")),
                                                rel=1e-3)
