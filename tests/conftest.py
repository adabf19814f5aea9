"""Shared fixtures: the reference scenario, its variants and random candidate NDVAs."""

from __future__ import annotations

import dataclasses
import os

# Under pytest-xdist every worker is a process of its own: one numba thread each, and
# OpenMP threads that sleep when idle, so that 2 workers on 2 cores do not spin against
# each other (numba and libgomp read these at import; results do not depend on them).
if os.environ.get("PYTEST_XDIST_WORKER"):
    os.environ.setdefault("NUMBA_NUM_THREADS", "1")
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

import json
import math
from pathlib import Path
from typing import Any

import pytest

from ndva_study import Absorber, Scenario, absorber_for, load_scenario, reference_scenario_path
from ndva_study.paper import table1_absorber
from ndva_study.periodic import find_coexisting
from ndva_study.simulate import random_candidates
from ndva_study.steady import steady_state
from ndva_study.studies import pareto, robustness


@pytest.fixture(scope="session")
def reference() -> Scenario:
    """The reference scenario, ``data/scenarios/reference.toml``."""
    return load_scenario(reference_scenario_path())


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} as TOML")


def dump_toml(doc: dict[str, Any]) -> str:
    """TOML text of a scenario document (tables of scalars and lists only).

    Entries that are not tables are written as top-level keys, before the tables.
    """
    out = [f"{k} = {_toml_value(v)}" for k, v in doc.items() if not isinstance(v, dict)]
    for table, rec in doc.items():
        if not isinstance(rec, dict):
            continue
        out.append(f"[{table}]")
        out.extend(f"{k} = {_toml_value(v)}" for k, v in rec.items())
        out.append("")
    return "\n".join(out)


@pytest.fixture
def write_scenario(tmp_path: Path):
    """Write a scenario document (a dict as parsed by tomllib) to a TOML file in tmp_path."""
    counter = iter(range(10**6))

    def write(doc: dict[str, dict[str, Any]] | str) -> Path:
        path = tmp_path / f"scenario_{next(counter)}.toml"
        path.write_text(doc if isinstance(doc, str) else dump_toml(doc), encoding="utf-8")
        return path

    return write


@pytest.fixture(name="random_candidates")
def _random_candidates_fixture():
    """:func:`random_candidates` as a fixture."""
    return random_candidates


# -- shared scenarios, absorbers and computed tables ------------------------------------

@pytest.fixture(scope="session")
def ref(reference: Scenario) -> Scenario:
    """The reference scenario (the name most test modules use)."""
    return reference


@pytest.fixture(scope="session")
def cheap(ref):
    """A cheaper steady-state procedure for GA runs (same physics; coarser step,
    shorter windows)."""
    return dataclasses.replace(
        ref.with_values(steps_per_period=256, window_periods=4, max_windows=4,
                        steady_rtol=1e-3),
        name="cheap")


@pytest.fixture(scope="session")
def absorbers(ref):
    """The BPF-tuned DVA, the Table 1 NDVA and a milder NDVA (not the shipped GA results,
    so the tests do not depend on a result file)."""
    return {"DVA": absorber_for(ref, "linear"), "Table 1 NDVA": table1_absorber(ref),
            "mild NDVA": Absorber(1.2 * ref.ndva.m2, ref.ndva.zeta2, 1.1 * ref.dva.a1,
                                  -2.0e9, 1.0e14)}


@pytest.fixture(scope="session")
def rotor(ref, absorbers):
    return robustness.rotor_speed_robustness(ref, absorbers, [0.95, 0.99, 1.0, 1.01, 1.05])


@pytest.fixture(scope="session")
def force(ref, absorbers):
    return robustness.force_level_sweep(ref, absorbers, [1e-3, 0.1, 1.0, 3.0])


@pytest.fixture(scope="session")
def front(cheap):
    return pareto.pareto_front(cheap, pop_size=12, n_gen=4, seed=3, max_windows=None)


@pytest.fixture(scope="session")
def coexisting(ref):
    return find_coexisting(ref, "nonlinear", n_starts=24, seed=0)


@pytest.fixture(name="dop853_steady_state", scope="session")
def _dop853_steady_state_fixture():
    """The study's steady-state procedure on scipy's DOP853 (rtol 1e-10): the independent
    time route, as a function ``(scenario, absorber) -> SteadyState`` that asserts "ok"."""
    def steady(scenario, absorber):
        """The study's steady-state procedure on scipy's DOP853: the independent time route."""
        res = steady_state(scenario, absorber, method="reference", solver="DOP853", rtol=1e-10,
                           atol=1e-14)
        assert res.converged
        return res

    return steady


@pytest.fixture(name="dop853_periodic", scope="session")
def _dop853_periodic_fixture():
    """The T-periodic orbit of Eq. (10)–(11) on scipy's DOP853 (rtol 1e-10), by Newton on
    the one-period map from a guess, with a finite-difference monodromy: an independent
    check, in a dozen periods, that a design has a stable periodic steady state with the
    amplitudes the fast path measured (the guess only picks the orbit Newton lands on).

    ``(scenario, absorber, y0) -> SimpleNamespace(y0, amplitudes, multipliers, residual,
    iterations)``: ``amplitudes`` (m) at each ``scenario.system.f``, ``multipliers`` the Floquet
    multipliers largest first, ``residual`` the last scaled ``|y(T) - y0|``.
    """
    from types import SimpleNamespace

    import numpy as np
    from scipy.integrate import solve_ivp

    from ndva_study.model import equations_of_motion

    def periodic(scenario, absorber, y0, *, tol=1e-9, max_iter=8, samples=2048):
        ab = absorber_for(scenario, absorber)
        rhs = equations_of_motion(scenario.system, ab)
        T = 1.0 / scenario.system.f_rot

        def flow(y, t_eval=None):
            sol = solve_ivp(rhs, (0.0, T), y, method="DOP853", rtol=1e-10, atol=1e-14,
                            t_eval=t_eval)
            assert sol.success, sol.message
            return sol.y

        def monodromy(y, yT, scale):
            Phi = np.empty((4, 4))
            for j in range(4):
                h = 1e-6 * scale[j]
                Phi[:, j] = (flow(y + h * np.eye(4)[j])[:, -1] - yT) / h
            return Phi

        grid = np.linspace(0.0, T, samples + 1)
        y = np.asarray(y0, dtype=float)
        Y = flow(y, grid)
        # displacements and velocities each scaled by their largest value over the orbit
        sx, sv = np.max(np.abs(Y[0::2])), np.max(np.abs(Y[1::2]))
        scale = np.array([sx, sv, sx, sv])
        for iterations in range(max_iter + 1):
            yT = Y[:, -1]
            residual = float(np.max(np.abs(yT - y) / scale))
            if residual <= tol or iterations == max_iter:
                break
            y = y - np.linalg.solve(monodromy(y, yT, scale) - np.eye(4), yT - y)
            Y = flow(y, grid)
        multipliers = np.linalg.eigvals(monodromy(y, yT, scale))
        multipliers = multipliers[np.argsort(-np.abs(multipliers), kind="stable")]
        X1 = np.fft.rfft(Y[0, :-1])
        amplitudes = 2.0 * np.abs(X1[scenario.system.harmonics]) / samples
        return SimpleNamespace(y0=y, amplitudes=amplitudes, multipliers=multipliers,
                               residual=residual, iterations=iterations)

    return periodic


# -- sweep specifications ---------------------------------------------------------------

SWEEP_NOTEBOOK = Path(__file__).resolve().parent / "data" / "sweep_square.ipynb"


@pytest.fixture(name="write_spec", scope="session")
def _write_spec_fixture():
    """Write a sweep specification ``name.toml`` into a folder: ``(folder, text, name)``."""
    def write_spec(folder: Path, text: str, name: str = "test") -> Path:
        path = folder / f"{name}.toml"
        path.write_text(text, encoding="utf-8")
        return path

    return write_spec


@pytest.fixture(name="square_spec", scope="session")
def _square_spec_fixture(write_spec):
    """A specification over ``tests/data/sweep_square.ipynb``: ``(folder, vary, fixed, extra)``."""

    def square_spec(folder: Path, vary: str, fixed: str = "", extra: str = "") -> Path:
        return write_spec(folder, f'notebook = "{SWEEP_NOTEBOOK}"\n{extra}\n[fixed]\n{fixed}\n'
                                  f"[vary]\n{vary}\n")

    return square_spec


@pytest.fixture(name="dop853_flow", scope="session")
def _dop853_flow_fixture():
    """scipy's DOP853 over whole rotor periods from a state: the independent integrator of
    the periodic tests, and the state's scales (displacement, velocity) for comparisons."""
    from types import SimpleNamespace

    import numpy as np
    from scipy.integrate import solve_ivp

    from ndva_study.model import equations_of_motion

    def flow(scenario, absorber, y0, periods=1.0, n_eval=None):
        T = periods / scenario.system.f_rot
        t_eval = None if n_eval is None else np.linspace(0.0, T, n_eval + 1)
        sol = solve_ivp(equations_of_motion(scenario.system, absorber_for(scenario, absorber)),
                        (0.0, T), np.asarray(y0, dtype=float), method="DOP853", rtol=1e-10,
                        atol=1e-14, t_eval=t_eval)
        assert sol.success
        return sol

    def scales(y0):
        sx = max(abs(y0[0]), abs(y0[2]))
        sv = max(abs(y0[1]), abs(y0[3]))
        return np.array([sx, sv, sx, sv])

    return SimpleNamespace(flow=flow, scales=scales)
