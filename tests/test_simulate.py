"""Time histories: the fast path against the reference path, failures reported, the RK4 step."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ndva_study import (
    Absorber,
    ScenarioError,
    SimulationError,
    simulate,
    steady_state,
    steady_state_batch,
)
from ndva_study import _kernels as K
from ndva_study.scenario import min_steps_per_period
from ndva_study.simulate import candidate_params, record_batch

OK, NOT_CONVERGED, DIVERGED, NEGATIVE_STIFFNESS, UNDER_RESOLVED, NOT_PERIODIC = range(6)


def _row(ab: Absorber) -> np.ndarray:
    return np.array([ab.kernel_row])


# -- time histories of both paths ----------------------------------------------------------


@pytest.mark.parametrize("configuration", ["none", "linear", "nonlinear"])
def test_time_histories_of_both_paths_agree(reference, configuration):
    fast = simulate(reference, configuration, t_end=0.6, method="fast")
    ref = simulate(reference, configuration, t_end=0.6, method="reference", rtol=1e-9,
                   atol=1e-13)
    np.testing.assert_array_equal(fast.t, ref.t)
    assert fast.t[-1] == pytest.approx(0.6, abs=reference.dt)
    scale = np.max(np.abs(ref.x1))
    assert scale > 0
    np.testing.assert_allclose(fast.x1, ref.x1, rtol=0, atol=1e-4 * scale)
    if configuration == "none":
        assert fast.x2 is None and ref.x2 is None
    else:
        np.testing.assert_allclose(fast.x2, ref.x2, rtol=0, atol=1e-4 * np.max(np.abs(ref.x2)))


# -- absorber rows -------------------------------------------------------------------------


def test_candidate_params_orders_the_columns():
    P = candidate_params([[18.9, 2.21e5, -8.1e9, 2.45e14]], zeta2=0.005)
    np.testing.assert_array_equal(P, [[18.9, 0.005, 2.21e5, -8.1e9, 2.45e14]])
    with pytest.raises(ValueError, match="shape"):
        candidate_params(np.ones((2, 5)), 0.005)


# -- failures are reported, not returned as numbers ------------------------------------


def test_spring_reaching_zero_stiffness_gives_status_3(reference):
    # Softening without a quintic term: k_eff = a1 + 3 a3 x² is zero at x = 1 mm.
    a1 = reference.ndva.a1
    P = np.array([[reference.ndva.m2, reference.ndva.zeta2, a1, -a1 / (3 * 1e-3**2), 0.0],
                  [reference.ndva.m2, reference.ndva.zeta2, -1.0, 0.0, 0.0]])
    b = steady_state_batch(reference, P)
    np.testing.assert_array_equal(b.status, [NEGATIVE_STIFFNESS, NEGATIVE_STIFFNESS])
    assert np.all(np.isnan(b.amplitudes)) and not np.any(b.valid)
    *_, status = record_batch(reference, P, t_end=1.0)
    np.testing.assert_array_equal(status, [NEGATIVE_STIFFNESS, NEGATIVE_STIFFNESS])


def test_an_absorber_the_time_step_cannot_follow_is_not_a_measurement(reference):
    # A 1 kg, 2e8 N/m absorber rings at 2.3 kHz, beyond RK4's stability at 512 steps per
    # rotor period: the explicit integrator blows up. It must be reported, not read.
    ab = Absorber(1.0, 0.005, 2e8)
    b = steady_state_batch(reference, _row(ab))
    assert b.status[0] in (DIVERGED, UNDER_RESOLVED)
    assert np.all(np.isnan(b.amplitudes)) and not b.valid[0]
    with pytest.raises(SimulationError, match="failed"):
        steady_state(reference, ab)
    with pytest.raises(SimulationError, match="m2=1"):
        simulate(reference, ab, t_end=1.0)
    *_, status = record_batch(reference, _row(ab), t_end=1.0)
    assert status[0] in (DIVERGED, UNDER_RESOLVED)


def test_a_record_under_resolved_at_first_is_refined_to_the_reference(reference):
    # A strongly hardening spring stiffens beyond what 512 steps per period resolve.
    ab = Absorber(reference.ndva.m2, reference.ndva.zeta2, reference.dva.a1, 0.0, 1e19)
    t_end = 5.0 / reference.system.f_rot
    fast = simulate(reference, ab, t_end=t_end)
    ref = simulate(reference, ab, t_end=t_end, method="reference", rtol=1e-11, atol=1e-15)
    assert fast.t.size == ref.t.size  # refined internally, sampled back onto dt
    gap = np.max(np.abs(fast.x1 - ref.x1)) / np.max(np.abs(ref.x1))
    assert gap < 3e-3  # unrefined, at 512 steps per period, it is 3.3e-2


# -- the integrator's step -----------------------------------------------------------------


def test_rk4_loses_amplitude_as_its_stability_function_says():
    # Undamped oscillator at omega dt = 0.35 (the kernel's limit): per step RK4 multiplies
    # the energy by |R(i w dt)|^2 = 1 - (w dt)^6/72 + (w dt)^8/576, 2.3e-4 of amplitude
    # per period of the mode, as the _kernels comment says.
    theta = K.OMEGA_DT_LIMIT
    m1, k1, dt = 2.0, 8.0, theta / 2.0   # omega = 2 rad/s
    x, v = 1e-3, 0.0
    n = 1000
    for _ in range(n):
        x, v, _, _, _ = K.rk4_step(x, v, 0.0, 0.0, 0.0, 0.0, 0.0, dt, m1, 0.0, k1, 1.0, 0.0,
                                    1.0, 0.0, 0.0, False)
    energy = (0.5 * m1 * v**2 + 0.5 * k1 * x**2) / (0.5 * k1 * 1e-6)
    per_step = 1.0 - theta**6 / 72.0 + theta**8 / 576.0
    assert energy == pytest.approx(per_step**n, rel=1e-10)
    loss_per_period = 1.0 - per_step ** (0.5 * 2.0 * math.pi / theta)
    assert loss_per_period == pytest.approx(2.3e-4, rel=0.03)


def test_the_scenario_check_uses_the_integrators_step_limit(reference):
    need = min_steps_per_period(reference)
    # The highest harmonic (11/rev) sets it here: omega dt <= 0.35 at 2 pi 11 / N.
    assert need == math.ceil(2.0 * math.pi * 11 / K.OMEGA_DT_LIMIT)
    with pytest.raises(ScenarioError, match="steps_per_period"):
        reference.with_values(steps_per_period=need - 1)
    reference.with_values(steps_per_period=need)
    # A stiff DVA's upper mode, not the harmonics, sets it then.
    stiff = reference.with_values(k2=400.0 * reference.dva.a1, steps_per_period=4096)
    w_mode = max(np.sqrt(np.linalg.eigvals(np.array(
        [[(stiff.system.k1 + stiff.dva.a1) / stiff.system.m1, -stiff.dva.a1 / stiff.system.m1],
         [-stiff.dva.a1 / stiff.ndva.m2, stiff.dva.a1 / stiff.ndva.m2]])).real))
    assert min_steps_per_period(stiff) == math.ceil(
        w_mode / (stiff.system.f_rot * K.OMEGA_DT_LIMIT))
