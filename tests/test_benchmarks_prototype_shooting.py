"""The shooting prototype (benchmarks/prototype_shooting.py) against exact linear truths.

For a linear absorber the periodic response is the exact receptance of
:func:`ndva_study.frf.linear_amplitudes`, and the Floquet multipliers of the one-period
map are ``exp(λ T)`` for the eigenvalues λ of the constant state matrix: both are known
without any time integration, so they check the prototype's Newton iteration, its DFT
and its stability test independently.
"""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks import prototype_shooting as ps
from ndva_study import linear_amplitudes, load_scenario, reference_scenario_path, steady
from ndva_study.model import Absorber
from ndva_study.scenario import absorber_for


@pytest.fixture(scope="module")
def scenario():
    return load_scenario(reference_scenario_path())


def _floquet_radius(s, ab: Absorber) -> float:
    """Largest |exp(λ T)| of the linear 2-DOF system (independent of any integrator)."""
    sy = s.system
    c2 = 2.0 * ab.zeta2 * np.sqrt(ab.m2 * ab.a1)
    K = np.array([[sy.k1 + ab.a1, -ab.a1], [-ab.a1, ab.a1]])
    C = np.array([[sy.c1 + c2, -c2], [-c2, c2]])
    Minv = np.diag([1.0 / sy.m1, 1.0 / ab.m2])
    A = np.block([[np.zeros((2, 2)), np.eye(2)], [-Minv @ K, -Minv @ C]])
    return float(np.max(np.abs(np.exp(np.linalg.eigvals(A) / sy.f_rot))))


# The lane variant only: the scalar one ("newton") adds a minute of compilation on a
# fresh clone, and its agreement with the lane variant is what the benchmark counts.
@pytest.mark.parametrize("variant", ["chord"])
def test_linear_absorbers_match_the_exact_receptance(scenario, variant):
    dva = absorber_for(scenario, "linear")
    # The BPF-tuned DVA and two detuned ones (stiffness x0.7 and x1.4).
    abs_ = [Absorber(dva.m2, dva.zeta2, dva.a1 * f) for f in (1.0, 0.7, 1.4)]
    P = np.array([ab.kernel_row for ab in abs_])
    calls = ps.record_calls(steady.steady_state_batch, scenario, P)
    amps, status, why, _stroke, _wdt, rho, _shots, _growth = ps.run_variant(
        calls[0], 0.25, variant)
    assert list(status) == [ps.SHOT] * 3, [ps.WHY_NAMES[w] for w in why]
    for i, ab in enumerate(abs_):
        exact = linear_amplitudes(scenario, ab)
        # RK4 at 512 steps per period is within 1e-4 of the exact response.
        np.testing.assert_allclose(amps[i], exact, rtol=2e-4, atol=0.0)
        assert rho[i] == pytest.approx(_floquet_radius(scenario, ab), rel=1e-4)


def test_prototype_as_the_kernel_gives_the_from_rest_answer(scenario):
    """Patched in as the kernel, the prototype returns the reference NDVA's OK state."""
    P = np.array([absorber_for(scenario, "nonlinear").kernel_row])
    rest = steady.steady_state_batch(scenario, P)
    kernel = steady.steady_batch
    steady.steady_batch = ps.Prototype(0.25)
    try:
        shot = steady.steady_state_batch(scenario, P)
    finally:
        steady.steady_batch = kernel
    assert int(shot.status[0]) == int(rest.status[0]) == 0
    rtol, atol = scenario.settings.steady_rtol, scenario.settings.steady_atol
    assert ps.tolerance_units(shot.amplitudes, rest.amplitudes, rtol, atol)[0] <= 3.0
