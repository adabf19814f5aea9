"""Spectra: the FFT helpers on known signals, and the two measurements against the truth."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ndva_study import (
    Absorber,
    absorber_for,
    attenuation,
    attenuation_ratio,
    harmonic_amplitudes,
    linear_amplitudes,
    record_amplitudes,
    steady_state,
    steady_state_amplitudes,
)
from ndva_study.design import read_rejected_designs
from ndva_study.spectrum import (
    acceleration_g,
    amplitude_spectrum,
    record_amplitudes_batch,
    subharmonic_amplitudes,
)

# -- FFT helpers on signals with known spectra --------------------------------------


def test_harmonic_amplitudes_recover_a_known_multisine_exactly():
    rng = np.random.default_rng(5)
    f0, N, periods = 4.3, 512, 3
    dt = 1.0 / (f0 * N)
    t = np.arange(periods * N) * dt
    f = f0 * np.arange(1, 12)
    A = rng.uniform(1e-6, 1e-3, f.size)
    phase = rng.uniform(-math.pi, math.pi, f.size)
    x = 0.7e-3 + sum(a * np.cos(2 * math.pi * fi * t + p) for a, fi, p in zip(A, f, phase,
                                                                             strict=True))
    np.testing.assert_allclose(harmonic_amplitudes(x, dt, f), A, rtol=1e-9, atol=1e-15)
    # A subset and an order of our choosing.
    np.testing.assert_allclose(harmonic_amplitudes(x, dt, f[[7, 3]]), A[[7, 3]], rtol=1e-9)


def test_harmonic_amplitudes_refuse_a_record_of_partial_periods():
    f0, N = 4.3, 512
    dt = 1.0 / (f0 * N)
    x = np.cos(2 * math.pi * f0 * np.arange(3 * N + 100) * dt)
    with pytest.raises(ValueError, match="whole number of periods"):
        harmonic_amplitudes(x, dt, [f0])


def test_harmonic_amplitudes_refuse_a_frequency_above_nyquist():
    dt = 1e-3
    x = np.zeros(1000)
    with pytest.raises(ValueError, match="Nyquist"):
        harmonic_amplitudes(x, dt, [500.0])


@pytest.mark.parametrize("window", ["boxcar", "hann"])
def test_amplitude_spectrum_reads_a_sine_on_a_bin(window):
    n, dt, k = 4096, 1e-3, 200
    f = k / (n * dt)
    t = np.arange(n) * dt
    A = 2.5e-4
    freq, amp = amplitude_spectrum(A * np.sin(2 * math.pi * f * t + 0.3) + 1e-4, dt, window)
    assert freq[k] == pytest.approx(f, rel=1e-12)
    assert amp[k] == pytest.approx(A, rel=1e-10)
    assert amp[0] == pytest.approx(1e-4, rel=1e-10)
    if window == "hann":
        # The periodic Hann window spreads an on-bin sine over three bins: A/2 either side.
        np.testing.assert_allclose(amp[[k - 1, k + 1]], A / 2, rtol=1e-10)
        assert amp[k + 2] < 1e-12 * A
    else:
        assert np.max(np.delete(amp, [0, k])) < 1e-12 * A


def test_amplitude_spectrum_reads_dc_and_nyquist_without_doubling():
    n, dt = 1024, 1e-3
    x = 3e-4 + 2e-4 * np.cos(math.pi * np.arange(n))  # DC plus a cosine at Nyquist
    freq, amp = amplitude_spectrum(x, dt)
    assert freq[-1] == pytest.approx(0.5 / dt)
    assert amp[0] == pytest.approx(3e-4, rel=1e-12)
    assert amp[-1] == pytest.approx(2e-4, rel=1e-12)


def test_amplitude_spectrum_hann_tames_leakage_off_a_bin():
    n, dt = 4096, 1e-3
    t = np.arange(n) * dt
    x = np.cos(2 * math.pi * (200.5 / (n * dt)) * t)
    far = slice(260, 1000)
    assert np.max(amplitude_spectrum(x, dt, "hann")[1][far]) < 1e-3 * np.max(
        amplitude_spectrum(x, dt, "boxcar")[1][far])


# -- the two measurements -------------------------------------------------------------


def test_record_with_the_transient_skipped_converges_to_the_exact_steady_state(reference):
    s = reference
    T = 1.0 / s.system.f_rot
    t0 = 120 * T  # 28 s: 15 time constants of the slowest linear mode
    A = record_amplitudes(s, "linear", t_start=t0, t_end=t0 + 16 * T)
    np.testing.assert_allclose(A, linear_amplitudes(s, "linear"), rtol=5e-3)


def test_record_with_the_transient_skipped_converges_to_the_ndva_steady_state(reference):
    # Fast RK4 record, transient skipped, against the steady state on scipy's DOP853.
    s = reference
    T = 1.0 / s.system.f_rot
    t0 = 200 * T
    A = record_amplitudes(s, "nonlinear", t_start=t0, t_end=t0 + 16 * T)
    ref = steady_state(s, "nonlinear", method="reference", solver="DOP853", rtol=1e-10,
                       atol=1e-14)
    assert ref.converged
    np.testing.assert_allclose(A, ref.amplitudes, rtol=2e-4)


@pytest.mark.parametrize("configuration", ["none", "linear", "nonlinear"])
def test_the_papers_whole_record_measurement_is_not_the_steady_state(reference,
                                                                      configuration):
    # From rest over t_end = 10 s the start-up transient is still in the record.
    A = record_amplitudes(reference, configuration)
    steady = steady_state_amplitudes(reference, configuration)
    assert np.max(np.abs(A / steady - 1.0)) > 0.02


def test_record_batch_equals_record_one_at_a_time(reference):
    P = np.array([absorber_for(reference, c).kernel_row for c in ("nonlinear", "linear")])
    A, status = record_amplitudes_batch(reference, P, t_end=4.0, window="hann")
    assert np.all(status == 0)
    np.testing.assert_allclose(A[0], record_amplitudes(reference, "nonlinear", t_end=4.0,
                                                       window="hann"), rtol=1e-12)
    np.testing.assert_allclose(A[1], record_amplitudes(reference, "linear", t_end=4.0,
                                                       window="hann"), rtol=1e-12)


# -- attenuation -------------------------------------------------------------------------


def test_attenuation_ratio_definition():
    np.testing.assert_allclose(attenuation_ratio([1.0, 0.5, 2.0], [1.0, 1.0, 1.0]),
                               [0.0, 50.0, -100.0])


@pytest.mark.parametrize("variant", ["reference", "detuned"])
def test_attenuation_of_the_dva_matches_the_frf(reference, variant):
    s = reference if variant == "reference" else reference.with_values(k2=0.9 * reference.dva.a1)
    exact = 100.0 * (1.0 - linear_amplitudes(s, "linear") / linear_amplitudes(s, "none"))
    np.testing.assert_allclose(attenuation(s, "linear"), exact, rtol=0, atol=0.05)
    # The tuned DVA attenuates most at the BPF; detuning costs attenuation there.
    tuned = 100.0 * (1.0 - linear_amplitudes(reference, "linear")
                     / linear_amplitudes(reference, "none"))
    assert tuned[reference.system.bpf_index] > 30.0
    if variant == "detuned":
        assert exact[s.system.bpf_index] < tuned[reference.system.bpf_index] - 10.0


def test_attenuation_by_record_uses_the_record(reference):
    s = reference
    rec = attenuation(s, "linear", measurement="record")
    expected = attenuation_ratio(record_amplitudes(s, "linear"), record_amplitudes(s, "none"))
    np.testing.assert_allclose(rec, expected, rtol=1e-12)
    with pytest.raises(ValueError, match="measurement"):
        attenuation(s, "linear", measurement="peak")


def test_record_window_outside_the_record_is_named(reference):
    from ndva_study import record_amplitudes

    with pytest.raises(ValueError, match="t_start: expected 0 <= t_start < t_end"):
        record_amplitudes(reference, "linear", t_end=1.0, t_start=5.0)


# -- "steady" means T-periodic: subharmonic responses are reported, not measured ----------


def test_subharmonic_lines_vanish_for_a_periodic_response_and_not_for_a_flip(reference):
    periodic = subharmonic_amplitudes(reference, "nonlinear", periods=16)
    assert list(periodic.per_rev[:3]) == [0.5, 1.5, 2.5]
    A = steady_state_amplitudes(reference, "nonlinear")
    assert periodic.x1.max() < 1e-6 * A.max()          # exactly zero in the limit
    X = read_rejected_designs()["ga_reference_seed0"]["X"]
    flip = subharmonic_amplitudes(reference, Absorber.from_design_row(X, reference.ndva.zeta2))
    assert flip.x1.max() > 1e-6 and flip.stroke.max() > 1e-5   # micrometres between lines
    with pytest.raises(ValueError, match="periods"):
        subharmonic_amplitudes(reference, "linear", order=2, periods=15)


# -- accelerations in g ------------------------------------------------------------------


def test_acceleration_in_g_is_omega_squared_x_over_standard_gravity():
    g0 = 9.80665
    assert acceleration_g(1.0, g0 / (2 * math.pi) ** 2) == pytest.approx(1.0, rel=1e-15)
    assert acceleration_g(10.0, 1e-3) == pytest.approx((20 * math.pi) ** 2 * 1e-3 / g0)
    assert acceleration_g(2.0, 1.0) == pytest.approx(4.0 * acceleration_g(1.0, 1.0))  # f in Hz
    f = np.array([[4.3], [17.2], [34.4]])
    x = np.array([1e-6, 1e-5, 1e-4, 1e-3])
    a = acceleration_g(f, x)
    assert a.shape == (3, 4)
    np.testing.assert_allclose(a, (2 * np.pi * f) ** 2 * x / g0, rtol=1e-15)
    np.testing.assert_array_equal(acceleration_g([17.2, 34.4], 0.0), [0.0, 0.0])
