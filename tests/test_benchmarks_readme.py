"""The README's benchmark table against the committed record it is generated from, and
``make bench`` writing only to ``build/``."""

from __future__ import annotations

import copy
import shlex
from pathlib import Path

import pytest

from benchmarks import readme as B
from benchmarks import run as R
from ndva_study import paths
from ndva_study.errors import DataError
from ndva_study.io import read_json, write_json_atomic


@pytest.fixture(scope="module")
def record():
    return read_json(B.RECORD)


def test_the_readme_shows_the_committed_record():
    assert B.update_readme(check=True), (
        "the README's benchmark table differs from benchmarks/measured.json: run "
        "python -m benchmarks.readme --record benchmarks/measured.json --update-readme")


def test_the_committed_record_is_a_full_run_whose_verdicts_match_its_numbers(record):
    B.check_record(record)
    s = record["benchmarks"]["simulate"]
    assert s["meets_speed_target"] == (s["speedup"] >= s["targets"]["speedup_min"])
    assert s["meets_accuracy_target"] == (s["max_rel_diff"] < s["targets"]["max_rel_diff"])


def test_the_headline_numbers_come_from_the_record(record):
    doc = copy.deepcopy(record)
    s = doc["benchmarks"]["simulate"]
    s["speedup"], s["meets_speed_target"] = 1234.4, True
    s["max_rel_diff"], s["meets_accuracy_target"] = 2.5e-3, False
    s["straightforward_rtol"] = 1e-8
    doc["benchmarks"]["ga"]["ga_wall_s"] = 9.87
    text = B.bench_markdown(doc)
    assert "(rtol 1e-08, atol" in text
    assert "**1\u2009234× faster**" in text
    assert "2.5e-03 (the target, < 1e-03, is **missed**)" in text
    assert "**9.9 s** wall" in text


def test_the_strongest_alternatives_are_rows_when_the_record_has_them(record):
    doc = copy.deepcopy(record)
    method = {"s_per_candidate_period": 2e-5, "error": 3e-5, "threads": 1, "ratio_to_fast": 1.0}
    doc["benchmarks"]["baselines"] = {
        "n_candidates": 64, "strongest": "stacked_dop853", "speedup": 25.5,
        "two_thread_scaling": 1.7,
        "methods": {"fast": method, "fast_2_threads": method,
                    "stacked_dop853": {**method, "rtol": 1e-5, "ratio_to_fast": 25.5},
                    "numpy_rk4": {**method, "ratio_to_fast": 300.0},
                    "loop_dop853": {**method, "rtol": 1e-5, "ratio_to_fast": 500.0}}}
    text = B.bench_markdown(doc)
    assert "stacked system of every candidate (vectorised right-hand side), 1 thread, rtol 1e-05" \
        in text
    assert "**25.5×** faster" in text and "**300.0×** faster" in text
    assert "1.70× (the strongest alternative, stacked_dop853, is 25.5× slower" in text
    assert "**25.5×**" not in B.bench_markdown(record)
    # The strongest alternative is the headline, the first row, above the naive loop.
    first = text.splitlines()[2]
    assert first.startswith("| **Headline.**") and "**25.5× faster**" in first
    assert text.index("**Headline.**") < text.index("the naive way")
    doc["benchmarks"]["baselines"].update(target=25.0, meets_target=True)
    assert "the target, 25×, is met" in B.bench_markdown(doc)


def test_the_floor_is_rows_when_the_record_has_it(record):
    doc = copy.deepcopy(record)
    doc["benchmarks"]["floor"] = {
        "floor_rows": 1800, "ga_pop_size": 50, "ga_n_gen": 50, "n_calls": 99,
        "floor_ns_per_lane_step": 12.34, "fast_ns_per_useful_lane_step": 23.46,
        "fast_ns_per_lane_step": 15.0, "useful_share": 0.62, "twin_share": 0.34,
        "ratio_to_floor": 2.5, "target_factor": 2.0, "meets_floor_target": False}
    text = B.bench_markdown(doc)
    assert "| 12.3 ns per lane-step |" in text
    assert "23.5 ns (15.0 per lane stepped; 62 % of lanes useful, 34 % twins): **2.50×** the " \
        "floor (the target, within 2×, is **missed**)" in text
    assert text.index("The floor") < text.index("Paper-scale GA")
    without = copy.deepcopy(record)
    without["benchmarks"].pop("floor", None)
    assert "The floor" not in B.bench_markdown(without)


@pytest.mark.parametrize(("change", "words"), [
    (lambda d: d.update(quick=True), "expected a full run"),
    (lambda d: d["benchmarks"].pop("ga"), "no 'ga' benchmark"),
    (lambda d: d["benchmarks"]["periodic"].update(error="RuntimeError: x"),
     "'periodic' failed or was quick: RuntimeError: x"),
])
def test_a_record_that_cannot_stand_for_the_readme_is_refused(record, change, words):
    doc = copy.deepcopy(record)
    change(doc)
    with pytest.raises(DataError, match=words):
        B.bench_markdown(doc)


def test_update_rewrites_only_its_block_and_needs_its_markers(record, tmp_path):
    path = tmp_path / "measured.json"
    write_json_atomic(path, record)
    readme = tmp_path / "README.md"
    readme.write_text(f"# x\n\nbefore\n\n{B.START}\nold\n{B.END}\n\nafter\n", encoding="utf-8")
    assert not B.update_readme(readme, path)
    text = readme.read_text(encoding="utf-8")
    assert text.startswith("# x\n\nbefore\n\n") and text.endswith(f"{B.END}\n\nafter\n")
    assert B.bench_markdown(record) in text
    assert B.update_readme(readme, path, check=True)
    readme.write_text("# x\n", encoding="utf-8")
    with pytest.raises(DataError, match="no generated block"):
        B.update_readme(readme, path)


# -- make bench leaves the checkout as it was; publishing a run is an explicit step -------


def _bench_recipe() -> list[list[str]]:
    """The commands of the Makefile's ``bench`` target, split as the shell would."""
    lines = (paths.ROOT / "Makefile").read_text(encoding="utf-8").splitlines()
    start = lines.index("bench: $(STAMP)")
    recipe = []
    for line in lines[start + 1:]:
        if not line.startswith("\t"):
            break
        recipe.append(shlex.split(line.strip()))
    return recipe


@pytest.fixture
def checkout(tmp_path, monkeypatch):
    """Copies of the README and of the committed record where the module looks for them,
    and a fresh run's record (another speed-up) as ``make bench`` would leave it."""
    readme, measured = tmp_path / "README.md", tmp_path / "measured.json"
    readme.write_bytes(paths.README.read_bytes())
    measured.write_bytes(B.RECORD.read_bytes())
    monkeypatch.setattr(B, "README", readme)
    monkeypatch.setattr(B, "RECORD", measured)
    monkeypatch.setattr(B, "PREVIEW", tmp_path / "build" / "bench.md")
    run = read_json(measured)
    run["benchmarks"]["simulate"]["speedup"] = 4321.0
    fresh = write_json_atomic(tmp_path / "build" / "bench.json", run)
    assert B.bench_markdown(run) != B.bench_markdown(read_json(measured))
    return readme, measured, fresh, run


def test_make_bench_writes_only_the_run_and_its_table_into_build(checkout):
    readme, measured, fresh, run = checkout
    recipe = _bench_recipe()
    assert [cmd[:3] for cmd in recipe] == [["$(PY)", "-m", "benchmarks.run"],
                                           ["$(PY)", "-m", "benchmarks.readme"]]
    # The runner writes its default output, under build/.
    assert recipe[0][3:] == [] and R.DEFAULT_OUTPUT.parent == paths.BUILD
    # The table step reads that output and touches neither the README nor the record.
    args = recipe[1][3:]
    assert [paths.ROOT / a for a in args if a.endswith(".json")] == [R.DEFAULT_OUTPUT]
    before = {p: p.read_bytes() for p in (readme, measured)}
    assert B.main([str(fresh) if a.endswith(".json") else a for a in args]) == 0
    assert {p: p.read_bytes() for p in (readme, measured)} == before
    assert B.PREVIEW.read_text(encoding="utf-8") == B.bench_markdown(run) + "\n"
    assert B.PREVIEW.parent == fresh.parent


def test_update_readme_publishes_a_run_as_the_record_and_the_table(checkout):
    readme, measured, fresh, run = checkout
    old = readme.read_text(encoding="utf-8")
    assert B.main(["--record", str(fresh), "--update-readme"]) == 0
    assert read_json(measured) == run
    new = readme.read_text(encoding="utf-8")
    assert f"{B.START}\n{B.bench_markdown(run)}\n{B.END}" in new
    assert new.split(B.START)[0] == old.split(B.START)[0]      # nothing else changed
    assert new.split(B.END)[1] == old.split(B.END)[1]
    # From the committed record itself: the table it already shows, nothing rewritten.
    before = {p: p.read_bytes() for p in (readme, measured)}
    assert B.main(["--record", str(measured), "--update-readme"]) == 0
    assert {p: p.read_bytes() for p in (readme, measured)} == before


@pytest.mark.parametrize("publish", [False, True])
def test_a_quick_run_is_refused_in_one_line_and_nothing_is_written(checkout, capsys,
                                                                   publish):
    readme, measured, fresh, run = checkout
    run["quick"] = True
    quick = write_json_atomic(Path(fresh).with_name("quick.json"), run)
    before = {p: p.read_bytes() for p in (readme, measured)}
    assert B.main(["--record", str(quick), *(["--update-readme"] if publish else [])]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1
    assert err.startswith(f"error: --record {quick}: bench record: expected a full run")
    assert {p: p.read_bytes() for p in (readme, measured)} == before
    assert not B.PREVIEW.exists()
