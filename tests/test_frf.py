"""The exact linear truth: the FRF against closed forms, and the time domain against the FRF."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ndva_study import Absorber, linear_amplitudes, receptance, steady_state
from ndva_study.frf import receptance_1dof, receptance_2dof
from ndva_study.status import Status

# -- the FRF itself ---------------------------------------------------------------


def test_1dof_static_and_resonant_values():
    m1, k1, zeta1 = 344.0, 1.6e7, 0.005
    c1 = 2 * zeta1 * math.sqrt(k1 * m1)
    wn = math.sqrt(k1 / m1)
    assert receptance_1dof(0.0, m1, k1, c1) == pytest.approx(1.0 / k1, rel=1e-14)
    # At resonance the stiffness and inertia cancel: X/F = 1/(i c1 wn), i.e. Q/k1 with
    # Q = 1/(2 zeta1), lagging by 90 degrees.
    H = receptance_1dof(wn, m1, k1, c1)
    assert abs(H) == pytest.approx(1.0 / (2 * zeta1 * k1), rel=1e-12)
    assert np.angle(H) == pytest.approx(-math.pi / 2, abs=1e-12)
    # Far above resonance the mass dominates: X/F -> -1/(m1 w^2).
    w = 1e3 * wn
    assert receptance_1dof(w, m1, k1, c1).real == pytest.approx(-1 / (m1 * w**2), rel=1e-5)


def test_2dof_undamped_absorber_gives_an_anti_resonance_at_its_own_frequency(reference):
    s = reference
    wa = math.sqrt(s.dva.a1 / s.ndva.m2)
    H = receptance_2dof(wa, s.system.m1, s.system.k1, s.system.c1, s.ndva.m2, s.dva.a1, 0.0)
    assert abs(H) < 1e-12 * abs(receptance_1dof(wa, s.system.m1, s.system.k1, s.system.c1))
    # ... and it is a notch: nearby the primary moves again.
    sy = s.system
    H_near = receptance_2dof(1.01 * wa, sy.m1, sy.k1, sy.c1, s.ndva.m2, s.dva.a1, 0.0)
    assert abs(H_near) > 1e-3 * abs(receptance_1dof(wa, s.system.m1, s.system.k1, s.system.c1))


def test_2dof_static_value_is_the_primary_spring(reference):
    s, sy = reference, reference.system
    static = receptance_2dof(0.0, sy.m1, sy.k1, sy.c1, s.ndva.m2, s.dva.a1, s.dva.c2)
    assert static == pytest.approx(1.0 / s.system.k1, rel=1e-14)


def test_2dof_matches_a_direct_solve_of_the_dynamic_stiffness(reference):
    s = reference
    M = np.diag([s.system.m1, s.ndva.m2])
    C = np.array([[s.system.c1 + s.dva.c2, -s.dva.c2], [-s.dva.c2, s.dva.c2]])
    K = np.array([[s.system.k1 + s.dva.a1, -s.dva.a1], [-s.dva.a1, s.dva.a1]])
    w = np.linspace(1.0, 2 * math.pi * 60.0, 157)
    direct = np.array([np.linalg.solve(K - wi**2 * M + 1j * wi * C, [1.0, 0.0])[0] for wi in w])
    np.testing.assert_allclose(receptance(s, "linear", w), direct, rtol=1e-10)
    np.testing.assert_allclose(receptance(s, "none", w),
                               1.0 / (s.system.k1 - s.system.m1 * w**2 + 1j * s.system.c1 * w),
                               rtol=1e-12)


def test_2dof_tends_to_1dof_for_a_vanishing_absorber(reference):
    s = reference
    w = np.linspace(10.0, 300.0, 50)
    m2 = 1e-9
    sy = s.system
    H2 = receptance_2dof(w, sy.m1, sy.k1, sy.c1, m2, m2 * 100.0**2, 2 * 0.005 * m2 * 100.0)
    np.testing.assert_allclose(H2, receptance_1dof(w, sy.m1, sy.k1, sy.c1), rtol=1e-6)


def test_receptance_refuses_a_nonlinear_absorber(reference):
    with pytest.raises(ValueError, match="a3"):
        receptance(reference, "nonlinear", 100.0)


def test_linear_amplitudes_are_force_times_receptance(reference):
    s = reference
    w = 2 * math.pi * s.system.f
    np.testing.assert_allclose(linear_amplitudes(s, "none"),
                               s.system.F0 / np.abs(s.system.k1 - s.system.m1 * w**2
                                                    + 1j * s.system.c1 * w), rtol=1e-12)


# -- the time-domain steady state held to the exact FRF -----------------------------


def _variants(s):
    w_bpf = 2 * math.pi * s.system.BPF
    heavy = 0.1 * s.system.m1
    return {
        "reference": s,
        "mass ratio 0.1": s.with_values(m2=heavy, k2=heavy * w_bpf**2),
        "more damping": s.with_values(zeta1=0.02, zeta2=0.08),
        "light damping": s.with_values(zeta1=0.002, zeta2=0.002),
        "rotor speed x1.15": s.with_rotor_speed(1.15),
        "detuned DVA": s.with_values(k2=0.8 * s.dva.a1),
        "softer primary": s.with_values(k1=0.3 * s.system.k1, m1=1.2 * s.system.m1,
                                              F0=s.system.F0[::-1].copy()),
    }


VARIANTS = ["reference", "mass ratio 0.1", "more damping", "light damping",
            "rotor speed x1.15", "detuned DVA", "softer primary"]


@pytest.mark.parametrize("variant", VARIANTS)
@pytest.mark.parametrize("configuration", ["none", "linear"])
def test_steady_state_matches_the_exact_frf(reference, variant, configuration):
    s = _variants(reference)[variant]
    res = steady_state(s, configuration)
    assert res.converged and res.status is Status.OK
    np.testing.assert_allclose(res.amplitudes, linear_amplitudes(s, configuration), rtol=5e-3)


@pytest.mark.parametrize("variant", ["reference", "detuned DVA", "mass ratio 0.1",
                                     "more damping"])
def test_ndva_without_nonlinear_terms_is_the_linear_dva(reference, variant):
    s = _variants(reference)[variant]
    flat = s.with_values(a1=s.dva.a1, a3=0.0, a5=0.0)
    res = steady_state(flat, "nonlinear")
    assert res.converged
    np.testing.assert_allclose(res.amplitudes, linear_amplitudes(s, "linear"), rtol=5e-3)
    # The same as an explicitly linear absorber, path for path.
    lin = steady_state(s, Absorber(s.ndva.m2, s.ndva.zeta2, s.dva.a1))
    np.testing.assert_allclose(res.amplitudes, lin.amplitudes, rtol=1e-12)


def test_the_nonlinear_terms_matter_for_the_reference_ndva(reference):
    # Guard for the test above: the Table 1 NDVA is not the linear DVA in disguise.
    nl = steady_state(reference, "nonlinear").amplitudes
    lin = linear_amplitudes(reference, "linear")
    assert np.max(np.abs(nl / lin - 1.0)) > 0.05


def test_receptance_of_a_vanishing_absorber_is_the_primary_alone(reference):
    s = reference
    w = np.array([10.0, 100.0])
    h = receptance_2dof(w, s.system.m1, s.system.k1, s.system.c1, 1e-12, s.dva.a1, 0.0)
    np.testing.assert_allclose(h, receptance_1dof(w, s.system.m1, s.system.k1, s.system.c1),
                               rtol=1e-9, atol=0)
