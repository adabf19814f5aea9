"""The explorer's menus: the readings and the absorbers it offers, against the files."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from ndva_study import design
from ndva_study import explorer as ex
from ndva_study.design import read_ga_result
from ndva_study.scenario import ScenarioError


def test_ga_designs_are_the_saved_best_designs(reference):
    designs = ex.ga_designs()
    assert designs, "data/results/ga_*_best.json: expected at least one saved GA design"
    for label, path in designs.items():
        assert label in ex.absorber_choices()
        ab = ex.absorber_of(label, reference)
        np.testing.assert_array_equal([ab.m2, ab.a1, ab.a3, ab.a5],
                                      read_ga_result(path).best_X)
        assert ab.zeta2 == reference.ndva.zeta2


def test_typed_in_absorbers_are_checked_field_by_field(reference):
    typed = {"m2": 20.0, "a1": 2.0e5, "a3": 0.0, "a5": 0.0}
    ab = ex.absorber_of(ex.TYPED_IN, reference, typed)
    assert (ab.m2, ab.a1, ab.a3, ab.a5, ab.zeta2) == (20.0, 2.0e5, 0.0, 0.0, reference.ndva.zeta2)
    with pytest.raises(ScenarioError, match=r"m2: expected a positive finite value, got -1"):
        ex.absorber_of(ex.TYPED_IN, reference, {**typed, "m2": -1.0})
    with pytest.raises(ValueError, match=r"needs m2, a1, a3 and a5; missing \['a5'\]"):
        ex.absorber_of(ex.TYPED_IN, reference, {k: typed[k] for k in ("m2", "a1", "a3")})
    with pytest.raises(ValueError, match=r"absorber: unknown choice 'NDVA'; expected one of "
                                         r"\['DVA', 'Table 1 NDVA'"):
        ex.absorber_of("NDVA", reference)


def test_scenario_files_lists_every_reading(tmp_path):
    with pytest.raises(ValueError, match=r"expected \*.toml files in .*found none"):
        ex.scenario_files(tmp_path)
    shutil.copy(ex.SCENARIOS_DIR / "reference.toml", tmp_path / "reference.toml")
    shutil.copy(ex.SCENARIOS_DIR / "reference.toml", tmp_path / "another.toml")
    assert list(ex.scenario_files(tmp_path)) == ["another", "reference"]
    assert "reference" in ex.scenario_files()



def test_the_menu_names_the_absorbers_as_the_design_does(reference):
    # One name per absorber in the study: the comparison tables' labels.
    assert (ex.DVA, ex.TABLE1_NDVA) == (design.DVA, design.TABLE1_NDVA)
    choices = ex.absorber_choices()
    assert choices[:2] == [design.DVA, design.TABLE1_NDVA] and choices[-1] == ex.TYPED_IN
    assert choices[2:-1] == list(ex.ga_designs())
    dva = ex.absorber_of(ex.DVA, reference)
    assert (dva.m2, dva.a1, dva.is_linear) == (reference.ndva.m2, reference.dva.a1, True)
    typed = ex.absorber_of(ex.TYPED_IN, reference, dict(zip(
        ex.ABSORBER_KEYS, (18.0, 2.2e5, -8e9, 2.4e14), strict=True)))
    assert typed.design_row == (18.0, 2.2e5, -8e9, 2.4e14)
