"""Linear absorber tuning against independent truths.

Each closed form is checked against a brute-force optimum of the exact FRF
(:func:`ndva_study.frf.receptance_2dof`) computed here, not by the module's optimisers;
the numerical optima against the closed forms they must reduce to.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq, minimize, minimize_scalar

from ndva_study import tuning
from ndva_study.frf import receptance, receptance_2dof
from ndva_study.scenario import absorber_for, provenance_table

MU = 0.055




def H(Omega, f, zeta, zeta1=0.0, mu=MU):
    """|k1 X1/F| straight from the 2-DOF receptance with m1 = k1 = 1, zeta2 = c2/(2 m2 ω_a)."""
    f = np.asarray(f, dtype=float)
    zeta = np.asarray(zeta, dtype=float)
    return np.abs(receptance_2dof(Omega, 1.0, 1.0, 2.0 * zeta1, mu, mu * f**2,
                                  2.0 * zeta * mu * f))


def dense_peak(f, zeta, zeta1=0.0, mu=MU):
    """max |H| on a very fine grid: 400 001 points over 0 < Ω < 2."""
    W = np.linspace(1e-6, 2.0, 400_001)
    return float(H(W, f, zeta, zeta1, mu).max())


def h2_quadrature(f, zeta, zeta1=0.0, mu=MU):
    """∫_0^∞ |H|² dΩ by adaptive quadrature."""
    g = lambda w: H(w, f, zeta, zeta1, mu) ** 2  # noqa: E731
    a = quad(g, 0.0, 3.0, points=[0.8, 0.9, 1.0, 1.1], limit=500, epsabs=0, epsrel=1e-12)[0]
    return a + quad(g, 3.0, np.inf, limit=200, epsrel=1e-12)[0]


# -- closed forms ------------------------------------------------------------------

def test_closed_forms_give_the_study_notes_values_for_mu_0055():
    dh = tuning.den_hartog(MU)
    assert dh.f == pytest.approx(0.94787, abs=1e-5)
    # the notes quote Den Hartog's c2 / (2 m2 ω_n); zeta2 = that / f
    assert dh.zeta2 * dh.f == pytest.approx(0.13253, abs=1e-5)
    na = tuning.hinf_nishihara_asami(MU)
    assert (na.f, na.zeta2) == pytest.approx((0.94786, 0.14017), abs=1e-5)
    w = tuning.h2_warburton(MU)
    assert (w.f, w.zeta2) == pytest.approx((0.96081, 0.11492), abs=1e-5)


def _fixed_points(f, mu=MU):
    """Frequencies where the curves of two dampings cross (the only crossings: at fixed
    Ω, |H|² is a monotone function of zeta²)."""
    d = lambda w: H(w, f, 0.05, mu=mu) - H(w, f, 0.5, mu=mu)  # noqa: E731
    W = np.linspace(0.5, 1.5, 2001)
    s = np.sign(d(W))
    roots = [brentq(d, W[i], W[i + 1], xtol=1e-14) for i in np.flatnonzero(s[:-1] != s[1:])]
    assert len(roots) == 2
    return roots


def test_den_hartog_fixed_points_have_equal_height_sqrt_1_plus_2_over_mu():
    f = tuning.den_hartog(MU).f
    P, Q = _fixed_points(f)
    hP, hQ = H(P, f, 0.2), H(Q, f, 0.2)
    assert hP == pytest.approx(hQ, rel=1e-8)
    assert hP == pytest.approx(math.sqrt(1.0 + 2.0 / MU), rel=1e-8)
    # the crossings really are fixed: a third damping passes through them too
    assert H(P, f, 0.9) == pytest.approx(hP, rel=1e-8)
    # and away from f = 1/(1+mu) the heights differ
    P1, Q1 = _fixed_points(1.0)
    assert abs(H(P1, 1.0, 0.2) / H(Q1, 1.0, 0.2) - 1.0) > 0.05


def test_den_hartog_damping_is_brock_average_of_the_fixed_point_optima():
    t = tuning.den_hartog(MU)
    h = 1e-6

    def slope(w, z):
        return (H(w + h, t.f, z) ** 2 - H(w - h, t.f, z) ** 2) / (2 * h)

    zetas = [brentq(lambda z, w=w: slope(w, z), 0.02, 1.0, xtol=1e-12)
             for w in _fixed_points(t.f)]
    assert np.mean(np.square(zetas)) == pytest.approx(t.zeta2**2, rel=1e-4)


def _brute_force_hinf(mu=MU):
    """min over f of (min over zeta of the peak): nested bounded scalar searches, each
    point's peak the maximum of a 20 001-point Ω grid."""
    W = np.linspace(0.75, 1.25, 20_001)

    def best_zeta(f):
        return minimize_scalar(lambda z: H(W, f, z, mu=mu).max(), bounds=(0.05, 0.3),
                               method="bounded", options={"xatol": 1e-8})

    res = minimize_scalar(lambda f: best_zeta(f).fun, bounds=(0.9, 1.0), method="bounded",
                          options={"xatol": 1e-8})
    inner = best_zeta(res.x)
    return float(res.x), float(inner.x), float(inner.fun)


def test_hinf_closed_form_is_the_brute_force_minmax_of_the_frf():
    f, z, peak = _brute_force_hinf()
    na = tuning.hinf_nishihara_asami(MU)
    assert f == pytest.approx(na.f, rel=1e-3)
    assert z == pytest.approx(na.zeta2, rel=1e-3)
    assert dense_peak(na.f, na.zeta2) == pytest.approx(peak, rel=1e-6)
    # and the exact optimum beats Den Hartog's approximation, if only just
    dh = tuning.den_hartog(MU)
    assert dense_peak(na.f, na.zeta2) < dense_peak(dh.f, dh.zeta2)


def test_h2_closed_form_is_the_minimum_of_the_integrated_squared_frf():
    res = minimize(lambda x: h2_quadrature(*x), [0.95, 0.10], method="Nelder-Mead",
                   options={"xatol": 1e-8, "fatol": 1e-12})
    w = tuning.h2_warburton(MU)
    assert res.x == pytest.approx([w.f, w.zeta2], rel=1e-4)


@pytest.mark.parametrize("f, zeta, zeta1", [(0.96, 0.11, 0.0), (0.5, 0.005, 0.005),
                                             (1.1, 0.3, 0.05)])
def test_h2_norm_equals_quadrature(f, zeta, zeta1):
    assert tuning.h2_norm(MU, f, zeta, zeta1) == pytest.approx(
        h2_quadrature(f, zeta, zeta1), rel=1e-7)


def test_h2_norm_of_a_nearly_massless_absorber_is_the_primary_alone():
    zeta1 = 0.02
    assert tuning.h2_norm(1e-9, 0.9, 0.1, zeta1) == pytest.approx(math.pi / (4 * zeta1),
                                                                 rel=1e-6)
    assert tuning.h2_norm(MU, 0.9, 0.0, 0.0) == math.inf


@pytest.mark.parametrize("f, zeta, zeta1", [(0.9478, 0.14, 0.0), (0.5, 0.005, 0.005),
                                             (0.96, 0.02, 0.01), (1.2, 0.6, 0.0)])
def test_peak_magnification_equals_dense_grid_maximum(f, zeta, zeta1):
    peak, where = tuning.peak_magnification(MU, f, zeta, zeta1)
    assert peak == pytest.approx(dense_peak(f, zeta, zeta1), rel=1e-6)
    assert H(where, f, zeta, zeta1) == pytest.approx(peak, rel=1e-12)


# -- numerical optima --------------------------------------------------------------

def test_hinf_numerical_reduces_to_the_exact_solution_without_primary_damping():
    na = tuning.hinf_nishihara_asami(MU)
    t = tuning.hinf_numerical(MU, 0.0)
    assert (t.f, t.zeta2) == pytest.approx((na.f, na.zeta2), rel=1e-6)
    dist = []
    for zeta1 in (0.02, 0.005, 0.001):
        tz = tuning.hinf_numerical(MU, zeta1)
        dist.append(math.hypot(tz.f - na.f, tz.zeta2 - na.zeta2))
    assert dist[0] > dist[1] > dist[2] > 0
    assert dist[2] < 1e-3


def test_hinf_numerical_beats_every_closed_form_on_a_damped_primary():
    zeta1 = 0.02
    t = tuning.hinf_numerical(MU, zeta1)
    best = dense_peak(t.f, t.zeta2, zeta1)
    for closed in (tuning.den_hartog, tuning.hinf_nishihara_asami, tuning.h2_warburton):
        c = closed(MU)
        assert best <= dense_peak(c.f, c.zeta2, zeta1) * (1 + 1e-9), closed.__name__
    # a genuine improvement over the undamped-primary optimum, not a tie
    na = tuning.hinf_nishihara_asami(MU)
    assert best < dense_peak(na.f, na.zeta2, zeta1) * (1 - 1e-3)


def test_h2_numerical_reduces_to_warburton_and_improves_on_it_when_damped():
    w = tuning.h2_warburton(MU)
    t = tuning.h2_numerical(MU, 0.0)
    assert (t.f, t.zeta2) == pytest.approx((w.f, w.zeta2), rel=1e-6)
    zeta1 = 0.05
    td = tuning.h2_numerical(MU, zeta1)
    assert h2_quadrature(td.f, td.zeta2, zeta1) < h2_quadrature(w.f, w.zeta2, zeta1)


# -- scenario level ----------------------------------------------------------------

def test_bpf_tuning_puts_the_absorber_and_an_anti_resonance_on_the_bpf(ref):
    p = tuning.bpf_tuning(ref)
    w_bpf = 2.0 * math.pi * ref.system.BPF
    assert p.m2 == ref.ndva.m2 and p.zeta2 == ref.ndva.zeta2
    assert math.sqrt(p.k2 / p.m2) == pytest.approx(w_bpf, rel=1e-12)
    assert tuning.tuned_scenario(ref, "bpf").dva.omega == pytest.approx(w_bpf, rel=1e-12)
    undamped = ref.with_values(zeta2=0.0)
    ab = tuning.tuned_absorber(undamped, "bpf")
    W = w_bpf * np.linspace(0.95, 1.05, 2001)
    x = np.abs(receptance(undamped, ab, W))
    x_alone = np.abs(receptance(undamped, None, w_bpf))
    assert np.abs(receptance(undamped, ab, w_bpf)) < 1e-9 * x_alone
    assert W[np.argmin(x)] == pytest.approx(w_bpf, rel=1e-4)


@pytest.mark.parametrize("method", tuning.METHODS)
def test_tuned_scenario_and_tuned_absorber_agree(ref, method):
    s = tuning.tuned_scenario(ref, method)
    ab = tuning.tuned_absorber(ref, method)
    assert absorber_for(s, "linear") == ab
    assert ab.is_linear and ab.m2 == ref.ndva.m2
    for key in ("m1", "k1", "zeta1", "m2", "a1", "a3", "a5"):
        assert s.value(key) == ref.value(key), key
    assert np.array_equal(s.system.f, ref.system.f) and np.array_equal(s.system.F0, ref.system.F0)
    rows = {r["key"]: r for r in provenance_table(s)}
    assert rows["k2"]["provenance"] == "derived"
    assert (method if method != "bpf" else "BPF") in rows["k2"]["note"]


def test_tuned_scenario_uses_the_method_and_the_given_mass_ratio(ref):
    mu = 0.1
    s = tuning.tuned_scenario(ref, "hinf", mu=mu)
    na = tuning.hinf_nishihara_asami(mu)
    assert s.ndva.m2 == pytest.approx(mu * ref.system.m1, rel=1e-12)
    assert s.dva.omega / s.system.omega_n == pytest.approx(na.f, rel=1e-12)
    assert s.ndva.zeta2 == pytest.approx(na.zeta2, rel=1e-12)
    assert s.dva.c2 == pytest.approx(2 * na.zeta2 * s.ndva.m2 * s.dva.omega, rel=1e-12)
    sb = tuning.tuned_scenario(ref, "bpf", mu=mu)
    assert sb.ndva.zeta2 == ref.ndva.zeta2
    assert sb.dva.omega == pytest.approx(2 * math.pi * ref.system.BPF, rel=1e-12)
    # the numerical optimum is taken for the scenario's own primary damping
    tn = tuning.hinf_numerical(ref.mu, ref.system.zeta1)
    an = tuning.tuned_absorber(ref, "hinf_numerical")
    assert math.sqrt(an.a1 / an.m2) / ref.system.omega_n == pytest.approx(tn.f, rel=1e-12)


def test_bad_method_or_mass_ratio_is_a_clear_error(ref):
    with pytest.raises(ValueError,
                       match=r"method: expected one of 'bpf'.*'hinf_numerical'.*got 'notch'"):
        tuning.tuned_scenario(ref, "notch")
    with pytest.raises(ValueError, match="method"):
        tuning.tuned_absorber(ref, "Den Hartog")
    with pytest.raises(ValueError, match=r"mu: .*-0\.1"):
        tuning.tuned_absorber(ref, "hinf", mu=-0.1)
    with pytest.raises(ValueError, match="mu"):
        tuning.den_hartog(float("nan"))


def test_tuning_table_attenuation_and_peak_from_the_exact_frf(ref):
    table = tuning.tuning_table(ref, methods=("bpf", "hinf", "hinf_numerical"))
    assert list(table["method"]) == ["bpf", "hinf", "hinf_numerical"]
    assert {"f", "zeta2", "k2", "c2", "peak", "attenuation_bpf"} <= set(table.columns)
    w = 2.0 * math.pi * ref.system.BPF
    alone = abs(1.0 / (ref.system.k1 - ref.system.m1 * w**2 + 1j * ref.system.c1 * w))
    for _, row in table.iterrows():
        sy = ref.system
        with_dva = abs(receptance_2dof(w, sy.m1, sy.k1, sy.c1, ref.ndva.m2, row.k2, row.c2))
        assert row.attenuation_bpf == pytest.approx(100 * (1 - with_dva / alone), rel=1e-9)
        assert row.c2 == pytest.approx(2 * row.zeta2 * math.sqrt(row.k2 * ref.ndva.m2), rel=1e-12)
        assert row.peak == pytest.approx(dense_peak(row.f, row.zeta2, sy.zeta1, ref.mu), rel=1e-6)
    bpf, hinf, num = (table.iloc[i] for i in range(3))
    # the notch beats the resonance-tuned optima at the BPF; they win on the peak
    assert bpf.attenuation_bpf > 0 > hinf.attenuation_bpf
    assert num.peak <= hinf.peak < bpf.peak

