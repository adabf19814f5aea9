"""Run every benchmark, print a readable report and write ``build/bench.json``.

Usage::

    .venv/bin/python -m benchmarks.run            # the full run (make bench)
    .venv/bin/python -m benchmarks.run --quick    # a small smoke run
    .venv/bin/python -m benchmarks.run --only simulate ga

The benchmark interface
-----------------------
A benchmark is a module ``benchmarks/bench_<name>.py``; this runner discovers every such
file (in name order) and needs nothing else registered. Each module provides

``run(quick: bool = False) -> dict``
    Does the measurement and returns its results as a dict of JSON-able values (numbers,
    strings, bools, lists, nested dicts; numpy scalars and arrays are converted). With
    ``quick=True`` it must finish in well under a minute (fewer candidates, fewer
    repeats): a smoke test of the benchmark, not a measurement. Timings on the shared
    machine are noisy: return ratios (speed-ups) alongside the seconds, and name keys
    with their unit (``*_s``, ``*_ms``, ``*_bytes``, ``*_rel_diff``).

``report(result: dict) -> str`` (optional)
    A human-readable summary of ``run``'s result; without it the runner prints the
    dict's keys and values.

A benchmark that raises is reported (its traceback is printed and stored as ``error``)
and the others still run; the exit status is then 1.

Output
------
``build/bench.json`` (``--output`` to change it), written atomically with
:func:`ndva_study.io.write_json_atomic`::

    {"quick": ..., "machine": {...}, "versions": {...},
     "benchmarks": {"<name>": {..., "wall_s": ..., "quick": ...}, ...}}

With ``--only``, the named benchmarks' entries replace theirs in an existing file and the
other entries are kept, so the file always holds the latest result of every benchmark.
"""

from __future__ import annotations

import argparse
import importlib
import os
import platform
import sys
import time
import traceback
from pathlib import Path
from typing import Any

from ndva_study import paths
from ndva_study.io import package_versions, read_json, write_json_atomic

ROOT = paths.ROOT
DEFAULT_OUTPUT = paths.BUILD / "bench.json"


def discover() -> dict[str, str]:
    """Benchmark names and module paths: ``{"simulate": "benchmarks.bench_simulate", ...}``."""
    here = Path(__file__).resolve().parent
    return {p.stem.removeprefix("bench_"): f"benchmarks.{p.stem}"
            for p in sorted(here.glob("bench_*.py"))}


def machine() -> dict[str, Any]:
    """What the timings were measured on."""
    info: dict[str, Any] = {"platform": platform.platform(), "cpu_count": os.cpu_count(),
                            "python": platform.python_version()}
    try:
        info["load_average_1_5_15"] = list(os.getloadavg())
    except OSError:
        info["load_average_1_5_15"] = None
    try:
        import numba

        info["numba_threads"] = numba.config.NUMBA_NUM_THREADS
    except ImportError:  # pragma: no cover - numba is a dependency
        info["numba_threads"] = None
    return info


def _format_value(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)) and len(v) > 8:
        return f"[{', '.join(_format_value(x) for x in v[:8])}, ... ({len(v)} values)]"
    if isinstance(v, (list, tuple)):
        return f"[{', '.join(_format_value(x) for x in v)}]"
    return str(v)


def format_result(result: dict[str, Any], indent: str = "  ") -> str:
    """Generic report: one ``key: value`` line per entry, nested dicts indented."""
    lines = []
    for k, v in result.items():
        if isinstance(v, dict):
            lines.append(f"{indent}{k}:")
            lines.append(format_result(v, indent + "  "))
        else:
            lines.append(f"{indent}{k}: {_format_value(v)}")
    return "\n".join(lines)


def run_one(name: str, module_name: str, quick: bool) -> dict[str, Any]:
    """Import and run one benchmark; print its report; return its result (or its error)."""
    print(f"== {name} ({module_name}{', quick' if quick else ''}) ==", flush=True)
    t0 = time.perf_counter()
    try:
        module = importlib.import_module(module_name)
        result = dict(module.run(quick=quick))
    except Exception:
        tb = traceback.format_exc()
        print(tb, file=sys.stderr, flush=True)
        return {"error": tb.strip().splitlines()[-1], "traceback": tb,
                "wall_s": time.perf_counter() - t0, "quick": quick}
    result["wall_s"] = time.perf_counter() - t0
    result["quick"] = quick
    report = getattr(module, "report", None)
    text = report(result) if callable(report) else format_result(result)
    print(text, flush=True)
    print(f"  ({name}: {result['wall_s']:.1f} s wall)\n", flush=True)
    return result


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.run", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="small smoke run of each benchmark")
    parser.add_argument("--only", nargs="+", metavar="NAME",
                        help="run only these benchmarks (names without 'bench_')")
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT,
                        help=f"JSON file to write (default {DEFAULT_OUTPUT.relative_to(ROOT)})")
    args = parser.parse_args(argv)

    found = discover()
    names = list(found) if args.only is None else args.only
    unknown = [n for n in names if n not in found]
    if unknown:
        parser.error(f"unknown benchmark {unknown[0]!r}; expected one of {sorted(found)}")

    results = {}
    if args.only is not None and args.output.exists():
        try:
            results = dict(read_json(args.output).get("benchmarks", {}))
        except (OSError, ValueError):
            results = {}
    # The machine's state before the benchmarks load it (the load average above all).
    measured_on = machine()
    failed = []
    for name in names:
        results[name] = run_one(name, found[name], args.quick)
        if "error" in results[name]:
            failed.append(name)

    doc = {"quick": args.quick, "machine": measured_on, "versions": package_versions(),
           "benchmarks": results}
    write_json_atomic(args.output, doc)
    print(f"wrote {args.output}")
    if failed:
        print(f"failed: {', '.join(failed)}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
