"""Shared fixtures: the reference scenario, its variants and random candidate NDVAs."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest

from ndva_study import Scenario, load_scenario, reference_scenario_path
from ndva_study.simulate import random_candidates


@pytest.fixture(scope="session")
def reference() -> Scenario:
    """The reference scenario, ``data/scenarios/reference.toml``."""
    return load_scenario(reference_scenario_path())


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v)
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, int):
        return str(v)
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"cannot write {v!r} as TOML")


def dump_toml(doc: dict[str, Any]) -> str:
    """TOML text of a scenario document (tables of scalars and lists only).

    Entries that are not tables are written as top-level keys, before the tables.
    """
    out = [f"{k} = {_toml_value(v)}" for k, v in doc.items() if not isinstance(v, dict)]
    for table, rec in doc.items():
        if not isinstance(rec, dict):
            continue
        out.append(f"[{table}]")
        out.extend(f"{k} = {_toml_value(v)}" for k, v in rec.items())
        out.append("")
    return "\n".join(out)


@pytest.fixture
def write_scenario(tmp_path: Path):
    """Write a scenario document (a dict as parsed by tomllib) to a TOML file in tmp_path."""
    counter = iter(range(10**6))

    def write(doc: dict[str, dict[str, Any]] | str) -> Path:
        path = tmp_path / f"scenario_{next(counter)}.toml"
        path.write_text(doc if isinstance(doc, str) else dump_toml(doc), encoding="utf-8")
        return path

    return write


@pytest.fixture(name="random_candidates")
def _random_candidates_fixture():
    """:func:`random_candidates` as a fixture."""
    return random_candidates
