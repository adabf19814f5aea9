"""The repository layout that :mod:`ndva_study.paths` names."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from ndva_study import paths

COMMITTED = ["DATA", "SCENARIOS", "REFERENCE_SCENARIO", "READINGS", "BOUNDS", "PAPER",
             "CLAIMS", "REJECTED_DESIGNS", "SWEEPS", "RESULTS", "READINGS_RESULTS",
             "SEED_CONVERGENCE",
             "README", "FIGURES", "NOTEBOOKS"]


@pytest.mark.parametrize("name", COMMITTED)
def test_every_committed_path_exists_inside_the_repository(name):
    path = getattr(paths, name)
    assert path.is_absolute()
    assert path.exists(), f"paths.{name} = {path} does not exist"
    assert path.resolve().is_relative_to(paths.ROOT)


def test_every_name_is_listed_and_the_build_folder_is_ignored_by_git():
    # Every constant is one of the committed paths, the root or the build folder, which
    # holds only regenerated files: git must ignore it.
    constants = {n for n in paths.__all__ if n.isupper()}
    assert constants == set(COMMITTED) | {"ROOT", "BUILD"}
    ignored = (paths.ROOT / ".gitignore").read_text(encoding="utf-8").split()
    assert paths.BUILD.relative_to(paths.ROOT).as_posix() + "/" in ignored


def test_every_figure_the_readme_shows_is_in_the_figures_folder():
    text = paths.README.read_text(encoding="utf-8")
    shown = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    figures = [Path(s) for s in shown if s.startswith("figures/")]
    assert figures, "the README shows no figure"
    missing = [str(f) for f in figures if not (paths.FIGURES / f.name).is_file()]
    assert not missing, f"the README shows figures that are not in {paths.FIGURES}: {missing}"


def test_repo_relative_strips_the_root_and_keeps_outside_paths_absolute(tmp_path):
    assert paths.repo_relative(paths.REFERENCE_SCENARIO) == "data/scenarios/reference.toml"
    outside = tmp_path / "x.json"
    assert paths.repo_relative(outside) == str(outside.resolve())


# -- GA result files -------------------------------------------------------------------


def test_ga_result_spells_the_committed_file_names():
    # The committed files of notebook 03 are the truth of the format.
    r = paths.RESULTS
    assert paths.ga_result("reference", "equal", 0) == r / "ga_reference_seed0.json"
    assert paths.ga_result("reference", "free", 4) == r / "ga_reference_free_seed4.json"
    assert paths.ga_result("reference", "equal", paths.GAFile.BEST) == r / "ga_reference_best.json"
    assert paths.ga_result("reference", "relative", "summary") == \
        r / "ga_reference_relative_summary.json"
    for variant in ("equal", "free", "relative"):
        for which in (0, 4, paths.GAFile.BEST, paths.GAFile.SUMMARY):
            assert paths.ga_result("reference", variant, which).is_file(), (variant, which)


def test_ga_result_names_the_clis_tables_and_takes_a_folder(tmp_path):
    names = {k: paths.ga_result("blades_3", "free", k, tmp_path) for k in paths.GAFile}
    assert {k.value: p.name for k, p in names.items()} == {
        "best": "ga_blades_3_free_best.json", "summary": "ga_blades_3_free_summary.json",
        "runs": "ga_blades_3_free_runs.csv", "table1": "ga_blades_3_free_table1.csv",
        "comparison": "ga_blades_3_free_comparison.json"}
    assert all(p.parent == tmp_path for p in names.values())
    assert paths.ga_result("x", "equal", np.int64(7), tmp_path) == tmp_path / "ga_x_seed7.json"


@pytest.mark.parametrize(("args", "words"), [
    (("reference", "equal", "bets"), "which: expected a seed .* 'summary'.* got 'bets'"),
    (("reference", "equal", -1), "which: expected a seed >= 0 .* got -1"),
    (("reference", "equal", True), "which: expected a seed .* got True"),
    (("reference", "equal", 1.0), "which: expected a seed .* got 1.0"),
    (("reference", "Free", 0), "variant: expected lowercase words .* got 'Free'"),
    (("reference", "", 0), "variant: expected lowercase words .* got ''"),
    (("reference", "_free", 0), "variant: expected lowercase words .* got '_free'"),
    (("a/b", "equal", 0), "reading: expected a scenario name, .* got 'a/b'"),
    (("", "equal", 0), "reading: expected a scenario name, .* got ''"),
])
def test_ga_result_refuses_a_bad_name_naming_the_field_and_the_value(args, words):
    with pytest.raises(ValueError, match=words):
        paths.ga_result(*args)


def test_ga_seed_results_lists_one_variants_seeds_in_seed_order(tmp_path):
    for seed in (10, 2, 0):
        paths.ga_result("reference", "equal", seed, tmp_path).write_text("{}")
    for other in ("ga_reference_free_seed1.json", "ga_reference_best.json",
                  "ga_reference_seedx.json", "ga_reference_relative_seed3.json"):
        (tmp_path / other).write_text("{}")
    assert [p.name for p in paths.ga_seed_results("reference", "equal", tmp_path)] == [
        "ga_reference_seed0.json", "ga_reference_seed2.json", "ga_reference_seed10.json"]
    assert [p.name for p in paths.ga_seed_results("reference", "free", tmp_path)] == [
        "ga_reference_free_seed1.json"]
    assert paths.ga_seed_results("blades_3", "equal", tmp_path) == []
