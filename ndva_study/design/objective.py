"""The GA's objective: Eq. (12)–(13), the k_eff constraint and what a candidate is worth.

The design variables are the paper's ``X = (m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
:func:`fitness` evaluates Eq. (12), ``I = Σ w_i A(f_i)``, for a batch of such rows on the
fast batched steady-state path (or the paper's whole-record FFT); :func:`evaluate` also
returns what the measurement found. A candidate without a valid Eq. (12) value — non-finite
or non-physical parameters, a non-positive tangent stiffness, a diverged or under-resolved
run, a response that is not T-periodic ("not periodic") or whose start-up transient is
chaotic ("sensitive"), and by default one that is still approaching ("not converged") or
whose settling stopped at its cap before the transient could decay ("settling capped") —
gets ``inf``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import check_choice
from ..frf import linear_amplitudes
from ..scenario import Scenario
from ..simulate import candidate_params
from ..spectrum import Measurement, record_amplitudes_batch
from ..status import Status
from ..steady import steady_state_batch

__all__ = [
    "DESIGN_UNITS",
    "DESIGN_VARIABLES",
    "Evaluation",
    "Policy",
    "as_design",
    "equal_weights",
    "evaluate",
    "fitness",
    "k_eff_constraint",
    "normalised_weights",
    "validate_weights",
]


#: The paper's design variables, in the order of every design row ``X``.
DESIGN_VARIABLES = ("m2", "a1", "a3", "a5")
#: Their units.
DESIGN_UNITS = {"m2": "kg", "a1": "N/m", "a3": "N/m^3", "a5": "N/m^5"}
#: What to do with a response that is not a steady state: ``"reject"`` counts it as
#: invalid, ``"keep"`` uses its last period's amplitudes.
Policy = Literal["reject", "keep"]


def equal_weights(scenario: Scenario) -> NDArray:
    """The equal weights of Eq. (13), ``w_i = 1/n`` for the n excitation harmonics.

    Parameters
    ----------
    scenario : Scenario
        Gives n, the number of harmonics in ``scenario.system.f``.

    Returns
    -------
    numpy.ndarray, shape (n,)
    """
    n = scenario.system.f.size
    return np.full(n, 1.0 / n)


def validate_weights(weights: ArrayLike | None, scenario: Scenario) -> NDArray:
    """Weights ``w_i`` of Eq. (12): Eq. (13)'s ``1/n`` by default, else checked.

    Parameters
    ----------
    weights : array_like or None
        One weight per harmonic; None for :func:`equal_weights`.
    scenario : Scenario
        Gives the number of harmonics.

    Returns
    -------
    numpy.ndarray, shape (n,)
        The weights as floats.

    Raises
    ------
    ValueError
        If the weights are not one finite, non-negative number per harmonic of the
        scenario with at least one positive.
    """
    if weights is None:
        return equal_weights(scenario)
    n = scenario.system.f.size
    try:
        w = np.asarray(weights, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(
            f"weights: expected {n} non-negative numbers (one per harmonic f_i), got "
            f"{weights!r}"
        ) from None
    if w.ndim != 1 or w.size != n:
        raise ValueError(
            f"weights: expected {n} values (one per harmonic f_i of scenario "
            f"{scenario.name!r}), got shape {w.shape}: {np.ravel(w).tolist()}"
        )
    if not np.all(np.isfinite(w)):
        raise ValueError(f"weights: expected finite values, got {w.tolist()}")
    if np.any(w < 0):
        raise ValueError(f"weights: expected non-negative values, got {w.tolist()}")
    if not np.any(w > 0):
        raise ValueError(f"weights: expected at least one positive value, got {w.tolist()}")
    return w


def as_design(X: ArrayLike) -> NDArray:
    """Design rows ``(m2, a1, a3, a5)`` as a float array of shape (n, 4).

    Only the shape is checked: non-finite or non-physical values pass, for
    :func:`evaluate` to mark them invalid.

    Parameters
    ----------
    X : array_like, shape (n, 4) or (4,)
        Designs: mass (kg) and spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵).

    Returns
    -------
    numpy.ndarray, shape (n, 4)

    Raises
    ------
    ValueError
        If ``X`` is not numbers, or not rows of four.
    """
    try:
        X = np.atleast_2d(np.asarray(X, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(
            f"X: expected numbers in rows (m2, a1, a3, a5), got {X!r}"
        ) from None
    if X.ndim != 2 or X.shape[1] != 4:
        raise ValueError(
            f"X: expected shape (n, 4) in the order (m2, a1, a3, a5), got {X.shape}"
        )
    return X


def k_eff_constraint(X: ArrayLike, k_eff_margin: float = 0.0) -> NDArray:
    """Normalised Eq. (8) constraint ``G0 <= 0``: ``min_x k_eff >= k_eff_margin · a1``.

    ``G0 = 9 a3² / (20 a1 a5 (1 - k_eff_margin)) - 1`` for ``a3 < 0`` (the minimum of
    ``k_eff = a1 + 3 a3 x² + 5 a5 x⁴`` is ``a1 - 9 a3² / (20 a5)``); ``-1`` for
    ``a3 >= 0`` and ``a5 >= 0`` (``k_eff >= a1``); ``+inf`` where ``a5 < 0``, or
    ``a3 < 0 = a5`` (unbounded softening), or the row is not finite.

    Parameters
    ----------
    X : array_like, shape (n, 4) or (4,)
        Designs ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵); ``a1 <= 0`` also gives
        ``+inf``.
    k_eff_margin : float
        Required reserve ``min_x k_eff / a1`` (-), in [0, 1).

    Returns
    -------
    numpy.ndarray, shape (n,)
        ``G0`` (-); feasible where ``<= 0``.

    Raises
    ------
    ValueError
        If ``X`` is not rows of four numbers.
    """
    X = as_design(X)
    _, a1, a3, a5 = X.T
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        g = 9.0 * a3 ** 2 / (20.0 * a1 * a5 * (1.0 - k_eff_margin)) - 1.0
    g = np.where(a3 >= 0, -1.0, g)
    bad = ~np.all(np.isfinite(X), axis=1) | (a5 < 0) | (a1 <= 0) | ((a3 < 0) & (a5 <= 0))
    return np.where(bad | ~np.isfinite(g), np.inf, g)


@dataclass(frozen=True, eq=False, kw_only=True)
class Evaluation:
    """Eq. (12) for a batch of candidates, with what the measurement found.

    Attributes
    ----------
    fitness : ndarray, shape (n,)
        ``I = Σ w_i A(f_i)`` (m); ``inf`` where :attr:`valid` is False.
    amplitudes : ndarray, shape (n, n_harmonics)
        x1 amplitude (m) at each ``f_i``; NaN where no measurement exists.
    status : ndarray of int, shape (n,)
        :class:`~ndva_study.status.Status` codes (any member, ``INVALID`` for a row that
        is not a physical absorber and was not simulated).
    valid : ndarray of bool, shape (n,)
        Whether ``fitness`` is a measurement.
    stroke : ndarray, shape (n,)
        Largest absorber stroke ``|x2 - x1|`` (m) in the last steady-state window (NaN
        for the record measurement or without a run).
    k_eff_g : ndarray, shape (n,)
        The constraint :func:`k_eff_constraint` (<= 0 is feasible).
    """

    fitness: NDArray
    amplitudes: NDArray
    status: NDArray
    valid: NDArray
    stroke: NDArray
    k_eff_g: NDArray


def evaluate(X: ArrayLike, scenario: Scenario, weights: ArrayLike | None = None,
             measurement: Measurement = "steady", *, not_converged: Policy = "reject",
             not_periodic: Policy = "reject", k_eff_margin: float = 0.0,
             chunk: int = 256) -> Evaluation:
    """Eq. (12) for candidate rows ``X = (m2, a1, a3, a5)``, with status and amplitudes.

    Parameters
    ----------
    X : array_like, shape (n, 4)
        Absorber mass (kg) and spring coefficients of Eq. (5) (N/m, N/m³, N/m⁵).
    scenario : Scenario
        Primary, excitation and ``zeta2`` (the ζ of Eq. (7)).
    weights : array_like, optional
        ``w_i`` of Eq. (12), one per harmonic; default Eq. (13)'s ``1/n``.
    measurement : {"steady", "record"}
        ``"steady"``: periodic steady state on the fast batched path
        (:func:`ndva_study.steady.steady_state_batch`); ``"record"``: the paper's FFT of
        the whole record from rest (:func:`ndva_study.spectrum.record_amplitudes_batch`),
        with the steady state run as well for its status, so that a candidate without a
        T-periodic steady state is rejected whichever the measurement.
    not_converged : {"reject", "keep"}
        A steady state still approaching after ``scenario.settings.max_windows`` windows, or one
        whose settling stopped at its cap ("settling capped"): "reject" (default) counts it
        as invalid; "keep" uses the last period's amplitudes.
    not_periodic : {"reject", "keep"}
        A response that is not T-periodic (subharmonic, quasi-periodic or chaotic): its
        harmonic amplitudes miss the vibration between the harmonics that Eq. (12) never
        sees, so "reject" (default, and always in the optimisers) counts it as invalid;
        "keep" uses the last period's amplitudes, for comparisons that show what a
        design does (the status flags it).
    k_eff_margin : float
        Required reserve of tangent stiffness in the constraint (see
        :func:`k_eff_constraint`); rows that violate it are not simulated.
    chunk : int
        Rows per simulation call, which bounds memory whatever n is.

    Returns
    -------
    Evaluation
    """
    X = as_design(X)
    w = validate_weights(weights, scenario)
    check_choice(measurement, "measurement", Measurement)
    check_choice(not_converged, "not_converged", Policy)
    check_choice(not_periodic, "not_periodic", Policy)
    if int(chunk) < 1:
        raise ValueError(f"chunk: expected a positive number of rows, got {chunk!r}")
    if not (isinstance(k_eff_margin, (int, float)) and 0 <= k_eff_margin < 1):
        raise ValueError(f"k_eff_margin: expected a number in [0, 1), got {k_eff_margin!r}")
    n, nh = X.shape[0], scenario.system.f.size
    amps = np.full((n, nh), np.nan)
    stroke = np.full(n, np.nan)
    status = np.full(n, Status.INVALID, dtype=np.int64)
    g0 = k_eff_constraint(X, k_eff_margin)
    physical = np.all(np.isfinite(X), axis=1) & (X[:, 0] > 0) & (X[:, 1] > 0) & (X[:, 3] >= 0)
    status[physical & (g0 > 0)] = Status.NEGATIVE_STIFFNESS
    run = np.flatnonzero(physical & (g0 <= 0))
    for start in range(0, run.size, int(chunk)):
        rows = run[start:start + int(chunk)]
        P = candidate_params(X[rows], scenario.ndva.zeta2)
        # Only Status.OK counts unless not-periodic responses are kept for display, so a
        # chaotic start-up may end the row at once.
        b = steady_state_batch(scenario, P, chunk=int(chunk),
                               stop_sensitive=not_periodic == "reject")
        amps[rows], status[rows], stroke[rows] = b.amplitudes, b.status, b.stroke
        if measurement == "record":
            a, s = record_amplitudes_batch(scenario, P, chunk=min(int(chunk), 64))
            amps[rows] = a
            status[rows] = np.where(s == Status.OK, b.status, s)
    ok = status == Status.OK
    if not_converged == "keep":
        ok |= (status == Status.NOT_CONVERGED) | (status == Status.SETTLING_CAPPED)
    if not_periodic == "keep":
        ok |= status == Status.NOT_PERIODIC
    ok &= np.all(np.isfinite(amps), axis=1)
    I = np.full(n, np.inf)
    # An explicit per-row sum, not a BLAS product: its value must not depend on how many
    # rows share the call, or the GA's best would not re-evaluate to the same number.
    I[ok] = np.sum(amps[ok] * w, axis=1)
    return Evaluation(fitness=I, amplitudes=amps, status=status, valid=ok, stroke=stroke,
                      k_eff_g=g0)


def fitness(X: ArrayLike, scenario: Scenario, weights: ArrayLike | None = None,
            measurement: Measurement = "steady", **kwargs: Any) -> NDArray:
    """The GA's objective, Eq. (12): ``I = Σ_i w_i A(f_i)`` (m), one value per row of X.

    Parameters
    ----------
    X : array_like, shape (n, 4)
        Candidates ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).
    scenario : Scenario
    weights : array_like, optional
        Non-negative, finite, one per harmonic; default the equal ``1/n`` of Eq. (13).
    measurement : {"steady", "record"}
        Steady-state amplitudes (fast batched path) or the paper's whole-record FFT.
    **kwargs
        ``not_converged``, ``not_periodic``, ``k_eff_margin``, ``chunk`` of
        :func:`evaluate`.

    Returns
    -------
    ndarray, shape (n,)
        ``inf`` for a candidate without a valid value (see :func:`evaluate`).

    Raises
    ------
    ValueError
        On bad weights, X of the wrong shape, or an unknown measurement.

    Examples
    --------
    Eq. (12) of the BPF-tuned DVA, as a design row ``(m2, k2, 0, 0)``, in µm:

    >>> from ndva_study import load_scenario, reference_scenario_path, tuned_absorber
    >>> s = load_scenario(reference_scenario_path())
    >>> dva = tuned_absorber(s, "bpf")
    >>> I = fitness([[dva.m2, dva.a1, 0.0, 0.0]], s)
    >>> round(1e6 * float(I[0]), 2)
    80.7
    """
    return evaluate(X, scenario, weights, measurement, **kwargs).fitness


def normalised_weights(scenario: Scenario) -> NDArray:
    """Weights ``w_i = 1 / (n A_none(f_i))`` that make Eq. (12) the mean relative amplitude.

    With them ``I = mean_i A(f_i) / A_none(f_i) = 1 - mean attenuation / 100``: every
    harmonic counts by how much it is reduced, not by how large it is. ``A_none`` is the
    exact steady state of the primary alone (:func:`ndva_study.frf.linear_amplitudes`).
    The paper allows weights "adjusted to prioritize certain frequencies" (Sec. 3); with
    equal weights the largest harmonic, here the primary's resonance, dominates.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary and the excitation harmonics.

    Returns
    -------
    numpy.ndarray, shape (n,)
        The weights (1/m).
    """
    A0 = linear_amplitudes(scenario, None)
    return 1.0 / (A0.size * A0)
