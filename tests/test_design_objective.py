"""Eq. (12)–(13) and the k_eff constraint (ndva_study.design.objective) against exact
linear results, brute force and the whole-record FFT; invalid candidates flagged."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ndva_study import design as O
from ndva_study.frf import linear_amplitudes
from ndva_study.model import Absorber, k_eff
from ndva_study.spectrum import record_amplitudes
from ndva_study.status import Status
from ndva_study.steady import steady_state_amplitudes

TABLE1_A = (2.21e5, -8.1e9, 2.45e14)




def _candidates(s):
    """Table 1 NDVA, the BPF-tuned DVA and a milder NDVA, rows (m2, a1, a3, a5)."""
    return np.array([
        [s.ndva.m2, *TABLE1_A],
        [s.ndva.m2, s.dva.a1, 0.0, 0.0],
        [1.2 * s.ndva.m2, 1.1 * s.dva.a1, -2.0e9, 1.0e14],
    ])


def test_fitness_is_eq12_of_steady_state_amplitudes_with_equal_weights(ref):
    X = _candidates(ref)
    I = O.fitness(X, ref)
    for row, value in zip(X, I, strict=True):
        A = steady_state_amplitudes(ref, Absorber(row[0], ref.ndva.zeta2, *row[1:]))
        assert value == pytest.approx(sum(a / 11.0 for a in A), rel=1e-12)


def test_fitness_is_eq12_with_non_uniform_weights(ref):
    X = _candidates(ref)
    w = np.random.default_rng(7).uniform(0.0, 3.0, ref.system.f.size)
    I = O.fitness(X, ref, weights=w)
    bpf_only = O.fitness(X, ref, weights=np.eye(ref.system.f.size)[ref.system.bpf_index])
    for i, row in enumerate(X):
        A = steady_state_amplitudes(ref, Absorber(row[0], ref.ndva.zeta2, *row[1:]))
        assert I[i] == pytest.approx(sum(wi * a for wi, a in zip(w, A, strict=True)), rel=1e-12)
        assert bpf_only[i] == pytest.approx(A[ref.system.bpf_index], rel=1e-12)


def test_default_weights_are_eq13(ref):
    X = _candidates(ref)[:1]
    assert O.fitness(X, ref)[0] == O.fitness(X, ref, weights=[1 / 11] * 11)[0]
    np.testing.assert_array_equal(O.equal_weights(ref), np.full(11, 1 / 11))


def test_fitness_of_linear_dva_matches_exact_frf(ref):
    # Independent truth: the 2-DOF receptance; Eq. (12) of the exact amplitudes.
    dva = Absorber(ref.ndva.m2, ref.ndva.zeta2, ref.dva.a1)
    exact = linear_amplitudes(ref, dva).mean()
    assert O.fitness([ref.dva.design_row], ref)[0] == pytest.approx(exact, rel=1e-3)


def test_record_measurement_is_eq12_of_whole_record_fft(ref):
    X = _candidates(ref)[:2]
    I = O.fitness(X, ref, measurement="record")
    for row, value in zip(X, I, strict=True):
        A = record_amplitudes(ref, Absorber(row[0], ref.ndva.zeta2, *row[1:]))
        assert value == pytest.approx(A.mean(), rel=1e-12)


def test_unknown_measurement_is_rejected(ref):
    with pytest.raises(ValueError, match="measurement"):
        O.fitness(_candidates(ref)[:1], ref, measurement="fft")


@pytest.mark.parametrize("weights, why", [
    ([-0.1] + [0.1] * 10, "non-negative"),
    ([math.nan] + [0.1] * 10, "finite"),
    ([math.inf] + [0.1] * 10, "finite"),
    ([0.1] * 10, "11 values"),
    ([0.1] * 12, "11 values"),
    ([[0.1] * 11], "11 values"),
    ([0.0] * 11, "positive"),
    (["a"] * 11, "non-negative numbers"),
])
def test_bad_weights_raise_naming_weights(ref, weights, why):
    with pytest.raises(ValueError, match="weights") as err:
        O.fitness(_candidates(ref)[:1], ref, weights=weights)
    assert why in str(err.value)


def test_invalid_candidates_are_flagged_not_crashed_on(ref):
    m2 = ref.ndva.m2
    valid = [m2, *TABLE1_A]
    X = np.array([
        valid,
        [m2, 2.21e5, -1.0e11, 1.0e14],   # 9 a3^2 > 20 a1 a5: k_eff < 0 near 2.6 mm
        [m2, 2.21e5, -1.0e9, 0.0],       # unbounded softening
        [m2, 2.21e5, 0.0, -1.0e14],      # a5 < 0: softens without bound at large stroke
        [-1.0, 2.21e5, 0.0, 0.0],        # m2 < 0
        [0.0, 2.21e5, 0.0, 0.0],         # m2 = 0
        [math.nan, 2.21e5, 0.0, 0.0],
        [m2, math.inf, 0.0, 0.0],
        [m2, -2.21e5, 0.0, 0.0],         # a1 < 0
        [m2, 1.0e12, 0.0, 0.0],          # omega dt ~ 100: RK4 blows up
    ])
    ev = O.evaluate(X, ref)
    assert ev.valid.tolist() == [True] + [False] * 9
    assert np.isfinite(ev.fitness[0]) and np.all(np.isinf(ev.fitness[1:]))
    assert ev.status[:-1].tolist() == [0, 3, 3] + [Status.INVALID] * 6
    assert ev.status[-1] in (2, 4)  # diverged, or under-resolved at every refinement
    # The valid row is the same whatever shares its batch.
    assert ev.fitness[0] == O.fitness([valid], ref)[0]


def test_not_converged_is_rejected_by_default_and_kept_on_request(ref):
    # Half a time constant of settling and three windows: the DVA is still approaching.
    s = ref.with_values(settle_time_constants=0.5, max_windows=3)
    X = [[s.ndva.m2, s.dva.a1, 0.0, 0.0]]
    rej = O.evaluate(X, s)
    keep = O.evaluate(X, s, not_converged="keep")
    assert rej.status[0] == Status.NOT_CONVERGED and not rej.valid[0]
    assert np.isinf(rej.fitness[0])
    assert keep.valid[0] and keep.fitness[0] == pytest.approx(keep.amplitudes[0].mean())
    with pytest.raises(ValueError, match="not_converged"):
        O.evaluate(X, s, not_converged="maybe")


def test_a_capped_settling_is_rejected_by_default_and_kept_with_not_converged(ref):
    # Undamped: no settling is long enough, it stops at its cap, and the windows find no
    # steady state. Like a run still approaching, it is kept only on request.
    s = ref.with_values(zeta1=0.0, zeta2=0.0, max_windows=3)
    X = [[s.ndva.m2, s.dva.a1, 0.0, 0.0]]
    rej = O.evaluate(X, s)
    keep = O.evaluate(X, s, not_converged="keep")
    assert rej.status[0] == Status.SETTLING_CAPPED and not rej.valid[0]
    assert np.isinf(rej.fitness[0])
    assert keep.valid[0] and keep.fitness[0] == pytest.approx(keep.amplitudes[0].mean())


def test_a_response_that_is_not_periodic_is_rejected_unless_kept_for_display(ref):
    # The period-doubled GA optimum of data/rejected_designs.toml.
    X = [O.read_rejected_designs()["ga_reference_seed0"]["X"]]
    rej = O.evaluate(X, ref)
    shown = O.evaluate(X, ref, not_periodic="keep", not_converged="keep")
    assert rej.status[0] in (Status.SENSITIVE, Status.NOT_PERIODIC) and not rej.valid[0]
    assert shown.status[0] == Status.NOT_PERIODIC and shown.valid[0]


def test_k_eff_constraint_agrees_with_brute_force_minimum(ref):
    # Independent truth: min of k_eff(x) = a1 + 3 a3 x^2 + 5 a5 x^4 on a fine stroke grid.
    rng = np.random.default_rng(5)
    b = O.load_bounds()
    g = b.xl + rng.random((200, 4)) * (b.xu - b.xl)
    X = O.genes_to_design(g, ref)
    G0 = O.k_eff_constraint(X)
    for (_, a1, a3, a5), g0 in zip(X, G0, strict=True):
        x_soft = math.sqrt(-3 * a3 / (10 * a5))
        x = np.linspace(0, 3 * x_soft, 20001)
        kmin = k_eff(x, a1, a3, a5).min()
        if abs(g0) > 1e-6:
            assert (kmin > 0) == (g0 < 0)
    # In genes the condition reads log_x5 - log_x3 < log10(20/9) / 4.
    np.testing.assert_array_equal(G0 < 0, g[:, 3] - g[:, 2] < math.log10(20 / 9) / 4)


def test_k_eff_margin_tightens_the_constraint():
    a1, a3, a5 = 2.0e5, -3.0e9, 1.0e14
    x = np.linspace(0.0, 0.02, 200001)
    reserve = k_eff(x, a1, a3, a5).min() / a1  # brute force: 0.7975
    for margin in (0.0, 0.5, 0.79, 0.80, 0.9):
        assert (O.k_eff_constraint([[20.0, a1, a3, a5]], margin)[0] <= 0) == (reserve >= margin)


def test_relative_weights_make_eq12_the_mean_relative_amplitude(reference):
    from ndva_study.design import fitness, normalised_weights
    from ndva_study.frf import linear_amplitudes
    # For the DVA, the mean relative amplitude is the mean of |H_dva / H_alone| at the f_i
    # from the exact FRF (an independent truth; the fitness comes from time integration).
    X = np.array([[reference.ndva.m2, reference.dva.a1, 0.0, 0.0]])
    w = normalised_weights(reference)
    A = linear_amplitudes(reference, "linear")
    A0 = linear_amplitudes(reference, "none")
    assert fitness(X, reference, w)[0] == pytest.approx(np.mean(A / A0), rel=1e-4)


@pytest.mark.parametrize("margin", [1.0, -0.5, "x"])
def test_k_eff_margin_outside_0_1_is_refused(reference, margin):
    X = np.array([[reference.ndva.m2, reference.dva.a1, 0.0, 0.0]])
    with pytest.raises(ValueError, match="k_eff_margin"):
        O.fitness(X, reference, k_eff_margin=margin)
