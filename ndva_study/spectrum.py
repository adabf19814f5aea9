"""Spectra of the primary's response: two distinct measurements.

1. :func:`steady_state_amplitudes` — the periodic steady state: the transient is
   discarded (scaled with the slowest decay of the scenario at hand), whole fundamental
   periods are analysed so every ``f_i`` lies on a DFT bin (no window function needed),
   every harmonic must converge and the state must return after one rotor period.
2. :func:`record_amplitudes` — the paper's measurement (Fig. 6): the FFT of the whole
   record simulated from rest, start-up transient included, with an explicit window and
   record length. Its numbers depend on both choices; the steady state's do not.

:func:`attenuation` turns either into the paper's "attenuation ratio" (Fig. 7).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray
from scipy.signal import get_window

from . import _kernels as K
from .errors import SimulationError, SteadyStateWarning
from .model import Absorber, absorber_for
from .scenario import Scenario
from .simulate import (
    _MAX_SETTLE_PERIODS,
    _failure,
    _params_of,
    _settle_capped,
    _settle_demand,
    _settling_capped,
    _solve_reference,
    record_batch,
    settle_periods,
    simulate,
    steady_state_batch,
)
from .status import MEASURED, Status

__all__ = [
    "G0",
    "SteadyState",
    "acceleration_g",
    "amplitude_spectrum",
    "attenuation",
    "attenuation_ratio",
    "attenuation_summary",
    "harmonic_amplitudes",
    "record_amplitudes",
    "record_amplitudes_batch",
    "steady_state",
    "steady_state_amplitudes",
    "subharmonic_amplitudes",
]


def harmonic_amplitudes(x: ArrayLike, dt: float, f: ArrayLike) -> NDArray:
    """Amplitudes (units of x) at frequencies ``f`` of a record of whole periods.

    The record ``x`` (n samples, spacing ``dt``) must span a whole number of periods of
    every ``f_i``: ``f_i * n * dt`` is then an integer, ``f_i`` sits exactly on an FFT bin,
    and for a periodic signal the rectangular window is exact.

    Parameters
    ----------
    x : array_like, shape (n,)
        The record, uniformly sampled.
    dt : float
        Sampling interval (s).
    f : array_like
        Frequencies to read (Hz).

    Returns
    -------
    numpy.ndarray
        Amplitude at each ``f_i``, in the units of ``x``.

    Raises
    ------
    ValueError
        If some ``f_i`` does not fall on a bin, or lies at or above Nyquist.
    """
    x = np.asarray(x, dtype=float)
    f = np.asarray(f, dtype=float)
    n = x.size
    bins = f * n * dt
    k = np.rint(bins).astype(np.int64)
    if not np.allclose(bins, k, rtol=0, atol=1e-6):
        raise ValueError(
            f"record length {n * dt:.6g} s is not a whole number of periods of f = "
            f"{f.tolist()} Hz; expected f_i * T integer"
        )
    if np.any(k >= n / 2):
        raise ValueError(f"f: {f.max():g} Hz is at or above Nyquist {0.5 / dt:g} Hz")
    X = np.fft.rfft(x)
    return 2.0 * np.abs(X[k]) / n


def amplitude_spectrum(x: ArrayLike, dt: float, window: str = "boxcar") -> tuple[NDArray, NDArray]:
    """One-sided amplitude spectrum of a record (frequency in Hz, amplitude in units of x).

    Amplitudes are corrected by the window's coherent gain, so a sine on a bin reads its
    amplitude.

    Parameters
    ----------
    x : array_like, shape (n,)
        The record, uniformly sampled.
    dt : float
        Sampling interval (s).
    window : str
        Any :func:`scipy.signal.get_window` name; ``"boxcar"`` applies none.

    Returns
    -------
    freq : numpy.ndarray, shape (n // 2 + 1,)
        Bin frequencies (Hz).
    amp : numpy.ndarray, shape (n // 2 + 1,)
        Amplitude at each bin, in the units of ``x``.
    """
    x = np.asarray(x, dtype=float)
    w = get_window(window, x.size, fftbins=True)
    X = np.fft.rfft(x * w)
    amp = 2.0 * np.abs(X) / np.sum(w)
    # DC and (for an even length) Nyquist have no negative-frequency twin to fold in.
    amp[0] /= 2.0
    if x.size % 2 == 0:
        amp[-1] /= 2.0
    return np.fft.rfftfreq(x.size, dt), amp


def record_amplitudes(scenario: Scenario, absorber: str | Absorber | None, *,
                      t_end: float | None = None, t_start: float = 0.0,
                      window: str = "boxcar", method: str = "fast") -> NDArray:
    """The paper's measurement: FFT of x1 over a record simulated from rest.

    The record covers ``[t_start, t_end]`` (default the whole of ``[0, scenario.t_end]``,
    start-up transient included, as in Fig. 6) and is multiplied by ``window``. The
    amplitude at ``f_i`` is read at the nearest FFT bin; with a record that is not a whole
    number of periods, or with a window other than boxcar, leakage changes it.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation and the sampling interval ``scenario.dt``.
    absorber : {"none", "linear", "nonlinear"} or Absorber or None
        Configuration of :func:`ndva_study.model.absorber_for`.
    t_end : float, optional
        End of the record and of the simulation (s); default ``scenario.t_end``.
    t_start : float
        Start of the analysed part of the record (s); earlier samples are dropped.
    window : str
        Any :func:`scipy.signal.get_window` name, as for :func:`amplitude_spectrum`.
    method : {"fast", "reference"}
        Integrator of :func:`ndva_study.simulate.simulate`.

    Returns
    -------
    ndarray
        x1 amplitude (m) at each ``f_i``.

    Raises
    ------
    ValueError
        Unless ``0 <= t_start < t_end``.
    SimulationError
        If the simulation fails (see :func:`ndva_study.simulate.simulate`).
    """
    t_end = scenario.t_end if t_end is None else float(t_end)
    if not (0.0 <= t_start < t_end):
        raise ValueError(f"t_start: expected 0 <= t_start < t_end = {t_end!r} s, got "
                         f"{t_start!r}")
    h = simulate(scenario, absorber, t_end=t_end, method=method)
    return _read_bins(h.t, h.x1, scenario, t_start, window)


def _read_bins(t: NDArray, x1: NDArray, scenario: Scenario, t_start: float,
               window: str) -> NDArray:
    keep = t >= t_start - 1e-12
    # The sample at t_end closes the record; a periodic record of n samples excludes it.
    x = x1[keep][:-1]
    freq, amp = amplitude_spectrum(x, scenario.dt, window)
    idx = np.rint(scenario.f / (freq[1] - freq[0])).astype(np.int64)
    return amp[idx]


def record_amplitudes_batch(scenario: Scenario, P: ArrayLike, *, t_end: float | None = None,
                            t_start: float = 0.0, window: str = "boxcar",
                            chunk: int = 64) -> tuple[NDArray, NDArray]:
    """:func:`record_amplitudes` for absorber rows ``(m2, zeta2, a1, a3, a5)``, fast path.

    Parameters
    ----------
    scenario : Scenario
        The primary and the excitation Eq. (9).
    P : array_like, shape (n, 5)
        Absorber rows ``(m2, zeta2, a1, a3, a5)`` in kg, -, N/m, N/m³, N/m⁵ (Eq. (7)–(8)).
    t_end : float, optional
        End of the record and of the simulation (s); default ``scenario.t_end``.
    t_start : float
        Start of the analysed part of the record (s); 0 keeps the start-up transient.
    window : str
        Any :func:`scipy.signal.get_window` name, as for :func:`amplitude_spectrum`.
    chunk : int
        Rows simulated per compiled call (memory: the time histories of a chunk).

    Returns
    -------
    amplitudes : ndarray, shape (n, n_harmonics)
        x1 amplitude (m) at each harmonic; NaN for a row that did not run to the end.
    status : ndarray of int, shape (n,)
        :class:`ndva_study.status.Status` code of each row.
    """
    P = np.atleast_2d(np.asarray(P, dtype=float))
    out = np.full((P.shape[0], scenario.f.size), np.nan)
    status = np.zeros(P.shape[0], dtype=np.int64)
    for start in range(0, P.shape[0], chunk):
        rows = slice(start, start + chunk)
        t, X1, _, s = record_batch(scenario, P[rows], t_end)
        status[rows] = s
        for j, i in enumerate(range(*rows.indices(P.shape[0]))):
            if s[j] == K.OK:
                out[i] = _read_bins(t, X1[j], scenario, t_start, window)
    return out, status


@dataclass(frozen=True)
class SteadyState:
    """The periodic steady state of one configuration.

    Attributes
    ----------
    amplitudes : ndarray
        x1 amplitude (m) at each ``f_i``, over the last period analysed.
    converged : bool
        Whether the response is a T-periodic steady state (status "ok"; see
        :func:`ndva_study.simulate.steady_state_batch` for what that guarantees).
    status : str
        "ok", "not converged", "not periodic", "sensitive", "settling capped", ...
    t_settle : float
        Transient discarded (s).
    windows : int
        Windows of ``scenario.window_periods`` periods analysed.
    stroke : float
        Largest ``|x2 - x1|`` (m) in the last window (NaN without absorber).
    return_residual : float
        How far the state missed its value one rotor period later, scaled by its range
        (-); at most ``scenario.periodic_tol`` when converged.
    change : float
        Change of the harmonics between the last two windows in units of their
        tolerance (-).
    growth : float
        Largest separation of the twin run (started with the absorber displaced by
        ``scenario.start_perturbation``) from the main one, in units of that displacement
        (-); above ``scenario.sensitivity_limit`` for "sensitive".
    """

    amplitudes: NDArray
    converged: bool
    status: str
    t_settle: float
    windows: int
    stroke: float
    return_residual: float = float("nan")
    change: float = float("nan")
    growth: float = float("nan")


def steady_state(scenario: Scenario, absorber: str | Absorber | None, *, method: str = "fast",
                 solver: str = "RK45", rtol: float = 1e-9, atol: float = 1e-13) -> SteadyState:
    """Periodic steady state of x1 for one configuration (see module docstring).

    Both methods run the same procedure: the transient of
    :func:`ndva_study.simulate.settle_periods` is discarded, then windows of
    ``scenario.window_periods`` rotor periods are integrated until the shared rule of
    :func:`ndva_study._kernels.window_status` decides. "ok" guarantees a T-periodic
    response (its state returns after one rotor period within ``periodic_tol``) whose
    harmonics have converged per harmonic to ``steady_rtol |X_i| + steady_atol``, and a
    twin run from a perturbed start did not separate from it (not "sensitive").

    Parameters
    ----------
    scenario : Scenario
    absorber : {"none", "linear", "nonlinear"} or Absorber
    method : {"fast", "reference"}
        Compiled RK4 (:func:`ndva_study.simulate.steady_state_batch`), or ``solve_ivp``
        with ``solver``/``rtol``/``atol``.
    solver, rtol, atol
        Of the reference path's ``solve_ivp``.

    Warns
    -----
    SteadyStateWarning
        When the response is "not periodic" (its state does not return after one rotor
        period: subharmonic, quasi-periodic or chaotic), "sensitive" (T-periodic in this
        run, but reached through a chaotic start-up transient), "not converged" within
        ``scenario.max_windows``, or "settling capped" (the settling stopped at its cap of
        4000 rotor periods before the time constants it asked for, and the windows found
        no steady state: the warning names the cap, not a subharmonic).

    Raises
    ------
    SimulationError
        When the run diverged, met a non-positive stiffness or stayed under-resolved.
    """
    ab = absorber_for(scenario, absorber)
    P, has = _params_of(ab)
    if method == "fast":
        b = steady_state_batch(scenario, P, has_absorber=has)
        code = int(b.status[0])
        res = SteadyState(b.amplitudes[0], code == K.OK, Status(code).label,
                          int(b.settle_periods[0]) / scenario.f_rot, int(b.windows[0]),
                          float(b.stroke[0]) if has else float("nan"),
                          float(b.return_residual[0]), float(b.change[0]),
                          float(b.growth[0]))
        if code not in MEASURED:
            raise SimulationError(_failure(scenario, ab, Status(code).label))
    elif method == "reference":
        res = _steady_reference(scenario, ab, int(settle_periods(scenario, P, has)[0]),
                                bool(_settle_capped(scenario, P, has)[0]), solver, rtol, atol)
    else:
        raise ValueError(f"method: expected 'fast' or 'reference', got {method!r}")
    if res.status == "sensitive":
        warnings.warn(
            f"steady state of scenario {scenario.name!r} sensitive: a twin run started with "
            f"the absorber displaced by {scenario.start_perturbation:g} m separated "
            f"{res.growth:.3g} times from it (sensitivity_limit "
            f"{scenario.sensitivity_limit:g}): a chaotic start-up transient, whose end state "
            f"is not reproducible; the amplitudes are this run's last period's",
            SteadyStateWarning, stacklevel=2,
        )
    elif res.status == Status.SETTLING_CAPPED.label:
        demand = float(_settle_demand(scenario, P, has)[0])
        asked = (f"{demand:.0f} rotor periods ({demand / scenario.f_rot:.3g} s) for "
                 f"settle_time_constants = {scenario.settle_time_constants:g} time constants "
                 f"of the slowest decay" if np.isfinite(demand) else
                 "endless settling (a mode that does not decay)")
        warnings.warn(
            f"steady state of scenario {scenario.name!r} settling capped: the transient asks "
            f"for {asked}, but the settling stops at its cap of {_MAX_SETTLE_PERIODS} rotor "
            f"periods ({res.t_settle:.3g} s); the {res.windows} windows of "
            f"{scenario.window_periods} periods that followed found no steady state (last "
            f"change of the harmonics {res.change:.3g} times their tolerance, return residual "
            f"{res.return_residual:.3g} against periodic_tol {scenario.periodic_tol:g}), as "
            f"a transient that has not decayed would, whatever response it leads to: no "
            f"steady state is established, and the amplitudes are the last period's",
            SteadyStateWarning, stacklevel=2,
        )
    elif res.status == "not periodic":
        warnings.warn(
            f"steady state of scenario {scenario.name!r} not periodic: after {res.windows} "
            f"windows of {scenario.window_periods} periods the state misses its value one "
            f"rotor period later by {res.return_residual:.3g} of its range (periodic_tol "
            f"{scenario.periodic_tol:g}): a subharmonic, quasi-periodic or chaotic response; "
            f"the amplitudes are the last period's",
            SteadyStateWarning, stacklevel=2,
        )
    elif not res.converged:
        warnings.warn(
            f"steady state of scenario {scenario.name!r} not converged after {res.windows} "
            f"windows of {scenario.window_periods} periods ({res.status}); the amplitudes "
            f"are the last period's",
            SteadyStateWarning, stacklevel=2,
        )
    return res


def _steady_reference(scenario: Scenario, ab: Absorber | None, n_settle: int, capped: bool,
                      solver: str, rtol: float, atol: float) -> SteadyState:
    """The procedure of the fast path on ``solve_ivp``, window by window, with its twin;
    ``capped`` says that ``n_settle`` is the cap of :func:`settle_periods`."""
    s = scenario
    T = 1.0 / s.f_rot
    N, M = s.steps_per_period, s.window_periods
    harm = s.harmonics
    twin = ab is not None and not ab.is_linear
    y = np.zeros(2 if ab is None else 4)
    yt = np.array([0.0, 0.0, s.start_perturbation, 0.0])
    growth = 1.0

    def follow_twin(t_periods: NDArray, main: NDArray) -> None:
        """Advance the twin over the period boundaries ``t_periods`` beside ``main``."""
        nonlocal twin, yt, growth
        if not twin:
            return
        Yt = _solve_reference(s, ab, t_periods, yt, solver, rtol, atol)
        yt = Yt[:, -1]
        for k in range(1, t_periods.size):
            sep = max(abs(main[0, k] - Yt[0, k]), abs(main[2, k] - Yt[2, k]))
            sep /= s.start_perturbation
            growth = max(growth, sep)
            if sep > s.sensitivity_limit or sep < K._MERGED:
                twin = False
                return

    t_settle = np.arange(n_settle + 1) * T
    Y = _solve_reference(s, ab, t_settle, y, solver, rtol, atol)
    y = Y[:, -1]
    follow_twin(t_settle, Y)
    t0 = n_settle * T
    prev = np.full(harm.size, np.nan + 0j)
    change = change_prev = residual_first = np.inf
    for w in range(s.max_windows):
        t = t0 + np.arange(M * N + 1) * (T / N)
        Y = _solve_reference(s, ab, t, y, solver, rtol, atol)
        stroke = float(np.max(np.abs(Y[2] - Y[0]))) if ab is not None else float("nan")
        follow_twin(t[::N], Y[:, ::N])
        last = Y[:, (M - 1) * N:]
        X = np.fft.rfft(last[0, :-1])[harm] * (2.0 / N)
        # The shared rule reads four state variables; the primary alone has x2 = ẋ2 = 0.
        Y4 = last if ab is not None else np.vstack([last, np.zeros_like(last)])
        ymax = np.ascontiguousarray(np.max(np.abs(Y4[:, :-1]), axis=1))
        residual = K.return_residual(np.ascontiguousarray(Y4[:, 0]),
                                     np.ascontiguousarray(Y4[:, -1]), ymax)
        change_prev = change
        change = K.window_change(np.ascontiguousarray(X.real), np.ascontiguousarray(X.imag),
                                 np.ascontiguousarray(prev.real),
                                 np.ascontiguousarray(prev.imag), s.steady_rtol, s.steady_atol)
        if w == 0:
            residual_first = residual
        prev = X
        verdict = K.window_status(w, change, change_prev, residual, residual_first,
                                  s.periodic_tol, s.max_windows)
        if verdict >= 0:
            if verdict == K.OK and growth > s.sensitivity_limit:
                verdict = K.SENSITIVE
            verdict = _settling_capped(np.array([verdict]), np.array([capped]))[0]
            return SteadyState(np.abs(X), verdict == K.OK, Status(int(verdict)).label,
                               n_settle * T,
                               w + 1, stroke, float(residual), float(change), growth)
        y, t0 = Y[:, -1], t[-1]
    raise AssertionError("window_status decides at the last window")  # pragma: no cover


def steady_state_amplitudes(scenario: Scenario, absorber: str | Absorber | None, *,
                            method: str = "fast", **kwargs) -> NDArray:
    """Amplitude of x1 (m) at each ``f_i`` in the periodic steady state.

    Shorthand for ``steady_state(scenario, absorber, method=method, **kwargs).amplitudes``;
    it warns (:class:`SteadyStateWarning`) when the steady state did not converge.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation and the steady-state settings.
    absorber : {"none", "linear", "nonlinear"} or Absorber or None
        Configuration of :func:`ndva_study.model.absorber_for`.
    method : {"fast", "reference"}
        As for :func:`steady_state`.
    **kwargs
        ``solver``, ``rtol`` and ``atol`` of :func:`steady_state`'s reference path.

    Returns
    -------
    numpy.ndarray, shape (n_harmonics,)
        The amplitudes (m).

    Raises
    ------
    SimulationError
        When the run diverged, met a non-positive stiffness or stayed under-resolved.
    """
    return steady_state(scenario, absorber, method=method, **kwargs).amplitudes


def subharmonic_amplitudes(scenario: Scenario, absorber: str | Absorber | None, *,
                           order: int = 2, periods: int = 16) -> pd.DataFrame:
    """Lines between the rotor harmonics: x1 and stroke amplitudes at ``j / order`` per rev.

    The record from rest (fast path) runs through the transient of
    :func:`ndva_study.simulate.settle_periods` and ``periods`` further rotor periods, a
    multiple of ``order``, so that every ``j/order`` harmonic lies on an FFT bin of those
    last periods. A T-periodic steady state has none of these lines; a period-doubled one
    (``order = 2``) carries its subharmonic there, which Eq. (12), evaluated at the
    integer harmonics only, never sees.

    Parameters
    ----------
    scenario : Scenario
    absorber : {"none", "linear", "nonlinear"} or Absorber
    order : int
        Denominator of the fractional harmonics (2: half-integer orders).
    periods : int
        Rotor periods analysed after the transient (a multiple of ``order``).

    Returns
    -------
    pandas.DataFrame
        One row per fractional order below the highest forced harmonic: ``per_rev``
        (j/order), ``f_Hz``, ``x1`` (m) and ``stroke`` (amplitude of ``x2 - x1``, m; NaN
        without absorber).
    """
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or order < 2:
        raise ValueError(f"order: expected a whole number >= 2, got {order!r}")
    if (isinstance(periods, bool) or not isinstance(periods, (int, np.integer))
            or periods < order or periods % order):
        raise ValueError(f"periods: expected a positive multiple of order={order}, got "
                         f"{periods!r}")
    ab = absorber_for(scenario, absorber)
    P, has = _params_of(ab)
    n_settle = int(settle_periods(scenario, P, has)[0])
    h = simulate(scenario, ab, t_end=(n_settle + periods) / scenario.f_rot)
    n = periods * scenario.steps_per_period
    X1 = np.abs(np.fft.rfft(h.x1[-n - 1:-1])) * (2.0 / n)
    XR = (np.abs(np.fft.rfft(h.x2[-n - 1:-1] - h.x1[-n - 1:-1])) * (2.0 / n) if has
          else np.full(X1.size, np.nan))
    j = np.array([j for j in range(1, order * int(scenario.harmonics.max())) if j % order])
    bins = j * periods // order
    return pd.DataFrame({"per_rev": j / order, "f_Hz": j / order * scenario.f_rot,
                         "x1": X1[bins], "stroke": XR[bins]})


#: Standard gravity (m/s²), the unit g in which rotorcraft vibration is specified.
G0 = 9.80665


def acceleration_g(f: ArrayLike, x: ArrayLike) -> NDArray:
    """Acceleration amplitude (g) of a harmonic displacement of amplitude ``x`` at ``f``.

    ``(2 pi f)^2 x / g0``: the unit rotorcraft vibration is specified in (cockpit N/rev
    vibration is of the order of 0.1 g).

    Parameters
    ----------
    f : array_like
        Frequency (Hz).
    x : array_like
        Displacement amplitude (m), broadcast against ``f``.

    Returns
    -------
    numpy.ndarray
        Acceleration amplitude (g).
    """
    return (2.0 * np.pi * np.asarray(f, dtype=float)) ** 2 * np.asarray(x, dtype=float) / G0


def attenuation_ratio(A: ArrayLike, A_none: ArrayLike) -> NDArray:
    """Attenuation ratio (%) ``100 (1 - A / A_none)`` per harmonic.

    Positive: the absorber reduces x1 at that harmonic; negative: it amplifies it.

    Parameters
    ----------
    A, A_none : array_like
        x1 amplitudes with the absorber and of the primary alone, in the same units and of
        broadcastable shapes.

    Returns
    -------
    numpy.ndarray
        The ratio (%).
    """
    return 100.0 * (1.0 - np.asarray(A, dtype=float) / np.asarray(A_none, dtype=float))


def attenuation(scenario: Scenario, absorber: str | Absorber, *, measurement: str = "steady",
                **kwargs) -> NDArray:
    """The paper's attenuation ratio (Fig. 7), in percent, at each ``f_i``.

    ``100 (1 - A_abs(f_i) / A_none(f_i))`` where ``A_abs`` is the amplitude of x1 with the
    absorber and ``A_none`` that of the primary alone under the same excitation, both from
    the same ``measurement``: ``"steady"`` (:func:`steady_state_amplitudes`) or
    ``"record"`` (:func:`record_amplitudes`, the paper's whole-record FFT).

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary, the excitation and the measurement settings.
    absorber : {"linear", "nonlinear"} or Absorber
        Configuration of :func:`ndva_study.model.absorber_for`.
    measurement : {"steady", "record"}
        Which amplitudes are compared.
    **kwargs
        Passed to the measurement's function for both runs (e.g. ``t_end``, ``window``
        for ``"record"``).

    Returns
    -------
    numpy.ndarray, shape (n_harmonics,)
        The ratio (%) at each ``f_i``.

    Raises
    ------
    ValueError
        For an unknown ``measurement``.
    SimulationError
        If either run fails.
    """
    if measurement == "steady":
        A = steady_state_amplitudes(scenario, absorber, **kwargs)
        A0 = steady_state_amplitudes(scenario, "none", **kwargs)
    elif measurement == "record":
        A = record_amplitudes(scenario, absorber, **kwargs)
        A0 = record_amplitudes(scenario, "none", **kwargs)
    else:
        raise ValueError(f"measurement: expected 'steady' or 'record', got {measurement!r}")
    return attenuation_ratio(A, A0)


def attenuation_summary(scenario: Scenario, att: ArrayLike) -> dict[str, float]:
    """Scalars of an attenuation-per-harmonic vector (%), for tables and sweeps.

    ``bpf``: at the blade-passing frequency; ``mean``: over all harmonics; ``mean_other``:
    over all but the BPF (the bandwidth side of the trade-off); ``neighbours``: mean of
    the two harmonics next to the BPF; ``worst``: the most negative (an amplification).

    Parameters
    ----------
    scenario : Scenario
        Locates the BPF among the harmonics (``scenario.bpf_index``).
    att : array_like, shape (n_harmonics,)
        Attenuation ratio (%) at each ``f_i``, e.g. from :func:`attenuation`.

    Returns
    -------
    dict of str to float
        ``bpf``, ``mean``, ``mean_other``, ``neighbours`` and ``worst`` (%).
    """
    a = np.asarray(att, dtype=float)
    b = scenario.bpf_index
    other = np.delete(a, b)
    nb = [i for i in (b - 1, b + 1) if 0 <= i < a.size]
    return {"bpf": float(a[b]), "mean": float(np.mean(a)), "mean_other": float(np.mean(other)),
            "neighbours": float(np.mean(a[nb])), "worst": float(np.min(a))}
