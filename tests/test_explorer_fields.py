"""The explorer's typed fields: each checks its own value, and clamps nothing."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ndva_study import explorer as ex
from ndva_study.design import DESIGN_VARIABLES


@pytest.mark.parametrize(("key", "text", "value", "message"), [
    ("zeta1", "0.02", 0.02, ""),
    ("zeta1", " 0 ", 0.0, ""),
    ("zeta1", "-0.1", None, "-0.1 is out of range; expected 0 ≤ ζ1 < 1"),
    ("zeta1", "5", None, "5 is out of range; expected 0 ≤ ζ1 < 1"),
    ("zeta1", "1", None, "1 is out of range; expected 0 ≤ ζ1 < 1"),
    ("F_bpf", "1e9", None, "1e9 is out of range; expected 0 ≤ F0 ≤ 1e7 N"),
    ("F_bpf", "1e7", 1e7, ""),
    ("F_bpf", "abc", None, "'abc' is not a number; expected 0 ≤ F0 ≤ 1e7 N"),
    ("F_bpf", "nan", None, "'nan' is not a finite number; expected 0 ≤ F0 ≤ 1e7 N"),
    ("F_bpf", "inf", None, "'inf' is not a finite number; expected 0 ≤ F0 ≤ 1e7 N"),
    ("F_bpf", "-inf", None, "'-inf' is not a finite number"),
    ("F_bpf", "", None, "empty; expected 0 ≤ F0 ≤ 1e7 N"),
    ("m2", "0", None, "0 is out of range; expected m2 > 0 kg"),
    ("m2", "−3", None, "-3 is out of range; expected m2 > 0 kg"),   # a Unicode minus
    ("a1", "-2.21e5", None, "-2.21e5 is out of range; expected a1 > 0 N/m"),
    ("a3", "-8.1e9", -8.1e9, ""),
    ("a5", "1e400", None, "'1e400' is not a finite number; expected any finite a5"),
])
def test_each_field_checks_its_own_value_and_clamps_nothing(key, text, value, message):
    check = ex.check_field(ex.FIELDS[key], text)
    assert check.value == value and check.ok is (value is not None)
    assert check.message.startswith(message) and bool(check.message) is (value is None)


def test_the_fields_cover_what_settings_accept():
    # The same intervals as Settings and Absorber: what a field allows, they accept.
    for key, text in (("zeta1", "0.999"), ("F_bpf", "0"), ("F_8rev", "1e7")):
        v = ex.check_field(ex.FIELDS[key], text).value
        ex.Settings(**{key: v})
    assert not ex.FIELDS["zeta1"].allows(1.0) and ex.FIELDS["zeta1"].allows(0.0)


@pytest.mark.parametrize(("value", "text"), [
    (-39097954471.987686, "-3.91e10"), (0.005, "0.005"), (1000.0, "1000"), (18.922, "18.92"),
    (2.45e14, "2.45e14"), (0.0, "0"), (1.5e-7, "1.5e-7"), (123456.0, "1.235e5"),
])
def test_values_are_shown_to_4_significant_figures(value, text):
    assert ex.format_number(value) == text
    assert float(text) == pytest.approx(value, rel=5e-4)


def test_the_spring_fault_names_the_coefficient_of_eq_8():
    a1 = 2.21e5
    assert ex.spring_faults(a1, -8.1e9, 2.45e14) == {}       # Table 1: 9 a3² < 20 a1 a5
    assert ex.spring_faults(a1, 0.0, 0.0) == {}              # the DVA
    assert ex.spring_faults(a1, 1e9, 0.0) == {}              # hardening only
    bad = ex.spring_faults(a1, -8.1e9, -1e20)
    assert list(bad) == ["a5"] and "a5 = -1e20 < 0" in bad["a5"] and "Eq. (8)" in bad["a5"]
    bad = ex.spring_faults(a1, -1e12, 2.45e14)
    assert list(bad) == ["a3"] and "9 a3² ≥ 20 a1 a5" in bad["a3"]
    # The bound it gives is where k_eff's minimum, a1 - 9 a3²/(20 a5), reaches zero.
    bound = -np.sqrt(20 * a1 * 2.45e14 / 9)
    assert f"a3 > {ex.format_number(bound)} N/m³" in bad["a3"]
    assert ex.spring_faults(a1, 0.999 * bound, 2.45e14) == {}
    assert list(ex.spring_faults(a1, 1.001 * bound, 2.45e14)) == ["a3"]
    assert "a5 > 0" in ex.spring_faults(a1, -1.0, 0.0)["a3"]



def test_one_table_gives_every_field_its_part_and_label():
    assert list(ex.FIELDS) == [*ex.READING_KEYS, *ex.ABSORBER_KEYS]
    assert ex.READING_KEYS == ("F_bpf", "F_8rev", "zeta1")
    # The typed-in absorber is a design row, in the GA's order.
    assert ex.ABSORBER_KEYS == DESIGN_VARIABLES
    # Every reading field is a setting of the reading, by the same name.
    assert set(ex.READING_KEYS) <= set(vars(ex.Settings()))
    assert [f.description(4) for f in ex.FIELDS.values()] == [
        "F0 at BPF (N)", "F0 at 8/rev (N)", "ζ1 (primary)", "m2 (kg)", "a1 (N/m)",
        "a3 (N/m³)", "a5 (N/m⁵)"]
    assert ex.FIELDS["F_8rev"].description(5) == "F0 at 10/rev (N)"
    assert all(f.unit in f.label or not f.unit for f in ex.FIELDS.values())


def test_a_field_of_no_known_part_is_refused():
    with pytest.raises(ValueError, match=r"x.part: expected one of 'reading', 'absorber', "
                                         r"got 'primary'"):
        ex.Field("x", "x", "", "x", "primary")


@pytest.mark.parametrize(("field", "words"), [
    (ex.Field("x", "x", "m", "x", "reading", 0.0, 1.0, low_open=True), "0 < x ≤ 1 m"),
    (ex.Field("x", "x", "", "x", "reading", high=2.0, high_open=True), "x < 2"),
    (ex.Field("x", "x", "N", "x", "reading", low=-1.0), "x ≥ -1 N"),
    (ex.Field("x", "x", "N", "x", "reading"), "any finite x"),
])
def test_an_interval_reads_as_it_is_allowed(field, words):
    assert field.interval == words
    lo, hi = field.low, field.high
    for v, inside in ((lo, not field.low_open), (hi, not field.high_open)):
        if math.isfinite(v):
            assert field.allows(v) is inside
