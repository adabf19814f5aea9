"""Scenario files and Scenario objects: every bad input is a ScenarioError naming the key."""

from __future__ import annotations

import copy
import dataclasses
import math
import tomllib
import warnings

import numpy as np
import pytest

from ndva_study import ScenarioError, ScenarioWarning, load_scenario, reference_scenario_path
from ndva_study.scenario import SCENARIO_KEYS, provenance_table


@pytest.fixture(scope="module")
def reference_doc() -> dict:
    return tomllib.loads(reference_scenario_path().read_text(encoding="utf-8"))


def edited(doc: dict, key: str, **fields) -> dict:
    """A deep copy of ``doc`` with ``doc[key]`` updated (a field set to None is removed)."""
    out = copy.deepcopy(doc)
    rec = out.setdefault(key, {})
    for k, v in fields.items():
        if v is None:
            rec.pop(k, None)
        else:
            rec[k] = v
    return out


def load_error(write_scenario, doc) -> str:
    with pytest.raises(ScenarioError) as info:
        load_scenario(write_scenario(doc))
    return str(info.value)


# -- the reference file ---------------------------------------------------------


def test_reference_file_round_trips_through_the_test_writer(reference, reference_doc,
                                                            write_scenario):
    assert load_scenario(write_scenario(reference_doc)) == reference


def test_reference_table1_ratios(reference):
    s = reference
    assert s.ndva.m2 / s.system.m1 == pytest.approx(0.055, rel=1e-4)
    assert s.dva.omega / s.system.omega_n == pytest.approx(0.5, rel=1e-4)
    assert s.system.zeta1 == 0.005 and s.ndva.zeta2 == 0.005
    assert (s.ndva.a1, s.ndva.a3, s.ndva.a5) == (2.21e5, -8.1e9, 2.45e14)


def test_reference_derived_values_agree_with_their_formulas(reference):
    s = reference
    w_bpf = 2.0 * math.pi * s.system.BPF
    bpf = s.system.BPF
    assert bpf == pytest.approx(17.2, rel=1e-12)
    assert s.system.f_rot == pytest.approx(4.3, rel=1e-12)
    np.testing.assert_allclose(s.system.f, 4.3 * np.arange(1, 12), rtol=1e-12)
    assert s.system.f[s.system.bpf_index] == pytest.approx(s.system.BPF, rel=1e-12)
    assert s.ndva.m2 == pytest.approx(s.ndva.a1 / w_bpf**2, rel=1e-4)
    assert s.dva.a1 == pytest.approx(s.ndva.m2 * w_bpf**2, rel=1e-4)
    assert s.system.m1 == pytest.approx(s.ndva.m2 / 0.055, rel=1e-4)
    assert s.system.k1 == pytest.approx(s.system.m1 * (2.0 * w_bpf) ** 2, rel=1e-4)
    assert s.ndva.omega == pytest.approx(w_bpf, rel=1e-4)
    # t_end is a whole number of rotor periods, so the record's bins fall on every f_i.
    periods = s.settings.t_end * s.system.f_rot
    assert periods == pytest.approx(round(periods), abs=1e-9)


def test_reference_k_eff_stays_positive_with_its_closed_form(reference):
    s = reference
    x = np.linspace(0.0, 0.02, 200001)
    k = s.ndva.a1 + 3 * s.ndva.a3 * x**2 + 5 * s.ndva.a5 * x**4
    assert 9 * s.ndva.a3**2 < 20 * s.ndva.a1 * s.ndva.a5
    assert s.ndva.k_eff_min == pytest.approx(k.min(), rel=1e-6)
    assert s.ndva.k_eff_min > 0


def test_reference_every_key_has_its_provenance(reference):
    rows = provenance_table(reference)
    assert {r["key"] for r in rows} >= {"m1", "k1", "zeta1", "m2", "k2", "zeta2", "a1", "a3",
                                         "a5", "f", "F0", "n_blades", "t_end"}
    for r in rows:
        assert r["provenance"] in ("paper", "derived", "assumed")
        assert r["note"].strip(), r["key"]


# -- errors from a file ---------------------------------------------------------


def test_invalid_toml_names_the_file(write_scenario):
    path = write_scenario("[m1]\nvalue = = 3\n")
    with pytest.raises(ScenarioError, match="not valid TOML") as info:
        load_scenario(path)
    assert path.name in str(info.value)


def test_missing_file_is_a_scenario_error(tmp_path):
    with pytest.raises(ScenarioError, match="cannot read"):
        load_scenario(tmp_path / "absent.toml")


@pytest.mark.parametrize("key", ["m1", "k1", "zeta1", "m2", "k2", "zeta2", "a1", "a3", "a5",
                                 "f", "F0"])
def test_missing_key(reference_doc, write_scenario, key):
    doc = copy.deepcopy(reference_doc)
    del doc[key]
    msg = load_error(write_scenario, doc)
    assert "missing" in msg and repr(key) in msg


def test_unknown_key(reference_doc, write_scenario):
    doc = edited(reference_doc, "m3", value=1.0, unit="kg", provenance="assumed", reason="x")
    msg = load_error(write_scenario, doc)
    assert "unknown key" in msg and "'m3'" in msg


def test_unknown_record_field(reference_doc, write_scenario):
    msg = load_error(write_scenario, edited(reference_doc, "m1", units="kg"))
    assert msg.startswith("m1:") and "'units'" in msg


def test_entry_that_is_not_a_table(reference_doc, write_scenario):
    doc = copy.deepcopy(reference_doc)
    doc["m1"] = 344.0
    msg = load_error(write_scenario, doc)
    assert msg.startswith("m1:") and "344.0" in msg


@pytest.mark.parametrize("key, value", [("m1", 0.0), ("m1", -344.0), ("k1", -1.0),
                                        ("m2", 0.0), ("k2", -2.21e5), ("a1", 0.0)])
def test_non_positive_mass_or_stiffness(reference_doc, write_scenario, key, value):
    msg = load_error(write_scenario, edited(reference_doc, key, value=value))
    assert msg.startswith(f"{key}:") and "positive" in msg and repr(value) in msg


@pytest.mark.parametrize("key", ["zeta1", "zeta2"])
def test_negative_damping(reference_doc, write_scenario, key):
    msg = load_error(write_scenario, edited(reference_doc, key, value=-0.01))
    assert msg.startswith(f"{key}:") and "-0.01" in msg and "non-negative" in msg


def test_zero_damping_is_allowed(reference_doc, write_scenario):
    s = load_scenario(write_scenario(edited(reference_doc, "zeta2", value=0.0)))
    assert s.ndva.zeta2 == 0.0 and s.dva.c2 == 0.0


def test_f_and_F0_of_different_lengths(reference_doc, write_scenario):
    doc = edited(reference_doc, "F0", value=[100.0] * 10)
    msg = load_error(write_scenario, doc)
    assert "f" in msg and "F0" in msg and "11" in msg and "10" in msg


@pytest.mark.parametrize("key, value", [("m1", math.nan), ("k1", math.inf),
                                        ("a3", -math.inf), ("t_end", math.nan)])
def test_non_finite_scalar(reference_doc, write_scenario, key, value):
    msg = load_error(write_scenario, edited(reference_doc, key, value=value))
    assert msg.startswith(f"{key}:") and "finite" in msg and repr(value) in msg


@pytest.mark.parametrize("key", ["f", "F0"])
def test_non_finite_array(reference_doc, write_scenario, key):
    values = list(reference_doc[key]["value"])
    values[2] = math.inf
    msg = load_error(write_scenario, edited(reference_doc, key, value=values))
    assert msg.startswith(f"{key}:") and "finite" in msg and "inf" in msg


def test_value_that_is_not_a_number(reference_doc, write_scenario):
    msg = load_error(write_scenario, edited(reference_doc, "m1", value="heavy"))
    assert msg.startswith("m1:") and "'heavy'" in msg and "number" in msg


def test_k_eff_turning_non_positive(reference_doc, write_scenario, reference):
    # 9 a3² >= 20 a1 a5: the tangent stiffness of Eq. (8) reaches zero at some stroke.
    a3 = -1.001 * math.sqrt(20.0 * reference.ndva.a1 * reference.ndva.a5 / 9.0)
    msg = load_error(write_scenario, edited(reference_doc, "a3", value=a3))
    assert "a3" in msg and "k_eff" in msg and repr(a3) in msg


def test_softening_without_quintic_term(reference_doc, write_scenario):
    msg = load_error(write_scenario, edited(reference_doc, "a5", value=0.0))
    assert "a3" in msg and "k_eff" in msg and "a5=0.0" in msg


def test_negative_quintic_term(reference_doc, write_scenario):
    msg = load_error(write_scenario, edited(reference_doc, "a5", value=-1.0))
    assert msg.startswith("a5:") and "-1.0" in msg


@pytest.mark.parametrize("provenance", ["guessed", "", None])
def test_wrong_provenance(reference_doc, write_scenario, provenance):
    doc = edited(reference_doc, "m1", provenance=provenance)
    msg = load_error(write_scenario, doc)
    assert msg.startswith("m1:") and "provenance" in msg and repr(provenance) in msg


@pytest.mark.parametrize("key, provenance, needed", [("F0", "assumed", "reason"),
                                                     ("m1", "derived", "formula"),
                                                     ("a1", "paper", "source")])
def test_provenance_without_its_note(reference_doc, write_scenario, key, provenance, needed):
    for empty in (None, "  "):
        doc = edited(reference_doc, key, provenance=provenance, **{needed: empty})
        msg = load_error(write_scenario, doc)
        assert msg.startswith(f"{key}:") and repr(needed) in msg and repr(provenance) in msg


@pytest.mark.parametrize("key, unit", [("m1", "g"), ("k1", "N/mm"), ("f", "rad/s"),
                                       ("a3", None)])
def test_wrong_unit(reference_doc, write_scenario, key, unit):
    msg = load_error(write_scenario, edited(reference_doc, key, unit=unit))
    assert msg.startswith(f"{key}:") and "unit" in msg and repr(unit) in msg


def test_frequencies_that_are_not_harmonics(reference_doc, write_scenario):
    f = list(reference_doc["f"]["value"])
    f[1] = 4.3 * math.sqrt(2.0)
    msg = load_error(write_scenario, edited(reference_doc, "f", value=f))
    assert msg.startswith("f:") and "multiples" in msg


def test_whole_number_field_given_as_fraction(reference_doc, write_scenario):
    msg = load_error(write_scenario, edited(reference_doc, "window_periods", value=2.5))
    assert msg.startswith("window_periods:") and "2.5" in msg


# -- the same checks on a Scenario built in code ---------------------------------


@pytest.mark.parametrize("key, value, words", [
    ("m1", -1.0, ("positive",)),
    ("k2", 0.0, ("positive",)),
    ("zeta1", -0.005, ("non-negative",)),
    ("m2", math.nan, ("finite",)),
    ("a1", math.inf, ("finite",)),
    ("m1", "344", ("number",)),
    ("steps_per_period", 64, ("at least",)),
    ("max_windows", 0, ("positive whole",)),
    ("steady_rtol", 0.0, ("positive",)),
])
def test_replace_runs_the_same_checks(reference, key, value, words):
    with pytest.raises(ScenarioError) as info:
        reference.with_values(**{key: value})
    msg = str(info.value)
    assert msg.startswith(f"{key}:") and repr(value) in msg
    for w in words:
        assert w in msg


def test_replace_f_and_F0_lengths(reference):
    with pytest.raises(ScenarioError, match="f and F0") as info:
        reference.with_values(F0=reference.system.F0[:-1])
    assert "11" in str(info.value) and "10" in str(info.value)


def test_replace_non_finite_force(reference):
    F0 = reference.system.F0.copy()
    F0[0] = math.nan
    with pytest.raises(ScenarioError, match=r"^F0:.*finite.*nan"):
        reference.with_values(F0=F0)


def test_replace_k_eff_non_positive(reference):
    a3 = -1.01 * math.sqrt(20.0 * reference.ndva.a1 * reference.ndva.a5 / 9.0)
    with pytest.raises(ScenarioError, match="k_eff") as info:
        reference.with_values(a3=a3)
    assert "a3" in str(info.value)
    # ... while just inside the bound is accepted, with k_eff_min from its closed form.
    a3_ok = -0.99 * math.sqrt(20.0 * reference.ndva.a1 * reference.ndva.a5 / 9.0)
    s = reference.with_values(a3=a3_ok)
    assert s.ndva.k_eff_min == pytest.approx(reference.ndva.a1 * (1 - 0.99**2), rel=1e-9)


def test_no_harmonic_at_the_bpf_is_refused_at_construction(reference):
    # Not later, when the BPF is first looked up.
    with pytest.raises(ScenarioError, match=r"^n_blades: 13 .*55\.9 Hz.*not in f") as info:
        reference.with_values(n_blades=13)
    assert "harmonic orders [1, 2, 3" in str(info.value)


def test_no_harmonic_at_the_bpf_is_refused_in_a_file(reference_doc, write_scenario):
    msg = load_error(write_scenario, edited(reference_doc, "n_blades", value=12))
    assert msg.startswith("n_blades: 12 ") and "51.6 Hz" in msg and "not in f" in msg


def test_scenario_is_immutable(reference):
    with pytest.raises(dataclasses.FrozenInstanceError):
        reference.system.m1 = 1.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        reference.system.f[0] = 1.0


def test_derived_properties_follow_replace(reference):
    s = reference.with_values(m1=2.0 * reference.system.m1, zeta1=0.01, k2=0.81 * reference.dva.a1)
    assert s.mu == pytest.approx(reference.mu / 2.0, rel=1e-12)
    assert s.system.omega_n == pytest.approx(reference.system.omega_n / math.sqrt(2.0), rel=1e-12)
    assert s.system.c1 == pytest.approx(2 * 0.01 * math.sqrt(s.system.k1 * s.system.m1), rel=1e-12)
    assert s.dva.omega == pytest.approx(0.9 * reference.dva.omega, rel=1e-12)
    assert s.dva.c2 == pytest.approx(2 * s.ndva.zeta2 * math.sqrt(s.dva.a1 * s.ndva.m2), rel=1e-12)
    assert s != reference


def test_rotor_speed_and_force_scale(reference):
    s = reference.with_rotor_speed(1.1)
    assert s.system.f_rot == pytest.approx(1.1 * 4.3, rel=1e-12)
    assert s.system.Omega == pytest.approx(2 * math.pi * 1.1 * 4.3, rel=1e-12)
    bpf = s.system.BPF
    assert bpf == pytest.approx(4 * 1.1 * 4.3, rel=1e-12)
    assert s.system.bpf_index == 3
    np.testing.assert_array_equal(s.system.harmonics, np.arange(1, 12))
    assert s.dt == pytest.approx(1.0 / (1.1 * 4.3 * s.settings.steps_per_period), rel=1e-12)
    # The absorbers are hardware: the DVA is now detuned from the BPF.
    assert s.dva.a1 == reference.dva.a1 and s.dva.omega < 2 * math.pi * s.system.BPF
    g = reference.with_force_scale(0.5)
    np.testing.assert_allclose(g.system.F0, 0.5 * reference.system.F0, rtol=0)


def test_fundamental_of_a_sparse_harmonic_set(reference):
    s = reference.with_values(f=[8.6, 17.2, 25.8], F0=[1.0, 2.0, 3.0], n_blades=2)
    assert s.system.f_rot == pytest.approx(8.6, rel=1e-12)
    np.testing.assert_array_equal(s.system.harmonics, [1, 2, 3])
    s = reference.with_values(f=[12.9, 17.2], F0=[1.0, 2.0])
    assert s.system.f_rot == pytest.approx(4.3, rel=1e-12)
    np.testing.assert_array_equal(s.system.harmonics, [3, 4])
    assert s.system.bpf_index == 1


@pytest.mark.parametrize("factor", [0.0, -1.0, float("nan"), "fast"])
def test_scale_factors_must_be_positive_numbers(reference, factor):
    with pytest.raises(ScenarioError, match="factor: expected a positive finite scale factor"):
        reference.with_force_scale(factor)
    with pytest.raises(ScenarioError, match="factor"):
        reference.with_rotor_speed(factor)


# -- nonsense that used to load: records, harmonics, forces, tolerances ------------------


def test_a_record_shorter_than_one_rotor_period_is_refused(reference, reference_doc,
                                                           write_scenario):
    # At 0.01 s the FFT bins are 100 Hz apart: every harmonic would read the DC bin.
    with pytest.raises(ScenarioError) as info:
        reference.with_values(t_end=0.01)
    msg = str(info.value)
    assert msg.startswith("t_end:") and "0.01 s" in msg and "at least one rotor period" in msg
    assert "0.232558 s" in msg and "every harmonic reads the DC bin" in msg
    msg = load_error(write_scenario, edited(reference_doc, "t_end", value=0.2))
    assert msg.startswith("t_end:") and "0.2 s" in msg and "0.859 periods" in msg
    # One period exactly is the shortest record accepted.
    assert reference.with_values(t_end=1.0 / reference.system.f_rot).settings.t_end > 0


def test_a_record_of_a_fractional_number_of_periods_warns_about_leakage(reference_doc,
                                                                        write_scenario):
    path = write_scenario(edited(reference_doc, "t_end", value=10.1))
    with pytest.warns(ScenarioWarning) as record:
        s = load_scenario(path)
    msg = str(record[0].message)
    assert msg.startswith("t_end: 10.1 s") and path.name in msg and "leaks" in msg
    assert "43.4297 rotor periods" in msg and "10 s (43 periods)" in msg  # as sampled
    assert s.settings.t_end == 10.1
    # A whole number of periods loads in silence.
    with warnings.catch_warnings():
        warnings.simplefilter("error", ScenarioWarning)
        load_scenario(write_scenario(reference_doc))


def test_every_shipped_scenario_loads():
    # Some shipped readings have records of a fractional number of periods: they load, with
    # the leakage warning (see the report of issue 16).
    paths = sorted(reference_scenario_path().parent.glob("*.toml"))
    assert len(paths) > 1
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ScenarioWarning)
        for path in paths:
            load_scenario(path)


def test_a_duplicate_harmonic_is_refused(reference, reference_doc, write_scenario):
    f = [*reference.system.f.tolist(), 17.2]
    F0 = [*reference.system.F0.tolist(), 10.0]
    with pytest.raises(ScenarioError) as info:
        reference.with_values(f=f, F0=F0)
    msg = str(info.value)
    assert msg.startswith("f: harmonic 4 ") and "2 times" in msg and "17.2" in msg
    assert "expected each harmonic once" in msg
    doc = edited(edited(reference_doc, "f", value=f), "F0", value=F0)
    assert load_error(write_scenario, doc).startswith("f: harmonic 4 ")


def test_forces_that_are_all_zero_are_refused(reference, reference_doc, write_scenario):
    with pytest.raises(ScenarioError, match=r"^F0: expected at least one positive amplitude"):
        reference.with_values(F0=np.zeros_like(reference.system.F0))
    msg = load_error(write_scenario, edited(reference_doc, "F0", value=[0.0] * 11))
    assert msg.startswith("F0:") and "[0.0, 0.0" in msg and "positive" in msg
    # One force is enough.
    F0 = np.where(reference.system.harmonics == reference.system.n_blades, 1000.0, 0.0)
    assert reference.with_values(F0=F0).system.F0.sum() == 1000.0


def test_a_negative_force_is_refused(reference, reference_doc, write_scenario):
    F0 = reference.system.F0.copy()
    F0[3] = -1000.0
    with pytest.raises(ScenarioError, match=r"^F0: expected non-negative amplitudes.*-1000\.0"):
        reference.with_values(F0=F0)
    msg = load_error(write_scenario, edited(reference_doc, "F0", value=F0.tolist()))
    assert msg.startswith("F0:") and "-1000.0" in msg


@pytest.mark.parametrize("key, value, words", [
    ("steady_rtol", 1.0, ("below 1", "converged")),
    ("steady_rtol", 5.0, ("below 1",)),
    ("periodic_tol", 1.0, ("below 1", "T-periodic")),
    ("periodic_tol", 2.0, ("below 1",)),
    ("sensitivity_limit", 1.0, ("above 1", "sensitive")),
    ("sensitivity_limit", 0.5, ("above 1",)),
    ("sensitivity_limit", math.inf, ("finite",)),
    ("start_perturbation", 1e-5, ("1e-15 m", "1e-06 m")),
    ("start_perturbation", 1e-3, ("1e-06 m",)),
    ("start_perturbation", 1e-17, ("1e-15 m",)),
])
def test_tolerances_beyond_any_meaning_are_refused(reference, reference_doc, write_scenario,
                                                   key, value, words):
    with pytest.raises(ScenarioError) as info:
        reference.with_values(**{key: value})
    for msg in (str(info.value),
                load_error(write_scenario, edited(reference_doc, key, value=value))):
        assert msg.startswith(f"{key}:") and repr(value) in msg
        for w in words:
            assert w in msg, msg


@pytest.mark.parametrize("key, value", [
    ("steady_rtol", 0.5), ("periodic_tol", 0.5), ("sensitivity_limit", 1.001),
    ("start_perturbation", 1e-6), ("start_perturbation", 1e-15),
])
def test_tolerances_at_the_edges_of_their_ranges_are_accepted(reference, key, value):
    assert reference.with_values(**{key: value}).value(key) == value


# -- one reading: a system, two absorbers of one mass, the settings ---------------


def test_a_reading_is_a_system_two_absorbers_and_settings(reference):
    s = reference
    assert s.dva.is_linear and s.dva.a1 == s.value("k2")
    assert (s.dva.m2, s.dva.zeta2) == (s.ndva.m2, s.ndva.zeta2)
    assert s.mu == s.dva.m2 / s.system.m1
    assert s.dt == 1.0 / (s.system.f_rot * s.settings.steps_per_period)
    assert set(s.values()) == set(SCENARIO_KEYS)


def test_the_flat_keys_round_trip(reference):
    s = reference.with_values(**reference.values())
    assert s == reference and s.system.f_rot == reference.system.f_rot
    k2 = reference.with_values(k2=2.0e5, a3=-1.0e9)
    assert k2.dva.a1 == 2.0e5 and k2.ndva.a1 == reference.ndva.a1 and k2.ndva.a3 == -1.0e9
    assert reference.with_values() is reference
    with pytest.raises(ScenarioError, match=r"^unknown key 'mass'"):
        reference.with_values(mass=1.0)
    with pytest.raises(KeyError, match="'mass' is not a scenario key"):
        reference.value("mass")


def test_the_rotor_frequency_is_stored_and_follows_the_rotor_speed(reference):
    s = reference.with_rotor_speed(0.93)
    assert s.system.f_rot == reference.system.f_rot * 0.93
    np.testing.assert_array_equal(s.system.f, reference.system.f * 0.93)
    # A new list of frequencies brings its own rotor frequency; other changes keep it.
    assert reference.with_values(f=reference.system.f * 2.0).system.f_rot == 8.6
    assert s.with_values(zeta1=0.01).system.f_rot == s.system.f_rot


def test_parts_that_do_not_fit_together_are_refused(reference):
    heavier = dataclasses.replace(reference.ndva, m2=2.0 * reference.ndva.m2)
    with pytest.raises(ScenarioError, match=r"^m2: the DVA has .* and the NDVA .*; expected "
                                            r"one value for both"):
        dataclasses.replace(reference, ndva=heavier)
    damped = dataclasses.replace(reference.ndva, zeta2=0.01)
    with pytest.raises(ScenarioError, match=r"^zeta2: the DVA has"):
        dataclasses.replace(reference, ndva=damped)
    with pytest.raises(ScenarioError, match=r"^dva: expected a linear spring"):
        dataclasses.replace(reference, dva=reference.ndva)
    with pytest.raises(ScenarioError, match=r"^settings: expected a SolverSettings"):
        dataclasses.replace(reference, settings={"t_end": 1.0})
