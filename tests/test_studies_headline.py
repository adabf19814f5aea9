"""The headline reading (ndva_study.studies.headline): the criteria on hand-built readings, in
their order, and the committed readings' headline against the bare section's closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ndva_study.errors import DataError
from ndva_study.paths import READINGS_RESULTS
from ndva_study.readings import load_readings, plausibility_weights, reading_scenario
from ndva_study.studies import headline as H
from ndva_study.studies.prior import load_prior
from ndva_study.studies.reading_result import ReadingResult, read_reading_results

ROTOR = [100, 100, 100, 1000, 100, 100, 100, 250, 100, 100, 100]


def _reading(name, bare_g, F0=ROTOR, n_blades=4):
    return ReadingResult(name=name, statement="", scenario={"F0": list(F0), "n_blades": n_blades},
                         designs=None, verdicts=None, accelerations=None,
                         signature={"bare_peak_g": bare_g}, ga={}, settings={})


@pytest.mark.parametrize(("F0", "n", "shaped"), [
    (ROTOR, 4, True),
    ([1000] * 11, 4, False),  # equal forces: no harmonic leads
    ([100, 100, 100, 1000, 100, 100, 100, 100, 100, 100, 100], 4, False),  # 2N/rev no higher
    ([100, 100, 100, 1000, 100, 100, 100, 250, 300, 100, 100], 4, False),  # 9/rev above 2N
    ([100, 100, 100, 250, 100, 100, 100, 1000, 100, 100, 100], 4, False),  # 2N above N
    ([100] * 6 + [1000] + [100] * 4, 7, True),  # 14/rev beyond the 11 harmonics
])
def test_a_rotor_spectrum_is_n_per_rev_first_then_twice_it(F0, n, shaped):
    assert H.rotor_shaped(F0, n) is shaped


def test_a_blade_count_beyond_the_harmonics_is_named():
    with pytest.raises(DataError, match="n_blades = 12"):
        H.rotor_shaped(ROTOR, 12)


def test_the_criteria_apply_in_their_order():
    results = {"loud": _reading("loud", 7.4),  # the heaviest weight, but several g
               "flat": _reading("flat", 0.05, F0=[10] * 11),  # quiet, no rotor spectrum
               "a": _reading("a", 0.15), "b": _reading("b", 0.10), "c": _reading("c", 0.12)}
    weights = {"loud": 1.0, "flat": 0.9, "a": 0.6, "b": 0.6, "c": 0.5}
    h = H.headline_reading(results, weights, 0.2)
    assert h.within_bound == ("flat", "a", "b", "c")
    assert h.rotor_shaped == ("a", "b", "c")
    # a and b tie on weight: the lower bare level decides.
    assert (h.name, h.weight, h.bare_peak_g, h.tied) == ("b", 0.6, 0.10, ("a",))
    # A laxer bound lets the loud reading in, and its weight wins.
    assert H.headline_reading(results, weights, 10.0).name == "loud"


def test_no_reading_meeting_the_criteria_or_a_bad_bound_is_an_error():
    results = {"loud": _reading("loud", 7.4)}
    with pytest.raises(DataError, match=r"no reading keeps the bare section within 0\.2 g"):
        H.headline_reading(results, {"loud": 1.0}, 0.2)
    with pytest.raises(DataError, match="limit_g = -1"):
        H.headline_reading(results, {"loud": 1.0}, -1.0)
    with pytest.raises(DataError, match="reading 'loud' has no plausibility weight"):
        H.headline_reading(results, {}, 0.2)


def test_the_committed_headline_is_within_the_bound_by_the_closed_form():
    defined = load_readings()
    results = read_reading_results(READINGS_RESULTS, defined)
    limit = load_prior().limit_g
    h = H.headline_reading(results, plausibility_weights(defined), limit)
    s = reading_scenario(h.name).system
    # The bare primary's steady state is its receptance exactly: a = w^2 |H1(w)| F / g0.
    w = 2 * math.pi * np.asarray(s.f)
    H1 = 1.0 / np.abs(s.k1 - s.m1 * w**2 + 1j * s.c1 * w)
    a_g = w**2 * H1 * np.asarray(s.F0) / 9.80665
    assert a_g.max() <= limit
    # The saved level is the fast path's steady state: RK4, good to about 1e-4.
    assert math.isclose(a_g.max(), h.bare_peak_g, rel_tol=1e-4)
    # The literal reading is not the headline: several g at 8/rev.
    lit = reading_scenario(H.LITERAL).system
    wl = 2 * math.pi * np.asarray(lit.f)
    a_lit = wl**2 * np.asarray(lit.F0) / np.abs(lit.k1 - lit.m1 * wl**2 + 1j * lit.c1 * wl)
    assert a_lit.max() / 9.80665 > 1.0 and h.name != H.LITERAL
