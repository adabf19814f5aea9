"""``python -m ndva_study.design`` writes one result per seed and a summary."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ndva_study import design as O
from ndva_study.design.cli import main as cli_main


def test_cli_writes_one_file_per_seed_and_a_summary(ref, tmp_path, capsys):
    scen = Path(__file__).resolve().parent.parent / "data" / "scenarios" / "reference.toml"
    rc = cli_main(["--scenario", str(scen), "--seeds", "0", "1", "--pop-size", "4",
                 "--n-gen", "2", "--out", str(tmp_path), "--quiet"])
    assert rc == 0
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == ["ga_reference_seed0.json", "ga_reference_seed1.json",
                     "ga_reference_summary.csv", "ga_reference_summary.json",
                     "ga_reference_table1.csv"]
    s = json.loads((tmp_path / "ga_reference_summary.json").read_text())
    runs = [O.read_ga_result(tmp_path / f"ga_reference_seed{k}.json") for k in (0, 1)]
    fit = [r.best_fitness for r in runs]   # NaN for a run without a feasible candidate
    assert np.isfinite(np.nanmin(fit))
    assert s["spread"]["best_fitness"]["min"] == np.nanmin(fit)
    assert s["spread"]["best_fitness"]["max"] == np.nanmax(fit)
    for v in ("m2", "a1", "a3", "a5"):
        sp = s["spread"][v]
        assert sp["min"] <= sp["median"] <= sp["max"]
