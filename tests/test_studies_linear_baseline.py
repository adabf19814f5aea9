"""Tests of ndva_study.studies.linear_baseline: the exact Eq. (12) of linear absorbers and
its global minimum, against the complex receptance and the integrated steady state."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ndva_study.design.objective import fitness
from ndva_study.frf import receptance_2dof
from ndva_study.studies import linear_baseline as LB


def _eq12_complex(s, r):
    # The textbook route: complex receptance, |.|, times the force, mean over harmonics.
    k2 = s.ndva.m2 * (2 * math.pi * s.system.BPF * r) ** 2
    c2 = 2 * s.ndva.zeta2 * math.sqrt(s.ndva.m2 * k2)
    sy = s.system
    H = receptance_2dof(2 * math.pi * np.asarray(sy.f), sy.m1, sy.k1, sy.c1, s.ndva.m2, k2, c2)
    return float(np.mean(np.abs(H) * np.asarray(s.system.F0)))


def test_eq12_is_the_complex_receptance_in_real_arithmetic(reference):
    r = np.random.default_rng(1).uniform(0.3, 3.0, 25)
    ours = LB.linear_eq12(reference, r)
    assert ours.shape == r.shape
    np.testing.assert_allclose(ours, [_eq12_complex(reference, v) for v in r], rtol=1e-12)


def test_best_is_the_minimum_of_a_dense_grid_and_agrees_with_integration(reference):
    best = LB.best_linear_absorber(reference)
    dense = np.linspace(*LB.R_BOUNDS, 20001)
    assert best.eq12 <= LB.linear_eq12(reference, dense).min() * (1 + 1e-9)
    for dr in (-1e-3, 1e-3):  # a minimum, not a grid point
        assert LB.linear_eq12(reference, best.r + dr) > best.eq12
    assert best.k2 == pytest.approx(best.m2 * (2 * math.pi * reference.system.BPF * best.r) ** 2)
    # The integrated steady state of the same absorber (compiled RK4, fast path).
    eq12 = fitness([[reference.ndva.m2, best.k2, 0.0, 0.0]], reference)[0]
    assert eq12 == pytest.approx(best.eq12, rel=1e-3)
    assert not best.on_edge


def test_a_narrow_box_puts_the_optimum_on_its_edge_or_inside(reference):
    # Eq. (12) of a linear absorber dips wherever it is tuned onto a harmonic or the
    # primary's resonance; it falls from the BPF tuning (r = 1) towards 1.1.
    inside = LB.best_linear_absorber(reference, (2.1, 2.25))
    edge = LB.best_linear_absorber(reference, (0.9, 1.1))
    assert 2.1 < inside.r < 2.25 and not inside.on_edge
    assert inside.r == pytest.approx(LB.best_linear_absorber(reference).r, rel=1e-6)
    assert edge.on_edge and edge.r == pytest.approx(1.1)


def test_table_has_the_published_columns(reference):
    t = LB.linear_baseline_table(["reference"])
    assert list(t.columns) == ["reading", "r", "k2", "eq12_um"]
    assert t.loc[0, "eq12_um"] == pytest.approx(1e6 * LB.best_linear_absorber(reference).eq12)


def test_committed_table_is_what_the_code_computes():
    committed = pd.read_csv(LB.LINEAR_BASELINE_CSV)
    fresh = LB.linear_baseline_table(list(committed["reading"]))
    pd.testing.assert_frame_equal(committed, fresh, rtol=1e-9)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"r_bounds": (3.0, 0.3)}, "r_bounds"), ({"r_bounds": (0.0, 1.0)}, "r_bounds"),
    ({"r_bounds": (0.3, math.inf)}, "r_bounds"), ({"n_grid": 2}, "n_grid"),
    ({"n_grid": 10.5}, "n_grid")])
def test_bad_boxes_are_refused(reference, kwargs, match):
    with pytest.raises(ValueError, match=match):
        LB.best_linear_absorber(reference, **kwargs)


def test_bad_ratios_are_refused(reference):
    with pytest.raises(ValueError, match="r: expected positive"):
        LB.linear_eq12(reference, [1.0, -1.0])
