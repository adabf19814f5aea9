"""The live explorer: its computation against the exact FRF, and its widgets without a browser."""

from __future__ import annotations

import dataclasses
import shutil

import numpy as np
import pytest

from ndva_study import explorer as ex
from ndva_study.design import read_ga_result
from ndva_study.frf import linear_amplitudes, receptance
from ndva_study.model import Absorber
from ndva_study.scenario import ScenarioError


def _exact_stroke(scenario, ab: Absorber, n: int = 8192) -> float:
    """max |x2 - x1| of the exact linear steady state, from the phasors of every harmonic.

    Eq. (4) and (11): ``X2 - X1 = m2 ω² X1 / (k2 - m2 ω² + i c2 ω)``; the excitation is
    ``Σ F0_i cos(ω_i t)``, so the sum is sampled over one rotor period.
    """
    w = 2.0 * np.pi * scenario.f
    X1 = scenario.F0 * receptance(scenario, ab, w)
    c2 = 2.0 * ab.zeta2 * np.sqrt(ab.a1 * ab.m2)
    Xrel = ab.m2 * w**2 * X1 / (ab.a1 - ab.m2 * w**2 + 1j * c2 * w)
    t = np.arange(n) / (n * scenario.f_rot)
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
    s = dataclasses.replace(reference, zeta1=settings.zeta1 or reference.zeta1)
    F0 = s.F0.copy()
    if settings.F_bpf is not None:
        F0[3] = settings.F_bpf          # 4/rev: the BPF of the 4-bladed reference
    if settings.F_8rev is not None:
        F0[7] = settings.F_8rev         # 8/rev
    s = dataclasses.replace(s, F0=F0 * settings.force_scale,
                            f=s.f * settings.rotor_speed_factor)
    A, A0 = linear_amplitudes(s, ab), linear_amplitudes(s, None)
    np.testing.assert_allclose(r.scenario.f, s.f, rtol=1e-12)
    np.testing.assert_allclose(r.scenario.F0, s.F0, rtol=1e-12)
    np.testing.assert_allclose(r.amplitudes, A, rtol=5e-3)
    np.testing.assert_allclose(r.amplitudes_alone, A0, rtol=5e-3)
    np.testing.assert_allclose(r.attenuation, 100 * (1 - A / A0), atol=0.3)
    assert r.fitness == pytest.approx(np.mean(A), rel=5e-3)
    assert r.stroke == pytest.approx(_exact_stroke(s, ab), rel=1e-2)
    assert r.periodic and r.status == "ok"


def test_the_dva_attenuates_the_bpf_by_the_exact_52_percent(reference):
    r = ex.compute(reference, ex.absorber_of(ex.DVA, reference))
    A = linear_amplitudes(reference, "linear")
    A0 = linear_amplitudes(reference, "none")
    exact = 100 * (1 - A[reference.bpf_index] / A0[reference.bpf_index])
    assert exact == pytest.approx(52.0, abs=0.05)
    assert r.bpf_attenuation == pytest.approx(exact, abs=0.05)


def test_a_linear_absorber_attenuates_the_same_whatever_the_force(reference):
    ab = ex.absorber_of(ex.DVA, reference)
    one = ex.compute(reference, ab, ex.Settings())
    more = ex.compute(reference, ab, ex.Settings(F_bpf=3000.0, force_scale=0.5))
    k = reference.bpf_index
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


def test_ga_designs_are_the_saved_best_designs(reference):
    designs = ex.ga_designs()
    assert designs, "data/results/ga_*_best.json: expected at least one saved GA design"
    for label, path in designs.items():
        assert label in ex.absorber_choices()
        ab = ex.absorber_of(label, reference)
        np.testing.assert_array_equal([ab.m2, ab.a1, ab.a3, ab.a5],
                                      read_ga_result(path).best_X)
        assert ab.zeta2 == reference.zeta2


def test_typed_in_absorbers_are_checked_field_by_field(reference):
    typed = {"m2": 20.0, "a1": 2.0e5, "a3": 0.0, "a5": 0.0}
    ab = ex.absorber_of(ex.TYPED_IN, reference, typed)
    assert (ab.m2, ab.a1, ab.a3, ab.a5, ab.zeta2) == (20.0, 2.0e5, 0.0, 0.0, reference.zeta2)
    with pytest.raises(ScenarioError, match=r"m2: expected a positive finite value, got -1"):
        ex.absorber_of(ex.TYPED_IN, reference, {**typed, "m2": -1.0})
    with pytest.raises(ValueError, match=r"needs m2, a1, a3 and a5; missing \['a5'\]"):
        ex.absorber_of(ex.TYPED_IN, reference, {k: typed[k] for k in ("m2", "a1", "a3")})
    with pytest.raises(ValueError, match=r"absorber: unknown choice 'NDVA'; expected one of "
                                         r"\['DVA', 'Table 1 NDVA'"):
        ex.absorber_of("NDVA", reference)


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
    s = dataclasses.replace(reference, f=reference.f[:7], F0=reference.F0[:7])
    with pytest.raises(ValueError, match=r"F_8rev: the reading .* has no excitation at 8/rev"):
        ex.configure(s, ex.Settings(F_8rev=100.0))
    assert ex.configure(s, ex.Settings(F_bpf=10.0)).F0[s.bpf_index] == 10.0


def test_a_response_that_is_not_periodic_is_reported_as_such(reference):
    # Above about 4x the reference forces the Table 1 NDVA stops responding periodically
    # (notebook 06); at 6x its steady-state windows never agree.
    r = ex.compute(reference, ex.absorber_of(ex.TABLE1_NDVA, reference),
                   ex.Settings(force_scale=6.0))
    assert not r.periodic
    assert r.status == "not converged"
    assert "NOT periodic (not converged)" in ex.format_result(r)


def test_format_result_lists_every_harmonic_and_marks_the_bpf(reference):
    r = ex.compute(reference, ex.absorber_of(ex.DVA, reference))
    text = ex.format_result(r)
    rows = [line for line in text.splitlines() if "/rev" in line and "Hz" not in line]
    assert len(rows) == reference.f.size
    assert rows[reference.bpf_index].endswith("<- BPF")
    assert f"{r.bpf_attenuation:14.1f}" in rows[reference.bpf_index]
    assert "periodic" in text.splitlines()[-1]


def test_scenario_files_lists_every_reading(tmp_path):
    with pytest.raises(ValueError, match=r"expected \*.toml files in .*found none"):
        ex.scenario_files(tmp_path)
    shutil.copy(ex.SCENARIOS_DIR / "reference.toml", tmp_path / "reference.toml")
    shutil.copy(ex.SCENARIOS_DIR / "reference.toml", tmp_path / "another.toml")
    assert list(ex.scenario_files(tmp_path)) == ["another", "reference"]
    assert "reference" in ex.scenario_files()


# -- the widgets, without a browser --------------------------------------------------------

@pytest.fixture(scope="module")
def app():
    return ex.Explorer()


def test_the_explorer_starts_on_the_table1_ndva_at_the_reference(app, reference):
    direct = ex.compute(reference, ex.absorber_of(ex.TABLE1_NDVA, reference))
    assert app.error == ""
    np.testing.assert_array_equal(app.result.attenuation, direct.attenuation)
    assert app.controls["F_bpf"].value == 1000.0
    assert app.controls["F_8rev"].value == 250.0
    assert app.controls["zeta1"].value == reference.zeta1
    assert app.controls["m2"].disabled


def test_moving_a_control_recomputes_and_redraws(app, reference):
    before, image = app.result, app._image.value
    app.controls["rotor_speed_factor"].value = 0.97
    after = app.result
    assert after is not before
    assert after.scenario.f_rot == pytest.approx(0.97 * reference.f_rot)
    assert after.bpf_attenuation != pytest.approx(before.bpf_attenuation, abs=1.0)
    assert bytes(app._image.value) != bytes(image)
    assert bytes(app._image.value).startswith(b"\x89PNG")
    assert f">{after.bpf_attenuation:.1f}<" in app._status.value
    app.controls["rotor_speed_factor"].value = 1.0
    np.testing.assert_array_equal(app.result.attenuation, before.attenuation)


@pytest.mark.parametrize(("control", "value", "check"), [
    ("force_scale", 2.0, lambda r, s: np.allclose(r.scenario.F0, 2 * s.F0)),
    ("F_bpf", 500.0, lambda r, s: r.scenario.F0[3] == 500.0),
    ("F_8rev", 50.0, lambda r, s: r.scenario.F0[7] == 50.0),
    ("zeta1", 0.03, lambda r, s: r.scenario.zeta1 == 0.03),
])
def test_each_setting_reaches_the_computation(app, reference, control, value, check):
    old = app.controls[control].value
    before = app.result
    app.controls[control].value = value
    try:
        assert check(app.result, reference)
        assert not np.array_equal(app.result.amplitudes, before.amplitudes)
    finally:
        app.controls[control].value = old


def test_choosing_an_absorber_shows_its_design_and_its_result(app, reference):
    app.controls["absorber"].value = ex.DVA
    try:
        assert [app.controls[k].value for k in ("m2", "a1", "a3", "a5")] == \
            [reference.m2, reference.k2, 0.0, 0.0]
        assert app.result.bpf_attenuation == pytest.approx(52.0, abs=0.1)
        app.controls["absorber"].value = ex.TYPED_IN
        assert not app.controls["a1"].disabled
        app.controls["a1"].value = 1.1 * reference.k2     # a detuned DVA
        assert app.result.absorber.a1 == pytest.approx(1.1 * reference.k2)
        assert app.result.bpf_attenuation < 40
        app.controls["a5"].value = -1.0
        assert app.result is None
        assert "a5" in app.error or "k_eff" in app.error
        assert "ndva-error" in app._status.value
    finally:
        app.controls["absorber"].value = ex.TABLE1_NDVA
    assert app.error == "" and app.result.label == ex.TABLE1_NDVA


def test_the_reading_menu_offers_every_scenario_file_and_brings_its_forces(tmp_path, reference):
    text = (ex.SCENARIOS_DIR / "reference.toml").read_text(encoding="utf-8")
    (tmp_path / "reference.toml").write_text(text, encoding="utf-8")
    other = text.replace('name = "reference"', 'name = "heavy"').replace(
        "value = [100.0, 100.0, 100.0, 1000.0, 100.0, 100.0, 100.0, 250.0,",
        "value = [100.0, 100.0, 100.0, 2000.0, 100.0, 100.0, 100.0, 700.0,")
    assert other != text
    (tmp_path / "heavy.toml").write_text(other, encoding="utf-8")
    app = ex.Explorer(scenarios_dir=tmp_path)
    assert list(app.controls["reading"].options) == ["heavy", "reference"]
    app.controls["reading"].value = "heavy"
    assert (app.controls["F_bpf"].value, app.controls["F_8rev"].value) == (2000.0, 700.0)
    assert app.result.scenario.name == "heavy"
    assert app.result.scenario.F0[3] == 2000.0
    with pytest.raises(ValueError, match=r"reading: unknown scenario 'nope'; expected one of"):
        ex.Explorer(reading="nope", scenarios_dir=tmp_path)


def test_the_explorer_displays_as_a_widget_with_a_short_text_form(app):
    bundle = app._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/plain"].startswith("NDVA explorer")
