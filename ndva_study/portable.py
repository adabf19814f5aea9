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
multiply-add is fused), in a fixed order, or it is correctly rounded, and so the same
double however it was computed. :func:`exp10`, :func:`log10` and :func:`power` are
evaluated first in compiled double-double arithmetic (about 104 bits) with a proven bound
of its error, and that double is returned when the whole interval the bound allows rounds
to it; the rare others (a value within about 2^-95 of a midpoint between two doubles,
special values, the edges of the range) are evaluated by :mod:`mpmath` at 128 bits, or
exactly in rationals for a whole exponent, and rounded once. The circle table comes from
mpmath. An mpmath result is the correctly rounded one unless the exact value lies within
2^-128 (relative) of a midpoint.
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


def _elementwise(fast, exact, *args: ArrayLike) -> NDArray:
    # The compiled double-double path decides almost every element; the rest (a result
    # too close to a midpoint between two doubles, special values, the edges of the range)
    # take the 128-bit one, element by element.
    arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in args))
    shape = arrays[0].shape
    flat = [np.ascontiguousarray(a).ravel() for a in arrays]
    out, ok = fast(*flat)
    for i in np.flatnonzero(~ok):
        out[i] = exact(*(float(a[i]) for a in flat))
    return out.reshape(shape)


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


# --- The fast path: double-double arithmetic, compiled, with a proven error bound -------
#
# A double-double (h, l) stands for h + l with |l| <= ulp(h)/2. Only + - * / enter it,
# each rounded on its own (numba without fastmath fuses no multiply-add), so the
# error-free transformations two_sum and two_prod are exact and every result below is the
# same on every CPU -- except the starting guess of the logarithm, which comes from libm
# and is corrected by a Newton step whose residual is measured. Each function carries an
# upper bound of its error, in units of U2 = u^2 = 2^-106 from the bounds of Joldes,
# Muller and Popescu (ACM TOMS 44(2), 2017), rounded up: 4 U2 for a sum of two
# double-doubles (their 3 u^2 + 13 u^3), 8 U2 for a product (their 7 u^2), 3 U2 for a
# double-double times a double (their 1.5 u^2 + 4 u^3). A result is returned only when the
# whole interval (value ± 4 × bound) lies inside one double's rounding interval: it is
# then the correctly rounded double, whatever the computation's last bits were.

_U2 = 2.0**-106
_STEPS = 256        # table steps per octave of exp: |r| <= ln2/512 < 0.00136
_EXP_TERMS = 10     # Taylor terms of expm1(r): remainder below 2^-120 |r|
_DD_TERMS = 6       # in double-double; the terms r^6/7! on (below 2^-69) in doubles
_EXP_MAX_ARG = 700.0  # |t| of exp(t) on the fast path: the result stays a normal double


def _dd(v) -> tuple[float, float]:
    """The double-double nearest an mpmath number."""
    hi = float(v)
    return hi, float(v - _MP.mpf(hi))


def _split(v, bits: int) -> tuple[float, float, float]:
    """``v`` as ``c1 + c2 + c3``, ``c1`` with ``bits`` significant bits (so that ``c1``
    times a small whole number is exact), ``c2`` and ``c3`` the next 53 bits each."""
    m, e = _MP.frexp(v)
    c1 = float(_MP.ldexp(_MP.nint(_MP.ldexp(m, bits)), e - bits))
    r = v - c1
    c2 = float(r)
    return c1, c2, float(r - c2)


def _constants() -> NDArray:
    with _MP.workprec(320):
        ln2, ln10 = _MP.log(2), _MP.log(10)
        rows = [
            *_split(ln2 / _STEPS, 34),  # _LN2_STEP: |n| < 2^19, so n c1 is exact
            *_split(ln2, 42),           # _LN2: |e| < 2^11, so e c1 is exact
            *_split(ln10, 53),          # _LN10
            *_dd(1 / ln10),             # _INV_LN10
            float(_STEPS / ln2),        # _N_PER_UNIT: only picks n
        ]
        for j in range(_STEPS):         # _TABLE: 2^(j/256)
            rows += _dd(_MP.power(2, _MP.mpf(j) / _STEPS))
        for k in range(_EXP_TERMS + 1):  # _FACT: 1/k!
            rows += _dd(1 / _MP.factorial(k))
    out = np.array(rows)
    out.setflags(write=False)
    return out


# Offsets into _C (compile-time constants of the kernels).
_LN2_STEP, _LN2, _LN10, _INV_LN10, _N_PER_UNIT, _TABLE = 0, 3, 6, 9, 11, 12
_FACT = _TABLE + 2 * _STEPS
_C = _constants()


@njit(cache=True)
def _two_sum(a, b):
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


@njit(cache=True)
def _fast_two_sum(a, b):
    s = a + b
    return s, b - (s - a)


@njit(cache=True)
def _two_prod(a, b):
    # Dekker's product with Veltkamp's splitting (exact for |a|, |b| < 2^995).
    p = a * b
    c = 134217729.0 * a
    ah = c - (c - a)
    al = a - ah
    c = 134217729.0 * b
    bh = c - (c - b)
    bl = b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


@njit(cache=True)
def _dd_add(ah, al, bh, bl):
    s, e = _two_sum(ah, bh)
    t, f = _two_sum(al, bl)
    s, e = _fast_two_sum(s, e + t)
    return _fast_two_sum(s, e + f)


@njit(cache=True)
def _dd_mul(ah, al, bh, bl):
    p, e = _two_prod(ah, bh)
    return _fast_two_sum(p, e + (ah * bl + al * bh))


@njit(cache=True)
def _dd_mul_d(ah, al, b):
    p, e = _two_prod(ah, b)
    return _fast_two_sum(p, e + al * b)


@njit(cache=True)
def _expm1_taylor(rh, rl, C):
    """``exp(r) - 1`` for ``|r| <= 0.00136``, relative error below 14 U2.

    ``r (1/1! + r (1/2! + ... r (1/6! + r q)))``, Horner in double-doubles, with
    ``q = 1/7! + r (1/8! + ...)`` in doubles: ``r q`` is below 2^-69 of the sum, so its
    few rounding errors stay below 2^-120 of it.
    """
    q = C[_FACT + 2 * _EXP_TERMS]
    for k in range(_EXP_TERMS - 1, _DD_TERMS, -1):
        q = q * rh + C[_FACT + 2 * k]
    ph, pl = _two_prod(q, rh)
    for k in range(_DD_TERMS, 0, -1):
        ph, pl = _dd_add(ph, pl, C[_FACT + 2 * k], C[_FACT + 1 + 2 * k])
        ph, pl = _dd_mul(ph, pl, rh, rl)
    return ph, pl


@njit(cache=True)
def _exp_dd(th, tl, C):
    """``exp(t) = 2^k (zh + zl) (1 + θ)`` with ``|θ| <= 8 U2`` for ``|t| <= 700``.

    ``t = n ln2/256 + r``, ``|r| <= ln2/512``: ``exp(t) = 2^(n // 256) 2^((n mod 256)/256)
    exp(r)``, the table from mpmath, ``r`` exact to within 0.1 U2 (ln2/256 in three parts,
    ``n c1`` exact).
    """
    n = math.floor(th * C[_N_PER_UNIT] + 0.5)
    rh, rl = _dd_add(th, tl, -n * C[_LN2_STEP], 0.0)
    p2, e2 = _two_prod(n, C[_LN2_STEP + 1])
    rh, rl = _dd_add(rh, rl, -p2, -e2)
    rh, rl = _dd_add(rh, rl, -n * C[_LN2_STEP + 2], 0.0)
    ph, pl = _expm1_taylor(rh, rl, C)
    j = int(n) % _STEPS
    Th, Tl = C[_TABLE + 2 * j], C[_TABLE + 1 + 2 * j]
    qh, ql = _dd_mul(Th, Tl, ph, pl)
    zh, zl = _dd_add(Th, Tl, qh, ql)
    return (int(n) - j) // _STEPS, zh, zl


@njit(cache=True)
def _round_dd(zh, zl, err):
    """``(zh, True)`` when every number within ``4 err`` of ``zh + zl`` rounds to ``zh``.

    Else ``(zh, False)``; also for a zero, not finite or not comfortably normal ``zh``.
    """
    a = abs(zh)
    if not (a >= 2.0**-1000 and a <= 2.0**1000):
        return zh, False
    low = zl if zh > 0 else -zl
    m, e = math.frexp(a)
    half = math.ldexp(1.0, e - 54)        # half the spacing of the doubles above a
    below = 0.5 * half if m == 0.5 else half
    err4 = 4.0 * err
    slack = 1.0 - 2.0**-30                # covers the rounding of these two sums
    return zh, (low + err4 < slack * half) and (err4 - low < slack * below)


@njit(cache=True)
def _ln_dd(x, C):
    """``ln x = eh + el`` within ``err`` for a positive normal finite ``x``; ``ok`` False
    when the starting guess was too poor for one Newton step.

    ``x = 2^e m``, ``m`` in [1/√2, √2); ``y0`` = libm's ``log(m)`` (any CPU's, a guess
    only); one Newton step on ``exp(y) = m``: ``y1 = y0 + (m e^-y0 - 1)``, with
    ``m e^-y0 - 1 = (m - 1)(1 + E) + E``, ``E = expm1(-y0)``, so that it keeps its relative
    accuracy for ``m`` near 1 (``m - 1`` is exact). ``y1 - ln m = e^δ - 1 - δ`` for
    ``δ = ln m - y0``, at most ``0.6 δ²``, and ``|δ| <= 1.01 |m e^-y0 - 1|``.
    """
    m, e = math.frexp(x)
    if m < 0.7071067811865476:
        m, e = 2.0 * m, e - 1
    y0 = math.log(m)
    w = -y0
    if math.floor(w * C[_N_PER_UNIT] + 0.5) == 0.0:
        Eh, El = _expm1_taylor(w, 0.0, C)
        errE = 14.0 * _U2 * abs(Eh)
    else:
        k, zh, zl = _exp_dd(w, 0.0, C)    # k is 0 or -1 here: scaling is exact
        Eh, El = _dd_add(math.ldexp(zh, k), math.ldexp(zl, k), -1.0, 0.0)
        errE = 8.0 * _U2 * math.ldexp(abs(zh), k) + 4.0 * _U2 * abs(Eh)
    d = m - 1.0                           # exact (Sterbenz)
    qh, ql = _dd_mul_d(Eh, El, d)
    uh, ul = _dd_add(d, 0.0, Eh, El)
    uh, ul = _dd_add(uh, ul, qh, ql)
    if not abs(uh) <= 2.0**-30:
        return 0.0, 0.0, 0.0, False
    lh, ll = _dd_add(y0, 0.0, uh, ul)
    err = (errE * (1.0 + abs(d)) + 12.0 * _U2 * (abs(d) + abs(Eh) + abs(qh) + abs(lh))
           + 0.6 * (1.01 * abs(uh)) ** 2)
    if e == 0:
        return lh, ll, err, True
    fe = float(e)
    sh, sl = _two_prod(fe, C[_LN2 + 1])
    sh, sl = _dd_add(fe * C[_LN2], 0.0, sh, sl)        # e c1 exact
    c = fe * C[_LN2 + 2]
    sh, sl = _dd_add(sh, sl, c, 0.0)
    rh, rl = _dd_add(sh, sl, lh, ll)
    err = err + 8.0 * _U2 * abs(sh) + 2.0**-53 * abs(c) + 4.0 * _U2 * abs(rh) + 2.0**-140
    return rh, rl, err, True


@njit(cache=True)
def _finish_exp(th, tl, errt, C):
    """``exp(t)`` rounded, ``t`` known to within ``errt``; ``ok`` False if undecided."""
    if not abs(th) <= _EXP_MAX_ARG:
        return 0.0, False
    k, zh, zl = _exp_dd(th, tl, C)
    y, ok = _round_dd(zh, zl, (8.0 * _U2 + 1.02 * errt) * abs(zh))
    return math.ldexp(y, k), ok           # exact: the result is a normal double


@njit(cache=True)
def _exp10_rows(x, C):
    out = np.empty(x.size)
    ok = np.zeros(x.size, np.bool_)
    for i in range(x.size):
        v = x[i]
        if not abs(v) <= 300.0:
            continue
        ah, al = _two_prod(v, C[_LN10])
        bh, bl = _two_prod(v, C[_LN10 + 1])
        c = v * C[_LN10 + 2]
        th, tl = _dd_add(ah, al, bh, bl)
        th, tl = _dd_add(th, tl, c, 0.0)
        errt = 8.0 * _U2 * abs(th) + 2.0**-53 * abs(c) + 2.0**-150 * abs(v)
        out[i], ok[i] = _finish_exp(th, tl, errt, C)
    return out, ok


@njit(cache=True)
def _log10_rows(x, C):
    out = np.empty(x.size)
    ok = np.zeros(x.size, np.bool_)
    for i in range(x.size):
        v = x[i]
        if not (v >= 2.0**-1022 and v <= 1.7976931348623157e308):
            continue
        lh, ll, err, good = _ln_dd(v, C)
        if not good:
            continue
        rh, rl = _dd_mul(lh, ll, C[_INV_LN10], C[_INV_LN10 + 1])
        out[i], ok[i] = _round_dd(rh, rl, 0.44 * err + 9.0 * _U2 * abs(rh))
    return out, ok


@njit(cache=True)
def _power_rows(x, p, C):
    out = np.empty(x.size)
    ok = np.zeros(x.size, np.bool_)
    for i in range(x.size):
        v, q = x[i], p[i]
        if not (v >= 2.0**-1022 and v <= 1.7976931348623157e308 and abs(q) <= 2.0**900):
            continue
        lh, ll, err, good = _ln_dd(v, C)
        if not good:
            continue
        th, tl = _dd_mul_d(lh, ll, q)
        out[i], ok[i] = _finish_exp(th, tl, abs(q) * err + 3.0 * _U2 * abs(th), C)
    return out, ok


def _exp10_fast(x: NDArray) -> tuple[NDArray, NDArray]:
    return _exp10_rows(x, _C)


def _log10_fast(x: NDArray) -> tuple[NDArray, NDArray]:
    return _log10_rows(x, _C)


def _power_fast(x: NDArray, p: NDArray) -> tuple[NDArray, NDArray]:
    return _power_rows(x, p, _C)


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
    return _elementwise(_exp10_fast, _exp10, x)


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
    return _elementwise(_log10_fast, _log10, x)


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
    return _elementwise(_power_fast, _power, x, p)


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
    # Every simulation of a scenario asks for the same force: computed once (0.35 ms).
    return _harmonic_sum(F0.tobytes(), h.tobytes(), n).copy()


@functools.lru_cache(maxsize=16)
def _harmonic_sum(F0_bytes: bytes, h_bytes: bytes, n: int) -> NDArray:
    F0, h = np.frombuffer(F0_bytes), np.frombuffer(h_bytes, dtype=np.int64)
    cos = cos_sin_2pi(n).cos
    j = np.arange(n, dtype=np.int64)
    F = np.zeros(n)
    for Fi, hi in zip(F0, h, strict=True):
        F = F + Fi * cos[(hi * j) % n]
    F.setflags(write=False)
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
