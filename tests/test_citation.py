"""LICENSE and CITATION.cff agree with pyproject.toml and name the replicated paper."""

from __future__ import annotations

import tomllib
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
PAPER = ("Conceptual modeling and analysis of a nonlinear dynamic vibration absorber for "
         "helicopter applications")


def _project() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]


def test_license_file_is_the_mit_license_that_pyproject_declares():
    text = (ROOT / "LICENSE").read_text(encoding="utf-8")
    assert _project()["license"] == {"text": "MIT"}
    assert text.startswith("MIT License\n")
    assert "Copyright (c) 2026 The NDVA study contributors" in text
    assert "Permission is hereby granted, free of charge" in text


def test_citation_cff_has_the_required_fields_and_matches_the_project():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    assert cff["cff-version"] == "1.2.0"
    for key in ("message", "title", "authors"):
        assert cff.get(key), key
    assert cff["version"] == _project()["version"]
    assert cff["license"] == _project()["license"]["text"]
    assert all(set(a) & {"name", "family-names"} for a in cff["authors"])


def test_citation_cff_names_the_replicated_paper_without_inventing_authors():
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text(encoding="utf-8"))
    refs = [r for r in cff["references"] if r["title"] == PAPER]
    assert len(refs) == 1
    ref = refs[0]
    assert ref["type"] == "article"
    # The copy of the paper we have names no authors: no person may appear as one.
    assert all("family-names" not in a and "given-names" not in a for a in ref["authors"])
    assert "names no authors" in ref["notes"]
