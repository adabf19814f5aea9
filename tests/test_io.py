"""Result files: written whole or not at all, plain JSON."""

from __future__ import annotations

import json
import math
import os
import stat

import numpy as np
import pytest

from ndva_study.errors import DataError
from ndva_study.io import (
    package_versions,
    read_json,
    temporary_file,
    to_jsonable,
    update_marked_block,
    write_json_atomic,
    write_text_atomic,
)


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


def test_a_marked_block_is_rewritten_and_nothing_around_it(tmp_path):
    path = tmp_path / "README.md"
    path.write_text("top\n<!-- a -->\nold\n<!-- b -->\nbottom <!-- a --> inline\n",
                    encoding="utf-8")
    assert not update_marked_block(path, "<!-- a -->", "<!-- b -->", "new", check=True)
    assert "old" in path.read_text(encoding="utf-8")          # check writes nothing
    assert not update_marked_block(path, "<!-- a -->", "<!-- b -->", lambda: "new\nrows")
    assert path.read_text(encoding="utf-8") == (
        "top\n<!-- a -->\nnew\nrows\n<!-- b -->\nbottom <!-- a --> inline\n")
    assert update_marked_block(path, "<!-- a -->", "<!-- b -->", "new\nrows", check=True)


def test_a_file_without_both_markers_is_a_data_error_and_content_is_not_made(tmp_path):
    path = tmp_path / "README.md"
    path.write_text("top\n<!-- a -->\nno end\n", encoding="utf-8")

    def never() -> str:
        raise AssertionError("content made although the markers are missing")

    with pytest.raises(DataError, match=r"no generated block; expected '<!-- a -->'"):
        update_marked_block(path, "<!-- a -->", "<!-- b -->", never)
    assert path.read_text(encoding="utf-8") == "top\n<!-- a -->\nno end\n"


@pytest.fixture
def umask_027():
    """The process's umask set to 027 (group read, others nothing) for one test."""
    old = os.umask(0o027)
    yield 0o027
    os.umask(old)


def _mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


def test_written_files_get_the_mode_of_any_new_file_not_mkstemps_0600(tmp_path, umask_027):
    # The truth: what a plain open() creates under this umask (0640); mkstemp gives 0600.
    plain = tmp_path / "plain.txt"
    plain.write_text("x", encoding="utf-8")
    assert _mode(plain) == 0o640
    readme = tmp_path / "README.md"
    readme.write_text("<!-- a -->\nold\n<!-- b -->\n", encoding="utf-8")
    os.chmod(readme, 0o600)
    written = [write_text_atomic(tmp_path / "t.txt", "text"),
               write_json_atomic(tmp_path / "sub" / "r.json", {"a": 1})]
    assert not update_marked_block(readme, "<!-- a -->", "<!-- b -->", "new")
    fd, name = temporary_file(tmp_path, prefix=".x.", suffix=".tmp")
    os.close(fd)
    for path in [*written, readme, name]:
        assert _mode(path) == _mode(plain), path
    assert os.path.basename(name).startswith(".x.") and name.endswith(".tmp")
    assert os.umask(0o027) == 0o027   # nothing changed the umask on the way
