"""The chain in every reading (ndva_study.studies.across_readings): the tables on hand-built
inputs, a tiny run, and the saved results of `make readings` re-checked design by design."""

from __future__ import annotations

import dataclasses
import io
import json
import math
import tomllib
from types import MappingProxyType

import numpy as np
import pandas as pd
import pytest

from ndva_study import readings
from ndva_study.design import evaluate, read_ga_result
from ndva_study.errors import DataError
from ndva_study.io import to_jsonable
from ndva_study.model import Absorber
from ndva_study.paths import READINGS, READINGS_RESULTS, RESULTS, SEED_CONVERGENCE, ga_result
from ndva_study.periodic import solve_periodic
from ndva_study.status import Status
from ndva_study.studies import across_readings as A
from ndva_study.studies import verdicts
from ndva_study.studies.verdicts import Evidence
from ndva_study.tuning import tuned_scenario

G0 = 9.80665
MU = 0.055
NAMES = list(tomllib.loads(READINGS.read_text(encoding="utf-8")))
H = list(range(1, 12))


def _accel(f, x):
    return (2 * math.pi * f) ** 2 * x / G0


# -- hand-built inputs ---------------------------------------------------------------------


def _evidence(scenario, amplitudes, designs):
    idx = pd.Index(H, name="harmonic")
    att = pd.DataFrame({k: np.zeros(11) for k in amplitudes if k != "none"}, index=idx)
    return Evidence(scenario=scenario, attenuation=att,
                    record_attenuation=att[["DVA", "Table 1 NDVA"]],
                    amplitudes=pd.DataFrame(amplitudes, index=idx),
                    designs=pd.DataFrame.from_dict(designs, orient="index"),
                    measures=MappingProxyType({}), crossings=())


def _row(variant, fitness):
    return {"m2": 1.0, "a1": 1.0, "a3": 0.0, "a5": 0.0, "fitness": fitness, "status": "ok",
            "stroke": 1e-3, "variant": variant}


def test_acceleration_table_in_um_and_g_from_the_closed_form(ref):
    rng = np.random.default_rng(1)
    names = ["none", "DVA", "Table 1 NDVA", "equal seed0", "equal seed1", "equal seed2",
             "free seed0", "free seed1"]
    amps = {k: rng.uniform(1e-7, 1e-4, 11) for k in names}
    designs = {"DVA": _row("", 3e-5), "Table 1 NDVA": _row("", 4e-5),
               "equal seed0": _row("equal", 3e-5), "equal seed1": _row("equal", 1e-5),
               "equal seed2": _row("equal", 2e-5), "free seed0": _row("free", 2e-6),
               "free seed1": _row("free", 1e-6)}
    ev = _evidence(ref, amps, designs)
    t = A.acceleration_table(ev)
    assert list(t.columns) == ["harmonic", "f", "design", "x_um", "a_g"]
    labels = ["primary alone", "DVA", "Table 1 NDVA", "GA, equal mass", "GA, free mass"]
    assert list(dict.fromkeys(t.design)) == labels and len(t) == 5 * 11
    # The GA rows are the median seed by Eq. (12): the middle of three, the lower of two.
    source = dict(zip(labels, ["none", "DVA", "Table 1 NDVA", "equal seed2", "free seed1"],
                      strict=True))
    for label, col in source.items():
        rows = t[t.design == label]
        assert list(rows.harmonic) == H
        np.testing.assert_allclose(rows.f, np.array(H) * ref.system.f_rot, rtol=1e-12)
        np.testing.assert_allclose(rows.x_um, 1e6 * amps[col], rtol=1e-12)
        np.testing.assert_allclose(rows.a_g, _accel(rows.f.to_numpy(), amps[col]), rtol=1e-12)
    assert A.median_seed(ev, "equal") == "equal seed2"
    assert A.median_seed(ev, "free") == "free seed1"
    assert A.median_seed(ev, "other") is None
    # Without GA seeds the table has the three fixed designs only.
    bare = _evidence(ref, {k: amps[k] for k in names[:3]},
                     {k: designs[k] for k in ("DVA", "Table 1 NDVA")})
    assert list(dict.fromkeys(A.acceleration_table(bare).design)) == labels[:3]


# -- a tiny run on the reference -------------------------------------------------------------


@pytest.fixture(scope="module")
def tiny(reference):
    return A.run_reading("reference", "the reference", reference, [0, 1], pop_size=6, n_gen=2)


def _ga_scenario(scenario, variant):
    """The scenario each GA variant ran on: the equal-mass GA's has m2/m1 = 0.055."""
    if variant == "equal" and not math.isclose(scenario.mu, MU, rel_tol=1e-9):
        return tuned_scenario(scenario, "bpf", mu=MU)
    return scenario


def _check_ga_records(result, scenario):
    for variant in A.VARIANTS:
        runs = result.ga[variant]
        X = np.array([g["X"] for g in runs])
        names = [f"{variant} seed{g['seed']}" for g in runs]
        assert list(result.designs.loc[names, "variant"]) == [variant] * len(runs)
        np.testing.assert_array_equal(result.designs.loc[names, ["m2", "a1", "a3", "a5"]], X)
        if variant == "equal":
            np.testing.assert_allclose(X[:, 0] / scenario.system.m1, MU, rtol=1e-3)
        ev = evaluate(X, _ga_scenario(scenario, variant))
        assert [g["fitness"] for g in runs] == list(ev.fitness), variant
        assert all(g["status"] == Status.OK.label for g in runs)


def _check_accelerations(result):
    a = result.accelerations
    np.testing.assert_allclose(a.f, a.harmonic * result.scenario["f_rot"], rtol=1e-12)
    np.testing.assert_allclose(a.a_g, _accel(a.f.to_numpy(), 1e-6 * a.x_um.to_numpy()),
                               rtol=1e-12)


def test_a_tiny_run_has_both_variants_and_a_verdict_on_every_claim(tiny, reference):
    d = tiny.designs
    assert d.loc["DVA", "variant"] == "" and d.loc["Table 1 NDVA", "variant"] == ""
    assert sorted(d.index[d.variant == "equal"]) == ["equal polished", "equal seed0",
                                                     "equal seed1"]
    assert sorted(d.index[d.variant == "free"]) == ["free polished", "free seed0", "free seed1"]
    # The polished best seed: never worse than the seed it starts from, by the GA's
    # measure and by the evidence's (the full steady-state procedure).
    for variant in ("equal", "free"):
        p = tiny.polished[variant]
        start = next(g for g in tiny.ga[variant] if g["seed"] == p["seed"])
        assert p["start_fitness"] == start["fitness"]
        assert p["fitness"] <= min(g["fitness"] for g in tiny.ga[variant])
        assert d.loc[f"{variant} polished", "fitness"] <= d.loc[
            f"{variant} seed{p['seed']}", "fitness"] * (1 + 1e-6)
        assert A.median_seed(tiny, variant) != f"{variant} polished"
    _check_ga_records(tiny, reference)
    assert list(tiny.verdicts.id) == list(verdicts.load_claims())
    assert set(tiny.verdicts.verdict) <= set(verdicts.VERDICTS)
    assert tiny.settings == {"seeds": [0, 1], "pop_size": 6, "n_gen": 2}
    assert (tiny.scenario["BPF"], tiny.scenario["n_blades"]) == (pytest.approx(17.2), 4)
    _check_accelerations(tiny)
    sc = A.reading_scalars(tiny)
    assert sum(sc[f"n_{v.replace(' ', '_')}"] for v in verdicts.VERDICTS) == len(tiny.verdicts)
    assert sc["fitness_dva"] == d.loc["DVA", "fitness"]


def test_the_bare_primary_in_g_against_its_exact_receptance(tiny, reference):
    s = reference
    w = 2 * math.pi * s.system.f
    x = s.system.F0 / np.abs(s.system.k1 - s.system.m1 * w**2 + 1j * w * s.system.c1)
    g = _accel(s.system.f, x)
    sig = tiny.signature
    assert sig["bare_peak_per_rev"] == int(s.system.harmonics[np.argmax(g)]) == 8
    assert sig["bare_peak_g"] == pytest.approx(g.max(), rel=1e-3)
    assert sig["plausible"] is bool(g.max() <= A.PLAUSIBLE_G) is False
    bare = tiny.accelerations[tiny.accelerations.design == "primary alone"]
    np.testing.assert_allclose(bare.a_g, g, rtol=1e-3)


def test_the_bare_peak_of_two_lines_equal_by_construction_does_not_hang_on_rounding(ref):
    # weak_8rev sets the bare 8/rev acceleration equal to the BPF's: whichever rounding
    # makes the larger, the peak is the lower harmonic, and a clear winner still wins.
    s = ref
    f = s.system.f
    for nudge, peak in ((1.0, 4), (1.0 + 1e-12, 4), (1.0 - 1e-12, 4), (1.001, 8)):
        x = 1e-6 * np.ones(11)
        x[3] = 1e-4
        x[7] = x[3] * (f[3] / f[7]) ** 2 * nudge   # the same acceleration, give or take
        amps = {"none": x, "DVA": x, "Table 1 NDVA": x}
        ev = dataclasses.replace(
            _evidence(s, amps, {}),
            measures=MappingProxyType(dict.fromkeys(
                ("fig6_peak_dva", "fig6_peak_ndva", "fig6_bpf_share_dva", "peak_ratio",
                 "fig5_decay_dva"), 1.0)))
        sig = A.figure_signature(ev)
        assert sig["bare_peak_per_rev"] == peak, nudge
        assert sig["bare_peak_g"] == pytest.approx(_accel(f[3], 1e-4) * max(1.0, nudge),
                                                   rel=1e-12)


def test_a_reading_result_round_trips_through_json(tiny, tmp_path):
    path = A.write_reading_result(tiny, tmp_path / "reference.json")
    back = A.read_reading_result(path)
    for key in ("name", "statement", "scenario", "signature", "ga", "settings"):
        assert getattr(back, key) == getattr(tiny, key), key
    for key in ("designs", "verdicts", "accelerations"):
        pd.testing.assert_frame_equal(getattr(back, key), getattr(tiny, key), check_like=True)
    assert A.read_reading_results(tmp_path, ["reference"])["reference"].name == "reference"


def test_a_read_back_reading_result_keeps_its_column_order(tiny, tmp_path):
    back = A.read_reading_result(A.write_reading_result(tiny, tmp_path / "reference.json"))
    for key in ("designs", "verdicts", "accelerations"):
        assert list(getattr(back, key).columns) == list(getattr(tiny, key).columns), key


def test_rejudge_gives_the_verdicts_of_a_run_from_its_saved_optima(tiny, reference):
    again = A.rejudge(tiny, reference)
    pd.testing.assert_frame_equal(again.verdicts, tiny.verdicts)
    assert again.designs is tiny.designs and again.ga is tiny.ga        # nothing else changes
    # A saved optimum that no longer measures as saved: stale, and the error says so.
    ga = {**tiny.ga, "equal": [{**tiny.ga["equal"][0],
                                "X": [tiny.ga["equal"][0]["X"][0], 2.5e5, -1e9, 1e14]},
                               *tiny.ga["equal"][1:]]}
    with pytest.raises(DataError, match=r"'reference': its designs .*make readings"):
        A.rejudge(dataclasses.replace(tiny, ga=ga), reference)


@pytest.fixture(scope="module")
def ga_dir(tmp_path_factory):
    """The runs of ``tiny``, one ga_task each (as the GA sweep runs them), in a folder."""
    folder = tmp_path_factory.mktemp("ga")
    for variant in A.VARIANTS:
        for seed in (0, 1):
            A.ga_task("reference", variant, seed, pop_size=6, n_gen=2, ga_dir=str(folder),
                      results_path=str(folder / f"{variant}_{seed}.json"))
    return folder


def test_the_ga_tasks_joined_give_the_result_of_one_run(tiny, reference, ga_dir):
    joined = A.run_reading("reference", "the reference", reference, [0, 1], pop_size=6,
                           n_gen=2, ga_dir=ga_dir)
    # As the file holds it, bit for bit: what `make readings` must leave unchanged.
    assert to_jsonable(joined.to_dict()) == to_jsonable(tiny.to_dict())
    assert sorted(p.name for p in ga_dir.glob("ga_*.json")) == [
        "ga_reference_free_seed0.json", "ga_reference_free_seed1.json",
        "ga_reference_seed0.json", "ga_reference_seed1.json"]
    for variant in A.VARIANTS:
        run = read_ga_result(ga_result("reference", variant, 1, ga_dir))
        scalars = json.loads((ga_dir / f"{variant}_1.json").read_text(encoding="utf-8"))
        assert set(scalars) == {"fitness", "status", "wall_time_s"}
        assert scalars["fitness"] == run.best_fitness == tiny.ga[variant][1]["fitness"]
        assert scalars["status"] == run.best_status.label
        assert scalars["wall_time_s"] > 0
        assert (run.settings["pop_size"], run.settings["n_gen"], run.seed) == (6, 2, 1)


def test_the_join_refuses_a_missing_run_or_one_of_another_budget(reference, ga_dir):
    with pytest.raises(DataError, match=r"ga_reference_seed2\.json: no GA result .*"
                                        r"'reference', equal mass, seed 2"):
        A.run_reading("reference", "", reference, [0, 2], pop_size=6, n_gen=2, ga_dir=ga_dir)
    with pytest.raises(DataError, match=r"ga_reference_seed0\.json: .*n_gen\) = "
                                        r"\('reference', 0, 6, 2\); expected "
                                        r"\('reference', 0, 6, 3\)"):
        A.run_reading("reference", "", reference, [0], pop_size=6, n_gen=3, ga_dir=ga_dir)
    with pytest.raises(ValueError, match=r"variant = 'fixed': expected one of \('equal', "):
        A.ga_task("reference", "fixed", 0, pop_size=6, n_gen=2)


def test_an_optimum_from_a_saved_record():
    o = verdicts.Optimum.of({"seed": 3, "X": [18.9, 2.2e5, -8e9, 2e14], "fitness": 1.0,
                             "active_bounds": ["r = upper (1.3)"]})
    assert o == verdicts.Optimum(3, (18.9, 2.2e5, -8e9, 2e14), ("r = upper (1.3)",))
    assert verdicts.Optimum.of({"seed": 0, "X": [1, 2, 3, 4]}).active_bounds == ()


# -- the saved results of `make readings` ----------------------------------------------------


def _saved(name):
    path = READINGS_RESULTS / f"{name}.json"
    assert path.is_file(), (f"{path} is missing: the saved results of every reading of "
                            f"{READINGS.name} come from `make readings`")
    return A.read_reading_result(path)


def test_there_is_one_saved_result_per_reading_and_no_other():
    assert READINGS_RESULTS.is_dir(), f"{READINGS_RESULTS} is missing: run `make readings`"
    assert sorted(p.stem for p in READINGS_RESULTS.glob("*.json")) == sorted(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_a_saved_result_has_the_full_budget_and_every_verdict(name):
    r = _saved(name)
    assert r.name == name
    assert r.statement == readings.load_readings()[name].statement
    assert r.settings == {"seeds": [0, 1, 2, 3, 4], "pop_size": 50, "n_gen": 50}
    for variant in A.VARIANTS:
        assert [g["seed"] for g in r.ga[variant]] == [0, 1, 2, 3, 4]
    assert list(r.verdicts.id) == list(verdicts.load_claims())
    assert set(r.verdicts.verdict) <= set(verdicts.VERDICTS)
    s = readings.reading_scenario(name)
    assert r.scenario["F0"] == list(s.system.F0) and r.scenario["t_end"] == s.settings.t_end
    assert r.scenario["m1"] == s.system.m1 and r.scenario["zeta2"] == s.ndva.zeta2
    _check_accelerations(r)


@pytest.mark.parametrize("name", NAMES)
def test_every_saved_ga_design_re_evaluates_to_its_fitness(name):
    _check_ga_records(_saved(name), readings.reading_scenario(name))


@pytest.mark.parametrize("name", NAMES)
def test_each_readings_best_equal_mass_design_is_a_stable_periodic_state_under_dop853(
        name, dop853_periodic):
    # Newton on DOP853's one-period map (rtol 1e-10), from the fast path's RK4 orbit at
    # twice the steps: a periodic orbit, stable, with the amplitudes the GA was scored
    # on. (The reference reading's designs are notebook 03's, which
    # tests/test_design_ga.py also runs from rest on DOP853.)
    r = _saved(name)
    s = _ga_scenario(readings.reading_scenario(name), "equal")
    best = min(r.ga["equal"], key=lambda g: g["fitness"])
    ab = Absorber.from_design_row(best["X"], s.ndva.zeta2)
    guess = solve_periodic(s, ab, steps_per_period=2 * s.settings.steps_per_period)
    assert guess.converged, (name, best["seed"], guess.message)
    orbit = dop853_periodic(s, ab, guess.y0)
    assert orbit.residual <= 1e-9, (name, orbit.residual, orbit.iterations)
    assert np.max(np.abs(orbit.multipliers)) < 1.0, (name, orbit.multipliers)
    fast = evaluate([best["X"]], s)
    assert fast.status[0] == Status.OK, (name, best["seed"], fast.status[0])
    # within the steady state's own tolerance, steady_rtol |X| + steady_atol, tenfold: a
    # harmonic forced at a fraction of a newton moves nanometres
    np.testing.assert_allclose(orbit.amplitudes, fast.amplitudes[0], rtol=5e-4,
                               atol=10 * s.settings.steady_atol)


@pytest.mark.parametrize("variant", A.VARIANTS)
def test_the_reference_readings_ga_is_the_ga_of_notebook_03(variant):
    # Two pipelines, the same seeds and budget: the same designs.
    r = _saved("reference")
    for g in r.ga[variant]:
        path = ga_result("reference", variant, g["seed"])
        assert path.is_file(), f"{path} is missing: notebook 03 writes it"
        nb = read_ga_result(path)
        np.testing.assert_array_equal(g["X"], nb.best_X, err_msg=str(path))
        assert g["fitness"] == nb.best_fitness, path


def test_the_committed_readings_csv_is_the_table_of_the_saved_results():
    path = RESULTS / "readings.csv"
    assert path.is_file(), f"{path} is missing: notebook 07 writes it"
    results = A.read_reading_results(READINGS_RESULTS, readings.load_readings())
    expected = pd.read_csv(io.StringIO(A.readings_table(results).to_csv(index=False)))
    pd.testing.assert_frame_equal(pd.read_csv(path), expected)


def test_the_committed_replication_csv_is_the_reference_readings_verdicts():
    # Notebook 05 writes it from the same evidence as the reference reading's chain.
    path = RESULTS / "replication.csv"
    assert path.is_file(), f"{path} is missing: notebook 05 writes it"
    v = _saved("reference").verdicts
    expected = pd.read_csv(io.StringIO(v[list(A.VERDICT_COLUMNS)].to_csv(index=False)))
    pd.testing.assert_frame_equal(pd.read_csv(path), expected)


def test_rejudge_from_the_command_line_writes_the_long_table(tmp_path):
    # One reading judged again; the table holds every reading, the others as saved.
    for p in READINGS_RESULTS.glob("*.json"):
        (tmp_path / p.name).write_bytes(p.read_bytes())
    out = tmp_path / "readings.csv"
    assert A.main(["--rejudge", "reference", "--results-dir", str(tmp_path),
                   "--table", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == (RESULTS / "readings.csv").read_text(
        encoding="utf-8")


def _verdict(name, cid):
    return _saved(name).verdicts.set_index("id").loc[cid]


def _band_margin(gap, close=2.0, near=10.0):
    """R-dva-bpf's rule by hand: the verdict, and the margin of the threshold nearest it."""
    verdict = ("reproduced" if gap <= close else "partly" if gap <= near
               else "not reproduced")
    return verdict, min(close - gap, near - gap, key=abs)


@pytest.mark.parametrize("name", NAMES)
def test_the_steady_measurement_of_the_dva_is_the_exact_frf(name):
    # The DVA's steady attenuation at the BPF from the 2-DOF receptance written out here:
    # [k1 + k2 - w^2 m1 + i w (c1 + c2), -(k2 + i w c2); -(k2 + i w c2), k2 - w^2 m2 + i w c2]
    # against the bare primary's k1 - w^2 m1 + i w c1.
    s = readings.reading_scenario(name)
    y = s.system
    m1, k1, m2, k2 = y.m1, y.k1, s.dva.m2, s.dva.a1
    c1, c2 = 2 * y.zeta1 * math.sqrt(k1 * m1), 2 * s.dva.zeta2 * math.sqrt(k2 * m2)
    w = 2 * math.pi * y.BPF
    Z = np.array([[k1 + k2 - w**2 * m1 + 1j * w * (c1 + c2), -(k2 + 1j * w * c2)],
                  [-(k2 + 1j * w * c2), k2 - w**2 * m2 + 1j * w * c2]])
    att = 100 * (1 - abs(np.linalg.solve(Z, [1.0, 0.0])[0] * (k1 - w**2 * m1 + 1j * w * c1)))
    verdict, margin = _band_margin(abs(att - 67.1))
    v = _verdict(name, "R-dva-bpf")
    assert v.verdict_steady == verdict and v.margin_steady == pytest.approx(margin, abs=1e-3)
    assert math.isnan(v.uncertainty_steady)       # no other value to be moved by


def _record_from_rest(s, m2=0.0, k2=0.0, zeta2=0.0, rtol=1e-8):
    """x1 from rest every dt over t_end, by DOP853 on the equations written out here."""
    from scipy.integrate import solve_ivp

    y = s.system
    m1, k1 = y.m1, y.k1
    c1, c2 = 2 * y.zeta1 * math.sqrt(k1 * m1), 2 * zeta2 * math.sqrt(k2 * m2)
    w, F0 = 2 * np.pi * np.asarray(y.f), np.asarray(y.F0)

    def rhs(t, u):
        x1, v1, x2, v2 = u
        f = k2 * (x2 - x1) + c2 * (v2 - v1)
        return [v1, (F0 @ np.cos(w * t) - c1 * v1 - k1 * x1 + f) / m1, v2,
                -f / m2 if m2 else 0.0]

    n = round(s.settings.t_end / s.dt)
    t = np.arange(n) * s.dt
    return solve_ivp(rhs, (0.0, t[-1]), [0.0] * 4, "DOP853", t_eval=t, rtol=rtol,
                     atol=1e-12).y[0]


def test_the_record_measurement_is_the_fft_of_the_record_from_rest():
    # The reference's 10 s record is 43 rotor periods: every harmonic on its own bin,
    # read as 2 |X_k| / n of numpy's rfft.
    s = readings.reading_scenario("reference")
    bare = _record_from_rest(s)
    dva = _record_from_rest(s, s.dva.m2, s.dva.a1, s.dva.zeta2)
    k = np.rint(np.asarray(s.system.f) * bare.size * s.dt).astype(int)

    def amp(x):
        return 2 * np.abs(np.fft.rfft(x))[k] / x.size

    att = 100 * (1 - amp(dva) / amp(bare))
    b = s.system.bpf_index
    verdict, margin = _band_margin(abs(att[b] - 67.1))
    v = _verdict("reference", "R-dva-bpf")
    assert v.verdict_record == verdict == "not reproduced"
    assert v.margin_record == pytest.approx(margin, abs=0.01)       # -13.4, by 43.7 %
    # C3 by the record: the start-up transient leaks into 1 and 2/rev, beyond the 10 %.
    # Every design fails it (not reproduced), the DVA the least: its margin decides.
    c3 = _verdict("reference", "C3")
    assert (c3.verdict, c3.verdict_steady, c3.verdict_record) == (
        "reproduced", "reproduced", "not reproduced")
    assert c3.margin_record == pytest.approx(10 - np.max(np.abs(att[:2])), abs=0.01)


@pytest.mark.parametrize("name", NAMES)
def test_the_measurements_are_the_sampled_readings_for_the_claims_without_a_ga(name):
    # ndva_study.studies.sampled_verdicts builds its evidence per measurement its own way
    # (its records, its bins): the same verdicts where no GA design enters the rule.
    from ndva_study.studies.sampled_verdicts import judge_sampled

    got = judge_sampled(readings.reading_scenario(name))
    v = _saved(name).verdicts.set_index("id")
    for cid in ("R-dva-bpf", "R-ndva-bpf", "F5", "F6"):
        for m in ("steady", "record"):
            if f"{cid}|{m}" in got:
                assert v.loc[cid, f"verdict_{m}"] == got[f"{cid}|{m}"], (cid, m)
        assert v.loc[cid, "verdict"] == got.get(f"{cid}|both", got.get(f"{cid}|record"))


@pytest.mark.parametrize("name", NAMES)
def test_the_saved_verdicts_are_those_of_the_saved_optima(name):
    # The verdicts are judged again from the saved designs by the rules of today's
    # data/claims.toml (`python -m ndva_study.studies.across_readings --rejudge`).
    r = _saved(name)
    again = A.rejudge(r, readings.reading_scenario(name), A.converged_designs().get(name))
    saved = r.verdicts[list(again.verdicts.columns)].replace({None: np.nan})
    pd.testing.assert_frame_equal(saved, again.verdicts, check_dtype=False)


@pytest.mark.parametrize("name", NAMES)
def test_the_ga_claims_rest_on_the_best_design_after_the_seed_doubling(name):
    # data/results/seed_convergence.csv, read independently of the package: each saved
    # reading's polished designs are the table's, never worse than any of its own seeds.
    table = pd.read_csv(SEED_CONVERGENCE).set_index(["reading", "variant"])
    r = _saved(name)
    for variant in A.VARIANTS:
        row = table.loc[(name, variant)]
        p = r.polished[variant]
        assert p["X"] == [row.m2, row.a1, row.a3, row.a5] and p["seed"] == row.best_seed
        assert p["n_seeds"] == row.n_seeds >= 5 and bool(row.converged)
        own = min(g["fitness"] for g in r.ga[variant] if g["status"] == "ok")
        assert 1e6 * own == pytest.approx(row.first_best_eq12_um, rel=1e-9)
        assert p["fitness"] <= own * (1 + 1e-9)
        assert r.designs.loc[f"{variant} polished", "m2"] == row.m2


def test_a_seed_doubling_of_another_reading_is_refused(reference, tiny):
    other = {v: {**p, "first_best_fitness": 2.0 * p["start_fitness"]}
             for v, p in tiny.polished.items()}
    with pytest.raises(DataError, match=r"'reference', equal-mass GA: the seed doubling's "
                                        r"best of the first seeds .* is not the saved runs'"):
        A.rejudge(tiny, reference, other)
    # Its own (here: the polish of its own seeds, as a table would give it) is taken.
    own = {v: {**p, "first_best_fitness": min(g["fitness"] for g in tiny.ga[v]
                                              if g["status"] == "ok")}
           for v, p in tiny.polished.items()}
    again = A.rejudge(tiny, reference, own)
    assert again.polished == own
    pd.testing.assert_frame_equal(again.verdicts, tiny.verdicts)
