"""The notebook runner of ``make figures``: parameters, in-place output, no timestamps."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import nbformat
import pytest

from ndva_study.pipeline.notebooks import execute_notebook, main, strip_volatile_metadata

DATA = Path(__file__).parent / "data"


def test_strip_volatile_metadata_removes_timestamps_only():
    nb = nbformat.v4.new_notebook()
    nb.metadata["papermill"] = {"start_time": "x"}
    cell = nbformat.v4.new_code_cell("1")
    cell.metadata.update({"execution": {"iopub.status.busy": "t"}, "papermill": {"duration": 1},
                          "tags": ["parameters"]})
    nb.cells = [cell]
    strip_volatile_metadata(nb)
    assert "papermill" not in nb.metadata
    assert cell.metadata == {"tags": ["parameters"]}


def test_execute_in_place_with_parameters(tmp_path):
    nb_path = tmp_path / "square.ipynb"
    shutil.copy(DATA / "sweep_square.ipynb", nb_path)
    out = tmp_path / "out.json"
    execute_notebook(nb_path, {"x": 3.0, "results_path": str(out)})
    nb = nbformat.read(nb_path, as_version=4)
    assert "papermill" not in nb.metadata
    assert all("execution" not in c.metadata for c in nb.cells)
    assert any(c.get("outputs") for c in nb.cells if c.cell_type == "code")
    assert json.loads(out.read_text())["square_dva"] == pytest.approx(9.0)
    assert not list(tmp_path.glob(".*.running.ipynb"))


def test_a_failing_notebook_is_reported_and_left_untouched(tmp_path, capsys):
    nb_path = tmp_path / "fail.ipynb"
    shutil.copy(DATA / "sweep_square.ipynb", nb_path)
    before = nb_path.read_bytes()
    assert main([str(nb_path), "-p", "x", "2.0", "-p", "fail_at", "2.0"]) == 1
    assert nb_path.read_bytes() == before
    assert "failed in cell" in capsys.readouterr().err


def test_unknown_parameters_are_refused_before_running(tmp_path, capsys):
    nb_path = tmp_path / "square.ipynb"
    shutil.copy(DATA / "sweep_square.ipynb", nb_path)
    before = nb_path.read_bytes()
    with pytest.raises(ValueError, match=r"square.ipynb: unknown parameter rotor_speed=1.1; "
                                         r"expected one of \[.*'x'"):
        execute_notebook(nb_path, {"rotor_speed": 1.1})
    assert main([str(nb_path), "-p", "rotor_speed", "1.1"]) == 2
    assert "unknown parameter rotor_speed=1.1" in capsys.readouterr().err
    assert nb_path.read_bytes() == before
