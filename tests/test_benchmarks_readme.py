"""The README's benchmark table against the committed record it is generated from."""

from __future__ import annotations

import copy

import pytest

from benchmarks import readme as B
from ndva_study.errors import DataError
from ndva_study.io import read_json, write_json_atomic


@pytest.fixture(scope="module")
def record():
    return read_json(B.RECORD)


def test_the_readme_shows_the_committed_record():
    assert B.update_readme(check=True), (
        "the README's benchmark table differs from benchmarks/measured.json: run "
        "python -m benchmarks.readme --record build/bench.json after make bench")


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
