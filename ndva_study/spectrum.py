"""Spectra of the primary's response: the FFT, amplitudes and attenuation.

Two distinct measurements feed :func:`attenuation`:

1. :func:`ndva_study.steady.steady_state_amplitudes` — the periodic steady state: the
   transient is discarded (scaled with the slowest decay of the scenario at hand), whole
   fundamental periods are analysed so every ``f_i`` lies on a DFT bin (no window
   function needed), every harmonic must converge and the state must return after one
   rotor period.
2. :func:`record_amplitudes` — the paper's measurement (Fig. 6): the FFT of the whole
   record simulated from rest, start-up transient included, with an explicit window and
   record length. Its numbers depend on both choices; the steady state's do not.

:func:`attenuation` turns either into the paper's "attenuation ratio" (Fig. 7).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
import pandas as pd
from numpy.typing import ArrayLike, NDArray

from .checks import check_choice
from .model import Absorber
from .scenario import Scenario, absorber_for
from .simulate import IntegrationMethod, absorber_rows, record_batch, simulate
from .status import Status
from .steady import settle_periods, steady_state_amplitudes

__all__ = [
    "G0",
    "Measurement",
    "acceleration_g",
    "amplitude_spectrum",
    "attenuation",
    "attenuation_ratio",
    "attenuation_summary",
    "harmonic_amplitudes",
    "record_amplitudes",
    "record_amplitudes_batch",
    "subharmonic_amplitudes",
]

#: How a response's amplitudes are measured: ``"steady"`` the periodic steady state
#: (:func:`ndva_study.steady.steady_state_amplitudes`), ``"record"`` the paper's FFT of the
#: whole record from rest (:func:`record_amplitudes`).
Measurement = Literal["steady", "record"]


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
    # Imported here: scipy.signal (with scipy.stats) costs a second at import, in every
    # process that imports the package's measurements, most of which never window.
    from scipy.signal import get_window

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
                      window: str = "boxcar",
                      method: IntegrationMethod = "fast") -> NDArray:
    """The paper's measurement: FFT of x1 over a record simulated from rest.

    The record covers ``[t_start, t_end]`` (default the whole of ``[0, scenario.settings.t_end]``,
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
        End of the record and of the simulation (s); default ``scenario.settings.t_end``.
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
    t_end = scenario.settings.t_end if t_end is None else float(t_end)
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
    idx = np.rint(scenario.system.f / (freq[1] - freq[0])).astype(np.int64)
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
        End of the record and of the simulation (s); default ``scenario.settings.t_end``.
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
    out = np.full((P.shape[0], scenario.system.f.size), np.nan)
    status = np.zeros(P.shape[0], dtype=np.int64)
    for start in range(0, P.shape[0], chunk):
        rows = slice(start, start + chunk)
        t, X1, _, s = record_batch(scenario, P[rows], t_end)
        status[rows] = s
        for j, i in enumerate(range(*rows.indices(P.shape[0]))):
            if s[j] == Status.OK:
                out[i] = _read_bins(t, X1[j], scenario, t_start, window)
    return out, status


def subharmonic_amplitudes(scenario: Scenario, absorber: str | Absorber | None, *,
                           order: int = 2, periods: int = 16) -> pd.DataFrame:
    """Lines between the rotor harmonics: x1 and stroke amplitudes at ``j / order`` per rev.

    The record from rest (fast path) runs through the transient of
    :func:`ndva_study.steady.settle_periods` and ``periods`` further rotor periods, a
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
    P, has = absorber_rows(ab)
    n_settle = int(settle_periods(scenario, P, has)[0])
    h = simulate(scenario, ab, t_end=(n_settle + periods) / scenario.system.f_rot)
    n = periods * scenario.settings.steps_per_period
    X1 = np.abs(np.fft.rfft(h.x1[-n - 1:-1])) * (2.0 / n)
    XR = (np.abs(np.fft.rfft(h.x2[-n - 1:-1] - h.x1[-n - 1:-1])) * (2.0 / n) if has
          else np.full(X1.size, np.nan))
    j = np.array([j for j in range(1, order * int(scenario.system.harmonics.max())) if j % order])
    bins = j * periods // order
    return pd.DataFrame({"per_rev": j / order, "f_Hz": j / order * scenario.system.f_rot,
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


def attenuation(scenario: Scenario, absorber: str | Absorber, *,
                measurement: Measurement = "steady", **kwargs) -> NDArray:
    """The paper's attenuation ratio (Fig. 7), in percent, at each ``f_i``.

    ``100 (1 - A_abs(f_i) / A_none(f_i))`` where ``A_abs`` is the amplitude of x1 with the
    absorber and ``A_none`` that of the primary alone under the same excitation, both from
    the same ``measurement``: ``"steady"`` (:func:`ndva_study.steady.steady_state_amplitudes`) or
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
    check_choice(measurement, "measurement", Measurement)
    if measurement == "steady":
        A = steady_state_amplitudes(scenario, absorber, **kwargs)
        A0 = steady_state_amplitudes(scenario, "none", **kwargs)
    else:
        A = record_amplitudes(scenario, absorber, **kwargs)
        A0 = record_amplitudes(scenario, "none", **kwargs)
    return attenuation_ratio(A, A0)


def attenuation_summary(scenario: Scenario, att: ArrayLike) -> dict[str, float]:
    """Scalars of an attenuation-per-harmonic vector (%), for tables and sweeps.

    ``bpf``: at the blade-passing frequency; ``mean``: over all harmonics; ``mean_other``:
    over all but the BPF (the bandwidth side of the trade-off); ``neighbours``: mean of
    the two harmonics next to the BPF; ``worst``: the most negative (an amplification).

    Parameters
    ----------
    scenario : Scenario
        Locates the BPF among the harmonics (``scenario.system.bpf_index``).
    att : array_like, shape (n_harmonics,)
        Attenuation ratio (%) at each ``f_i``, e.g. from :func:`attenuation`.

    Returns
    -------
    dict of str to float
        ``bpf``, ``mean``, ``mean_other``, ``neighbours`` and ``worst`` (%).
    """
    a = np.asarray(att, dtype=float)
    b = scenario.system.bpf_index
    other = np.delete(a, b)
    nb = [i for i in (b - 1, b + 1) if 0 <= i < a.size]
    return {"bpf": float(a[b]), "mean": float(np.mean(a)), "mean_other": float(np.mean(other)),
            "neighbours": float(np.mean(a[nb])), "worst": float(np.min(a))}
