"""Result files: written whole or not at all, plain JSON."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ndva_study.io import package_versions, read_json, to_jsonable, write_json_atomic


def test_round_trip_with_numpy_values_and_non_finite_as_null(tmp_path):
    obj = {"a": np.arange(3), "b": np.float64(1.5), "c": math.nan, "d": [np.int64(2), math.inf]}
    p = write_json_atomic(tmp_path / "sub" / "r.json", obj)
    assert read_json(p) == {"a": [0, 1, 2], "b": 1.5, "c": None, "d": [2, None]}
    assert to_jsonable(np.array([[1.0, 2.0]])) == [[1.0, 2.0]]


def test_a_failed_write_leaves_the_old_file_and_no_temporary(tmp_path):
    p = tmp_path / "r.json"
    write_json_atomic(p, {"ok": 1})

    class Unserialisable:
        pass

    with pytest.raises(TypeError):
        write_json_atomic(p, {"bad": Unserialisable()})
    assert json.loads(p.read_text()) == {"ok": 1}
    assert [q.name for q in tmp_path.iterdir()] == ["r.json"]


def test_package_versions_names_the_stack():
    v = package_versions()
    assert {"python", "numpy", "scipy", "numba", "pymoo", "ndva_study"} <= set(v)
    assert v["numpy"] == np.__version__
