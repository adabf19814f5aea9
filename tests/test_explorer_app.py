"""The explorer's widgets, without a browser: controls, messages and redraws."""

from __future__ import annotations

import numpy as np
import pytest

from ndva_study import explorer as ex


@pytest.fixture(scope="module")
def app():
    app = ex.Explorer()
    assert app.wait(timeout=300) is not None
    return app


def _type(app, key: str, text: str) -> None:
    app.controls[key].value = text


def test_the_explorer_starts_on_the_table1_ndva_at_the_reference(app, reference):
    direct = ex.compute(reference, ex.absorber_of(ex.TABLE1_NDVA, reference))
    assert app.error == ""
    np.testing.assert_array_equal(app.result.attenuation, direct.attenuation)
    assert app.controls["F_bpf"].value == "1000"
    assert app.controls["F_8rev"].value == "250"
    assert app.controls["zeta1"].value == ex.format_number(reference.system.zeta1)
    assert app.controls["m2"].disabled
    assert app.controls["m2"].value == "18.92"


def test_the_first_steady_state_runs_off_the_calling_thread(tmp_path):
    # The controls exist before the first result: the page can show them at once.
    app = ex.Explorer()
    try:
        assert "ndva-compiling" in app._status.value or app.result is not None
    finally:
        assert app.wait(timeout=300) is not None
    assert app._figure.layout.display == ""


def test_moving_a_control_recomputes_and_redraws(app, reference):
    before, figure = app.result, app._figure.value
    app.controls["rotor_speed_factor"].value = 0.97
    after = app.result
    assert after is not before
    assert after.scenario.system.f_rot == pytest.approx(0.97 * reference.system.f_rot)
    assert after.bpf_attenuation != pytest.approx(before.bpf_attenuation, abs=1.0)
    assert app._figure.value != figure and app._figure.value.startswith("<svg")
    assert f">{after.bpf_attenuation:.1f}<" in app._status.value
    assert f">{after.bpf_attenuation:.1f}%<" in app._figure.value
    app.controls["rotor_speed_factor"].value = 1.0
    np.testing.assert_array_equal(app.result.attenuation, before.attenuation)


@pytest.mark.parametrize(("control", "value", "check"), [
    ("force_scale", 2.0, lambda r, s: np.allclose(r.scenario.system.F0, 2 * s.system.F0)),
    ("F_bpf", "500", lambda r, s: r.scenario.system.F0[3] == 500.0),
    ("F_8rev", "50", lambda r, s: r.scenario.system.F0[7] == 50.0),
    ("zeta1", "0.03", lambda r, s: r.scenario.system.zeta1 == 0.03),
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


@pytest.mark.parametrize(("key", "text", "words"), [
    ("zeta1", "-0.1", "out of range; expected 0 ≤ ζ1 < 1"),
    ("zeta1", "5", "out of range"),
    ("F_bpf", "1e9", "out of range; expected 0 ≤ F0 ≤ 1e7 N"),
    ("F_8rev", "abc", "'abc' is not a number"),
    ("F_bpf", "nan", "not a finite number"),
    ("F_bpf", "inf", "not a finite number"),
])
def test_a_bad_setting_is_answered_beside_its_field_and_clears_the_figure(app, key, text,
                                                                            words):
    old = app.controls[key].value
    _type(app, key, text)
    try:
        assert words in app.field_messages[key]
        assert app.controls[key].value == text            # kept as typed, not clamped
        assert app.result is None and key in app.error
        assert app._figure.layout.display == "none"
        assert "ndva-error" in app._status.value
        others = [k for k, m in app.field_messages.items() if m and k != key]
        assert others == []
    finally:
        _type(app, key, old)
    assert app.error == "" and app.field_messages[key] == ""
    assert app._figure.layout.display == ""


def test_choosing_an_absorber_shows_its_design_and_its_result(app, reference):
    app.controls["absorber"].value = ex.DVA
    try:
        assert [app.controls[k].value for k in ("m2", "a1", "a3", "a5")] == \
            [ex.format_number(reference.ndva.m2), ex.format_number(reference.dva.a1), "0", "0"]
        assert app.result.bpf_attenuation == pytest.approx(52.0, abs=0.1)
        app.controls["absorber"].value = ex.TYPED_IN
        assert not app.controls["a1"].disabled
        _type(app, "a1", repr(1.1 * reference.dva.a1))           # a detuned DVA
        assert app.result.absorber.a1 == pytest.approx(1.1 * reference.dva.a1)
        assert app.result.bpf_attenuation < 40
        _type(app, "a5", "-1e20")
        assert app.result is None
        assert "a5 = -1e20 < 0" in app.field_messages["a5"]
        assert app.field_messages["a3"] == ""               # a3 is not to blame
        assert "ndva-error" in app._status.value
        _type(app, "a5", "0")
        for key, text in (("m2", "-1"), ("a1", "0")):
            _type(app, key, text)
            assert "out of range" in app.field_messages[key] and app.result is None
            assert app._figure.layout.display == "none"
            value = reference.ndva.m2 if key == "m2" else reference.dva.a1
            _type(app, key, ex.format_number(value))
        _type(app, "m2", "1e30")
        assert not app.result.periodic and app.error.startswith("No result: the response "
                                                                "diverged")
        assert app._figure.layout.display == "none"
        assert "nan" not in app._status.value.lower()
    finally:
        app.controls["absorber"].value = ex.TABLE1_NDVA
    assert app.error == "" and app.result.label == ex.TABLE1_NDVA
    assert not any(app.field_messages.values())
    assert all(m.value == "" for m in app._messages.values())


def test_a_ga_design_is_shown_to_4_significant_figures(app):
    label = next(iter(ex.ga_designs()))
    app.controls["absorber"].value = label
    try:
        for key in ("m2", "a1", "a3", "a5"):
            text = app.controls[key].value
            assert len(text.lstrip("-").split("e")[0].replace(".", "").lstrip("0")) <= 4
    finally:
        app.controls["absorber"].value = ex.TABLE1_NDVA


def test_the_reading_menu_offers_every_scenario_file_and_brings_its_forces(tmp_path, reference):
    text = (ex.SCENARIOS_DIR / "reference.toml").read_text(encoding="utf-8")
    (tmp_path / "reference.toml").write_text(text, encoding="utf-8")
    other = text.replace('name = "reference"', 'name = "heavy"').replace(
        "value = [100.0, 100.0, 100.0, 1000.0, 100.0, 100.0, 100.0, 250.0,",
        "value = [100.0, 100.0, 100.0, 2000.0, 100.0, 100.0, 100.0, 700.0,")
    assert other != text
    (tmp_path / "heavy.toml").write_text(other, encoding="utf-8")
    app = ex.Explorer(scenarios_dir=tmp_path)
    app.wait(timeout=300)
    assert list(app.controls["reading"].options) == ["heavy", "reference"]
    app.controls["reading"].value = "heavy"
    assert (app.controls["F_bpf"].value, app.controls["F_8rev"].value) == ("2000", "700")
    assert app.result.scenario.name == "heavy"
    assert app.result.scenario.system.F0[3] == 2000.0
    with pytest.raises(ValueError, match=r"reading: unknown scenario 'nope'; expected one of"):
        ex.Explorer(reading="nope", scenarios_dir=tmp_path)


def test_the_explorer_displays_as_a_widget_with_a_short_text_form(app):
    bundle = app._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    assert bundle["text/plain"].startswith("NDVA explorer")

