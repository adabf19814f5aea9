"""The notebook runner of ``make figures``: parameters, in-place output, no timestamps."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import nbformat
import pytest

from ndva_study.pipeline.notebooks import (
    execute_notebook,
    local_kernel_config,
    main,
    next_ready,
    notebook_after,
    strip_volatile_metadata,
)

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


def test_strip_volatile_metadata_removes_widget_state():
    nb = nbformat.v4.new_notebook()
    nb.metadata["widgets"] = {"application/vnd.jupyter.widget-state+json": {"state": {}}}
    nb.metadata["kernelspec"] = {"name": "python3"}
    strip_volatile_metadata(nb)
    assert dict(nb.metadata) == {"kernelspec": {"name": "python3"}}


def test_kernels_run_over_ipc_without_the_tcp_warning(tmp_path, capfd):
    nb_path = tmp_path / "square.ipynb"
    shutil.copy(DATA / "sweep_square.ipynb", nb_path)
    execute_notebook(nb_path, {"x": 2.0, "results_path": str(tmp_path / "out.json")})
    err = capfd.readouterr().err
    assert "without encryption" not in err, err
    assert json.loads((tmp_path / "out.json").read_text())["square_dva"] == pytest.approx(4.0)


def test_local_kernel_config_gives_absolute_unique_ipc_sockets(tmp_path, monkeypatch):
    from jupyter_client.manager import KernelManager

    a, b = local_kernel_config(), local_kernel_config()
    assert a.KernelManager.transport == "ipc"
    assert Path(a.KernelManager.ip).is_absolute()
    assert a.KernelManager.ip != b.KernelManager.ip
    # The client and the kernel in different working folders still meet on the sockets.
    (tmp_path / "kernel_cwd").mkdir()
    monkeypatch.chdir(tmp_path)
    km = KernelManager(kernel_name="python3", config=a)
    km.start_kernel(cwd=str(tmp_path / "kernel_cwd"))
    try:
        kc = km.client()
        kc.start_channels()
        try:
            kc.wait_for_ready(timeout=60)
            assert km.transport == "ipc"
            assert Path(f"{a.KernelManager.ip}-{km.shell_port}").is_socket()
        finally:
            kc.stop_channels()
    finally:
        km.shutdown_kernel(now=True)
    assert not list(tmp_path.rglob("*ipc*"))
    assert not Path(f"{a.KernelManager.ip}-{km.shell_port}").exists()


def test_local_kernel_config_refuses_a_runtime_folder_too_long_for_sockets(monkeypatch):
    monkeypatch.setenv("JUPYTER_RUNTIME_DIR", "/tmp/" + "r" * 120)
    with pytest.raises(ValueError, match=r"JUPYTER_RUNTIME_DIR: '/tmp/r+' is too long"):
        local_kernel_config()


def test_next_ready_waits_for_the_notebooks_of_the_run_only():
    a, b, c, d = (Path(f"/n/{k}.ipynb") for k in "abcd")
    after = {a: (), b: (a,), c: (d,)}   # d is not in the run: c does not wait for it
    assert next_ready([a, b, c], set(), after) == a
    assert next_ready([b, c], set(), after) == c          # b waits for a (running)
    assert next_ready([b], {c}, after) is None
    assert next_ready([b], {a, c}, after) == b
    assert next_ready([], {a, b, c}, after) is None


def test_every_notebook_waits_only_for_notebooks_that_exist():
    folder = Path(__file__).parents[1] / "notebooks"
    for nb in folder.glob("*.ipynb"):
        for dep in notebook_after(nb):
            assert dep.is_file(), (nb.name, dep)
            assert dep != nb.resolve()
    assert notebook_after(folder / "06_beyond.ipynb") == ((folder / "03_ga_optimisation.ipynb")
                                                          .resolve(),)


def test_notebook_after_refuses_what_is_not_a_list_of_notebooks(tmp_path):
    nb = nbformat.v4.new_notebook()
    nb.metadata["ndva_study"] = {"after": "03_ga_optimisation.ipynb"}
    path = tmp_path / "x.ipynb"
    nbformat.write(nb, path)
    with pytest.raises(ValueError, match=r"x.ipynb: metadata ndva_study.after = "
                                         r"'03_ga_optimisation.ipynb'; expected a list"):
        notebook_after(path)


def _copy_square(tmp_path: Path, name: str, after: list[str]) -> Path:
    nb = nbformat.read(DATA / "sweep_square.ipynb", as_version=4)
    if after:
        nb.metadata["ndva_study"] = {"after": after}
    path = tmp_path / name
    nbformat.write(nb, path)
    return path


def test_jobs_run_at_once_except_where_a_notebook_waits(tmp_path, capsys):
    a = _copy_square(tmp_path, "a.ipynb", [])
    b = _copy_square(tmp_path, "b.ipynb", ["a.ipynb"])
    c = _copy_square(tmp_path, "c.ipynb", [])
    assert main([str(a), str(b), str(c), "--jobs", "2"]) == 0
    lines = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("[")]
    event = [(ln.split()[1], "done" if "done" in ln else "start") for ln in lines]
    assert event.index((str(b), "start")) > event.index((str(a), "done"))
    # c does not wait: it starts beside a, before either is done.
    assert event.index((str(c), "start")) < event.index((str(a), "done"))
    for nb in (a, b, c):
        assert any(cell.get("outputs") for cell in nbformat.read(nb, as_version=4).cells)


def test_jobs_must_be_positive(capsys):
    with pytest.raises(SystemExit):
        main(["x.ipynb", "--jobs", "0"])
    assert "--jobs: expected a positive whole number, got 0" in capsys.readouterr().err
