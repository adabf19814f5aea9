"""Designs side by side (ndva_study.design.comparison): the DVA against the exact FRF, the
scalars read from the attenuation table."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from ndva_study import design as O
from ndva_study.frf import linear_amplitudes
from ndva_study.model import Absorber
from ndva_study.status import Status


def test_table1_comparison_dva_matches_exact_attenuation(ref):
    c = O.evaluate_table1(ref)
    assert list(c.attenuation.columns) == ["harmonic", "F0", "Table 1 NDVA", "DVA"]
    assert len(c.attenuation) == ref.system.f.size
    dva = Absorber(ref.ndva.m2, ref.ndva.zeta2, ref.dva.a1)
    exact = 100 * (1 - linear_amplitudes(ref, dva) / linear_amplitudes(ref, "none"))
    np.testing.assert_allclose(c.attenuation["DVA"], exact, atol=0.05)
    assert c.summary.loc["Table 1 NDVA", "status"] == Status.OK.label
    assert c.summary.loc["DVA", "fitness"] == pytest.approx(
        linear_amplitudes(ref, dva).mean(), rel=1e-3)


def test_comparison_scalars_read_the_attenuation_table(reference):
    from ndva_study.frf import linear_amplitudes
    from ndva_study.spectrum import attenuation_ratio

    cmp = O.compare_designs(reference, {"DVA": [reference.ndva.m2, reference.dva.a1, 0.0, 0.0]})
    out = O.comparison_scalars(reference, cmp, keys={"DVA": "dva"})
    exact = attenuation_ratio(linear_amplitudes(reference, "linear"),
                              linear_amplitudes(reference, "none"))
    b = reference.system.bpf_index
    assert out["att_bpf_dva"] == pytest.approx(exact[b], abs=0.01)
    assert out["att_mean_other_dva"] == pytest.approx(np.mean(np.delete(exact, b)), abs=0.01)
    assert out["att_neighbours_dva"] == pytest.approx((exact[b - 1] + exact[b + 1]) / 2, abs=0.01)
    assert out["fitness_dva"] == pytest.approx(np.mean(linear_amplitudes(reference, "linear")),
                                               rel=1e-3)
    assert out["fitness_none"] == pytest.approx(np.mean(linear_amplitudes(reference, "none")),
                                                rel=1e-3)


# -- hand-built comparisons: the vibration table and the flat scalars ----------------------


def _comparison(scenario, amps, att):
    idx = pd.Index(scenario.system.f, name="f")
    cols = {"harmonic": scenario.system.harmonics, "F0": scenario.system.F0}
    summary = pd.DataFrame({"fitness": [1e-5 * (k + 1) for k in range(len(att))],
                            "status": ["ok"] * (len(att) - 1) + ["not periodic"]},
                           index=pd.Index(list(att), name="design"))
    summary.attrs["fitness_none"] = 9e-5
    return O.DesignComparison(attenuation=pd.DataFrame({**cols, **att}, index=idx),
                              amplitudes=pd.DataFrame({**cols, **amps}, index=idx), summary=summary)


def test_vibration_table_in_um_and_g(ref):
    rng = np.random.default_rng(3)
    amps = {k: rng.uniform(1e-7, 1e-4, ref.system.f.size) for k in ("none", "DVA", "mine")}
    n = ref.system.f.size
    c = _comparison(ref, amps, {"DVA": np.zeros(n), "mine": np.zeros(n)})
    t = O.vibration_table(c)
    labels = ["primary alone", "DVA", "mine"]
    assert list(t.columns) == [("x1 (um)", k) for k in labels] + [("a1 (g)", k) for k in labels]
    assert t.index.name == "harmonic" and list(t.index) == list(range(1, 12))
    for label, col in zip(labels, ("none", "DVA", "mine"), strict=True):
        np.testing.assert_allclose(t[("x1 (um)", label)], 1e6 * amps[col], rtol=1e-12)
        np.testing.assert_allclose(t[("a1 (g)", label)],
                                   (2 * np.pi * ref.system.f) ** 2 * amps[col] / 9.80665,
                                   rtol=1e-12)
    t = O.vibration_table(c, {"with mine": "mine", "bare": "none"})
    assert list(t.columns) == [("x1 (um)", "with mine"), ("x1 (um)", "bare"),
                               ("a1 (g)", "with mine"), ("a1 (g)", "bare")]
    np.testing.assert_allclose(t[("x1 (um)", "bare")], 1e6 * amps["none"], rtol=1e-12)


def test_comparison_scalars_default_to_the_studys_short_keys(ref):
    assert O.SCALAR_KEYS == {"DVA": "dva", "GA NDVA": "ndva", "Table 1 NDVA": "table1",
                             "GA NDVA (free mass)": "ndva_free",
                             "GA NDVA (relative weights)": "ndva_relative"}
    rng = np.random.default_rng(4)
    att = {k: rng.uniform(-20, 80, ref.system.f.size) for k in ("DVA", "Table 1 NDVA",
                                                          "GA NDVA (free mass)", "mine")}
    rec = {k: rng.uniform(-20, 80, ref.system.f.size) for k in att}
    zeros = {k: np.zeros(ref.system.f.size) for k in ("none", *att)}
    out = O.comparison_scalars(ref, _comparison(ref, zeros, att), _comparison(ref, zeros, rec))
    b = ref.system.bpf_index
    for (name, a), k, fit in zip(att.items(), ("dva", "table1", "ndva_free", "mine"),
                                 (1e-5, 2e-5, 3e-5, 4e-5), strict=True):
        assert out[f"att_bpf_{k}"] == a[b] and out[f"fitness_{k}"] == pytest.approx(fit)
        assert out[f"att_mean_{k}"] == pytest.approx(a.mean(), rel=1e-12)
        assert out[f"att_mean_other_{k}"] == pytest.approx(np.delete(a, b).mean(), rel=1e-12)
        assert out[f"att_neighbours_{k}"] == pytest.approx((a[b - 1] + a[b + 1]) / 2, rel=1e-12)
        assert out[f"att_bpf_record_{k}"] == rec[name][b]
        assert out[f"att_mean_record_{k}"] == pytest.approx(rec[name].mean(), rel=1e-12)
    assert out["status_dva"] == Status.OK.label
    assert out["status_mine"] == Status.NOT_PERIODIC.label
    assert out["fitness_none"] == 9e-5
    assert not any(key.endswith("_DVA") or "Table 1" in key for key in out)


def _ga_file(path, X):
    r = O.GAResult(scenario_name="t", seed=0, best_X=np.asarray(X, dtype=float),
                   best_genes=np.zeros(4), best_fitness=1e-5, best_feasible=True,
                   best_amplitudes=np.zeros(11), best_status=Status.OK, best_stroke=1e-3,
                   history={"best": np.array([1e-5])}, n_evals=1, status_counts={"ok": 1},
                   settings={}, wall_time=0.0, versions={})
    return O.write_ga_result(r, path)


def test_reference_absorbers_read_the_free_mass_optimum_when_asked(ref, tmp_path):
    X = {"ga": [19.0, 2.3e5, -5e9, 1e14], "rel": [18.0, 2.0e5, -4e9, 2e14],
         "free": [34.0, 4.5e5, -7e9, 3e14]}
    paths = {k: _ga_file(tmp_path / f"{k}.json", x) for k, x in X.items()}
    got = O.reference_absorbers(ref, paths["ga"], paths["rel"], paths["free"],
                                include_free=True)
    assert list(got) == [O.DVA, O.GA_NDVA, O.TABLE1_NDVA, O.GA_RELATIVE, O.GA_FREE]
    for name, key in ((O.GA_NDVA, "ga"), (O.GA_RELATIVE, "rel"), (O.GA_FREE, "free")):
        ab = got[name]
        assert list(ab.design_row) == X[key] and ab.zeta2 == ref.ndva.zeta2
    assert got[O.DVA] == Absorber(ref.ndva.m2, ref.ndva.zeta2, ref.dva.a1)
    assert (got[O.TABLE1_NDVA].a1, got[O.TABLE1_NDVA].a3) == (2.21e5, -8.1e9)
    got = O.reference_absorbers(ref, paths["ga"], free_path=paths["free"],
                                include_relative=False, include_free=True)
    assert list(got) == [O.DVA, O.GA_NDVA, O.TABLE1_NDVA, O.GA_FREE]
    assert O.GA_FREE not in O.reference_absorbers(ref, paths["ga"], paths["rel"])
    with pytest.raises(OSError):
        O.reference_absorbers(ref, paths["ga"], paths["rel"], tmp_path / "absent.json",
                              include_free=True)


def test_the_default_free_mass_optimum_is_the_saved_one(ref):
    from ndva_study.paths import GAFile, ga_result

    path = ga_result("reference", "free", GAFile.BEST)
    assert path.is_file(), f"{path} is missing: notebook 03 writes it"
    ab = O.reference_absorbers(ref, include_free=True)[O.GA_FREE]
    np.testing.assert_array_equal(ab.design_row, O.read_ga_result(path).best_X)
