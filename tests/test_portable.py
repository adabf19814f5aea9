"""Tests of ndva_study.portable: correct rounding, agreement with the library routines it
replaces, and the same bits under emulated CPU feature levels."""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
from decimal import Decimal, localcontext
from fractions import Fraction
from pathlib import Path

import mpmath
import numpy as np
import pytest

from ndva_study import portable as P
from ndva_study.model import excitation
from ndva_study.portable import (
    cos_sin_2pi,
    exp10,
    harmonic_sum,
    log10,
    power,
    slowest_decay,
    solve,
)

FINGERPRINT = Path(__file__).with_name("cpu_fingerprint.py")


def _decimal_exp10(x: float) -> float:
    with localcontext() as ctx:
        ctx.prec = 60
        return float(Decimal(10) ** Decimal(x))


def _decimal_power(x: float, p: float) -> float:
    with localcontext() as ctx:
        ctx.prec = 60
        return float(Decimal(x) ** Decimal(p))


def test_exp10_log10_and_power_are_correctly_rounded():
    # Python's decimal module at 60 digits, rounded once to a double, is the truth.
    rng = np.random.default_rng(5)
    x = rng.uniform(-8, 8, 400)
    assert exp10(x).tolist() == [_decimal_exp10(float(v)) for v in x]
    y = rng.uniform(1e-6, 1e6, 400)
    with localcontext() as ctx:
        ctx.prec = 60
        truth = [float(Decimal(float(v)).log10()) for v in y]
    assert log10(y).tolist() == truth
    b, p = rng.uniform(0.01, 3.0, 400), rng.uniform(-21, 21, 400)
    assert power(b, p).tolist() == [_decimal_power(float(u), float(v)) for u, v in
                                    zip(b, p, strict=True)]


def test_whole_exponents_are_exact_then_rounded_once():
    rng = np.random.default_rng(6)
    b = rng.uniform(0.05, 3.0, 300)
    for n in (-16, 2, 5, 21):
        assert power(b, float(n)).tolist() == [_decimal_power(float(v), n) for v in b]
    assert power([1e300, -1e300], [2.0, 3.0]).tolist() == [np.inf, -np.inf]


def test_powers_special_values():
    assert exp10([0.0, 2.0, np.nan]).tolist()[:2] == [1.0, 100.0]
    assert np.isnan(exp10(np.nan))
    assert log10([0.0, 1000.0]).tolist() == [-np.inf, 3.0]
    assert np.isnan(log10(-1.0))
    assert power([0.0, 0.0, -2.0, -2.0], [2.0, -1.0, 3.0, 0.5]).tolist()[:3] == [0.0, np.inf,
                                                                               -8.0]
    assert np.isnan(power(-2.0, 0.5))


_TRUTH = mpmath.MPContext()
_TRUTH.prec = 320


def _rounded(v) -> float:
    """The double nearest an mpmath number, ties to even, subnormals included (CPython's
    int / int is correctly rounded)."""
    v = _TRUTH.mpf(v)
    if not _TRUTH.isfinite(v) or v == 0:
        return float(v)
    man, exp = int(v.man) * (-1 if v < 0 else 1), int(v.exp)
    return float(Fraction(man * 2**exp) if exp >= 0 else Fraction(man, 2**-exp))


def _true_exp10(x: float) -> float:
    if x == int(x) and abs(x) < 400:
        return float(Fraction(10) ** int(x))
    return _rounded(_TRUTH.power(10, _TRUTH.mpf(x)))


def _true_log10(x: float) -> float:
    return _rounded(_TRUTH.log10(_TRUTH.mpf(x)))


def _true_power(x: float, p: float) -> float:
    if p == int(p) and abs(p) <= 64:
        return float(Fraction(x) ** int(p))
    return _rounded(_TRUTH.power(_TRUTH.mpf(x), _TRUTH.mpf(p)))


def _hard_inputs() -> dict[str, tuple[np.ndarray, ...]]:
    """Random and adversarial inputs of the three functions, as (arguments, ...) per name.

    Adversarial: results on or within about 2^-105 of a midpoint between two doubles
    (``sqrt(1 + j 2^-52)`` for odd ``j`` lies 2^-107 j² below the midpoint ``1 + j 2^-53``;
    ``(2^27 - j)^2`` for odd ``j`` is a 54-bit odd integer, a midpoint; ``10^23`` too), exact
    results, results at the powers of two where the spacing of the doubles halves,
    subnormal and overflowing results, and the exponents the GA and the CMA-ES use.
    """
    rng = np.random.default_rng(11)
    j = np.arange(1, 400, 2, dtype=float)
    # Inputs rounded from the exact preimage of a midpoint M = 1 ± m 2^-53 (m odd): an
    # input's rounding moves the result by its condition number (about m 2^-53) times
    # 2^-53, so these lie within m 2^-106 of M.
    mids = [_TRUTH.mpf(1) + m * _TRUTH.mpf(2) ** -53 for m in range(1, 120, 2)]
    mids += [_TRUTH.mpf(1) - m * _TRUTH.mpf(2) ** -54 for m in range(1, 120, 2)]
    near_exp10 = [float(_TRUTH.log10(M)) for M in mids]
    bases = np.repeat([3.0, 0.3, 1.7, 20.0], len(mids))
    near_p = [float(_TRUTH.log(M) / _TRUTH.log(b)) for b in (3.0, 0.3, 1.7, 20.0) for M in mids]
    one = np.ones_like(j)
    bits = rng.integers(1, 0x7FF0000000000000, 3000, dtype=np.int64).view(float)
    eta = np.repeat([16.0, 21.0, -16.0, -21.0, 1 / 16, 1 / 21], 300)
    pow_x = np.concatenate([
        rng.uniform(0.0, 2.0, 4000), rng.uniform(0.9, 1.1, eta.size), 1.0 + j * 2.0**-52,
        1.0 - j * 2.0**-53, 2.0**27 - j, 2.0**18 - j, np.exp(rng.uniform(-700, 700, 2000)),
        bits[:2000], [2.0, 4.0, 8.0, 9.0, 1e-310, 5e-324, 1.7976931348623157e308, 1.0],
        rng.uniform(-3.0, 3.0, 300), [0.0, 0.0, 0.0, -8.0, np.inf, np.nan], bases,
    ])
    pow_p = np.concatenate([
        rng.uniform(-21.0, 21.0, 4000), eta, 0.5 * one, 0.5 * one, 2.0 * one, 3.0 * one,
        rng.uniform(-1.5, 1.5, 2000), rng.uniform(-3.0, 3.0, 2000),
        [1023.9999, 0.5, 1 / 3, 0.5, 1.01, 0.02, 0.999, 1e300],
        rng.integers(-5, 6, 300).astype(float), [2.0, -1.0, 0.0, 1 / 3, 0.5, 0.5], near_p,
    ])
    exp10_x = np.concatenate([
        rng.uniform(-1.5, 1.5, 4000), rng.uniform(-310.0, 310.0, 3000),
        rng.uniform(-324.0, -307.0, 500), np.arange(-30.0, 31.0),
        rng.uniform(-40.0, 40.0, 500) / 2.302585092994046,  # CMA-ES's step sizes
        j * 2.0**-53 / 2.302585092994046, -j * 2.0**-54 / 2.302585092994046,
        [308.2547155599167, 308.25471555991675, 309.0, -323.3, -324.0, 0.0, -0.0, 5e-324,
         np.inf, -np.inf, np.nan], near_exp10,
    ])
    log10_x = np.concatenate([
        rng.uniform(1e-6, 1e6, 2000), 1.0 + rng.uniform(-1e-6, 1e-6, 1000),
        1.0 + j * 2.0**-52, 1.0 - j * 2.0**-53, 10.0 ** np.arange(-20.0, 23.0),
        np.abs(bits), np.arange(1.0, 2000.0), 2.0 ** np.arange(-1074.0, 1024.0, 7.0),
        [5e-324, 2.2250738585072014e-308, 1.7976931348623157e308, 0.0, -1.0, np.inf, np.nan],
    ])
    return {"exp10": (exp10_x,), "log10": (log10_x,), "power": (pow_x, pow_p)}


@pytest.fixture(scope="module")
def hard_inputs():
    return _hard_inputs()


_TRUE = {"exp10": _true_exp10, "log10": _true_log10, "power": _true_power}
_FAST = {"exp10": P._exp10_rows, "log10": P._log10_rows, "power": P._power_rows}
_EXACT = {"exp10": P._exp10, "log10": P._log10, "power": P._power}
_PUBLIC = {"exp10": exp10, "log10": log10, "power": power}


@pytest.mark.parametrize("name", ["exp10", "log10", "power"])
def test_fast_path_is_the_correctly_rounded_result_where_it_decides(name, hard_inputs):
    args = hard_inputs[name]
    got, ok = _FAST[name](*args, P._C)
    idx = np.flatnonzero(ok)
    truth = [_TRUE[name](*(float(a[i]) for a in args)) for i in idx]
    assert got[idx].tolist() == truth
    # Where it does not decide, the 128-bit path does, and the public function is that
    # path everywhere (the old, all-mpmath implementation, to the bit: NaNs included).
    public = _PUBLIC[name](*args)
    exact = np.array([_EXACT[name](*(float(a[i]) for a in args)) for i in range(got.size)])
    assert public.view(np.int64).tolist() == exact.view(np.int64).tolist()
    # It decides most of these (the rest are out of its range or adversarial), and
    # refuses every midpoint it meets.
    assert ok.mean() > {"exp10": 0.85, "log10": 0.99, "power": 0.8}[name]
    if name == "power":
        on_midpoint = (args[1] == 2.0) & (args[0] > 2.0**26) & (args[0] < 2.0**27)
        assert on_midpoint.sum() == 200 and not ok[on_midpoint].any()
        assert exact[on_midpoint].tolist() == [float((2**27 - k) ** 2) for k in
                                               range(1, 400, 2)]


def test_fast_path_decides_the_ga_workload():
    rng = np.random.default_rng(3)
    genes = rng.uniform(-1.5, 1.5, 20000)
    _, ok = P._exp10_rows(genes, P._C)
    assert ok.all()
    base = rng.uniform(1e-3, 2.0, 20000)
    for p in (16.0, 21.0, -16.0, -21.0, 1 / 16, 1 / 21):
        _, ok = P._power_rows(base, np.full(base.size, p), P._C)
        assert ok.mean() > 0.9999


def test_fast_path_error_bounds_hold():
    # The double-double building blocks against mpmath: their errors stay well inside the
    # bounds the rounding test assumes (4x of these).
    rng = np.random.default_rng(8)
    u2 = 2.0**-106
    for t in np.concatenate([rng.uniform(-700, 700, 400), rng.uniform(-0.01, 0.01, 200)]):
        k, zh, zl = P._exp_dd(float(t), 0.0, P._C)
        true = _TRUTH.exp(_TRUTH.mpf(float(t))) / _TRUTH.mpf(2) ** k
        assert abs((_TRUTH.mpf(zh) + zl) / true - 1) < 8 * u2
    for r in np.concatenate([rng.uniform(-0.00136, 0.00136, 300), [0.00136, -0.00136]]):
        ph, pl = P._expm1_taylor(float(r), 0.0, P._C)
        true = _TRUTH.expm1(_TRUTH.mpf(float(r)))
        assert abs((_TRUTH.mpf(ph) + pl) / true - 1) < 14 * u2
    for x in np.concatenate([np.exp(rng.uniform(-700, 700, 400)),
                             1.0 + rng.uniform(-1e-9, 1e-9, 200)]):
        lh, ll, err, ok = P._ln_dd(float(x), P._C)
        assert ok and abs(_TRUTH.mpf(lh) + ll - _TRUTH.log(_TRUTH.mpf(float(x)))) < err


def test_rounding_test_refuses_every_interval_that_holds_a_midpoint():
    # Above 1.0 the doubles are 2^-52 apart (midpoint 1 + 2^-53), below it 2^-53 (1 - 2^-54);
    # the interval is value ± 4 err.
    def decided(zh, zl, err):
        return P._round_dd(zh, zl, err)[1]

    assert decided(1.0, 2.0**-53 - 2.0**-70, 2.0**-75)
    assert not decided(1.0, 2.0**-53 - 2.0**-70, 2.0**-72)
    assert decided(1.0, -(2.0**-54 - 2.0**-71), 2.0**-76)
    assert not decided(1.0, -(2.0**-54 - 2.0**-71), 2.0**-73)
    assert not decided(1.0, -(2.0**-54 + 2.0**-60), 0.0)     # past the midpoint below
    assert not decided(-1.0, 2.0**-54 - 2.0**-71, 2.0**-73)  # the same, mirrored
    assert decided(-1.0, 2.0**-54 - 2.0**-71, 2.0**-76)
    assert decided(3.0, 0.0, 0.0) and decided(1.5, 2.0**-54, 2.0**-60)
    assert not decided(1.5, 2.0**-54, 2.0**-56)
    for zh in (0.0, 1e-305, np.inf, np.nan):                # zero, near subnormal, special
        assert not decided(zh, 0.0, 0.0)


def test_a_wrong_fast_path_fails_these_tests(hard_inputs):
    # The tests above can see a fault: one table entry of 2^(j/64) off in its 56th bit.
    bad = P._C.copy()
    bad[P._TABLE + 2 * 37 + 1] += 2.0**-56
    x = hard_inputs["exp10"][0]
    got, ok = P._exp10_rows(x, bad)
    wrong = [i for i in np.flatnonzero(ok) if got[i] != _true_exp10(float(x[i]))]
    assert len(wrong) > 0


def test_circle_table_is_exact_where_the_value_is_known_and_close_elsewhere():
    n = 1024
    t = cos_sin_2pi(n)
    assert t.cos[0] == 1.0 and t.sin[0] == 0.0
    assert t.cos[n // 2] == -1.0 and t.sin[n // 4] == 1.0 and t.cos[n // 4] == 0.0
    k = np.arange(n)
    assert np.max(np.abs(t.cos - np.cos(2 * np.pi * k / n))) < 1e-15
    assert np.max(np.abs(t.sin - np.sin(2 * np.pi * k / n))) < 1e-15
    with pytest.raises(ValueError, match="n: expected a positive whole number"):
        cos_sin_2pi(0)


def test_harmonic_sum_is_eq9_on_the_grid(reference):
    n = 2 * reference.settings.steps_per_period
    t = np.arange(n) / (n * reference.system.f_rot)
    F = harmonic_sum(reference.system.F0, reference.system.harmonics, n)
    np.testing.assert_allclose(F, excitation(t, reference.system.f, reference.system.F0), rtol=0,
                               atol=1e-12 * float(np.sum(reference.system.F0)))
    # Computed once per force: a caller's copy can be changed without changing the next.
    F[:] = 0.0
    F0, h = reference.system.F0, reference.system.harmonics
    assert harmonic_sum(F0, h, n).tolist() == harmonic_sum(list(F0), list(h), n).tolist() \
        != F.tolist()


def test_slowest_decay_matches_the_eigenvalues():
    rng = np.random.default_rng(2)
    m1, k1, c1 = 1000.0, 1.1e7, 2 * 0.005 * (1.1e7 * 1000.0) ** 0.5
    m2 = rng.uniform(20, 100, 200)
    k2 = m2 * (2 * np.pi * rng.uniform(10, 40, 200)) ** 2
    c2 = 2 * rng.uniform(0.001, 0.2, 200) * np.sqrt(k2 * m2)
    A = np.zeros((200, 4, 4))
    A[:, 0, 1] = A[:, 2, 3] = 1.0
    A[:, 1, 0], A[:, 1, 1] = -(k1 + k2) / m1, -(c1 + c2) / m1
    A[:, 1, 2], A[:, 1, 3] = k2 / m1, c2 / m1
    A[:, 3, 0], A[:, 3, 1], A[:, 3, 2], A[:, 3, 3] = k2 / m2, c2 / m2, -k2 / m2, -c2 / m2
    truth = np.min(-np.linalg.eigvals(A).real, axis=1)
    np.testing.assert_allclose(slowest_decay(m1, c1, k1, m2, c2, k2), truth, rtol=1e-9)
    # Undamped: no decay.
    assert slowest_decay(m1, 0.0, k1, [50.0], [0.0], [1e6]).tolist() == [0.0]


def test_solve_matches_lapack_and_refuses_a_singular_matrix():
    rng = np.random.default_rng(4)
    for _ in range(20):
        A, b = rng.standard_normal((5, 5)), rng.standard_normal(5)
        np.testing.assert_allclose(solve(A, b), np.linalg.solve(A, b), rtol=1e-10, atol=1e-12)
    with pytest.raises(np.linalg.LinAlgError, match="singular"):
        solve(np.ones((3, 3)), np.ones(3))


def _levels(tmp_path: Path) -> dict[str, dict[str, str]]:
    """The host, and an x86-64 reduced to its baseline in NumPy, numba, libm and BLAS."""
    from numpy._core._multiarray_umath import __cpu_dispatch__, __cpu_features__

    found = [f for f in __cpu_dispatch__ if __cpu_features__.get(f)]
    reduced = {"NUMBA_CPU_NAME": "generic", "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
               "GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX512F,-AVX512DQ,-AVX2,-FMA,-FMA4,-AVX",
               "OPENBLAS_CORETYPE": "Prescott"}
    if found:
        reduced["NPY_DISABLE_CPU_FEATURES"] = " ".join(found)
    return {"host": {}, "baseline": reduced}


@pytest.mark.skipif(platform.machine() not in ("x86_64", "AMD64"),
                    reason="the feature levels emulated are x86-64's")
def test_results_are_the_same_bits_under_emulated_cpu_feature_levels(tmp_path):
    """A short GA, a rotor-speed sweep and every reading's Eq. (12), byte for byte.

    The first reduced level strips what this CPU adds to x86-64's baseline: NumPy's
    dispatched SIMD loops, numba's host target, glibc's FMA/AVX2 variants of exp, log,
    pow, sin and cos, and OpenBLAS's kernels. Each of the study's fixes (portable) is
    needed for the digests to agree; reverting one makes them differ.
    """
    env = {k: v for k, v in os.environ.items()
           if k not in ("NPY_DISABLE_CPU_FEATURES", "NUMBA_CPU_NAME", "GLIBC_TUNABLES",
                        "OPENBLAS_CORETYPE")}
    procs = {name: subprocess.Popen([sys.executable, str(FINGERPRINT)], env={**env, **extra},
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for name, extra in _levels(tmp_path).items()}
    digests = {}
    for name, p in procs.items():
        out, err = p.communicate(timeout=600)
        assert p.returncode == 0, f"{name}: {err[-2000:]}"
        digests[name] = json.loads(out)
    assert set(digests["host"]) == {"ga", "pareto", "rotor_speed", "readings_eq12", "genes",
                                    "operators", "settling", "fine_grid", "cmaes"}
    assert digests["baseline"] == digests["host"]


def test_every_sort_in_the_package_is_stable():
    # NumPy's default sort orders equal keys by its SIMD code for the CPU (x86-simd-sort on
    # AVX2 and AVX-512), so an index sort or a table sort with ties is only portable when
    # stable. A sort of values alone (np.sort) needs no kind: equal keys are equal values.
    import re

    root = Path(__file__).resolve().parents[1] / "ndva_study"
    call = re.compile(r"(?<!\w)(argsort|sort_values)\(")
    unstable = []
    for path in sorted(root.rglob("*.py")):
        text = path.read_text(encoding="utf-8")
        for m in call.finditer(text):
            depth, end = 0, m.end() - 1
            for end in range(m.end() - 1, len(text)):
                depth += {"(": 1, ")": -1}.get(text[end], 0)
                if depth == 0:
                    break
            args = text[m.end():end]
            if 'kind="stable"' not in args:
                unstable.append(f"{path.relative_to(root)}: {m.group(0)}{args})")
    assert not unstable, unstable
