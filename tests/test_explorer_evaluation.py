"""The explorer's steady state against the exact frequency response, and its settings."""

from __future__ import annotations

import numpy as np
import pytest

from ndva_study import explorer as ex
from ndva_study.frf import linear_amplitudes, receptance
from ndva_study.model import Absorber
from ndva_study.status import Status


def _exact_stroke(scenario, ab: Absorber, n: int = 8192) -> float:
    """max |x2 - x1| of the exact linear steady state, from the phasors of every harmonic.

    Eq. (4) and (11): ``X2 - X1 = m2 ω² X1 / (k2 - m2 ω² + i c2 ω)``; the excitation is
    ``Σ F0_i cos(ω_i t)``, so the sum is sampled over one rotor period.
    """
    w = 2.0 * np.pi * scenario.system.f
    X1 = scenario.system.F0 * receptance(scenario, ab, w)
    c2 = 2.0 * ab.zeta2 * np.sqrt(ab.a1 * ab.m2)
    Xrel = ab.m2 * w**2 * X1 / (ab.a1 - ab.m2 * w**2 + 1j * c2 * w)
    t = np.arange(n) / (n * scenario.system.f_rot)
    return float(np.max(np.abs(np.real(np.exp(1j * np.outer(t, w)) @ Xrel))))


@pytest.mark.parametrize("settings", [
    ex.Settings(),
    ex.Settings(rotor_speed_factor=0.97, zeta1=0.02),
    ex.Settings(rotor_speed_factor=1.04, force_scale=2.5, F_bpf=400.0, F_8rev=900.0),
])
def test_dva_result_equals_the_exact_frequency_response(reference, settings):
    ab = ex.absorber_of(ex.DVA, reference)
    r = ex.compute(reference, ab, settings, ex.DVA)
    # The same configuration built independently of explorer.configure.
    s = reference.with_values(zeta1=settings.zeta1 or reference.system.zeta1)
    F0 = s.system.F0.copy()
    if settings.F_bpf is not None:
        F0[3] = settings.F_bpf          # 4/rev: the BPF of the 4-bladed reference
    if settings.F_8rev is not None:
        F0[7] = settings.F_8rev         # 8/rev
    s = s.with_values(F0=F0 * settings.force_scale,
                            f=s.system.f * settings.rotor_speed_factor)
    A, A0 = linear_amplitudes(s, ab), linear_amplitudes(s, None)
    np.testing.assert_allclose(r.scenario.system.f, s.system.f, rtol=1e-12)
    np.testing.assert_allclose(r.scenario.system.F0, s.system.F0, rtol=1e-12)
    np.testing.assert_allclose(r.amplitudes, A, rtol=5e-3)
    np.testing.assert_allclose(r.amplitudes_alone, A0, rtol=5e-3)
    np.testing.assert_allclose(r.attenuation, 100 * (1 - A / A0), atol=0.3)
    assert r.fitness == pytest.approx(np.mean(A), rel=5e-3)
    assert r.stroke == pytest.approx(_exact_stroke(s, ab), rel=1e-2)
    assert r.periodic and r.status is Status.OK


def test_the_dva_attenuates_the_bpf_by_the_exact_52_percent(reference):
    r = ex.compute(reference, ex.absorber_of(ex.DVA, reference))
    A = linear_amplitudes(reference, "linear")
    A0 = linear_amplitudes(reference, "none")
    exact = 100 * (1 - A[reference.system.bpf_index] / A0[reference.system.bpf_index])
    assert exact == pytest.approx(52.0, abs=0.05)
    assert r.bpf_attenuation == pytest.approx(exact, abs=0.05)


def test_a_linear_absorber_attenuates_the_same_whatever_the_force(reference):
    ab = ex.absorber_of(ex.DVA, reference)
    one = ex.compute(reference, ab, ex.Settings())
    more = ex.compute(reference, ab, ex.Settings(F_bpf=3000.0, force_scale=0.5))
    k = reference.system.bpf_index
    assert more.amplitudes[k] == pytest.approx(one.amplitudes[k] * 1.5, rel=1e-3)
    np.testing.assert_allclose(more.attenuation, one.attenuation, atol=0.05)


def test_the_table1_ndva_depends_on_the_force_level(reference):
    ab = ex.absorber_of(ex.TABLE1_NDVA, reference)
    assert (ab.a1, ab.a3, ab.a5) == (2.21e5, -8.1e9, 2.45e14)
    r = ex.compute(reference, ab)
    # The README's 18.2 % at F_BPF = 1 kN, and the NDVA is not linear: a tenth of the
    # force moves its BPF attenuation by more than 10 points.
    assert r.bpf_attenuation == pytest.approx(18.2, abs=0.1)
    low = ex.compute(reference, ab, ex.Settings(force_scale=0.1))
    assert abs(low.bpf_attenuation - r.bpf_attenuation) > 10


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"rotor_speed_factor": 0.0}, r"rotor_speed_factor: expected a positive finite number, "
                                  r"got 0.0"),
    ({"force_scale": "big"}, r"force_scale: expected a positive finite number, got 'big'"),
    ({"F_bpf": -5.0}, r"F_bpf: expected a number in \[0, inf\) or None .*got -5.0"),
    ({"zeta1": 1.5}, r"zeta1: expected a number in \[0, 1\) or None .*got 1.5"),
])
def test_bad_settings_name_the_field_the_value_and_the_expectation(kwargs, message):
    with pytest.raises(ValueError, match=message):
        ex.Settings(**kwargs)


def test_a_reading_without_8rev_refuses_an_8rev_force(reference):
    s = reference.with_values(f=reference.system.f[:7], F0=reference.system.F0[:7])
    with pytest.raises(ValueError, match=r"F_8rev: the reading .* has no excitation at 8/rev"):
        ex.configure(s, ex.Settings(F_8rev=100.0))
    assert ex.configure(s, ex.Settings(F_bpf=10.0)).system.F0[s.system.bpf_index] == 10.0


def test_a_response_that_is_not_periodic_is_reported_as_such(reference):
    # Above about 4x the reference forces the Table 1 NDVA stops responding periodically
    # (notebook 06); at 6x its steady-state windows never agree.
    r = ex.compute(reference, ex.absorber_of(ex.TABLE1_NDVA, reference),
                   ex.Settings(force_scale=6.0))
    assert not r.periodic
    assert r.status is Status.NOT_CONVERGED
    assert "NOT periodic (not converged)" in ex.format_result(r)



def test_the_reading_gives_its_own_forces_and_damping(reference):
    # The reference: 4 blades, harmonics 1..8/rev, 1 kN at the BPF and 250 N at 8/rev.
    assert ex.twice_bpf_index(reference) == 7
    assert ex.reading_values(reference) == {"F_bpf": 1000.0, "F_8rev": 250.0,
                                            "zeta1": reference.system.zeta1}
    short = reference.with_values(f=reference.system.f[:7], F0=reference.system.F0[:7])
    assert ex.twice_bpf_index(short) is None
    assert ex.reading_values(short)["F_8rev"] == 0.0
    # Settings of the reading's own values change nothing.
    same = ex.configure(reference, ex.Settings(**ex.reading_values(reference)))
    np.testing.assert_array_equal(same.system.F0, reference.system.F0)
    np.testing.assert_array_equal(same.system.f, reference.system.f)


def test_a_result_says_whether_it_is_periodic_by_its_status(reference):
    r = ex.compute(reference, ex.absorber_of(ex.DVA, reference))
    assert isinstance(r.status, Status) and r.periodic and r.verdict == "periodic"
    with pytest.raises(TypeError):
        ex.ExplorerResult(r.scenario, r.label)        # keywords only
