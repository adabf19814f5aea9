"""Tests of ndva_study.studies.polish: the bounded Nelder-Mead on the GA's Eq. (12), against
the exact frequency response of a linear absorber and DOP853's periodic orbit."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from ndva_study import Absorber
from ndva_study.design.ga import optimiser_scenario
from ndva_study.design.genes import (
    design_to_genes,
    genes_to_design,
    load_bounds,
    with_fixed_mass_ratio,
)
from ndva_study.design.objective import evaluate
from ndva_study.frf import receptance_2dof
from ndva_study.paper import TABLE1
from ndva_study.paths import READINGS_RESULTS
from ndva_study.periodic import solve_periodic
from ndva_study.status import Status
from ndva_study.studies import polish as P
from ndva_study.studies.across_readings import read_reading_result

#: Strokes 10^6 x_ref and more: the cubic and quintic forces are 1e-12 of the linear one
#: at the stroke x_ref = F_BPF / a1, so the design is a linear absorber to the last digits.
LINEAR_LOG_X = (6.0, 7.0)


def _linear_box(ref, r):
    return dataclasses.replace(with_fixed_mass_ratio(load_bounds(), ref.mu), r=r,
                               log_x3=LINEAR_LOG_X, log_x5=LINEAR_LOG_X, a3_sign="positive")


def _linear_start(ref, r):
    return genes_to_design([[ref.mu, r, 6.5, 6.5]], ref, "positive")[0]


def _exact_eq12(ref, k2):
    # Eq. (12) with Eq. (13)'s weights from the complex receptance of the linear 2-DOF.
    sy, m2 = ref.system, ref.ndva.m2
    w = 2 * math.pi * np.asarray(sy.f)[:, None]
    c2 = 2 * ref.ndva.zeta2 * np.sqrt(m2 * k2)
    H = receptance_2dof(w, sy.m1, sy.k1, sy.c1, m2, k2[None, :], c2[None, :])
    return np.mean(np.abs(H) * np.asarray(sy.F0)[:, None], axis=0)


@pytest.fixture(scope="module")
def linear_polish(ref):
    return P.polish(_linear_start(ref, 2.0), ref, _linear_box(ref, (1.9, 2.4)))


def test_a_linear_absorber_is_polished_onto_the_optimum_of_a_dense_exact_scan(ref,
                                                                             linear_polish):
    # Between 1.9 and 2.4 x BPF a linear absorber has one minimum of Eq. (12) (tuned onto
    # the primary's resonance): the exact steady state on a dense grid of k2 finds it.
    m2, w = ref.ndva.m2, 2 * math.pi * ref.system.BPF
    k2 = m2 * (w * np.linspace(1.9, 2.4, 200001)) ** 2
    I = _exact_eq12(ref, k2)
    j = int(np.argmin(I))
    p = linear_polish
    assert 0 < j < k2.size - 1
    assert p.status is Status.OK and p.fixed == ("mu",)
    assert p.X[0] == p.start_X[0]                      # the mass is held
    assert p.X[1] == pytest.approx(k2[j], rel=2e-4)
    assert p.fitness == pytest.approx(I[j], rel=1e-4)
    assert p.fitness < 0.6 * p.start_fitness and p.gain == pytest.approx(
        1 - p.fitness / p.start_fitness)
    assert p.n_evals <= P.MAX_EVALS and p.converged and not p.active_bounds


def test_the_polish_is_deterministic_and_stays_in_its_box(ref, linear_polish):
    again = P.polish(_linear_start(ref, 2.0), ref, _linear_box(ref, (1.9, 2.4)))
    assert again == linear_polish
    box = _linear_box(ref, (1.9, 2.4))
    assert box.contains(linear_polish.genes)[0]
    np.testing.assert_allclose(design_to_genes(linear_polish.X, ref)[0], linear_polish.genes,
                               rtol=1e-12)


def test_without_a_gain_the_start_is_returned(ref):
    # From 1.28 to 1.3 x BPF (past the dip of the 5/rev tuning at 1.25) a linear
    # absorber's Eq. (12) only falls as r rises, towards the primary's resonance: from
    # r = 1.3, the box's top, every move is worse.
    r = np.linspace(1.28, 1.3, 101)
    k2 = ref.ndva.m2 * (2 * math.pi * ref.system.BPF * r) ** 2
    assert np.all(np.diff(_exact_eq12(ref, k2)) < 0)
    X0 = _linear_start(ref, 1.3)
    p = P.polish(X0, ref, _linear_box(ref, (1.28, 1.3)), fixed=("mu", "log_x3", "log_x5"))
    assert tuple(X0) == p.X and p.fitness == p.start_fitness and p.gain == 0.0
    assert "r = upper (1.3)" in p.active_bounds


def test_the_polished_reference_optimum_is_a_stable_periodic_orbit_under_dop853(
        ref, dop853_periodic):
    # The mass-free GA's best seed in the reference reading, polished: Newton on DOP853's
    # one-period map closes on a stable periodic orbit whose amplitudes give the polished
    # Eq. (12).
    saved = read_reading_result(READINGS_RESULTS / "reference.json")
    best = min(saved.ga["free"], key=lambda g: g["fitness"])
    p = P.polish(best["X"], ref, load_bounds())
    assert p.start_fitness == best["fitness"]      # the GA's own objective
    assert p.fitness < p.start_fitness and p.status is Status.OK
    ab = Absorber.from_design_row(p.X, ref.ndva.zeta2)
    guess = solve_periodic(ref, ab, steps_per_period=2 * ref.settings.steps_per_period)
    assert guess.converged, guess.message
    orbit = dop853_periodic(ref, ab, guess.y0)
    assert orbit.residual <= 1e-9 and np.max(np.abs(orbit.multipliers)) < 1.0
    assert float(np.mean(orbit.amplitudes)) == pytest.approx(p.fitness, rel=5e-4)
    # and it is what the GA's objective measures for it
    ev = evaluate([p.X], optimiser_scenario(ref))
    assert ev.status[0] == Status.OK and ev.fitness[0] == p.fitness


def test_the_equal_mass_box_keeps_its_mass(ref):
    saved = read_reading_result(READINGS_RESULTS / "reference.json")
    best = min(saved.ga["equal"], key=lambda g: g["fitness"])
    box = with_fixed_mass_ratio(load_bounds(), TABLE1["mu"])
    assert P.pinned_genes(box) == ("mu",) and P.pinned_genes(load_bounds()) == ()
    p = P.polish(best["X"], ref, box, max_evals=40)
    assert p.X[0] == pytest.approx(best["X"][0], rel=1e-14)     # m2, to rounding
    assert p.fitness <= p.start_fitness and p.n_evals <= 40


def test_bad_starts_and_settings_are_named(ref):
    box = _linear_box(ref, (1.9, 2.4))
    X0 = _linear_start(ref, 2.0)
    with pytest.raises(ValueError, match="outside the box"):
        P.polish(_linear_start(ref, 1.5), ref, box)
    with pytest.raises(ValueError, match="has not the box's sign"):
        P.polish(X0 * [1, 1, -1, 1], ref, box)
    with pytest.raises(ValueError, match="k_eff <= 0"):   # a softening spring, k_eff < 0
        P.polish([ref.ndva.m2, 2.2e5, -1e12, 1.0], ref, load_bounds())
    with pytest.raises(ValueError, match="fixed: expected gene names"):
        P.polish(X0, ref, box, fixed=("m2",))
    with pytest.raises(ValueError, match="max_evals"):
        P.polish(X0, ref, box, max_evals=0)
    with pytest.raises(ValueError, match="one design"):
        P.polish([X0, X0], ref, box)
