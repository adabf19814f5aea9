"""Arithmetic whose results are the same bits on every x86-64 CPU.

A saved or printed number of the study must not depend on the CPU that computed it. Three
things in the usual numerical stack do: glibc's ``exp``, ``log``, ``pow``, ``sin`` and
``cos`` pick an FMA or a non-FMA variant at load time (and so do Python's ``math`` and
``**``, which call them); NumPy's transcendental loops pick SVML or their own AVX-512 code
on CPUs that have it; and OpenBLAS picks its kernels (and with them the order and fusing
of every dot product, ``@``, ``linalg.solve`` and ``linalg.eigvals``) by CPU model. The
GA, chaotic start-ups and basin boundaries then grow a last-bit difference into a
different optimum.

This module is the one home of the replacements. Everything here uses only operations
whose results IEEE 754 fixes (``+ - * /`` and ``sqrt``, each a separate NumPy loop, so no
multiply-add is fused), in a fixed order, or it is correctly rounded: the transcendental
functions are evaluated by :mod:`mpmath` at 128 bits and rounded once to a double, which
is the correctly rounded result unless the exact value lies within 2^-128 (relative) of a
midpoint between two doubles.
"""

from __future__ import annotations

import functools
import math
from fractions import Fraction
from typing import NamedTuple

import mpmath
import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "CircleTable",
    "cos_sin_2pi",
    "exp10",
    "harmonic_sum",
    "log10",
    "power",
    "slowest_decay",
    "solve",
]

# A private context: mpmath's global one is shared with every other user of the package.
_MP = mpmath.MPContext()
_MP.prec = 128


def _elementwise(fn, *args: ArrayLike) -> NDArray:
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in args))
    out = np.empty(arrays[0].shape)
    flat = [a.ravel() for a in arrays]
    res = out.reshape(-1)
    for i in range(res.size):
        res[i] = fn(*(float(a[i]) for a in flat))
    return out


def _exp10(x: float) -> float:
    if x != x:
        return x
    return float(_MP.power(10, _MP.mpf(x)))


def _log10(x: float) -> float:
    if x != x or x < 0:
        return float("nan")
    if x == 0:
        return float("-inf")
    if x == float("inf"):
        return x
    return float(_MP.log10(_MP.mpf(x)))


def _power(x: float, p: float) -> float:
    if x != x or p != p:
        return float("nan")
    if x < 0 and p != int(p):
        return float("nan")
    if x == 0:
        return 0.0 if p > 0 else (1.0 if p == 0 else float("inf"))
    if p == int(p) and abs(p) <= 64:
        # A whole exponent (the GA's 16 and 21): exact in rationals, then rounded once,
        # several times faster than mpmath and the same double.
        try:
            return float(Fraction(x) ** int(p))
        except OverflowError:
            return math.copysign(math.inf, x) if int(p) % 2 else math.inf
    return float(_MP.power(_MP.mpf(x), _MP.mpf(p)))


def exp10(x: ArrayLike) -> NDArray:
    """``10**x``, correctly rounded, elementwise.

    Parameters
    ----------
    x : array_like
        Exponents (-).

    Returns
    -------
    numpy.ndarray
        ``10**x`` with the shape of ``x`` (``inf`` where it overflows, NaN for NaN).

    Examples
    --------
    >>> float(exp10(0.5)) == 3.1622776601683795
    True
    """
    return _elementwise(_exp10, x)


def log10(x: ArrayLike) -> NDArray:
    """Decimal logarithm, correctly rounded, elementwise.

    Parameters
    ----------
    x : array_like
        Positive numbers; 0 gives ``-inf``, a negative number or NaN gives NaN.

    Returns
    -------
    numpy.ndarray
        ``log10(x)`` with the shape of ``x``.
    """
    return _elementwise(_log10, x)


def power(x: ArrayLike, p: ArrayLike) -> NDArray:
    """``x**p``, correctly rounded, elementwise with broadcasting.

    Parameters
    ----------
    x : array_like
        Bases; a negative base needs a whole exponent (NaN otherwise).
    p : array_like
        Exponents.

    Returns
    -------
    numpy.ndarray
        ``x**p`` with the broadcast shape.
    """
    return _elementwise(_power, x, p)


class CircleTable(NamedTuple):
    """``cos(2π k / n)`` and ``sin(2π k / n)`` for ``k = 0 … n-1``, correctly rounded.

    Parameters
    ----------
    cos, sin : numpy.ndarray, shape (n,)
        The cosines and the sines (-), read-only.
    """

    cos: NDArray
    sin: NDArray


@functools.lru_cache(maxsize=16)
def cos_sin_2pi(n: int) -> CircleTable:
    """The n-th roots of unity as a cosine and a sine table, correctly rounded.

    Every sample of Eq. (9) on a grid of ``n`` points per rotor period, and every DFT
    coefficient over one period, is one of these values: they are computed once per ``n``
    and cached (read-only).

    Parameters
    ----------
    n : int
        Points per period, at least 1.

    Returns
    -------
    CircleTable
        Arrays of length ``n``.

    Raises
    ------
    ValueError
        For an ``n`` that is not a positive whole number.
    """
    if isinstance(n, bool) or int(n) != n or n < 1:
        raise ValueError(f"n: expected a positive whole number, got {n!r}")
    n = int(n)
    c = np.array([float(_MP.cospi(_MP.mpf(2 * k) / n)) for k in range(n)])
    s = np.array([float(_MP.sinpi(_MP.mpf(2 * k) / n)) for k in range(n)])
    c.setflags(write=False)
    s.setflags(write=False)
    return CircleTable(c, s)


def harmonic_sum(amplitudes: ArrayLike, orders: ArrayLike, n: int) -> NDArray:
    """Eq. (9) on ``n`` points of one period: ``Σ_i F0_i cos(2π h_i j / n)``, ``j < n``.

    The cosines come from :func:`cos_sin_2pi` (the phase ``h_i j mod n`` is exact in
    integers) and the terms are added in the order of the harmonics, one NumPy loop each,
    instead of by a BLAS matrix product whose order and fusing follow the CPU.

    Parameters
    ----------
    amplitudes : array_like, shape (m,)
        Force amplitudes ``F0_i`` (N).
    orders : array_like of int, shape (m,)
        Harmonic orders ``h_i`` (multiples of the rotor frequency).
    n : int
        Points per period.

    Returns
    -------
    numpy.ndarray, shape (n,)
        The force (N) at ``t = j T / n``.
    """
    F0 = np.asarray(amplitudes, dtype=float)
    h = np.asarray(orders, dtype=np.int64)
    if F0.shape != h.shape or F0.ndim != 1:
        raise ValueError(f"amplitudes, orders: expected two vectors of one length, got "
                         f"shapes {F0.shape} and {h.shape}")
    cos = cos_sin_2pi(n).cos
    j = np.arange(n, dtype=np.int64)
    F = np.zeros(n)
    for Fi, hi in zip(F0, h, strict=True):
        F = F + Fi * cos[(hi * j) % n]
    return F


def slowest_decay(m1: float, c1: float, k1: float, m2: ArrayLike, c2: ArrayLike,
                  k2: ArrayLike, iterations: int = 160) -> NDArray:
    """Smallest modal decay rate (1/s) of the linear two-mass system of Eq. (10)–(11).

    The characteristic polynomial of the primary (m1, c1, k1) with an absorber (m2, c2,
    k2) is ``m1 m2 λ⁴ + (m1 c2 + m2 c1 + m2 c2) λ³ + (m1 k2 + m2 k1 + m2 k2 + c1 c2) λ² +
    (c1 k2 + c2 k1) λ + k1 k2``. Every root has ``Re λ < -s`` exactly when the polynomial
    shifted by ``s`` is Hurwitz (Liénard–Chipart for a quartic: ``b0, b1, b3 > 0`` and
    ``b3 b2 b1 > b1² + b3² b0``), which is monotone in ``s``: the decay rate is found by
    bisection on ``[0, a3 / 4]`` (a3/4 is the mean decay rate), with arithmetic alone
    (compiled, without fast-math),
    instead of by LAPACK's eigenvalues, whose last bits follow the CPU.

    Parameters
    ----------
    m1, c1, k1 : float
        Primary mass (kg), damping (N s/m) and stiffness (N/m).
    m2, c2, k2 : array_like
        Absorber mass (kg), damping (N s/m) and stiffness (N/m) per row, positive mass
        and non-negative damping and stiffness.
    iterations : int
        Bisection steps (each halves the bracket).

    Returns
    -------
    numpy.ndarray
        ``min(-Re λ)`` per row (1/s); 0 for a system that does not decay.
    """
    rows = np.broadcast_arrays(np.asarray(m2, float), np.asarray(c2, float),
                               np.asarray(k2, float))
    shape = rows[0].shape
    m2, c2, k2 = (np.ascontiguousarray(v).ravel() for v in rows)
    out = _slowest_decay_rows(float(m1), float(c1), float(k1), m2, c2, k2, int(iterations))
    return out.reshape(shape)


@njit(cache=True)
def _hurwitz(a3, a2, a1, a0, s):
    b3 = a3 - 4.0 * s
    b2 = a2 - 3.0 * a3 * s + 6.0 * s * s
    b1 = a1 - 2.0 * a2 * s + 3.0 * a3 * s * s - 4.0 * s * s * s
    b0 = a0 - a1 * s + a2 * s * s - a3 * s * s * s + s * s * s * s
    return b3 > 0 and b1 > 0 and b0 > 0 and b3 * b2 * b1 > b1 * b1 + b3 * b3 * b0


@njit(cache=True)
def _slowest_decay_rows(m1, c1, k1, m2, c2, k2, iterations):
    # Compiled without fastmath: each operation rounds on its own, as NumPy's would.
    out = np.empty(m2.size)
    for i in range(m2.size):
        den = m1 * m2[i]
        a3 = (m1 * c2[i] + m2[i] * c1 + m2[i] * c2[i]) / den
        a2 = (m1 * k2[i] + m2[i] * k1 + m2[i] * k2[i] + c1 * c2[i]) / den
        a1 = (c1 * k2[i] + c2[i] * k1) / den
        a0 = (k1 * k2[i]) / den
        lo = 0.0
        hi = a3 * 0.25 if a3 * 0.25 > 0.0 else 0.0
        stable = _hurwitz(a3, a2, a1, a0, 0.0)
        for _ in range(iterations):
            mid = 0.5 * (lo + hi)
            if _hurwitz(a3, a2, a1, a0, mid):
                lo = mid
            else:
                hi = mid
        out[i] = lo if stable else 0.0
    return out


def solve(A: ArrayLike, b: ArrayLike) -> NDArray:
    """``A x = b`` for one small dense system, by Gaussian elimination with partial pivoting.

    For the Newton steps of shooting and continuation (4–5 unknowns), where LAPACK's
    result would follow OpenBLAS's CPU-chosen kernels in its last bits.

    Parameters
    ----------
    A : array_like, shape (n, n)
        The matrix.
    b : array_like, shape (n,)
        The right-hand side.

    Returns
    -------
    numpy.ndarray, shape (n,)

    Raises
    ------
    numpy.linalg.LinAlgError
        If ``A`` is singular (a zero pivot) or not finite.
    """
    M = np.array(A, dtype=float)
    x = np.array(b, dtype=float)
    n = M.shape[0]
    if M.shape != (n, n) or x.shape != (n,):
        raise ValueError(f"A, b: expected shapes (n, n) and (n,), got {M.shape} and {x.shape}")
    if not (np.all(np.isfinite(M)) and np.all(np.isfinite(x))):
        raise np.linalg.LinAlgError("solve: the system is not finite")
    for k in range(n):
        p = k + int(np.argmax(np.abs(M[k:, k])))
        if M[p, k] == 0.0:
            raise np.linalg.LinAlgError("solve: singular matrix")
        if p != k:
            M[[k, p]] = M[[p, k]]
            x[[k, p]] = x[[p, k]]
        f = M[k + 1:, k] / M[k, k]
        M[k + 1:, k:] = M[k + 1:, k:] - f[:, None] * M[k, k:]
        x[k + 1:] = x[k + 1:] - f * x[k]
    for k in range(n - 1, -1, -1):
        s = x[k]
        for j in range(k + 1, n):
            s = s - M[k, j] * x[j]
        x[k] = s / M[k, k]
    return x
