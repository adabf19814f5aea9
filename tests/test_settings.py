"""Solver settings: every value outside its meaningful range is refused, naming the field."""

from __future__ import annotations

import dataclasses
import math

import pytest

from ndva_study import ScenarioError, SolverSettings
from ndva_study.settings import START_PERTURBATION_RANGE


def test_the_defaults_are_valid_and_frozen():
    s = SolverSettings()
    assert s.steps_per_period == 512 and s.max_windows == 20
    with pytest.raises(dataclasses.FrozenInstanceError):
        s.t_end = 1.0  # type: ignore[misc]
    assert SolverSettings.unit("steady_atol") == "m" and SolverSettings.unit("t_end") == "s"


@pytest.mark.parametrize("key, value, words", [
    ("t_end", 0.0, r"^t_end: expected a positive value \(s\), got 0.0"),
    ("t_end", math.inf, r"^t_end: expected a finite number"),
    ("steps_per_period", 0, r"^steps_per_period: expected a positive whole number"),
    ("steps_per_period", 512.0, r"^steps_per_period: expected a positive whole number"),
    ("window_periods", True, r"^window_periods: expected a positive whole number"),
    ("max_windows", 2, r"^max_windows: expected at least 3"),
    ("steady_rtol", 1.0, r"^steady_rtol: expected a relative tolerance below 1"),
    ("steady_atol", -1e-10, r"^steady_atol: expected a positive value \(m\)"),
    ("periodic_tol", 1.0, r"^periodic_tol: expected a fraction of the state's range below 1"),
    ("sensitivity_limit", 1.0, r"^sensitivity_limit: expected a finite growth factor above 1"),
    ("start_perturbation", 1e-16, r"^start_perturbation: expected a displacement from 1e-15 m"),
    ("start_perturbation", 2e-6, r"^start_perturbation: expected a displacement"),
    ("settle_time_constants", "12", r"^settle_time_constants: expected a number \(-\)"),
])
def test_bad_settings_name_their_field(key, value, words):
    with pytest.raises(ScenarioError, match=words):
        SolverSettings(**{key: value})


@pytest.mark.parametrize("value", START_PERTURBATION_RANGE)
def test_the_ends_of_the_start_perturbation_range_are_accepted(value):
    assert SolverSettings(start_perturbation=value).start_perturbation == value
