"""A reading's GA runs (ndva_study.studies.reading_ga): the box each variant runs in, and the
record a reading saves of a run."""

from __future__ import annotations

import math

import pytest

from ndva_study.design.genes import load_bounds
from ndva_study.paper import TABLE1
from ndva_study.scenario import load_scenario, reference_scenario_path
from ndva_study.studies import reading_ga as RG


@pytest.fixture(scope="module")
def reference():
    return load_scenario(reference_scenario_path())


def test_the_equal_mass_variant_pins_the_mass_ratio_to_table_1(reference):
    bounds = load_bounds()
    s, b = RG.variant_setup(reference, "equal", bounds)
    # The paper's 0.055 (Table 1), as m2 / m1 of the scenario and as the pinned gene.
    assert math.isclose(s.ndva.m2 / s.system.m1, TABLE1["mu"], rel_tol=1e-12)
    # pymoo needs lower < upper: a band of 1e-6 of mu just below it, never heavier.
    assert b.xu[0] == TABLE1["mu"] and math.isclose(b.xl[0], TABLE1["mu"] * (1 - 1e-6),
                                                    rel_tol=1e-12)
    assert (b.xl[1:] == bounds.xl[1:]).all() and (b.xu[1:] == bounds.xu[1:]).all()


def test_the_free_mass_variant_keeps_the_reading_and_the_whole_box(reference):
    bounds = load_bounds()
    s, b = RG.variant_setup(reference, "free", bounds)
    assert s is reference and b is bounds and b.xl[0] < b.xu[0]


def test_an_unknown_variant_is_named_with_the_expected_ones(reference):
    with pytest.raises(ValueError, match=r"variant = 'heavy': expected one of \('equal', "):
        RG.variant_setup(reference, "heavy")
