"""The system: the primary and its excitation, with the rotor frequency stored."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from ndva_study import ScenarioError, System
from ndva_study.system import positive_factor, rotor_frequency

F_ROT = 4.3


def make(**changes) -> System:
    values = dict(m1=344.0, k1=1.6e7, zeta1=0.005, f_rot=F_ROT,
                  f=[4.3, 8.6, 12.9, 17.2], F0=[100.0, 100.0, 100.0, 1000.0], n_blades=4)
    values.update(changes)
    return System(**values)


def test_derived_values_follow_eq2_and_eq10():
    s = make()
    assert s.c1 == 2.0 * 0.005 * math.sqrt(1.6e7 * 344.0)
    assert s.omega_n == math.sqrt(1.6e7 / 344.0)
    assert s.Omega == 2.0 * math.pi * F_ROT and s.BPF == 4 * F_ROT
    np.testing.assert_array_equal(s.harmonics, [1, 2, 3, 4])
    assert s.bpf_index == 3


def test_frequencies_are_kept_as_listed_not_rebuilt_from_the_rotor_frequency():
    # 3 x 4.3 is not 12.9 in binary: the listed value is the one the results rest on.
    s = make()
    assert 3 * F_ROT != 12.9 and s.f[2] == 12.9


def test_rotor_speed_scales_the_rotor_frequency_and_every_harmonic_alike():
    s = make().with_rotor_speed(1.05)
    assert s.f_rot == F_ROT * 1.05
    np.testing.assert_array_equal(s.f, np.array([4.3, 8.6, 12.9, 17.2]) * 1.05)
    np.testing.assert_array_equal(s.harmonics, [1, 2, 3, 4])
    np.testing.assert_array_equal(make().with_force_scale(0.5).F0, [50.0, 50.0, 50.0, 500.0])


@pytest.mark.parametrize("changes, words", [
    ({"f_rot": 4.0}, r"^f: expected whole multiples of the rotor frequency f_rot = 4 Hz"),
    ({"f_rot": 8.6}, r"^f: expected whole multiples"),
    ({"f_rot": 0.0}, r"^f_rot: expected a positive value \(Hz\), got 0.0"),
    ({"f_rot": math.nan}, r"^f_rot: expected a finite number"),
    ({"m1": -1.0}, r"^m1: expected a positive value \(kg\)"),
    ({"zeta1": -0.1}, r"^zeta1: expected a non-negative value"),
    ({"n_blades": 5}, r"^n_blades: 5 puts the BPF at 5 x f_rot = 21.5 Hz"),
    ({"n_blades": 2.0}, r"^n_blades: expected a positive whole number"),
    ({"F0": [0.0, 0.0, 0.0, 0.0]}, r"^F0: expected at least one positive amplitude"),
    ({"F0": [1.0, 2.0]}, r"^f and F0 must have equal lengths"),
    ({"f": [4.3, 4.3, 12.9, 17.2]}, r"^f: harmonic 1 \(f_rot = 4.3 Hz\) appears 2 times"),
])
def test_bad_values_name_their_field(changes, words):
    with pytest.raises(ScenarioError, match=words):
        make(**changes)


def test_a_system_is_frozen_and_compares_by_value():
    s = make()
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.f_rot = 5.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        s.F0[0] = 1.0
    assert s == make() and s != make(zeta1=0.01) and s != make().with_rotor_speed(1.0 + 1e-15)


def test_rotor_frequency_is_the_common_divisor_of_the_harmonics():
    assert rotor_frequency([4.3, 8.6, 12.9]) == 4.3
    assert rotor_frequency([12.9, 17.2]) == 4.3
    assert rotor_frequency([8.6, 17.2, 25.8]) == 8.6
    with pytest.raises(ScenarioError, match=r"^f: expected whole multiples of one rotor"):
        rotor_frequency([1.0, math.pi])
    with pytest.raises(ScenarioError, match=r"^f: expected positive frequencies"):
        rotor_frequency([-4.3, 8.6])


@pytest.mark.parametrize("value", [0, -1.0, math.inf, "x", None])
def test_scale_factors_are_positive_finite_numbers(value):
    with pytest.raises(ScenarioError, match=r"^speed: expected a positive finite scale factor"):
        positive_factor("speed", value)
    assert positive_factor("speed", "1.5") == 1.5
