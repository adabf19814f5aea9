"""The paper-consistent reading (ndva_study.studies.consistency): the search space, the
optimality gap against Eq. (12) of hand-made neighbours, and the committed result."""

from __future__ import annotations

import dataclasses
import json
import math
from types import SimpleNamespace

import numpy as np
import pytest

from ndva_study import readings
from ndva_study.design import (
    design_to_genes,
    fitness,
    genes_to_design,
    load_bounds,
)
from ndva_study.paths import RESULTS
from ndva_study.scenario import scenario_from_dict
from ndva_study.studies import consistency as C

A1, A3, A5 = 2.21e5, -8.1e9, 2.45e14        # Table 1, written out here
SAVED = RESULTS / "paper_consistent.json"


def _scenario(x):
    reading = C.reading_of(x)
    return scenario_from_dict(readings.scenario_document(reading), origin=reading.name)


def _saved():
    assert SAVED.is_file(), f"{SAVED} is missing: run `make readings`"
    return json.loads(SAVED.read_text(encoding="utf-8"))


@pytest.mark.parametrize(("ib", "n"), [(0, 3), (1, 4), (2, 5)])
@pytest.mark.parametrize(("ic", "zeta2"), [(0, 0.005), (1, 0.005 / 0.49), (2, 0.0025)])
def test_a_point_is_a_reading_with_the_bpf_on_17_2_hz(ib, n, ic, zeta2):
    logF, r2, logro, t_end, r = 2.5, 0.7, -1.3, 12.0, 0.49
    s = _scenario([logF, r2, logro, t_end, r, ib + 0.2, ic - 0.3])   # indices are rounded
    assert s.system.n_blades == n and pytest.approx(17.2, rel=1e-12) == s.system.BPF
    assert s.system.f == pytest.approx(np.arange(1, 12) * 17.2 / n, rel=1e-12)
    h = s.system.harmonics
    F = 10.0**logF
    assert s.system.F0[h == n][0] == pytest.approx(F, rel=1e-12)
    assert s.system.F0[h == 2 * n][0] == pytest.approx(r2 * F, rel=1e-12)
    other = (h != n) & (h != 2 * n)
    assert other.sum() == 9
    assert np.all(s.system.F0[other] == pytest.approx(10.0**logro * F, rel=1e-12))
    assert s.dva.omega / s.system.omega_n == pytest.approx(r, rel=1e-12)
    assert s.ndva.m2 == pytest.approx(A1 / (2 * math.pi * 17.2) ** 2, rel=1e-12)
    assert s.ndva.zeta2 == pytest.approx(zeta2, rel=1e-12) and s.settings.t_end == t_end
    assert set(C.reading_of([logF, r2, logro, t_end, r, ib, ic]).changes) <= set(readings.CHANGES)


def _gap_by_hand(s, bounds, step=0.02):
    t1 = [s.ndva.m2, A1, A3, A5]
    g0 = design_to_genes([t1], s)[0]
    span = bounds.xu - bounds.xl
    # The spring genes only (r, log_x3, log_x5): the mass stays the paper's.
    G = [g0 + sign * step * span[j] * np.eye(4)[j] for j in (1, 2, 3) for sign in (1.0, -1.0)]
    X = genes_to_design(np.array(G), s, bounds.a3_sign)
    # The neighbours move one gene each: the others keep their value.
    back = design_to_genes(X, s)
    for k, g in enumerate(G):
        np.testing.assert_allclose(back[k], g, rtol=1e-12, atol=1e-12)
    I0 = fitness([t1], s)[0]
    In = fitness(X, s)
    return I0, In


def test_optimality_gap_is_the_best_neighbours_gain_on_eq_12(reference):
    bounds = load_bounds()
    I0, In = _gap_by_hand(reference, bounds)
    assert np.isfinite(I0) and np.isfinite(In).any()
    gap = C.optimality_gap(reference)
    assert gap >= 0.0
    assert gap == pytest.approx(max(0.0, (I0 - np.min(In)) / I0), rel=1e-12, abs=1e-15)
    assert gap > 0.0       # the Table 1 NDVA is no local optimum in the reference reading
    # A coarser step reaches farther neighbours: its gap is its own, by hand as well.
    I0, In = _gap_by_hand(reference, bounds, step=0.05)
    assert C.optimality_gap(reference, step=0.05) == pytest.approx(
        max(0.0, (I0 - np.min(In)) / I0), rel=1e-12, abs=1e-15)


def test_a_table1_ndva_without_a_valid_value_has_gap_one(reference):
    # Table 1's min k_eff is 0.455 a1: a margin of 0.9 rejects it before any simulation.
    strict = dataclasses.replace(load_bounds(), k_eff_margin=0.9)
    assert C.optimality_gap(reference, strict) == 1.0


def test_the_committed_result_reproduces_its_residual_and_gap():
    doc = _saved()
    best = doc["best"]
    s = _scenario(best["x"])
    residual, measures = C.paper_residual(s)
    assert residual == pytest.approx(best["residual"], rel=1e-9)
    for k, v in best["measures"].items():
        assert measures[k] == pytest.approx(v, rel=1e-9)
    # The residual is the RMS distance from the paper's three numbers (written out here).
    paper = {"dva_bpf": 67.1, "ndva_bpf": 55.4, "ndva_neighbour": 67.0}
    assert residual == pytest.approx(math.sqrt(np.mean([(measures[k] - v) ** 2
                                                        for k, v in paper.items()])), rel=1e-12)
    gap = C.optimality_gap(s)
    assert gap == pytest.approx(best["gap"], rel=1e-9, abs=1e-15)
    assert best["objective"] == pytest.approx(residual + 100.0 * doc["settings"]["weight"] * gap,
                                              rel=1e-9)
    assert best["objective"] == min(r["objective"] for r in doc["runs"])
    assert best in doc["runs"]


def test_the_committed_result_is_the_reading_its_point_gives_with_the_default_settings():
    doc = _saved()
    reading = C.reading_of(doc["best"]["x"])
    assert set(doc["changes"]) == set(reading.changes)
    for k, ch in reading.changes.items():
        assert doc["changes"][k] == {"value": ch.value, "reason": ch.reason}, k
    st = doc["settings"]
    assert st["seeds"] == list(C.SEEDS) and [r["seed"] for r in doc["runs"]] == list(C.SEEDS)
    assert st["maxiter"] == C.MAXITER and st["popsize"] == C.POPSIZE and st["weight"] == 1.0
    assert st["ranges"] == {k: list(v) for k, v in C.UNKNOWNS.items()}
    assert st["blades"] == list(C.BLADES) and st["conventions"] == list(C.CONVENTIONS)
    assert st["bpf_Hz"] == 17.2
    # The readings file reads this result as its paper_consistent reading.
    assert dict(readings.load_readings()["paper_consistent"].changes) == dict(reading.changes)


@pytest.fixture(scope="module")
def tiny():
    return C.search(seeds=(0,), maxiter=1, popsize=2)


def test_a_tiny_search_returns_its_best_point_consistently(tiny):
    assert isinstance(tiny, C.ConsistencyResult)
    (run,) = tiny.runs
    assert tiny.best == run and run["seed"] == 0
    assert run["n_evals"] == 2 * 7 * 2          # popsize x unknowns, initial + 1 generation
    x = np.array(run["x"])
    ranges = list(C.UNKNOWNS.values())
    assert all(lo <= v <= hi for v, (lo, hi) in zip(x[:5], ranges, strict=True))
    assert x[5] in (0, 1, 2) and x[6] in (0, 1, 2)
    s = _scenario(x)
    residual, _ = C.paper_residual(s)
    assert run["residual"] == residual and run["gap"] == C.optimality_gap(s)
    assert run["objective"] == pytest.approx(residual + 100.0 * run["gap"], rel=1e-12)
    assert tiny.unique                          # one seed agrees with itself
    names = list(C.UNKNOWNS)
    edge = [names[j] for j, (lo, hi) in enumerate(ranges)
            if min(x[j] - lo, hi - x[j]) <= 0.01 * (hi - lo)]
    assert tiny.on_bounds == edge
    assert tiny.reading().changes == C.reading_of(run["x"]).changes


def test_a_tiny_search_result_document_is_a_readable_search_file(tiny, tmp_path):
    path = tmp_path / "found.json"
    path.write_text(json.dumps(C.result_document(tiny)), encoding="utf-8")
    toml = tmp_path / "readings.toml"
    toml.write_text(f'[reference]\nstatement = "r"\n[found]\nstatement = "f"\n'
                    f"search = {json.dumps(str(path))}\n", encoding="utf-8")
    assert dict(readings.load_readings(toml)["found"].changes) == dict(tiny.reading().changes)


def _fake_search(monkeypatch, xs, objectives):
    """search() with differential evolution replaced by preset end points, one per seed."""
    ends = iter(zip(xs, objectives, strict=True))

    def fake_de(func, bounds, **kw):
        x, fun = next(ends)
        return SimpleNamespace(x=np.array(x, dtype=float), fun=fun, nfev=7)

    monkeypatch.setattr(C, "differential_evolution", fake_de)
    monkeypatch.setattr(C, "paper_residual", lambda s: (1.0, {"dva_bpf": 67.1}))
    monkeypatch.setattr(C, "optimality_gap", lambda s: 0.0)
    return C.search(seeds=list(range(len(xs))))


BASE = [2.0, 0.5, -1.0, 20.0, 0.5, 1.0, 2.0]


def _moved(j, fraction):
    lo, hi = list(C.UNKNOWNS.values())[j]
    x = list(BASE)
    x[j] += fraction * (hi - lo)
    return x


def test_the_best_is_the_lowest_objective_and_agreement_is_within_a_tenth(monkeypatch):
    res = _fake_search(monkeypatch, [_moved(3, 0.09), BASE, _moved(0, -0.09)], [3.0, 2.0, 4.0])
    assert res.best["seed"] == 1 and res.best["x"] == BASE
    assert res.unique and res.on_bounds == []
    assert res.settings["seeds"] == [0, 1, 2]
    res = _fake_search(monkeypatch, [BASE, _moved(3, 0.11)], [2.0, 3.0])   # t_end apart
    assert not res.unique
    res = _fake_search(monkeypatch, [BASE, [*BASE[:5], 2.0, 2.0]], [2.0, 3.0])  # other blades
    assert not res.unique
    res = _fake_search(monkeypatch, [BASE, [*BASE[:6], 0.0]], [2.0, 3.0])  # other convention
    assert not res.unique


def test_on_bounds_names_the_unknowns_within_a_hundredth_of_a_range_end(monkeypatch):
    lo = [v[0] for v in C.UNKNOWNS.values()]
    hi = [v[1] for v in C.UNKNOWNS.values()]
    span = [b - a for a, b in zip(lo, hi, strict=True)]
    x = list(BASE)
    x[0] = lo[0] + 0.005 * span[0]        # log10_F_bpf near its lower end
    x[3] = hi[3] - 0.009 * span[3]        # t_end near its upper end
    x[4] = hi[4] - 0.02 * span[4]         # frequency_ratio: not near enough
    res = _fake_search(monkeypatch, [x], [1.0])
    assert res.on_bounds == ["log10_F_bpf", "t_end"]


def test_agreement_is_per_unknown_and_unique_is_all_of_it(monkeypatch):
    span = {k: hi - lo for k, (lo, hi) in C.UNKNOWNS.items()}
    ranges = {k: list(v) for k, v in sorted(C.UNKNOWNS.items())}     # as a JSON file sorts
    far = list(BASE)
    far[4] += 0.2 * span["frequency_ratio"]
    near = list(BASE)
    near[3] -= 0.05 * span["t_end"]
    doc = {"best": {"x": BASE}, "settings": {"ranges": ranges},
           "runs": [{"x": BASE}, {"x": near}, {"x": [*far[:5], 0.0, 2.0]}]}
    got = C.agreement(doc)
    assert list(got) == [*C.UNKNOWNS, "n_blades", "damping_convention"]
    assert {k for k, v in got.items() if not v} == {"frequency_ratio", "n_blades"}
    loose = C.agreement(doc, rel=0.25)                 # 0.2 of the range is within 0.25
    assert {k for k, v in loose.items() if not v} == {"n_blades"}
    for xs in ([BASE, _moved(3, 0.09)], [BASE, _moved(3, 0.11)], [BASE, [*BASE[:6], 0.0]]):
        res = _fake_search(monkeypatch, xs, [1.0, 2.0])
        assert res.unique == all(C.agreement(C.result_document(res)).values())


def test_the_committed_result_says_unique_exactly_when_every_unknown_agrees():
    doc = _saved()
    assert doc["unique"] == all(C.agreement(doc).values())
