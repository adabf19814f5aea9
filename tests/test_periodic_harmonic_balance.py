"""Harmonic balance (ndva_study.periodic.harmonic_balance) against the exact FRF and DOP853:
two routes that share no code."""

from __future__ import annotations

import numpy as np
import pytest

from ndva_study import (
    linear_amplitudes,
    load_scenario,
    reference_scenario_path,
)
from ndva_study.periodic import (
    PeriodicSolution,
    solve_harmonic_balance,
    solve_periodic,
)


def test_harmonic_balance_of_the_linear_dva_is_the_exact_frf(ref):
    hb = solve_harmonic_balance(ref, "linear")
    assert hb.converged
    np.testing.assert_allclose(hb.amplitudes, linear_amplitudes(ref, "linear"), rtol=1e-10)


def test_harmonic_balance_of_the_ndva_agrees_with_time_integration_and_shooting(
        dop853_periodic, ref):
    hb = solve_harmonic_balance(ref, "nonlinear")
    assert hb.converged and hb.residual < 1e-9
    # Two routes that share no code: frequency domain against DOP853 in time (Newton on
    # its one-period map from the balance's state, closed to 1e-9 of the orbit's range).
    orbit = dop853_periodic(ref, "nonlinear", hb.y0)
    assert orbit.residual <= 1e-9
    np.testing.assert_allclose(hb.amplitudes, orbit.amplitudes, rtol=1e-7)
    shot = solve_periodic(ref, "nonlinear")
    np.testing.assert_allclose(hb.amplitudes, shot.amplitudes, rtol=2e-4)
    assert hb.stable == shot.stable
    np.testing.assert_allclose(np.abs(hb.floquet), np.abs(shot.floquet), rtol=1e-6)


def test_harmonic_balance_confirms_the_large_stroke_coexisting_solution(coexisting):
    large = coexisting.solutions[-1]
    ref = load_scenario(reference_scenario_path())
    hb = solve_harmonic_balance(ref, "nonlinear", start=large)
    assert hb.converged
    np.testing.assert_allclose(hb.amplitudes, large.amplitudes, rtol=5e-3)
    assert hb.stroke == pytest.approx(large.stroke, rel=5e-3)


def test_harmonic_balance_failure_is_reported_and_bad_input_named(ref):
    # from the linearised response, at twice the force, the solver stalls (Newton from the
    # state reached from rest succeeds: test_ndva_periodic_solution_agrees_...[2.0])
    hb = solve_harmonic_balance(ref.with_force_scale(2.0), "nonlinear", H=11)
    assert isinstance(hb, PeriodicSolution)
    assert not hb.converged and not hb.stable
    assert "not converged" in hb.message
    with pytest.raises(ValueError, match="H"):
        solve_harmonic_balance(ref, "nonlinear", H=5)
    with pytest.raises(ValueError, match="n_samples"):
        solve_harmonic_balance(ref, "nonlinear", H=33, n_samples=64)
