"""Readings of the paper (ndva_study.readings): the file, the search, and every re-derived
value against its closed form."""

from __future__ import annotations

import copy
import json
import math
import tomllib

import numpy as np
import pytest

from ndva_study import readings
from ndva_study.errors import DataError
from ndva_study.paths import READINGS, REFERENCE_SCENARIO, RESULTS, SCENARIOS, SWEEPS
from ndva_study.readings import Change, Reading
from ndva_study.scenario import load_scenario, scenario_from_dict

# Table 1 of the paper, written out here (not read through the package).
A1, MU, RATIO, ZETA = 2.21e5, 0.055, 0.5, 0.005
NAMES = list(tomllib.loads(READINGS.read_text(encoding="utf-8")))
REF_DOC = tomllib.loads(REFERENCE_SCENARIO.read_text(encoding="utf-8"))


def _write(tmp_path, text, name="readings.toml"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


_REF = '[reference]\nstatement = "the reference"\n'


def _scenario(reading):
    return scenario_from_dict(readings.scenario_document(reading), origin=reading.name)


def _receptance(w, m, k, c):
    return 1.0 / (k - m * w**2 + 1j * c * w)


# -- the readings file --------------------------------------------------------------------


def test_the_readings_file_loads_in_order_reference_first():
    got = readings.load_readings()
    assert list(got) == NAMES and NAMES[0] == "reference"
    assert not got["reference"].changes
    raw = tomllib.loads(READINGS.read_text(encoding="utf-8"))
    for name, r in got.items():
        assert r.name == name and r.statement == raw[name]["statement"]
        assert r.scenario_path == SCENARIOS / f"{name}.toml"
        for key, ch in r.changes.items():
            assert key in readings.CHANGES and ch.reason.strip()
        for key, rec in raw[name].get("changes", {}).items():
            assert r.changes[key] == Change(rec["value"], rec["reason"])


def test_the_searched_reading_carries_the_changes_of_its_json():
    raw = tomllib.loads(READINGS.read_text(encoding="utf-8"))
    searched = [n for n, rec in raw.items() if "search" in rec]
    assert searched == ["paper_consistent"]
    doc = json.loads((RESULTS / "paper_consistent.json").read_text(encoding="utf-8"))
    got = readings.load_readings()["paper_consistent"].changes
    assert set(got) == set(doc["changes"])
    for key, rec in doc["changes"].items():
        assert got[key] == Change(rec["value"], rec["reason"])


@pytest.mark.parametrize(("text", "match"), [
    ('[b]\nstatement = "b"\n' + _REF, r"\[reference\] first"),
    (_REF + '[b]\nstatement = "b"\nfoo = 1\n', r"\[b\] has an unknown key 'foo'"),
    (_REF + '[b]\nstatement = "  "\n', r"\[b\] needs a 'statement'"),
    (_REF + "[b.changes.zeta1]\nvalue = 0.01\nreason = \"r\"\n", r"\[b\] needs a 'statement'"),
    (_REF + '[b]\nstatement = "b"\n[b.changes.omega]\nvalue = 1.0\nreason = "r"\n',
     r"\[b\.changes\.omega\]: unknown change"),
    (_REF + '[b]\nstatement = "b"\n[b.changes.zeta1]\nvalue = 0.01\n',
     r"\[b\.changes\.zeta1\] needs 'value' and 'reason'"),
    (_REF + '[b]\nstatement = "b"\n[b.changes.zeta1]\nvalue = 0.01\nreason = ""\n',
     r"\[b\.changes\.zeta1\] needs 'value' and 'reason'"),
    (_REF + '[b]\nstatement = "b"\n[b.changes.zeta1]\nreason = "r"\n',
     r"\[b\.changes\.zeta1\] needs 'value' and 'reason'"),
    (_REF + '[b]\nstatement = "b"\nchanges = { t_end = 5.0 }\n',
     r"\[b\.changes\.t_end\] needs 'value' and 'reason'"),
    ('[reference]\nstatement = "r"\n[reference.changes.t_end]\nvalue = 5.0\nreason = "r"\n',
     r"\[reference\] first, with no changes"),
    ("[reference\n", "not valid TOML"),
])
def test_a_malformed_readings_file_names_the_reading_and_the_key(tmp_path, text, match):
    with pytest.raises(DataError, match=match):
        readings.load_readings(_write(tmp_path, text))


def test_a_missing_readings_file_is_a_data_error(tmp_path):
    with pytest.raises(DataError, match="cannot read readings file"):
        readings.load_readings(tmp_path / "absent.toml")


# -- plausibility weights ---------------------------------------------------------------------


def test_every_committed_reading_has_a_weight_with_its_reason():
    raw = tomllib.loads(READINGS.read_text(encoding="utf-8"))
    got = readings.load_readings()
    weights = readings.plausibility_weights(got)
    assert list(weights) == NAMES
    for name, rec in raw.items():
        assert weights[name] == rec["weight"] >= 0
        assert got[name].weight_reason == rec["weight_reason"] and rec["weight_reason"].strip()
    assert sum(weights.values()) > 0


def test_a_weight_and_its_reason_are_read_as_given(tmp_path):
    path = _write(tmp_path, _REF + 'weight = 1\nweight_reason = "why"\n'
                                   '[b]\nstatement = "b"\nweight = 0.0\nweight_reason = "out"\n')
    got = readings.load_readings(path)
    assert (got["reference"].weight, got["reference"].weight_reason) == (1.0, "why")
    assert isinstance(got["reference"].weight, float)
    assert (got["b"].weight, got["b"].weight_reason) == (0.0, "out")
    assert readings.plausibility_weights(got) == {"reference": 1.0, "b": 0.0}


@pytest.mark.parametrize(("weight", "match"), [
    ("-0.1", r"\[b\] weight = -0.1; expected a finite number >= 0"),
    ('"heavy"', r"\[b\] weight = 'heavy'; expected a finite number >= 0"),
    ("true", r"\[b\] weight = True; expected a finite number >= 0"),
    ("nan", r"\[b\] weight = nan; expected a finite number >= 0"),
    ("inf", r"\[b\] weight = inf; expected a finite number >= 0"),
    ("[0.5]", r"\[b\] weight = \[0.5\]; expected a finite number >= 0"),
])
def test_a_weight_that_is_not_a_finite_number_at_least_0_names_the_reading(
        tmp_path, weight, match):
    path = _write(tmp_path, _REF + f'[b]\nstatement = "b"\nweight = {weight}\n'
                                   'weight_reason = "r"\n')
    with pytest.raises(DataError, match=match):
        readings.load_readings(path)


@pytest.mark.parametrize(("lines", "match"), [
    ("weight = 0.5\n", r"\[b\] weight = 0.5 needs a 'weight_reason' \(a non-empty string\), "
                       r"got None"),
    ('weight = 0.5\nweight_reason = "  "\n', r"\[b\] weight = 0.5 needs a 'weight_reason'.*"
                                             r"got '  '"),
    ("weight = 0.5\nweight_reason = 3\n", r"\[b\] weight = 0.5 needs a 'weight_reason'.*got 3"),
    ('weight_reason = "r"\n', r"\[b\] has a 'weight_reason' but no 'weight'"),
    ("wieght = 0.5\n", r"\[b\] has an unknown key 'wieght'; expected .*'weight' and "
                       r"'weight_reason'"),
])
def test_a_weight_without_its_reason_or_a_reason_without_a_weight_is_refused(
        tmp_path, lines, match):
    path = _write(tmp_path, _REF + '[b]\nstatement = "b"\n' + lines)
    with pytest.raises(DataError, match=match):
        readings.load_readings(path)


def test_the_weights_need_one_for_every_reading_and_one_above_0(tmp_path):
    some = readings.load_readings(_write(tmp_path, _REF + 'weight = 1\nweight_reason = "r"\n'
                                                          '[b]\nstatement = "b"\n'))
    with pytest.raises(DataError, match=r"reading 'b' has no 'weight'; expected a "
                                        r"plausibility weight >= 0"):
        readings.plausibility_weights(some)
    zero = readings.load_readings(_write(tmp_path, _REF + 'weight = 0\nweight_reason = "r"\n',
                                         "zero.toml"))
    with pytest.raises(DataError, match=r"every weight is 0 \(readings \['reference'\]\); "
                                        "expected at least one"):
        readings.plausibility_weights(zero)


# -- `search = "<json>"` ---------------------------------------------------------------------


def _search_file(path, changes):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"statement": "found", "changes": changes}), encoding="utf-8")
    return path


def test_a_search_file_is_merged_with_the_inline_changes(tmp_path):
    js = _search_file(tmp_path / "found.json", {"zeta1": {"value": 0.02, "reason": "searched"},
                                                "n_blades": {"value": 5, "reason": "five"}})
    path = _write(tmp_path, _REF + f'[s]\nstatement = "x"\nsearch = {json.dumps(str(js))}\n'
                                   '[s.changes.t_end]\nvalue = 20.0\nreason = "inline"\n')
    got = readings.load_readings(path)["s"].changes
    assert dict(got) == {"t_end": Change(20.0, "inline"), "zeta1": Change(0.02, "searched"),
                         "n_blades": Change(5, "five")}


def test_a_relative_search_path_is_taken_from_the_repository_root(tmp_path, monkeypatch):
    _search_file(tmp_path / "sub" / "found.json", {"t_end": {"value": 7.0, "reason": "r"}})
    monkeypatch.setattr(readings, "ROOT", tmp_path)
    path = _write(tmp_path, _REF + '[s]\nstatement = "x"\nsearch = "sub/found.json"\n')
    assert readings.load_readings(path)["s"].changes == {"t_end": Change(7.0, "r")}


def test_a_missing_search_file_names_the_reading_and_make_readings(tmp_path, monkeypatch):
    monkeypatch.setattr(readings, "ROOT", tmp_path)
    path = _write(tmp_path, _REF + '[s]\nstatement = "x"\nsearch = "nowhere.json"\n')
    with pytest.raises(DataError, match=r"\[s\] search = 'nowhere.json'.*make readings"):
        readings.load_readings(path)


def test_a_search_file_without_changes_or_with_bad_ones_is_refused(tmp_path):
    bare = tmp_path / "bare.json"
    bare.write_text(json.dumps({"best": {}}), encoding="utf-8")
    path = _write(tmp_path, _REF + f'[s]\nstatement = "x"\nsearch = {json.dumps(str(bare))}\n')
    with pytest.raises(DataError, match="'changes' table for the reading 's'"):
        readings.load_readings(path)
    bad = _search_file(tmp_path / "bad.json", {"omega": {"value": 1.0, "reason": "r"}})
    path = _write(tmp_path, _REF + f'[s]\nstatement = "x"\nsearch = {json.dumps(str(bad))}\n',
                  "bad.toml")
    with pytest.raises(DataError, match=r"\[s\.changes\.omega\]: unknown change"):
        readings.load_readings(path)


# -- scenario_document: the re-derivations against their closed forms -------------------------


def _ref_value(key):
    return REF_DOC[key]["value"]


def _expected(changes):
    """Every value of a reading's scenario, from Table 1 and the reference by closed form."""
    ch = {k: c.value for k, c in changes.items()}
    f_rot = ch.get("f_rot", min(_ref_value("f")))
    n = ch.get("n_blades", _ref_value("n_blades"))
    r = ch.get("frequency_ratio", RATIO)
    w = 2 * math.pi * n * f_rot
    # At another rotor speed the record keeps a whole number of periods, the nearest to
    # the reference's seconds.
    t_end = (ch["t_end"] if "t_end" in ch else round(_ref_value("t_end") * f_rot) / f_rot
             if "f_rot" in ch else _ref_value("t_end"))
    out = {"f": [h * f_rot for h in range(1, 12)], "n_blades": n, "t_end": t_end,
           "zeta1": ch.get("zeta1", _ref_value("zeta1"))}
    if "f_rot" in ch or "n_blades" in ch:
        out["m2"] = A1 / w**2                 # sqrt(a1 / m2) on the BPF
        out["m1"] = out["m2"] / MU
        out["k2"] = out["m2"] * w**2          # the DVA on the BPF
    else:
        out.update(m2=_ref_value("m2"), m1=_ref_value("m1"), k2=_ref_value("k2"))
    if {"f_rot", "n_blades", "frequency_ratio"} & set(ch):
        out["k1"] = out["m1"] * (w / r) ** 2  # omega_n = omega_BPF / r
    else:
        out["k1"] = _ref_value("k1")
    out["zeta2"] = {"ratio": ZETA, "primary": ZETA / r, "loss_factor": ZETA / 2}[
        ch.get("damping_convention", "ratio")]
    out["F0"] = list(ch.get("F0", _ref_value("F0")))
    return out, w, r


def _touched(changes):
    """The scenario keys a reading's changes reach."""
    reach = {"f_rot": {"f", "m2", "m1", "k2", "k1", "t_end"},
             "n_blades": {"n_blades", "m2", "m1", "k2", "k1"},
             "frequency_ratio": {"k1"}, "zeta1": {"zeta1"}, "F0": {"F0"}, "F0_2bpf": {"F0"},
             "t_end": {"t_end"}, "damping_convention": set()}
    out = set().union(*(reach[k] for k in changes)) if changes else set()
    if changes.get("damping_convention", Change("ratio", "")).value != "ratio":
        out.add("zeta2")
    return out


@pytest.mark.parametrize("name", NAMES)
def test_every_reading_re_derives_its_scenario_by_the_closed_forms(name):
    reading = readings.load_readings()[name]
    doc = readings.scenario_document(reading)
    s = scenario_from_dict(copy.deepcopy(doc), origin=name)
    exp, w, r = _expected(reading.changes)
    assert s.name == name and s.statement == reading.statement
    for key in ("m1", "m2", "k1", "k2", "zeta1", "t_end"):
        assert s.value(key) == pytest.approx(exp[key], rel=1e-12), key
    np.testing.assert_allclose(s.system.f, exp["f"], rtol=1e-12)
    assert s.system.n_blades == exp["n_blades"]
    assert pytest.approx(w / (2 * math.pi), rel=1e-12) == s.system.BPF
    assert s.system.omega_n == pytest.approx(w / r, rel=1e-6)      # k1 of the file is rounded
    conv = reading.changes.get("damping_convention", Change("ratio", "")).value
    if conv == "primary":
        # c2 = 2 zeta m2 omega_n, written as c2 = 2 zeta2 sqrt(k2 m2).
        assert s.dva.c2 == pytest.approx(2 * ZETA * s.ndva.m2 * s.system.omega_n, rel=1e-6)
    assert s.ndva.zeta2 == pytest.approx(exp["zeta2"], rel=1e-12)
    F0 = np.array(exp["F0"])
    if "F0_2bpf" in reading.changes:
        h = s.system.harmonics
        c1 = 2 * s.system.zeta1 * math.sqrt(s.system.k1 * s.system.m1)
        acc = [abs(v**2 * _receptance(v, s.system.m1, s.system.k1, c1)) for v in (w, 2 * w)]
        i2 = h == 2 * s.system.n_blades
        got = s.system.F0
        assert got[i2][0] * acc[1] == pytest.approx(got[h == s.system.n_blades][0] * acc[0],
                                                    rel=1e-12)
        np.testing.assert_array_equal(s.system.F0[~i2], F0[~i2])
        assert s.system.F0[i2][0] < F0[i2][0]   # weaker than the reference's 250 N
    else:
        np.testing.assert_array_equal(s.system.F0, F0)
    # Keys the changes do not reach keep the reference's records, reasons and all.
    touched = _touched(dict(reading.changes))
    for key, rec in REF_DOC.items():
        if key != "scenario" and key not in touched:
            assert doc[key] == rec, key
    for key in touched:
        assert doc[key]["provenance"] in ("derived", "assumed"), key
    for key in ("n_blades", "zeta1", "F0", "t_end"):
        if key == "F0" and "F0_2bpf" in reading.changes and "F0" in reading.changes:
            # the 2 BPF force replaces one of the reading's forces: derived, both reasons kept
            assert doc[key]["provenance"] == "derived"
            assert reading.changes["F0"].reason in doc[key]["formula"]
            assert reading.changes["F0_2bpf"].reason in doc[key]["formula"]
        elif key in reading.changes:
            assert doc[key]["provenance"] == "assumed"
            assert doc[key]["reason"] == reading.changes[key].reason


def test_the_bpf_stays_on_17_2_hz_for_other_blade_counts():
    got = readings.load_readings()
    for name, n, resonance in (("blades_3", 3, 6.0), ("blades_5", 5, 10.0),
                               ("blades_6", 6, 12.0), ("blades_7", 7, 14.0)):
        s = _scenario(got[name])
        assert s.system.n_blades == n and pytest.approx(17.2, rel=1e-12) == s.system.BPF
        assert s.ndva.m2 == pytest.approx(A1 / (2 * math.pi * 17.2) ** 2, rel=1e-12)
        sy = s.system
        assert sy.omega_n / (2 * math.pi * sy.f_rot) == pytest.approx(resonance, rel=1e-12)
        assert sy.F0[sy.bpf_index] == 1000.0
        if 2 * n <= sy.harmonics.max():
            assert sy.F0[sy.harmonics == 2 * n][0] == 250.0
        else:   # twice the BPF, the primary's resonance, is beyond the eleven harmonics
            assert np.all(np.delete(sy.F0, sy.bpf_index) == 100.0)


def test_conventions_and_equal_acceleration_combine_with_other_changes():
    ch = {"n_blades": Change(5, "r"), "f_rot": Change(3.44, "r"),
          "frequency_ratio": Change(0.48, "r"), "zeta1": Change(0.02, "r"),
          "damping_convention": Change("primary", "r"),
          "F0": Change([50.0] * 4 + [800.0] + [50.0] * 4 + [300.0, 50.0], "r"),
          "F0_2bpf": Change("equal_acceleration", "r"), "t_end": Change(12.5, "r")}
    s = _scenario(Reading("combo", "all at once", ch))
    w = 2 * math.pi * 17.2
    m2 = A1 / w**2
    m1 = m2 / MU
    k1 = m1 * (w / 0.48) ** 2
    c1 = 2 * 0.02 * math.sqrt(k1 * m1)
    assert (s.ndva.m2, s.system.m1, s.system.k1, s.dva.a1) == pytest.approx(
        (m2, m1, k1, m2 * w**2), rel=1e-12)
    assert s.dva.c2 == pytest.approx(2 * ZETA * m2 * (w / 0.48), rel=1e-12)
    F10 = 800.0 * abs(w**2 * _receptance(w, m1, k1, c1)) / abs(
        (2 * w) ** 2 * _receptance(2 * w, m1, k1, c1))
    assert s.system.F0[9] == pytest.approx(F10, rel=1e-12)
    assert s.system.F0[4] == 800.0 and s.settings.t_end == 12.5 and s.system.zeta1 == 0.02
    s = _scenario(Reading("lf", "loss factor", {"damping_convention": Change("loss_factor", "r")}))
    assert s.ndva.zeta2 == ZETA / 2
    # "ratio" is the reference's own convention: nothing changes.
    s = _scenario(Reading("ra", "ratio", {"damping_convention": Change("ratio", "r")}))
    assert s.ndva.zeta2 == _ref_value("zeta2")


@pytest.mark.parametrize(("changes", "match"), [
    ({"f_rot": Change(0.0, "r")}, "f_rot = 0.0; expected a positive number"),
    ({"f_rot": Change(True, "r")}, "f_rot = True"),
    ({"t_end": Change("long", "r")}, "t_end = 'long'"),
    ({"frequency_ratio": Change(-0.5, "r")}, "frequency_ratio = -0.5"),
    ({"zeta1": Change(float("nan"), "r")}, "zeta1 = nan"),
    ({"damping_convention": Change("viscous", "r")}, "damping_convention = 'viscous'"),
    ({"F0": Change([100.0] * 10, "r")}, "expected 11 non-negative"),
    ({"F0": Change([100.0] * 10 + [-1.0], "r")}, "expected 11 non-negative"),
    ({"F0_2bpf": Change("equal_force", "r")}, "F0_2bpf = 'equal_force'"),
])
def test_a_change_of_the_wrong_kind_is_a_data_error_naming_it(changes, match):
    with pytest.raises(DataError, match=match):
        readings.scenario_document(Reading("bad", "bad", changes))


@pytest.mark.parametrize(("changes", "match"), [
    ({"n_blades": Change(0, "r")}, "n_blades = 0"),
    ({"n_blades": Change(-3, "r")}, "n_blades = -3"),
    ({"n_blades": Change(4.7, "r")}, "n_blades = 4.7"),
    ({"n_blades": Change(True, "r")}, "n_blades = True"),
    # 2 BPF = 12/rev is beyond the eleven harmonics of Eq. (9).
    ({"n_blades": Change(6, "r"), "F0_2bpf": Change("equal_acceleration", "r")}, "F0_2bpf"),
])
def test_a_blade_count_that_is_not_a_positive_whole_number_is_a_data_error(changes, match):
    with pytest.raises(DataError, match=match):
        readings.scenario_document(Reading("bad", "bad", changes))


# -- the committed scenario files -------------------------------------------------------------


def test_the_committed_scenario_files_are_what_the_readings_give():
    assert readings.write_scenario_files(check=True) == []
    assert readings.main(["--check"]) == 0
    assert sorted(p.stem for p in SCENARIOS.glob("*.toml")) == sorted(NAMES)


def test_check_reports_exactly_the_stale_and_the_missing_files(tmp_path):
    written = readings.write_scenario_files(out_dir=tmp_path)
    assert sorted(p.name for p in written) == sorted(f"{n}.toml" for n in NAMES[1:])
    for p in written:   # every written file loads, to the committed scenario
        assert load_scenario(p) == load_scenario(SCENARIOS / p.name)
    assert readings.write_scenario_files(out_dir=tmp_path, check=True) == []
    stale = tmp_path / "zeta1_002.toml"
    stale.write_text(stale.read_text(encoding="utf-8").replace("0.02", "0.03"), encoding="utf-8")
    (tmp_path / "blades_3.toml").unlink()
    got = readings.write_scenario_files(out_dir=tmp_path, check=True)
    assert sorted(p.name for p in got) == ["blades_3.toml", "zeta1_002.toml"]
    assert not (tmp_path / "blades_3.toml").exists()   # check writes nothing


def test_the_readings_sweep_runs_every_reading_in_file_order():
    # `make readings` runs data/sweeps/readings.toml: it must list exactly the readings.
    from ndva_study.pipeline.sweep_spec import load_sweep

    spec = load_sweep(SWEEPS / "readings.toml")
    assert list(spec.vary["reading"]) == list(readings.load_readings())


@pytest.mark.parametrize("name", NAMES)
def test_a_record_the_reading_does_not_set_is_a_whole_number_of_rotor_periods(name):
    reading = readings.load_readings()[name]
    if "t_end" in reading.changes:
        pytest.skip("the reading sets its own record length")
    s = scenario_from_dict(copy.deepcopy(readings.scenario_document(reading)), origin=name)
    periods = s.settings.t_end * s.system.f_rot
    assert periods == pytest.approx(round(periods), abs=1e-9)
    # the nearest to the reference's 10 s
    assert abs(s.settings.t_end - 10.0) < 0.5 / s.system.f_rot


@pytest.mark.parametrize("scale", [0.8, 1.3])
def test_the_bpf_only_rescales_time_when_the_masses_follow_a1(scale):
    """With m2 = a1 / (2 pi BPF)^2 and the ratios of Table 1, the stiffnesses do not depend on
    the BPF and the masses go as 1 / BPF^2: in the time tau = 2 pi BPF t the equations are
    the same. So every displacement verdict is the same at any BPF (rotor speed at a fixed
    blade count), and accelerations go as BPF^2. Checked on the steady state of both
    absorbers, against the reference moved to another BPF by hand."""
    from ndva_study import steady_state_amplitudes
    from ndva_study.spectrum import acceleration_g

    ref = load_scenario(REFERENCE_SCENARIO)
    m = 1.0 / scale**2
    moved = ref.with_values(f=ref.system.f * scale, m1=ref.system.m1 * m, m2=ref.ndva.m2 * m,
                            t_end=ref.settings.t_end / scale)
    assert moved.dva.a1 == ref.dva.a1 and moved.system.k1 == ref.system.k1
    bpf = moved.system.BPF
    assert bpf == pytest.approx(scale * ref.system.BPF, rel=1e-15)
    for config in ("linear", "nonlinear"):
        x_ref = steady_state_amplitudes(ref, config)
        x_moved = steady_state_amplitudes(moved, config)
        np.testing.assert_allclose(x_moved, x_ref, rtol=1e-9, atol=0)
        np.testing.assert_allclose(acceleration_g(moved.system.f, x_moved),
                                   scale**2 * acceleration_g(ref.system.f, x_ref), rtol=1e-9)


def test_the_loss_factor_reading_at_0455_gives_the_papers_dva_attenuation():
    # The reading the README and data/readings.toml name for it: the DVA's steady state
    # at the BPF, exact (frequency response), is the paper's 67.1 % to its one decimal.
    from ndva_study.paper import REPORTED
    from ndva_study.studies.replication import dva_bpf_attenuation_exact

    s = readings.reading_scenario("loss_factor_0455")
    assert round(dva_bpf_attenuation_exact(s), 1) == REPORTED["dva_bpf"]
    assert round(dva_bpf_attenuation_exact(readings.reading_scenario("reference")), 1) != \
        REPORTED["dva_bpf"]
