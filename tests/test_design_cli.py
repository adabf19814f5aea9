"""``python -m ndva_study.design`` writes one result per seed and a summary, and refuses bad
arguments in one line before anything runs."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ndva_study import design as O
from ndva_study.design.cli import main as cli_main
from ndva_study.design.comparison import GA_NDVA
from ndva_study.design.ga import GA_MAX_WINDOWS
from ndva_study.paths import GAFile, ga_result

SCENARIO = Path(__file__).resolve().parent.parent / "data" / "scenarios" / "reference.toml"


def test_cli_writes_one_file_per_seed_and_a_summary(ref, tmp_path, capsys):
    rc = cli_main(["--scenario", str(SCENARIO), "--seeds", "0", "1", "--pop-size", "4",
                   "--n-gen", "2", "--out", str(tmp_path), "--quiet"])
    assert rc == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["ga_reference_best.json", "ga_reference_comparison.json",
                     "ga_reference_runs.csv", "ga_reference_seed0.json",
                     "ga_reference_seed1.json", "ga_reference_summary.json",
                     "ga_reference_table1.csv"]
    s = json.loads((tmp_path / "ga_reference_summary.json").read_text())
    runs = [O.read_ga_result(tmp_path / f"ga_reference_seed{k}.json") for k in (0, 1)]
    # The one summary: the same bytes as write_ga_summary's (notebook 03's).
    O.write_ga_summary(runs, "equal", tmp_path / "again")
    for kind in (GAFile.BEST, GAFile.SUMMARY):
        assert (ga_result("reference", "equal", kind, tmp_path).read_bytes()
                == ga_result("reference", "equal", kind, tmp_path / "again").read_bytes())
    assert O.read_ga_result(tmp_path / "ga_reference_best.json").seed == s["best_seed"]
    fit = [r.best_fitness for r in runs]   # NaN for a run without a feasible candidate
    assert np.isfinite(np.nanmin(fit))
    assert s["spread"]["best_fitness"]["min"] == np.nanmin(fit)
    assert s["spread"]["best_fitness"]["max"] == np.nanmax(fit)
    for v in ("m2", "a1", "a3", "a5"):
        sp = s["spread"][v]
        assert sp["min"] <= sp["median"] <= sp["max"]
    # The equal variant (the default): the absorber has the scenario's mass, within the
    # pinned band just below it.
    for r in runs:
        assert r.best_X[0] / ref.system.m1 == pytest.approx(ref.mu, rel=2e-6)
        assert r.best_X[0] <= ref.ndva.m2


def test_a_variant_other_than_equal_leaves_the_mass_free(ref, tmp_path):
    rc = cli_main(["--scenario", str(SCENARIO), "--seeds", "0", "--pop-size", "6", "--n-gen",
                   "2", "--variant", "free", "--out", str(tmp_path), "--quiet"])
    assert rc == 0
    r = O.read_ga_result(tmp_path / "ga_reference_free_seed0.json")
    assert abs(r.best_X[0] / ref.system.m1 - ref.mu) > 1e-3 * ref.mu


def test_the_summary_and_the_comparison_take_the_seed_of_the_lowest_eq12(tmp_path):
    seeds = [0, 1, 2, 3]
    rc = cli_main(["--scenario", str(SCENARIO), "--seeds", *map(str, seeds), "--pop-size",
                   "6", "--n-gen", "2", "--out", str(tmp_path), "--quiet"])
    assert rc == 0
    # The truth: each seed's own result file.
    runs = {k: O.read_ga_result(tmp_path / f"ga_reference_seed{k}.json") for k in seeds}
    feasible = {k: r.best_fitness for k, r in runs.items() if r.best_feasible}
    assert len(set(feasible.values())) >= 2, "no choice between seeds: nothing tested"
    best = min(feasible, key=feasible.get)
    s = json.loads((tmp_path / "ga_reference_summary.json").read_text())
    assert s["best_seed"] == best
    assert s["best"] == runs[best].best
    c = json.loads(ga_result("reference", "equal", GAFile.COMPARISON, tmp_path).read_text())
    assert c["best_seed"] == best
    comparison = c["summary"]
    i = comparison["design"].index(GA_NDVA)
    assert [comparison[v][i] for v in ("m2", "a1", "a3", "a5")] == list(runs[best].best_X)


_BAD = [
    (["--pop-size", "0"], "--pop-size: expected a positive whole number, got 0"),
    (["--n-gen", "-1"], "--n-gen: expected a positive whole number, got -1"),
    (["--seeds", "0", "-2"], "--seeds: expected a non-negative whole number, got -2"),
    (["--max-windows", "2"], "--max-windows: expected a whole number >= 3, got 2"),
    (["--variant", "_free"], "--variant: expected lowercase words .* got '_free'"),
    (["--weights", "nan", *["1"] * 10], r"--weights: expected finite values, got \[nan, 1.0"),
    (["--weights", "1", "1"], r"--weights: expected 11 values .* got shape \(2,\)"),
    (["--weights", *["0"] * 11], "--weights: expected at least one positive value"),
    (["--scenario", "no/such.toml"], "--scenario: no/such.toml: cannot read scenario file"),
    (["--bounds", "no/such.toml"], "--bounds: no/such.toml: cannot read bounds file"),
]


@pytest.mark.parametrize(("args", "words"), _BAD, ids=[b[0][0] + "=" + b[0][1] for b in _BAD])
def test_a_bad_argument_is_refused_in_one_line_with_status_2(tmp_path, capsys, args, words):
    out = tmp_path / "out"
    rc = cli_main(["--scenario", str(SCENARIO), "--pop-size", "2", "--n-gen", "1",
                   "--out", str(out), "--quiet", *args])
    err = capsys.readouterr().err
    assert rc == 2
    assert err.count("\n") == 1 and err.startswith("error: "), err
    assert re.search(words, err), err
    assert not out.exists()   # refused before any GA ran


def test_the_module_exits_with_status_2_and_no_traceback(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "ndva_study.design", "--pop-size", "0",
                           "--out", str(tmp_path / "out")],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 2
    assert proc.stderr == "error: --pop-size: expected a positive whole number, got 0\n"
    assert proc.stdout == ""


def test_a_variant_names_the_files_and_the_windows_default_to_the_gas(tmp_path, monkeypatch):
    seen = []
    real = O.ga.run_ga

    def spy(*args, **kw):
        seen.append(kw["max_windows"])
        return real(*args, **kw)

    monkeypatch.setattr("ndva_study.design.cli.run_ga", spy)
    rc = cli_main(["--scenario", str(SCENARIO), "--seeds", "3", "--pop-size", "4",
                   "--n-gen", "1", "--out", str(tmp_path), "--quiet", "--variant", "free"])
    assert rc == 0
    assert seen == [GA_MAX_WINDOWS]
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        "ga_reference_free_best.json", "ga_reference_free_comparison.json",
        "ga_reference_free_runs.csv", "ga_reference_free_seed3.json",
        "ga_reference_free_summary.json", "ga_reference_free_table1.csv"]
