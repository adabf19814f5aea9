"""The periodic steady state: fast against reference, settling, statuses and the window rule."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numba import njit
from scipy.integrate import solve_ivp

from ndva_study import (
    Absorber,
    ScenarioError,
    SteadyStateWarning,
    absorber_for,
    linear_amplitudes,
    steady_state,
    steady_state_batch,
)
from ndva_study import _kernels as K
from ndva_study import steady as steady_module
from ndva_study.design.comparison import read_rejected_designs
from ndva_study.model import equations_of_motion, k_eff
from ndva_study.periodic import linear_guess, solve_periodic
from ndva_study.simulate import random_candidates
from ndva_study.status import Status
from ndva_study.steady import _steady_kernel, settle_periods

OK, NOT_CONVERGED, DIVERGED, NEGATIVE_STIFFNESS, UNDER_RESOLVED, NOT_PERIODIC = range(6)


def _row(ab: Absorber) -> np.ndarray:
    return np.array([ab.kernel_row])


# -- fast path against the reference path (DOP853, rtol 1e-10), real convergence checks ---


def _assert_paths_agree(scenario, absorber):
    """The fast RK4 steady state against the same procedure on scipy's DOP853.

    Both run the study's own settling, windows, per-harmonic convergence test and
    one-period return test; only the integrator differs.
    """
    fast = steady_state(scenario, absorber, method="fast")
    ref = steady_state(scenario, absorber, method="reference", solver="DOP853", rtol=1e-10,
                       atol=1e-14)
    assert fast.status is ref.status is Status.OK
    assert fast.return_residual <= scenario.settings.periodic_tol
    assert ref.return_residual <= scenario.settings.periodic_tol
    assert fast.windows == ref.windows and fast.t_settle == pytest.approx(ref.t_settle)
    np.testing.assert_allclose(fast.amplitudes, ref.amplitudes, rtol=2e-4)
    if not math.isnan(ref.stroke):
        assert fast.stroke == pytest.approx(ref.stroke, rel=2e-4)
    return fast


@pytest.mark.parametrize("configuration", ["linear", "nonlinear"])
def test_fast_path_matches_reference_path_on_the_reference_scenario(reference, configuration):
    fast = _assert_paths_agree(reference, configuration)
    if configuration == "nonlinear":
        assert fast.stroke > 1e-3  # through the softening region (k_eff minimum at 3.2 mm)


def test_fast_path_matches_reference_path_on_a_changed_scenario(reference):
    s = reference.with_force_scale(0.7).with_values(k1=0.8 * reference.system.k1,
                            m1=1.1 * reference.system.m1, zeta2=0.01, a1=0.9 * reference.ndva.a1)
    _assert_paths_agree(s, "nonlinear")


@pytest.mark.parametrize("i", range(3))
def test_fast_path_matches_reference_path_on_random_ndvas(reference, random_candidates, i):
    # Three of the seeded candidates with a T-periodic response (the others of the set
    # are period-doubled or chaotic: both paths must then say so, see below).
    P = random_candidates(reference, 8, seed=2026)
    rows = [j for j in range(8)
            if steady_state_batch(reference, P[j:j + 1]).status[0] == OK][:3]
    ab = Absorber(*P[rows[i]])
    fast = _assert_paths_agree(reference, ab)
    # The candidates are driven into their nonlinear range: over the strokes reached,
    # the tangent stiffness k_eff (Eq. (8)) departs from a1 by more than 5 %.
    x = np.linspace(0.0, fast.stroke, 201)
    assert np.max(np.abs(k_eff(x, ab.a1, ab.a3, ab.a5) / ab.a1 - 1.0)) > 0.05


# -- batching ----------------------------------------------------------------------------


def test_batched_result_equals_one_at_a_time(reference, random_candidates):
    P = np.vstack([random_candidates(reference, 5, seed=7),
                   [[reference.ndva.m2, reference.ndva.zeta2, reference.dva.a1, 0.0, 0.0]]])
    batch = steady_state_batch(reference, P)
    small_chunks = steady_state_batch(reference, P, chunk=2)
    for i in range(P.shape[0]):
        one = steady_state_batch(reference, P[i:i + 1])
        np.testing.assert_array_equal(batch.amplitudes[i], one.amplitudes[0])
        assert batch.status[i] == one.status[0]
        assert batch.windows[i] == one.windows[0]
        assert batch.stroke[i] == one.stroke[0]
    np.testing.assert_array_equal(batch.amplitudes, small_chunks.amplitudes)
    np.testing.assert_array_equal(batch.status, small_chunks.status)


def test_batch_of_the_primary_alone_is_its_exact_frequency_response(reference):
    b = steady_state_batch(reference, np.zeros((3, 5)), has_absorber=False)
    assert np.all(b.converged)
    exact = linear_amplitudes(reference, "none")
    for row in b.amplitudes:
        np.testing.assert_allclose(row, exact, rtol=1e-4)


# -- failures are reported, not returned as numbers --------------------------------------


def test_a_stiff_absorber_is_refined_until_resolved_and_then_exact(reference):
    # Linear absorber at ~190 Hz: under-resolved at 512 steps per period, resolved at 1024.
    ab = Absorber(reference.ndva.m2, 0.02, reference.ndva.m2 * (2 * math.pi * 190.0) ** 2)
    b = steady_state_batch(reference, _row(ab))
    assert b.status[0] == OK and b.steps_per_period[0] > reference.settings.steps_per_period
    np.testing.assert_allclose(b.amplitudes[0], linear_amplitudes(reference, ab), rtol=5e-3)


@pytest.mark.parametrize("column, value, key", [(0, 0.0, "m2"), (0, math.nan, "m2"),
                                                 (1, -0.1, "zeta2"), (4, math.inf, "a5")])
def test_malformed_rows_raise_a_clear_error(reference, column, value, key):
    P = np.array([absorber_for(reference, "nonlinear").kernel_row] * 2)
    P[1, column] = value
    with pytest.raises(ValueError, match=rf"P\[1\]: {key}={value!r}"):
        steady_state_batch(reference, P)
    with pytest.raises(ValueError, match="shape"):
        steady_state_batch(reference, P[:, :4])


# -- settling and convergence ------------------------------------------------------------


@pytest.mark.parametrize("configuration", ["none", "linear", "nonlinear"])
def test_halving_the_damping_doubles_the_settling(reference, configuration):
    light = reference.with_values(zeta1=reference.system.zeta1 / 2, zeta2=reference.ndva.zeta2 / 2)
    t0 = steady_state(reference, configuration).t_settle
    t1 = steady_state(light, configuration).t_settle
    assert t1 / t0 == pytest.approx(2.0, rel=0.02)


def test_settling_of_the_primary_alone_is_its_closed_form(reference):
    # The primary's free decay is exp(-zeta1 omega_n t): 12 time constants, whole periods.
    s = reference
    t_settle = steady_state(s, "none").t_settle
    expected = s.settings.settle_time_constants / (s.system.zeta1 * s.system.omega_n)
    assert expected <= t_settle < expected + 1.0 / s.system.f_rot


def test_the_settled_transient_is_what_the_settling_promises(reference):
    # Independent: DOP853 from rest over the settling the fast path discards, against the
    # exact periodic state of the linear DVA (complex FRF, no time stepping). What is left
    # of the transient is of the order of e^-settle_time_constants of the periodic state.
    ab = absorber_for(reference, "linear")
    n = settle_periods(reference, _row(ab))[0]
    yp = linear_guess(reference, "linear")
    span = (0.0, n / reference.system.f_rot)
    sol = solve_ivp(equations_of_motion(reference.system, ab), span, np.zeros(4),
                    method="DOP853", rtol=1e-11, atol=1e-16)
    sx, sv = max(abs(yp[0]), abs(yp[2])), max(abs(yp[1]), abs(yp[3]))
    left = np.abs(sol.y[:, -1] - yp) / np.array([sx, sv, sx, sv])
    bound = math.exp(-reference.settings.settle_time_constants)
    assert np.max(left) <= 3.0 * bound          # long enough
    assert np.max(left) >= 0.2 * bound          # and not needlessly longer


@pytest.mark.parametrize("configuration", [
    "none",         # resonance on 8/rev: the response grows forever
    "linear",       # free modes between the harmonics never decay
    "nonlinear",
])
def test_an_undamped_system_is_not_a_steady_state_and_says_so(reference, configuration):
    # No decay: the settling stops at its cap, and the windows, which would call the
    # response not converged or not periodic, have no settled response to judge.
    s = reference.with_values(zeta1=0.0, zeta2=0.0)
    with pytest.warns(SteadyStateWarning, match="settling capped.*a mode that does not decay"):
        res = steady_state(s, configuration)
    assert res.status is Status.SETTLING_CAPPED and not res.converged
    assert res.windows == s.settings.max_windows
    assert res.t_settle > 100.0  # no decay: the longest settling, not the shortest


def test_a_run_whose_settling_reached_the_cap_is_settling_capped(reference):
    # A rotor 1000 times faster: 8 time constants of the primary's decay are 31831 rotor
    # periods, and the settling stops at 4000, one time constant. The decay barely moves
    # the harmonics from one 8-period window to the next, so the windows alone would call
    # the bare primary "not periodic", a subharmonic it does not have.
    s = reference.with_rotor_speed(1000.0)
    P = _row(Absorber(1.0, 0.0, 1.0))
    b = steady_state_batch(s, P, has_absorber=False)
    assert b.settle_periods[0] == 4000
    assert b.status[0] == Status.SETTLING_CAPPED and b.valid[0] and not b.converged[0]
    assert np.all(np.isfinite(b.amplitudes))
    # Asked for just below the cap, the same settling is the windows' to judge.
    below = s.with_values(settle_time_constants=1.0)
    assert settle_periods(below, P, False)[0] < 4000
    assert steady_state_batch(below, P, has_absorber=False).status[0] == NOT_PERIODIC


def test_too_few_windows_is_refused(reference):
    with pytest.raises(ScenarioError, match="max_windows: expected at least 3"):
        reference.with_values(max_windows=2)


@pytest.mark.parametrize("configuration", ["none", "linear", "nonlinear"])
def test_a_run_stopped_while_approaching_is_not_converged_but_valid(reference, configuration):
    # Half a time constant of settling and three windows: still approaching.
    s = reference.with_values(settle_time_constants=0.5, max_windows=3)
    P = _row(absorber_for(s, configuration) or Absorber(1.0, 0.0, 1.0))
    b = steady_state_batch(s, P, has_absorber=configuration != "none")
    assert b.status[0] == NOT_CONVERGED and b.valid[0] and not b.converged[0]
    assert b.change[0] > 1.0
    assert np.all(np.isfinite(b.amplitudes))


def test_a_row_stopped_before_its_first_window_has_no_amplitudes(reference):
    # The old seed-2 GA optimum separates from its twin during the settling
    # (data/rejected_designs.toml): with stop_sensitive it stops there, before any window
    # has measured it, among ordinary rows of the same batch.
    X = read_rejected_designs()["ga_reference_seed2"]["X"]
    chaotic = Absorber.from_design_row(X, reference.ndva.zeta2).kernel_row
    P = np.array([chaotic, _row(absorber_for(reference, "nonlinear"))[0], chaotic])
    b = steady_state_batch(reference, P, stop_sensitive=True)
    assert list(b.status) == [Status.SENSITIVE, Status.OK, Status.SENSITIVE]
    assert list(b.windows[[0, 2]]) == [0, 0]
    assert np.all(np.isnan(b.amplitudes[[0, 2]]))
    # The ordinary row is unaffected: the same amplitudes as when computed alone.
    alone = steady_state_batch(reference, P[1:2], stop_sensitive=True).amplitudes[0]
    np.testing.assert_array_equal(b.amplitudes[1], alone)


def test_a_twin_that_closes_in_before_it_separates_is_still_sensitive(reference):
    # A GA-range NDVA (mass ratio 0.09) whose start-up first contracts a perturbation of
    # the absorber to about 1 % of its size within two rotor periods, then amplifies it
    # chaotically. A twin that came that close has not merged with the run from rest: a
    # merge rule loose enough to drop it (at a tenth of the start perturbation) would call
    # this design "ok".
    ab = Absorber(31.47397286935779, reference.ndva.zeta2, 180255.01983425766,
                  -333839821.80049753, 8.80353203091181e16)
    # Independent: DOP853 from rest and from the absorber displaced by the start
    # perturbation, their separation at the rotor-period boundaries where the twin is read.
    T = 1.0 / reference.system.f_rot
    t = np.arange(13) * T
    rhs = equations_of_motion(reference.system, ab)

    def run(y0):
        return solve_ivp(rhs, (0.0, t[-1]), y0, method="DOP853", rtol=1e-10, atol=1e-14,
                         t_eval=t).y

    d = reference.settings.start_perturbation
    sep = np.max(np.abs(run(np.zeros(4)) - run(np.array([0.0, 0.0, d, 0.0])))[[0, 2]],
                 axis=0) / d
    first_apart = int(np.argmax(sep > 1.0))     # the first boundary past the start
    assert first_apart > 1
    assert 3e-3 < sep[1:first_apart].min() < 3e-2             # closes in, never merges
    assert sep.max() > 1e3 * reference.settings.sensitivity_limit      # then chaotic
    for stop_sensitive in (False, True):
        b = steady_state_batch(reference, _row(ab), stop_sensitive=stop_sensitive)
        assert b.status[0] == Status.SENSITIVE, f"stop_sensitive={stop_sensitive}"
        assert b.growth[0] > reference.settings.sensitivity_limit
        assert not b.converged[0]


@pytest.mark.parametrize("stop_sensitive", [False, True])
def test_a_row_gives_the_same_result_alone_and_among_many(reference, stop_sensitive):
    # The kernel steps up to K.LANES runs side by side and gives a finished row's lane to
    # the next one. More rows than lanes, nonlinear ones with twins, rows that stop during
    # their settling (a chaotic start-up, k_eff <= 0) or mid-window (under-resolved), make
    # every lane serve several rows: nothing may leak from one row to the next, and the
    # split into pools must not matter. The kernel's own arrays are compared, before the
    # public path reruns or masks anything, for every row alone and in the crowd.
    X = read_rejected_designs()["ga_reference_seed2"]["X"]
    chaotic = Absorber.from_design_row(X, reference.ndva.zeta2).kernel_row
    t1 = absorber_for(reference, "nonlinear")
    softening = [t1.m2, t1.zeta2, t1.a1, 50.0 * t1.a3, 0.0]   # Table 1's a3 < 0, 50 times
    P = random_candidates(reference, 3 * K.LANES, 11)
    P = np.vstack([P[:5], chaotic, P[5:12], softening, P[12:30], chaotic, P[30:], softening])
    settle = settle_periods(reference, P)
    N = reference.settings.steps_per_period

    def kernel(rows, n_pools):
        return _steady_kernel(reference, P[rows], settle[rows], True, N, stop_sensitive,
                              n_pools)

    names = ("amplitudes", "status", "windows", "stroke", "omega_dt", "residual", "change",
             "growth")
    crowd = kernel(slice(None), 1)
    status, windows = crowd[1], crowd[2]
    assert {Status.OK, Status.UNDER_RESOLVED, Status.NEGATIVE_STIFFNESS} <= set(status)
    assert np.any((windows == 0) & (status != Status.UNDER_RESOLVED))   # stopped settling
    for n_pools in (2, 3, 7):
        for name, a, b in zip(names, kernel(slice(None), n_pools), crowd, strict=True):
            np.testing.assert_array_equal(a, b, err_msg=f"{n_pools} pools: {name}")
    for i in range(P.shape[0]):
        for name, a, b in zip(names, kernel(slice(i, i + 1), 1), crowd, strict=True):
            np.testing.assert_array_equal(a[0], b[i], err_msg=f"row {i} alone: {name}")


def test_the_kernel_counts_the_lane_steps_it_takes(reference):
    # A row's own run lasts its settling and its windows, every period N steps; a linear
    # absorber has no twin, and its one lane is padded to a whole vector of 4. A row that
    # stops mid-period (a softening spring reaching k_eff <= 0), with its twin beside it, is
    # stepped again through that period alone.
    N, M = reference.settings.steps_per_period, reference.settings.window_periods
    t1 = absorber_for(reference, "nonlinear")
    linear = np.array([[t1.m2, t1.zeta2, t1.a1, 0.0, 0.0]])
    settle = settle_periods(reference, linear)
    work = np.zeros((1, 5), dtype=np.int64)
    out = _steady_kernel(reference, linear, settle, True, N, False, 1, work)
    assert out[1][0] == Status.OK
    periods = int(settle[0]) + int(out[2][0]) * M
    assert work.tolist() == [[periods * N, 0, 3 * periods * N, 0, periods]]
    softening = np.array([[t1.m2, t1.zeta2, t1.a1, 50.0 * t1.a3, 0.0]])
    work[:] = 0
    out = _steady_kernel(reference, softening, settle_periods(reference, softening), True, N,
                         False, 1, work)
    assert out[1][0] == Status.NEGATIVE_STIFFNESS
    useful, twin, pad, replay, periods = work[0]
    assert (useful, twin, pad, replay) == (periods * N, periods * N, 2 * periods * N, N)


# -- warnings of steady_state ------------------------------------------------------------


def test_steady_state_reports_non_convergence(reference):
    s = reference.with_values(settle_time_constants=0.5, max_windows=3)
    with pytest.warns(SteadyStateWarning, match="not converged"):
        res = steady_state(s, "linear")
    assert not res.converged and res.status is Status.NOT_CONVERGED
    assert np.all(np.isfinite(res.amplitudes))


@pytest.mark.parametrize(("method", "cap"), [("fast", 4000), ("reference", 40)])
def test_a_capped_settling_is_named_in_the_warning_not_blamed_on_subharmonics(
        reference, method, cap, monkeypatch):
    # A rotor 1000 times faster: the settling the primary's decay asks for (31831 periods)
    # is cut at the cap, and the bare primary is no steady state yet. On solve_ivp the cap
    # is lowered to 40 periods: 4000 of them take DOP853 minutes and test nothing more.
    monkeypatch.setattr(steady_module, "_MAX_SETTLE_PERIODS", cap)
    s = reference.with_rotor_speed(1000.0)
    with pytest.warns(SteadyStateWarning, match="settling capped") as record:
        res = steady_state(s, "none", method=method)
    msg = str(record[0].message)
    assert "31831 rotor periods" in msg and f"its cap of {cap} rotor periods" in msg
    assert "subharmonic" not in msg
    assert res.status is Status.SETTLING_CAPPED and not res.converged
    assert res.t_settle == pytest.approx(cap / s.system.f_rot)


# -- "steady" means T-periodic: subharmonic responses are reported, not measured ---------


def _returns_dop853(scenario, absorber, periods=200, k_max=3):
    """Independent truth: DOP853 from rest over ``periods`` rotor periods, then how far
    the state misses itself after k = 1 .. k_max periods (scaled by its range)."""
    T = 1.0 / scenario.system.f_rot
    rhs = equations_of_motion(scenario.system, absorber)
    y = solve_ivp(rhs, (0.0, periods * T), np.zeros(4), method="DOP853", rtol=1e-10,
                  atol=1e-14).y[:, -1]
    misses = []
    for k in range(1, k_max + 1):
        sol = solve_ivp(rhs, (0.0, k * T), y, method="DOP853", rtol=1e-12, atol=1e-16,
                        dense_output=True)
        span = np.ptp(sol.sol(np.linspace(0.0, k * T, 2001)), axis=1)
        misses.append(float(np.max(np.abs(sol.y[:, -1] - y) / span)))
    return misses


def test_the_period_doubled_ga_optimum_is_not_periodic(reference):
    # The seed-0 GA optimum the old window test accepted (data/rejected_designs.toml, with
    # its provenance).
    X = read_rejected_designs()["ga_reference_seed0"]["X"]
    ab = Absorber.from_design_row(X, reference.ndva.zeta2)
    with pytest.warns(SteadyStateWarning, match="not periodic"):
        res = steady_state(reference, ab)
    assert res.status is Status.NOT_PERIODIC and not res.converged
    assert res.return_residual > 100 * reference.settings.periodic_tol
    one, two, _ = _returns_dop853(reference, ab)
    assert one > 0.05 and two < 1e-7          # period 2T, by an independent integrator
    shot = solve_periodic(reference, ab)      # its T-periodic orbit exists but flips
    assert shot.converged and shot.instability == "flip" and shot.max_multiplier > 1.0


def test_a_duffing_absorber_in_its_subharmonic_window_is_not_periodic(reference):
    # Constructed: a stiffly hardening cubic absorber (a5 = 0) tuned to 0.6 BPF, driven at
    # the BPF alone with 8 kN, answers with a 1/3 subharmonic of the rotor period.
    F0 = np.where(reference.system.harmonics == reference.system.n_blades, 8000.0, 0.0)
    s = reference.with_values(F0=F0)
    ab = Absorber(s.ndva.m2, 0.005, s.ndva.m2 * (2 * math.pi * 0.6 * s.system.BPF) ** 2, 1e13, 0.0)
    with pytest.warns(SteadyStateWarning, match="not periodic"):
        res = steady_state(s, ab)
    assert res.status is Status.NOT_PERIODIC
    one, two, three = _returns_dop853(s, ab)
    assert one > 0.05 and two > 0.05 and three < 1e-7


def test_a_periodic_response_stays_ok_under_both_checks(reference):
    # The Table 1 NDVA at the reference forces: T-periodic by DOP853, "ok" on the fast path.
    res = steady_state(reference, "nonlinear")
    assert res.status is Status.OK and res.return_residual < reference.settings.periodic_tol
    (one,) = _returns_dop853(reference, absorber_for(reference, "nonlinear"), periods=120,
                             k_max=1)
    assert one < 1e-6


def test_a_chaotic_start_up_is_sensitive_not_ok(reference):
    # The old seed-2 GA optimum: T-periodic in the run from rest, but reached through a
    # chaotic transient (data/rejected_designs.toml).
    X = read_rejected_designs()["ga_reference_seed2"]["X"]
    ab = Absorber.from_design_row(X, reference.ndva.zeta2)
    with pytest.warns(SteadyStateWarning, match="sensitive"):
        res = steady_state(reference, ab)
    assert res.status is Status.SENSITIVE and res.growth > reference.settings.sensitivity_limit
    # Independent: DOP853 from rest and from the absorber displaced by 0.1 nm.
    T = 1.0 / reference.system.f_rot
    rhs = equations_of_motion(reference.system, ab)
    t = np.arange(121) * T

    def run(y0):
        return solve_ivp(rhs, (0.0, t[-1]), y0, method="DOP853", rtol=1e-10, atol=1e-14,
                         t_eval=t).y

    d = reference.settings.start_perturbation
    sep = np.max(np.abs(run(np.zeros(4)) - run(np.array([0.0, 0.0, d, 0.0])))[[0, 2]],
                 axis=0) / d
    assert sep.max() > 1e5
    # The Table 1 NDVA's transient contracts: no twin separation, "ok".
    assert steady_state(reference, "nonlinear").growth <= 1.0 + 1e-9


# -- the steady-state rule on sequences with known limits --------------------------------


def test_window_change_is_per_harmonic_relative_plus_absolute():
    X = np.array([1e-3 + 0j, 1e-6 + 0j])
    prev = X + np.array([1e-8, 1e-11])          # both moved by 1e-5 of their own size
    e = K.window_change(X.real, X.imag, prev.real, prev.imag, 1e-4, 0.0)
    assert e == pytest.approx(0.1)
    # Relative to the largest amplitude the small harmonic's change would be invisible;
    # per harmonic, a tenfold change of it counts tenfold.
    prev[1] = 1.1e-6
    e = K.window_change(X.real, X.imag, prev.real, prev.imag, 1e-4, 0.0)
    assert e == pytest.approx(1e3)
    assert K.window_change(X.real, X.imag, prev.real, prev.imag, 1e-4, 1e-3) < 1e-3
    nan = np.full(2, np.nan)
    assert K.window_change(X.real, X.imag, nan, nan, 1e-4, 0.0) == math.inf


def test_return_residual_scales_positions_and_velocities_by_their_ranges():
    ya = np.array([1e-3, 0.1, 2e-3, 0.2])
    yb = ya + np.array([1e-6, 0.0, 0.0, 0.02])
    ymax = np.array([1e-3, 0.1, 2e-3, 0.2])
    assert K.return_residual(ya, yb, ymax) == pytest.approx(0.1)    # 0.02 of 0.2 m/s
    assert K.return_residual(ya, ya, ymax) == 0.0


@pytest.mark.parametrize("q", [0.3, 0.9, 0.99])
def test_convergence_is_declared_when_the_true_error_is_within_tolerance(q):
    # Exact geometric approach X_w = X_inf + a q^w: the rule's tail estimate is exact, so
    # "ok" must come at the first window whose true error |X_w - X_inf| is within
    # tolerance, never before.
    tol, a = 1e-4 * 1e-3, 1e-5
    err = [a * q**w for w in range(2000)]
    change = [math.inf] + [(err[w - 1] - err[w]) / tol for w in range(1, 2000)]
    first_ok = None
    for w in range(2, 2000):
        v = K.window_status(w, change[w], change[w - 1], 0.0, 0.0, 1e-3, 10**6)
        if v == K.OK:
            first_ok = w
            break
        assert v == -1
    # The closed form: the first window whose true remaining error and whose latest change
    # are both within tolerance.
    expected = next(w for w in range(2, 2000) if err[w] <= tol and change[w] <= 1.0)
    assert first_ok == expected
    assert err[first_ok] <= tol < err[first_ok - 2]


def test_the_last_window_tells_a_slow_approach_from_a_persistent_miss():
    # No convergence by the last window: a shrinking miss is a slow approach, a
    # persistent one is not periodic.
    assert K.window_status(9, 5.0, 6.0, 0.02, 0.1, 1e-3, 10) == K.NOT_CONVERGED
    assert K.window_status(9, 5.0, 6.0, 0.09, 0.1, 1e-3, 10) == K.NOT_PERIODIC
    assert K.window_status(9, 5.0, 6.0, 1e-4, 0.1, 1e-3, 10) == K.NOT_CONVERGED
    # Converged harmonics with a state that does not return after one period: a subharmonic.
    assert K.window_status(3, 0.01, 0.1, 0.05, 0.05, 1e-3, 10) == K.NOT_PERIODIC
    assert K.window_status(3, 0.01, 0.1, 1e-5, 0.05, 1e-3, 10) == K.OK
    # Two windows never suffice: the contraction needs two changes.
    assert K.window_status(1, 0.0, math.inf, 0.0, 0.0, 1e-3, 10) == -1


def test_the_python_face_of_the_rule_is_the_compiled_rule():
    rng = np.random.default_rng(3)
    X = rng.normal(size=5) + 1j * rng.normal(size=5)
    prev = X * (1 + 1e-5 * rng.normal(size=5))
    assert steady_module.window_change(X, prev, 1e-4, 1e-9) == K.window_change(
        X.real.copy(), X.imag.copy(), prev.real.copy(), prev.imag.copy(), 1e-4, 1e-9)
    assert steady_module.window_change(X, np.full(5, np.nan), 1e-4, 0.0) == math.inf
    # One period of a state that misses its start by 0.02 of its velocity range.
    Y = np.array([[1e-3, 0.5e-3, 1e-3], [0.1, -0.1, 0.1], [2e-3, -2e-3, 2e-3],
                  [0.2, 0.0, 0.22]])
    assert steady_module.return_residual(Y) == pytest.approx(0.1)
    with pytest.raises(ValueError, match=r"Y: expected shape \(4, n \+ 1\)"):
        steady_module.return_residual(Y[:3])


def test_the_settling_decay_rate_is_the_slowest_eigenvalue(reference):
    # Independent: the eigenvalues of the linear 2-DOF system (LAPACK), the DVA's spring.
    s = reference
    ab = absorber_for(s, "linear")
    k2, c2 = ab.a1, 2.0 * ab.zeta2 * math.sqrt(ab.m2 * ab.a1)
    M = np.diag([s.system.m1, ab.m2])
    C = np.array([[s.system.c1 + c2, -c2], [-c2, c2]])
    Kmat = np.array([[s.system.k1 + k2, -k2], [-k2, k2]])
    A = np.block([[np.zeros((2, 2)), np.eye(2)],
                  [-np.linalg.solve(M, Kmat), -np.linalg.solve(M, C)]])
    expected = -np.max(np.linalg.eigvals(A).real)
    rate = steady_module.settling_decay_rate(s, _row(ab))
    assert rate[0] == pytest.approx(expected, rel=1e-9)
    alone = steady_module.settling_decay_rate(s, _row(ab), False)
    assert alone[0] == pytest.approx(s.system.c1 / (2.0 * s.system.m1), rel=1e-15)


@njit(cache=True)
def _first_failure(m1, c1, k1, row, Fh, N, dt, n_periods, ke_lim, xmax):
    """A plain scalar run from rest: the first step (index, code, k_eff) failing the tests
    in their scalar order, (-1, 0, 0) if none does in ``n_periods`` periods."""
    m2, zeta2, a1, a3, a5 = row[0], row[1], row[2], row[3], row[4]
    cz = 2.0 * zeta2 * math.sqrt(m2)
    x1 = v1 = x2 = v2 = 0.0
    km = a1
    for p in range(n_periods * N):
        j = 2 * (p % N)
        x1, v1, x2, v2, ke = K.rk4_step(x1, v1, x2, v2, Fh[j], Fh[j + 1], Fh[(j + 2) % (2 * N)],
                                        dt, m1, c1, k1, m2, cz, a1, a3, a5, True)
        if ke > km and ke > ke_lim:
            return p, UNDER_RESOLVED, ke
        if ke <= 0.0:
            return p, NEGATIVE_STIFFNESS, ke
        if not (abs(x1) < xmax and abs(x2) < xmax):
            return p, DIVERGED, ke
        km = max(km, ke)
    return -1, 0, 0.0


def test_a_row_stops_at_the_step_where_a_plain_scalar_run_first_fails(reference):
    # The lanes only flag k_eff <= 0 and divergence as they step, and read under-resolution
    # off the running k_eff maximum at the period's end: a row must still stop with the
    # verdict of the first failing step of a plain run from rest, and report omega*dt
    # (Eq. 10-11's fastest linearised mode) at that step's k_eff.
    from ndva_study.simulate import divergence_limit, force_table

    P = random_candidates(reference, 3 * K.LANES, 11)
    settle = settle_periods(reference, P)
    N = reference.settings.steps_per_period
    _, status, _, _, wdt, *_ = _steady_kernel(reference, P, settle, True, N, False, 1)
    sy = reference.system
    dt = 1.0 / (sy.f_rot * N)
    Fh = force_table(reference, N)
    xmax = divergence_limit(reference)
    st = reference.settings
    n_periods = int(settle.max()) + st.max_windows * st.window_periods
    stopped = 0
    for i in np.flatnonzero(status == UNDER_RESOLVED)[:6]:
        m2 = P[i, 0]
        lim = ((K.OMEGA_DT_LIMIT / dt) ** 2 - sy.k1 / sy.m1) / (1.0 / sy.m1 + 1.0 / m2)
        p, code, ke = _first_failure(sy.m1, sy.c1, sy.k1, P[i], Fh, N, dt, n_periods, lim, xmax)
        if p < 0:
            continue          # under-resolved at its verdict, not stopped mid-run
        stopped += 1
        assert status[i] == code, f"row {i}"
        assert wdt[i] == math.sqrt(ke * (1.0 / sy.m1 + 1.0 / m2) + sy.k1 / sy.m1) * dt
    assert stopped >= 3
