"""The paper's numbers measured our way (ndva_study.studies.replication), against closed
forms and the exact FRF."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from ndva_study import design as O
from ndva_study import paper
from ndva_study.frf import linear_amplitudes
from ndva_study.model import Absorber, equations_of_motion
from ndva_study.scenario import absorber_for
from ndva_study.studies import replication as R


def test_dva_attenuation_at_the_bpf_from_a_direct_2x2_solve(reference):
    s = reference
    w = 2 * np.pi * s.system.BPF
    # Independent: solve the dynamic stiffness system directly.
    m1, k1, c1 = s.system.m1, s.system.k1, s.system.c1
    m2, k2, c2 = s.dva.m2, s.dva.a1, s.dva.c2
    Z = np.array([[k1 + k2 - m1 * w**2 + 1j * w * (c1 + c2), -(k2 + 1j * w * c2)],
                  [-(k2 + 1j * w * c2), k2 - m2 * w**2 + 1j * w * c2]])
    x1 = np.linalg.solve(Z, [1.0, 0.0])[0]
    x0 = 1.0 / (s.system.k1 - s.system.m1 * w**2 + 1j * w * s.system.c1)
    assert R.dva_bpf_attenuation_exact(s) == pytest.approx(100 * (1 - abs(x1) / abs(x0)), rel=1e-9)
    # At the tuned frequency (k2 = m2 w^2) the 2x2 solve reduces to a closed form: with
    # Z = k1 - m1 w^2 + i w c1 (the primary alone) and i w c2 = 2 i zeta2 k2,
    # |X1| / |X1 alone| = 2 zeta2 |Z| / |k2 + 2 i zeta2 (k2 - Z)|.
    Z = s.system.k1 - s.system.m1 * w**2 + 1j * w * s.system.c1
    closed = 2 * s.ndva.zeta2 * abs(Z) / abs(s.dva.a1 + 2j * s.ndva.zeta2 * (s.dva.a1 - Z))
    # (to 1e-6: the scenario file rounds m2, so k2 - m2 w^2 is 1e-3 N/m, not 0)
    assert R.dva_bpf_attenuation_exact(s) == pytest.approx(100 * (1 - closed), rel=1e-6)
    # The notes' small-damping estimate 2 zeta (1 - r^2) / (mu r^2) drops the denominator's
    # 2 i zeta2 (k2 - Z) term and the primary's damping: it misses by exactly that factor.
    r = s.dva.omega / s.system.omega_n
    approx = 2 * s.ndva.zeta2 * (1 - r**2) / (s.mu * r**2)
    factor = abs(1 + 2j * s.ndva.zeta2 * (1 - Z / s.dva.a1)) * (abs(Z.real) / abs(Z))
    assert closed == pytest.approx(approx / factor, rel=1e-8)


def test_damping_for_a_target_attenuation_round_trips(reference):
    z = R.dva_damping_for_attenuation(reference, 67.1)
    assert 0 < z < reference.ndva.zeta2
    assert R.dva_bpf_attenuation_exact(reference.with_values(zeta2=z)) == pytest.approx(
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
    h = reference.system.harmonics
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


# -- the data of Figs. 5-7 -------------------------------------------------------------------


@pytest.fixture(scope="module")
def figures(reference):
    absorbers = {"DVA": absorber_for(reference, "linear"),
                 "Table 1 NDVA": paper.table1_absorber(reference)}
    return absorbers, R.figure_data(reference, absorbers)


def test_figure_data_normalises_by_the_dvas_largest_displacement(figures, reference):
    absorbers, fd = figures
    assert list(fd.histories) == list(fd.spectra) == list(fd.steady) == list(fd.record) == \
        list(absorbers)
    h = fd.histories["DVA"]
    assert fd.x_max_dva == float(np.max(np.abs(h.x1)))
    # Independent: the same record from rest on DOP853.
    ivp = solve_ivp(equations_of_motion(reference.system, absorbers["DVA"]), (0.0, h.t[-1]),
                    np.zeros(4), method="DOP853", rtol=1e-10, atol=1e-14, t_eval=h.t)
    assert fd.x_max_dva == pytest.approx(np.max(np.abs(ivp.y[0])), rel=1e-3)
    assert h.t[-1] == pytest.approx(reference.settings.t_end)
    freq, amp = fd.spectra["DVA"]
    assert freq[1] == pytest.approx(1.0 / (h.t.size - 1) / reference.dt, rel=1e-12)
    assert amp.shape == freq.shape


def test_figure_data_steady_bars_are_the_steady_state_comparison(figures, reference):
    absorbers, fd = figures
    designs = {k: a.design_row for k, a in absorbers.items()}
    steady = O.compare_designs(reference, designs)
    record = O.compare_designs(reference, designs, measurement="record")
    for k in absorbers:
        np.testing.assert_array_equal(fd.steady[k], steady.attenuation[k].to_numpy())
        np.testing.assert_array_equal(fd.record[k], record.attenuation[k].to_numpy())
    assert list(fd.comparison.summary.index) == list(absorbers)
    exact = 100 * (1 - linear_amplitudes(reference, "linear") / linear_amplitudes(reference,
                                                                                  "none"))
    np.testing.assert_allclose(fd.steady["DVA"], exact, atol=0.05)


def test_figure_data_bars_use_each_absorbers_own_damping(reference):
    # Fig. 5-6 simulate each Absorber with its zeta2; Fig. 7's bars must show the same one.
    damped = Absorber(reference.ndva.m2, 10 * reference.ndva.zeta2, reference.dva.a1)
    fd = R.figure_data(reference, {"DVA": damped})
    exact = 100 * (1 - linear_amplitudes(reference, damped) / linear_amplitudes(reference,
                                                                                "none"))
    np.testing.assert_allclose(fd.steady["DVA"], exact, atol=0.05)


def test_figure_data_needs_the_normalising_absorber(reference):
    with pytest.raises(KeyError, match=r"dva: 'DVA' is not among the absorbers.*Table 1 NDVA"):
        R.figure_data(reference, {"Table 1 NDVA": paper.table1_absorber(reference)})
    with pytest.raises(KeyError, match="'nope'"):
        R.figure_data(reference, {"DVA": absorber_for(reference, "linear")}, dva="nope")
