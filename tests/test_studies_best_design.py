"""The best design of a reading's GA (ndva_study.studies.best_design): what is polished, and
the seed doubling's table read back."""

from __future__ import annotations

import math

import pandas as pd

from ndva_study.paths import SEED_CONVERGENCE
from ndva_study.scenario import load_scenario, reference_scenario_path
from ndva_study.studies import best_design as B


def test_no_seed_measured_ok_gives_nothing_to_polish():
    s = load_scenario(reference_scenario_path())
    records = [{"seed": 0, "X": [1.0, 1.0, 0.0, 0.0], "fitness": math.inf,
                "status": "not periodic"},
               {"seed": 1, "X": [1.0, 1.0, 0.0, 0.0], "fitness": 1e-5, "status": "sensitive"}]
    assert B.polish_best(s, "equal", records) is None


def test_a_missing_seed_doubling_table_gives_no_designs(tmp_path):
    assert B.converged_designs(tmp_path / "none.csv") == {}


def test_the_seed_doubling_table_reads_back_in_metres_and_fractions():
    table = pd.read_csv(SEED_CONVERGENCE, keep_default_na=False)
    got = B.converged_designs()
    assert sum(len(v) for v in got.values()) == len(table)
    row = table.iloc[0]
    rec = got[row["reading"]][row["variant"]]
    # The table is in µm and per cent; the designs in m and fractions.
    assert rec["fitness"] == 1e-6 * float(row["polished_eq12_um"])
    assert rec["gain"] == float(row["polish_gain_pct"]) / 100.0
    assert rec["X"] == [float(row[k]) for k in ("m2", "a1", "a3", "a5")]
    assert rec["n_seeds"] == int(row["n_seeds"])
