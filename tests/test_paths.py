"""The repository layout that :mod:`ndva_study.paths` names."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from ndva_study import paths

COMMITTED = ["DATA", "SCENARIOS", "REFERENCE_SCENARIO", "READINGS", "BOUNDS", "PAPER",
             "CLAIMS", "REJECTED_DESIGNS", "SWEEPS", "RESULTS", "READINGS_RESULTS",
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
