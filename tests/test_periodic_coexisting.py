"""Coexisting periodic states (ndva_study.periodic.coexisting) against scipy's DOP853: each
is a periodic orbit of Eq. (10)-(11), and an unstable one grows as its Floquet multiplier."""

from __future__ import annotations

import numpy as np
import pytest

from ndva_study.periodic import find_coexisting, monodromy, solve_periodic


def test_reference_ndva_has_two_coexisting_stable_solutions(ref, coexisting, dop853_flow):
    stable = [s for s in coexisting.solutions if s.stable]
    assert len(stable) >= 2
    small, large = stable[0], stable[-1]
    assert large.stroke > 2.0 * small.stroke
    bpf = ref.system.bpf_index
    assert abs(large.amplitudes[bpf] / small.amplitudes[bpf] - 1.0) > 0.5
    # each is a true periodic orbit of Eq. (10)-(11), not an artefact of the RK4 map
    for s in (small, large):
        yT = dop853_flow.flow(ref, "nonlinear", s.y0).y[:, -1]
        assert np.max(np.abs(yT - s.y0) / dop853_flow.scales(s.y0)) < 1e-3
    # the one the paper's simulation from rest reaches is the small-stroke one
    rest = solve_periodic(ref, "nonlinear", guess="rest")
    assert rest.stroke == pytest.approx(small.stroke, rel=1e-6)


def test_unstable_solution_perturbation_grows_as_its_multiplier(ref, dop853_flow):
    s = ref.with_rotor_speed(1.05)
    found = find_coexisting(s, "nonlinear", n_starts=48, seed=0)
    unstable = [x for x in found.solutions if not x.stable]
    assert unstable, "expected a saddle between the two stable branches"
    u = unstable[0]
    assert u.instability == "fold"
    _, Phi = monodromy(s, "nonlinear", u.y0, steps_per_period=u.steps_per_period)
    lam, V = np.linalg.eig(Phi)
    k = int(np.argmax(np.abs(lam)))
    v = np.real(V[:, k])
    sc = dop853_flow.scales(u.y0)
    d0 = 1e-7 * v / np.max(np.abs(v / sc))  # an eigenvector, 1e-7 of the orbit
    base = dop853_flow.flow(s, "nonlinear", u.y0).y[:, -1]
    pert = dop853_flow.flow(s, "nonlinear", u.y0 + d0).y[:, -1]
    growth = np.linalg.norm((pert - base) / sc) / np.linalg.norm(d0 / sc)
    assert growth == pytest.approx(abs(lam[k]), rel=0.05)
    assert growth > 1.0


def test_bad_input_names_the_field(ref):
    with pytest.raises(ValueError, match="n_starts"):
        find_coexisting(ref, "nonlinear", n_starts=0)
    with pytest.raises(ValueError, match="spread"):
        find_coexisting(ref, "nonlinear", spread=-1.0)
    with pytest.raises(ValueError, match="none"):
        find_coexisting(ref, "none")
