"""Periodic steady states by shooting (ndva_study.periodic.shooting) against independent
truths: the exact linear FRF, the eigenvalues of the linear state matrix, scipy's DOP853
for periodicity, monodromy and stability."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ndva_study import (
    Absorber,
    absorber_for,
    harmonic_amplitudes,
    linear_amplitudes,
)
from ndva_study.periodic import (
    PeriodicSolution,
    linear_guess,
    monodromy,
    periodic_orbit,
    solve_periodic,
)
from ndva_study.status import Status


def test_linear_dva_periodic_amplitudes_equal_exact_frf(ref):
    sol = solve_periodic(ref, "linear", guess="linear", steps_per_period=1024)
    assert sol.converged and sol.residual < 1e-10
    exact = linear_amplitudes(ref, "linear")
    np.testing.assert_allclose(sol.amplitudes, exact, rtol=1e-4)


def test_linear_dva_floquet_multipliers_equal_exp_of_state_matrix_eigenvalues(ref):
    ab = absorber_for(ref, "linear")
    c2 = 2.0 * ab.zeta2 * math.sqrt(ab.m2 * ab.a1)
    m1, k1, c1, m2, k2 = ref.system.m1, ref.system.k1, ref.system.c1, ab.m2, ab.a1
    A = np.array([
        [0.0, 1.0, 0.0, 0.0],
        [-(k1 + k2) / m1, -(c1 + c2) / m1, k2 / m1, c2 / m1],
        [0.0, 0.0, 0.0, 1.0],
        [k2 / m2, c2 / m2, -k2 / m2, -c2 / m2],
    ])
    expected = np.exp(np.linalg.eigvals(A) / ref.system.f_rot)
    sol = solve_periodic(ref, "linear", guess="linear", steps_per_period=2048)
    got = sol.floquet
    for lam in expected:
        assert np.min(np.abs(got - lam)) < 1e-6
    for mu in got:
        assert np.min(np.abs(expected - mu)) < 1e-6
    assert sol.stable and sol.instability == "none"


def test_linear_guess_is_the_periodic_state_of_the_linear_dva(ref, dop853_flow):
    y0 = linear_guess(ref, "linear")
    yT = dop853_flow.flow(ref, "linear", y0).y[:, -1]
    np.testing.assert_allclose(yT / dop853_flow.scales(y0), y0 / dop853_flow.scales(y0), atol=1e-7)


@pytest.mark.parametrize("force_scale", [1.0, 2.0])
def test_ndva_periodic_solution_agrees_with_long_time_integration(dop853_steady_state, ref,
                                                                  force_scale):
    s = ref.with_force_scale(force_scale)
    long = dop853_steady_state(s, "nonlinear")
    sol = solve_periodic(s, "nonlinear")
    assert sol.converged and sol.residual < 1e-9
    # RK4 at 512 steps per period against DOP853: 6e-5 on the 8/rev resonance.
    np.testing.assert_allclose(sol.amplitudes, long.amplitudes, rtol=2e-4)
    assert sol.stroke == pytest.approx(long.stroke, rel=2e-4)


def test_hardening_absorber_periodic_solution_agrees_with_long_time_integration(
        dop853_steady_state, ref):
    ab = Absorber(ref.ndva.m2, ref.ndva.zeta2, ref.ndva.a1, a3=2e9, a5=0.0)
    long = dop853_steady_state(ref, ab)
    sol = solve_periodic(ref, ab, guess="linear")
    assert sol.converged
    np.testing.assert_allclose(sol.amplitudes, long.amplitudes, rtol=2e-4)


def test_ndva_periodic_orbit_closes_under_an_independent_integrator(ref, dop853_flow):
    sol = solve_periodic(ref, "nonlinear")
    n = 512
    r = dop853_flow.flow(ref, "nonlinear", sol.y0, n_eval=n)
    sc = dop853_flow.scales(sol.y0)
    assert np.max(np.abs(r.y[:, -1] - sol.y0) / sc) < 1e-3
    A = harmonic_amplitudes(r.y[0, :-1], 1.0 / (ref.system.f_rot * n), ref.system.f)
    np.testing.assert_allclose(A, sol.amplitudes, rtol=5e-3)
    t, Y = periodic_orbit(ref, "nonlinear", sol)
    assert t[-1] == pytest.approx(1.0 / ref.system.f_rot)
    assert np.max(np.abs(Y[:, 2] - Y[:, 0])) == pytest.approx(sol.stroke, rel=1e-9)
    assert Y[-1] == pytest.approx(Y[0], rel=1e-6, abs=1e-12)


def test_monodromy_matches_finite_differences_of_an_independent_integrator(ref, dop853_flow):
    sol = solve_periodic(ref, "nonlinear")
    _, Phi = monodromy(ref, "nonlinear", sol.y0, steps_per_period=2048)
    sc = dop853_flow.scales(sol.y0)
    fd = np.empty((4, 4))
    for j in range(4):
        h = 1e-5 * sc[j]
        e = np.zeros(4)
        e[j] = h
        plus = dop853_flow.flow(ref, "nonlinear", sol.y0 + e).y[:, -1]
        minus = dop853_flow.flow(ref, "nonlinear", sol.y0 - e).y[:, -1]
        fd[:, j] = (plus - minus) / (2.0 * h)
    # Compare in scaled coordinates, where every entry is O(1).
    D = np.diag(sc)
    Dinv = np.diag(1.0 / sc)
    np.testing.assert_allclose(Dinv @ Phi @ D, Dinv @ fd @ D, atol=2e-3)


def test_attractor_reached_from_rest_has_all_multipliers_inside_unit_circle(ref):
    sol = solve_periodic(ref, "nonlinear", guess="rest")
    assert sol.converged
    assert np.all(np.abs(sol.floquet) < 1.0)
    assert sol.stable and sol.max_multiplier < 1.0


def test_non_converging_newton_is_reported_not_raised(ref):
    sol = solve_periodic(ref, "nonlinear", guess="linear", max_iter=1)
    assert isinstance(sol, PeriodicSolution)
    assert not sol.converged and not sol.stable
    assert "max_iter=1" in sol.message


def test_diverging_start_is_reported(ref):
    sol = solve_periodic(ref, "nonlinear", [0.0, 0.0, 10.0, 0.0])
    assert not sol.converged
    assert ("left" in sol.message) or ("under-resolved" in sol.message) or (
        "line search" in sol.message)


@pytest.mark.parametrize(("kwargs", "field"), [
    ({"absorber": "none"}, "absorber"),
    ({"y0": [0.0, 1.0]}, "y0"),
    ({"y0": [0.0, np.nan, 0.0, 0.0]}, "y0"),
    ({"tol": -1.0}, "tol"),
    ({"max_iter": 0}, "max_iter"),
    ({"steps_per_period": 10}, "steps_per_period"),
    ({"guess": "magic"}, "guess"),
])
def test_bad_input_names_the_field(ref, kwargs, field):
    kwargs = {"absorber": "nonlinear", **kwargs}
    with pytest.raises(ValueError, match=field):
        solve_periodic(ref, **kwargs)


def test_diagnose_names_the_period_doubling_of_a_rejected_design(ref):
    from ndva_study.design import read_rejected_designs
    from ndva_study.periodic import diagnose

    X = read_rejected_designs()["ga_reference_seed0"]["X"]
    d = diagnose(ref, Absorber.from_design_row(X, ref.ndva.zeta2))
    assert d.status is Status.NOT_PERIODIC and d.instability == "flip"
    assert d.multiplier.real < -1.0 and abs(d.multiplier.imag) < 1e-9
    assert d.line_per_rev % 1 == 0.5 and d.line_x1 > 1e-6        # micrometres at n + 1/2
    ok = diagnose(ref, "nonlinear")
    assert ok.status is Status.OK and ok.instability == "none" and abs(ok.multiplier) < 1.0
    assert ok.line_x1 < 1e-9
