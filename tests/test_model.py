"""The model, Eq. (4)–(11): forces against their derivatives, invariants along solutions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit
from scipy.integrate import cumulative_simpson, solve_ivp

from ndva_study import Absorber, ScenarioError, absorber_for
from ndva_study import _kernels as K
from ndva_study.model import (
    c_eff,
    damping_force,
    equations_of_motion,
    excitation,
    k_eff,
    k_eff_minimum,
    mechanical_energy,
    power_balance,
    spring_force,
    spring_potential,
)

SPRINGS = [  # (a1, a3, a5): Table 1's NDVA, a hardening one, a linear one
    (2.21e5, -8.1e9, 2.45e14),
    (1.5e5, 4e9, 1e13),
    (2.21e5, 0.0, 0.0),
]
STROKES = np.linspace(-6e-3, 6e-3, 25)


@pytest.mark.parametrize("a1, a3, a5", SPRINGS)
def test_k_eff_is_the_derivative_of_the_spring_force(a1, a3, a5):
    h = 1e-7
    numeric = (spring_force(STROKES + h, a1, a3, a5) - spring_force(STROKES - h, a1, a3, a5)) / (
        2 * h
    )
    np.testing.assert_allclose(k_eff(STROKES, a1, a3, a5), numeric, rtol=1e-7)


@pytest.mark.parametrize("a1, a3, a5", SPRINGS)
def test_spring_force_is_the_derivative_of_the_potential(a1, a3, a5):
    h = 1e-7
    numeric = (
        spring_potential(STROKES + h, a1, a3, a5) - spring_potential(STROKES - h, a1, a3, a5)
    ) / (2 * h)
    scale = np.max(np.abs(spring_force(STROKES, a1, a3, a5)))
    np.testing.assert_allclose(spring_force(STROKES, a1, a3, a5), numeric, rtol=0,
                               atol=1e-8 * scale)
    assert spring_potential(0.0, a1, a3, a5) == 0.0


def test_spring_force_eq5_values():
    # Eq. (5) at a stroke of 2 mm, written out by hand.
    x = 2e-3
    expected = 2.21e5 * x - 8.1e9 * x**3 + 2.45e14 * x**5
    assert spring_force(x, 2.21e5, -8.1e9, 2.45e14) == pytest.approx(expected, rel=1e-14)
    assert spring_force(-x, 2.21e5, -8.1e9, 2.45e14) == pytest.approx(-expected, rel=1e-14)


@pytest.mark.parametrize("a1, a3, a5", SPRINGS)
def test_c_eff_is_eq7(a1, a3, a5):
    m2, zeta = 18.9224, 0.005
    expected = 2 * zeta * np.sqrt(m2 * (a1 + 3 * a3 * STROKES**2 + 5 * a5 * STROKES**4))
    np.testing.assert_allclose(c_eff(STROKES, m2, zeta, a1, a3, a5), expected, rtol=1e-13)
    v = np.linspace(-0.3, 0.3, STROKES.size)
    np.testing.assert_allclose(damping_force(STROKES, v, m2, zeta, a1, a3, a5),
                               expected * v, rtol=1e-13)


def test_c_eff_of_the_linear_dva_is_c2(reference):
    s = reference
    x = np.linspace(-0.01, 0.01, 11)
    np.testing.assert_allclose(c_eff(x, s.ndva.m2, s.ndva.zeta2, s.dva.a1), s.dva.c2, rtol=1e-14)
    assert s.dva.c2 == pytest.approx(2 * s.ndva.zeta2 * math.sqrt(s.dva.a1 * s.ndva.m2), rel=1e-14)


def test_excitation_eq9(reference):
    s = reference
    t = np.random.default_rng(3).uniform(0.0, 5.0, 64)
    by_hand = np.zeros_like(t)
    for fi, Fi in zip(s.system.f, s.system.F0, strict=True):
        by_hand += Fi * np.cos(2 * math.pi * fi * t)
    np.testing.assert_allclose(excitation(t, s.system.f, s.system.F0), by_hand, rtol=1e-12,
                               atol=1e-9)
    # The forcing repeats every rotor period and peaks at t = 0 with the sum of F0.
    T = 1.0 / s.system.f_rot
    np.testing.assert_allclose(excitation(t + 3 * T, s.system.f, s.system.F0), by_hand, rtol=0,
                               atol=1e-8)
    assert excitation(0.0, s.system.f, s.system.F0) == pytest.approx(s.system.F0.sum(), rel=1e-14)
    assert excitation(t.reshape(8, 8), s.system.f, s.system.F0).shape == (8, 8)


def test_absorber_for_the_three_configurations(reference):
    s = reference
    assert absorber_for(s, "none") is None
    assert absorber_for(s, "linear") == Absorber(s.ndva.m2, s.ndva.zeta2, s.dva.a1, 0.0, 0.0)
    ab = s.ndva
    assert absorber_for(s, "nonlinear") == Absorber(ab.m2, ab.zeta2, ab.a1, ab.a3, ab.a5)
    with pytest.raises(ValueError, match="'quadratic'"):
        absorber_for(s, "quadratic")


@pytest.mark.parametrize("fields, key", [
    ({"m2": 0.0}, "m2"), ({"a1": -1.0}, "a1"), ({"zeta2": -0.1}, "zeta2"),
    ({"m2": math.nan}, "m2"), ({"a3": -1e10, "a5": 0.0}, "a3"),
])
def test_absorber_rejects_unphysical_values(fields, key):
    args = {"m2": 18.9, "zeta2": 0.005, "a1": 2.21e5, "a3": -8.1e9, "a5": 2.45e14} | fields
    with pytest.raises(ScenarioError) as info:
        Absorber(**args)
    assert str(info.value).startswith(f"{key}:")


def test_linear_equations_of_motion_match_the_matrix_form(reference):
    # M ÿ + C ẏ + K y = (F, 0) with the textbook 2-DOF matrices.
    s = reference
    M = np.diag([s.system.m1, s.ndva.m2])
    C = np.array([[s.system.c1 + s.dva.c2, -s.dva.c2], [-s.dva.c2, s.dva.c2]])
    K = np.array([[s.system.k1 + s.dva.a1, -s.dva.a1], [-s.dva.a1, s.dva.a1]])
    rhs = equations_of_motion(s.system, absorber_for(s, "linear"))
    rng = np.random.default_rng(7)
    for _ in range(5):
        t = rng.uniform(0, 1)
        x, v = rng.normal(0, 1e-3, 2), rng.normal(0, 1e-1, 2)
        F = np.array([excitation(t, s.system.f, s.system.F0), 0.0])
        acc = np.linalg.solve(M, F - C @ v - K @ x)
        np.testing.assert_allclose(rhs(t, np.array([x[0], v[0], x[1], v[1]])),
                                   [v[0], acc[0], v[1], acc[1]], rtol=1e-12)
    rhs1 = equations_of_motion(s.system, None)
    x1, v1 = 1e-3, 0.1
    np.testing.assert_allclose(
        rhs1(0.3, np.array([x1, v1])),
        [v1, (excitation(0.3, s.system.f, s.system.F0) - s.system.c1 * v1 - s.system.k1 * x1)
         / s.system.m1], rtol=1e-12)


def test_nonlinear_equations_of_motion_conserve_internal_forces(reference):
    # The absorber's spring and damper are internal: m1 ẍ1 + m2 ẍ2 = F - c1 ẋ1 - k1 x1,
    # and the absorber alone obeys m2 ẍ2 = -F_s - F_d, Eq. (11).
    s = reference
    ab = absorber_for(s, "nonlinear")
    rhs = equations_of_motion(s.system, ab)
    rng = np.random.default_rng(11)
    for _ in range(5):
        t = rng.uniform(0, 1)
        y = np.array([rng.normal(0, 1e-3), rng.normal(0, 0.1), rng.normal(0, 3e-3),
                      rng.normal(0, 0.3)])
        d = rhs(t, y)
        total = s.system.m1 * d[1] + ab.m2 * d[3]
        assert total == pytest.approx(
            excitation(t, s.system.f, s.system.F0) - s.system.c1 * y[1] - s.system.k1 * y[0],
            rel=1e-10)
        xr, vr = y[2] - y[0], y[3] - y[1]
        Fs = spring_force(xr, ab.a1, ab.a3, ab.a5)
        Fd = damping_force(xr, vr, ab.m2, ab.zeta2, ab.a1, ab.a3, ab.a5)
        assert ab.m2 * d[3] == pytest.approx(-(Fs + Fd), rel=1e-10)


@pytest.mark.parametrize("configuration", ["none", "linear", "nonlinear"])
def test_energy_balance_along_a_solution(reference, configuration):
    """E(t) - E(0) = ∫ (P_in - P_diss) dt along a tight solve_ivp solution."""
    s = reference.with_values(zeta2=0.05)  # more absorber dissipation to check
    ab = absorber_for(s, configuration)
    t = np.linspace(0.0, 1.5, 3 * 4096 + 1)
    n = 2 if ab is None else 4
    sol = solve_ivp(equations_of_motion(s.system, ab), (t[0], t[-1]), np.zeros(n), method="DOP853",
                    t_eval=t, rtol=1e-10, atol=1e-14)
    assert sol.success
    y = sol.y.T
    E = mechanical_energy(s.system, ab, y)
    P_in, P_diss = power_balance(s.system, ab, t, y)
    work = cumulative_simpson(P_in - P_diss, x=t, initial=0.0)
    dissipated = cumulative_simpson(P_diss, x=t, initial=0.0)
    assert dissipated[-1] > 0.05 * np.max(E)  # the damping terms matter in the balance
    np.testing.assert_allclose(E - E[0], work, rtol=0, atol=1e-6 * np.max(E))
    if ab is not None:
        stroke = np.max(np.abs(y[:, 2] - y[:, 0]))
        assert stroke > 1e-3  # the NDVA is driven into its nonlinear range


@pytest.mark.parametrize("key, value", [("a5", float("inf")), ("a3", float("nan")), ("m2", "a")])
def test_absorber_refuses_non_numbers_naming_the_field(key, value):
    from ndva_study import Absorber, ScenarioError

    fields = {"m2": 18.9, "zeta2": 0.005, "a1": 2.21e5, "a3": -8.1e9, "a5": 2.45e14}
    fields[key] = value
    with pytest.raises(ScenarioError, match=rf"{key}: expected a finite number, got {value!r}"):
        Absorber(**fields)


def test_k_eff_minimum_matches_a_dense_search():
    x = np.linspace(0.0, 0.05, 500001)
    for a1, a3, a5 in [(2.21e5, -8.1e9, 2.45e14), (1e5, -1e9, 1e13), (1e5, 3e9, 1e14)]:
        k = a1 + 3 * a3 * x**2 + 5 * a5 * x**4
        assert k_eff_minimum(a1, a3, a5) == pytest.approx(k.min(), rel=1e-6)
    assert k_eff_minimum(1e5, -1e9, 0.0) == -math.inf


@njit(cache=False)
def _kernel_k_eff(x, a1, a3, a5):
    # The kernels' form as the integrators use it: inlined into a compiled loop.
    out = np.empty_like(x)
    for i in range(x.size):
        out[i] = K.k_eff(x[i], a1[i], a3[i], a5[i])
    return out


def test_k_eff_in_python_and_in_the_kernels_is_the_same_arithmetic():
    # Random springs of every sign pattern Eq. (5) allows, softening ones (a3 < 0 < a5)
    # among them, at strokes up to 8 mm: the two forms give the same bits.
    rng = np.random.default_rng(17)
    n = 20000
    a1 = 10.0 ** rng.uniform(3.0, 7.0, n)
    a3 = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(6.0, 11.0, n)
    a5 = np.where(rng.random(n) < 0.1, 0.0, 10.0 ** rng.uniform(10.0, 16.0, n))
    x = rng.uniform(-8e-3, 8e-3, n)
    assert (a3 < 0).sum() > n // 3 and ((a3 < 0) & (a5 > 0)).sum() > n // 4
    py = k_eff(x, a1, a3, a5)
    kern = _kernel_k_eff(x, a1, a3, a5)
    assert py.tobytes() == kern.tobytes()
    # ... and both are the tangent of the spring force, Eq. (8) against Eq. (5).
    h = 1e-7
    slope = (spring_force(x + h, a1, a3, a5) - spring_force(x - h, a1, a3, a5)) / (2 * h)
    np.testing.assert_allclose(py, slope, rtol=1e-5, atol=1e-6 * a1.max())
    # A scalar stroke gives the same bits as the same stroke in an array.
    assert float(k_eff(x[3], a1[3], a3[3], a5[3])) == py[3]


def test_an_absorber_goes_to_its_rows_and_back():
    ab = Absorber(0.6, 0.05, 2.21e5, -8.1e9, 2.45e14)
    assert ab.design_row == (0.6, 2.21e5, -8.1e9, 2.45e14)
    assert ab.kernel_row == (0.6, 0.05, 2.21e5, -8.1e9, 2.45e14)
    assert Absorber.from_design_row(np.array(ab.design_row), ab.zeta2) == ab
    assert Absorber.from_design_row([[1.0, 2e5, 0.0, 0.0]], 0.1).is_linear
    with pytest.raises(ValueError, match=r"^X: expected a design row .* of 4 numbers"):
        Absorber.from_design_row(ab.kernel_row, ab.zeta2)
    with pytest.raises(ScenarioError, match=r"^a3: k_eff"):  # Eq. (8) checked on the way in
        Absorber.from_design_row([0.6, 2.21e5, -8.1e9, 0.0], 0.05)

