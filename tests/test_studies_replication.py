"""The paper's numbers measured our way (ndva_study.studies.replication), against closed
forms and the exact FRF."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from ndva_study import paper
from ndva_study.studies import replication as R


def test_dva_attenuation_at_the_bpf_from_a_direct_2x2_solve(reference):
    s = reference
    w = 2 * np.pi * s.BPF
    # Independent: solve the dynamic stiffness system directly.
    Z = np.array([[s.k1 + s.k2 - s.m1 * w**2 + 1j * w * (s.c1 + s.c2), -(s.k2 + 1j * w * s.c2)],
                  [-(s.k2 + 1j * w * s.c2), s.k2 - s.m2 * w**2 + 1j * w * s.c2]])
    x1 = np.linalg.solve(Z, [1.0, 0.0])[0]
    x0 = 1.0 / (s.k1 - s.m1 * w**2 + 1j * w * s.c1)
    assert R.dva_bpf_attenuation_exact(s) == pytest.approx(100 * (1 - abs(x1) / abs(x0)), rel=1e-9)
    # At the tuned frequency (k2 = m2 w^2) the 2x2 solve reduces to a closed form: with
    # Z = k1 - m1 w^2 + i w c1 (the primary alone) and i w c2 = 2 i zeta2 k2,
    # |X1| / |X1 alone| = 2 zeta2 |Z| / |k2 + 2 i zeta2 (k2 - Z)|.
    Z = s.k1 - s.m1 * w**2 + 1j * w * s.c1
    closed = 2 * s.zeta2 * abs(Z) / abs(s.k2 + 2j * s.zeta2 * (s.k2 - Z))
    # (to 1e-6: the scenario file rounds m2, so k2 - m2 w^2 is 1e-3 N/m, not 0)
    assert R.dva_bpf_attenuation_exact(s) == pytest.approx(100 * (1 - closed), rel=1e-6)
    # The notes' small-damping estimate 2 zeta (1 - r^2) / (mu r^2) drops the denominator's
    # 2 i zeta2 (k2 - Z) term and the primary's damping: it misses by exactly that factor.
    r = s.omega_dva / s.omega_n
    approx = 2 * s.zeta2 * (1 - r**2) / (s.mu * r**2)
    factor = abs(1 + 2j * s.zeta2 * (1 - Z / s.k2)) * (abs(Z.real) / abs(Z))
    assert closed == pytest.approx(approx / factor, rel=1e-8)


def test_damping_for_a_target_attenuation_round_trips(reference):
    z = R.dva_damping_for_attenuation(reference, 67.1)
    assert 0 < z < reference.zeta2
    assert R.dva_bpf_attenuation_exact(dataclasses.replace(reference, zeta2=z)) == pytest.approx(
        67.1, abs=1e-6)
    assert np.isnan(R.dva_damping_for_attenuation(reference, 101.0))


def test_crossings_of_a_known_curve():
    x = np.geomspace(1.0, 100.0, 201)
    y = np.log10(x) * 10.0  # crosses 5 at sqrt(10), 15 at 10 sqrt(10)
    assert R.crossings(x, y, 5.0) == [pytest.approx(np.sqrt(10.0), rel=1e-3)]
    assert R.crossings(x, y - (np.log10(x) - 1.0) ** 2 * 20, 9.0) != []
    assert R.crossings(x, y, 50.0) == []


def test_force_profile_puts_the_bpf_and_its_double_where_they_belong(reference):
    F0 = R.force_profile(reference, 1000.0, 0.25, 0.1)
    h = reference.harmonics
    assert F0[h == 4] == pytest.approx(1000.0) and F0[h == 8] == pytest.approx(250.0)
    assert np.all(F0[(h != 4) & (h != 8)] == pytest.approx(100.0))


def test_table1_ndva_tends_to_the_linear_dva_at_vanishing_force(reference):
    scan = R.table1_force_scan(reference, (1e-3, 1.0))
    assert scan.bpf.iloc[0] == pytest.approx(R.dva_bpf_attenuation_exact(reference), abs=0.05)
    assert scan.bpf.iloc[1] < scan.bpf.iloc[0] - 10  # softening detunes the notch at 1 kN


def test_long_hann_record_converges_to_the_exact_steady_state(reference):
    sens = R.measurement_sensitivity(reference, t_ends=(5.0, 80.0), windows=("hann",),
                                     skip_transient=(True,))
    exact = R.dva_bpf_attenuation_exact(reference)
    long = sens[sens.record_s == 80.0].dva_bpf.iloc[0]
    assert long == pytest.approx(exact, abs=0.2)


def test_calibration_grid_is_complete_sorted_and_rejects_zero_neighbour_forces(reference):
    cal = R.calibrate(reference, F_bpf=(500.0, 1000.0), r_2bpf=(0.25,), r_other=(0.1,),
                      t_ends=(5.0, 10.0), windows=("boxcar",))
    assert len(cal.table) == 4
    assert cal.table.residual.is_monotonic_increasing
    best = cal.best
    ours = np.array([best.dva_bpf, best.ndva_bpf, best.ndva_neighbour])
    goal = np.array([paper.REPORTED[k] for k in ("dva_bpf", "ndva_bpf", "ndva_neighbour")])
    assert best.residual == pytest.approx(np.sqrt(np.mean((ours - goal) ** 2)))
    with pytest.raises(ValueError, match="r_other"):
        R.calibrate(reference, r_other=(0.0, 0.1))
