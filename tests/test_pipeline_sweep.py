"""Sweeps: specification checks before anything runs, local and Dask runs, failures, resume.

The runs execute the tiny notebooks in ``tests/data/`` (``sweep_square.ipynb``: squares
and cubes, raises on demand; ``sweep_slow.ipynb``: sleeps, counts its runs), or their
function counterparts in ``tests/sweep_tasks.py``, so what each point must write is known
in closed form. Kernel starts cost seconds: 3 points a run.
"""

from __future__ import annotations

import json
import math
import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from ndva_study import paths
from ndva_study.pipeline.sweep import DURATION_KEY, PARAMETERS_KEY, main, run_sweep

DATA = paths.ROOT / "tests" / "data"
SLOW = DATA / "sweep_slow.ipynb"
# Where tests/sweep_tasks.py is importable from, for processes that pytest did not start.
TASKS_PATH = str(paths.ROOT / "tests")

POINTS = [(1.0, [0]), (2.0, [1, 2]), (3.0, [3])]


def _square_sweep_spec(square_spec, folder: Path) -> Path:
    xs = ", ".join(str(x) for x, _ in POINTS)
    seeds = ", ".join(str(s) for _, s in POINTS)
    return square_spec(folder, f"x = [{xs}]\nseeds = [{seeds}]",
                       fixed='label = "{point_dir}"\nfail_at = 2.0', extra='[plot]\nx = "x"')


@pytest.fixture(scope="module")
def local_run(tmp_path_factory, square_spec):
    """A 3-point sweep on 2 local processes whose middle point raises."""
    folder = tmp_path_factory.mktemp("local")
    spec = _square_sweep_spec(square_spec, folder)
    out = folder / "out"
    status = main([str(spec), "--out", str(out), "--workers", "2", "--no-progress"])
    return spec, out, status


def test_local_sweep_writes_points_summary_and_plot(local_run):
    _, out, _ = local_run
    for label in ("point_000", "point_002"):
        assert (out / f"{label}.ipynb").is_file()
        assert (out / f"{label}.json").is_file()
    executed = json.loads((out / "point_002.ipynb").read_text())
    assert executed["metadata"]["papermill"]["parameters"]["x"] == 3.0
    assert not list(out.glob(".*"))   # no temporary file left
    df = pd.read_csv(out / "summary.csv")
    assert list(df["point"]) == [0, 1, 2]
    assert list(df["x"]) == [x for x, _ in POINTS]
    assert list(df["seeds"]) == [json.dumps(s) for _, s in POINTS]
    ok = df[df["status"] == "ok"]
    assert list(ok["square_dva"]) == [x**2 for x in (1.0, 3.0)]
    assert list(ok["square_ndva"]) == [x**3 for x in (1.0, 3.0)]
    assert list(ok["n_times_x"]) == [2 * x for x in (1.0, 3.0)]
    assert list(ok["n_seeds"]) == [1, 1]
    # {point_dir}: the point's own folder, made for it.
    assert list(ok["label"]) == [str(out / "point_000"), str(out / "point_002")]
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == [
        "point_000", "point_001", "point_002"]
    assert set(ok["cwd"]) == {str(DATA)}   # each kernel ran in the notebook's folder
    png = (out / "summary.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(png) > 10_000


def test_failing_point_is_recorded_and_the_rest_complete(local_run):
    _, out, status = local_run
    assert status == 1
    df = pd.read_csv(out / "summary.csv", keep_default_na=False)
    assert list(df["status"]) == ["ok", "failed", "ok"]
    assert "RuntimeError: failing on purpose at x = 2.0" in df.loc[1, "error"]
    assert df.loc[0, "error"] == df.loc[2, "error"] == ""
    assert (out / "point_001.failed.ipynb").is_file()
    assert not (out / "point_001.ipynb").exists()
    assert not (out / "point_001.json").exists()


def test_rerun_retries_only_the_failed_point(local_run):
    spec, out, _ = local_run
    before = {p.name: p.stat().st_mtime_ns for p in out.glob("point_00[02].*")}
    df = run_sweep(spec, out_dir=out, n_workers=1, progress=False)
    assert df.attrs["n_run"] == 1
    assert df.attrs["n_reused"] == 2
    assert list(df["status"]) == ["ok", "failed", "ok"]
    assert {p.name: p.stat().st_mtime_ns for p in out.glob("point_00[02].*")} == before


def _square_function_spec(write_spec, folder: Path) -> Path:
    xs = ", ".join(str(x) for x, _ in POINTS)
    return write_spec(folder, 'function = "sweep_tasks:square"\n[fixed]\n'
                              'label = "{point_dir}"\nfail_at = 2.0\n[vary]\n'
                              f"x = [{xs}]\nn = [1, 2, 3]\n")


@pytest.fixture(scope="module")
def function_run(tmp_path_factory, write_spec):
    """The 3-point sweep of ``local_run`` as a function, whose middle point raises."""
    folder = tmp_path_factory.mktemp("function")
    spec = _square_function_spec(write_spec, folder)
    out = folder / "out"
    status = main([str(spec), "--out", str(out), "--workers", "2", "--no-progress"])
    return spec, out, status


def test_a_sweep_of_a_function_writes_its_points_summary_and_plot(function_run):
    _, out, status = function_run
    assert status == 1
    # No notebook: a point is its JSON, with the parameters and the call's duration.
    assert sorted(p.name for p in out.iterdir() if p.is_file()) == [
        "point_000.json", "point_001.failed.txt", "point_002.json", "summary.csv",
        "summary.png"]
    done = json.loads((out / "point_002.json").read_text())
    assert done[PARAMETERS_KEY] == {"x": 3.0, "n": 3, "fail_at": 2.0,
                                    "label": str(out / "point_002")}
    assert done[DURATION_KEY] >= 0.0
    assert "RuntimeError: failing on purpose at x = 2.0" in (
        out / "point_001.failed.txt").read_text()
    df = pd.read_csv(out / "summary.csv")
    assert list(df.columns[:6]) == ["point", "x", "n", "status", "error", "duration_s"]
    assert list(df["status"]) == ["ok", "failed", "ok"]
    assert "RuntimeError: failing on purpose at x = 2.0" in df.loc[1, "error"]
    assert df["error"].isna().tolist() == [True, False, True]
    ok = df[df["status"] == "ok"]
    assert list(ok["square_dva"]) == [1.0, 9.0]
    assert list(ok["square_ndva"]) == [1.0, 27.0]
    assert list(ok["n_times_x"]) == [1.0, 9.0]
    assert all(d >= 0.0 for d in ok["duration_s"])
    assert DURATION_KEY not in df.columns
    # The workers ran with one numba thread and passive OpenMP waits.
    for label in ("point_000", "point_002"):
        env = json.loads((out / f"{label}.json").read_text())
        assert env["numba_threads"] == os.environ.get("NUMBA_NUM_THREADS", "1")
        assert env["omp_wait"] == os.environ.get("OMP_WAIT_POLICY", "PASSIVE")
    assert list(ok["label"]) == [str(out / "point_000"), str(out / "point_002")]
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == [
        "point_000", "point_001", "point_002"]
    assert (out / "summary.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_rerun_of_a_function_sweep_retries_only_the_failed_and_damaged_points(write_spec,
                                                                                tmp_path):
    spec = write_spec(tmp_path, 'function = "sweep_tasks:square"\n[fixed]\nfail_at = 2.0\n'
                                "[vary]\nx = [1.0, 2.0, 3.0]\n")
    out = tmp_path / "out"
    first = run_sweep(spec, out_dir=out, n_workers=1, progress=False)
    assert first.attrs["n_run"] == 3
    kept = (out / "point_002.json").stat().st_mtime_ns
    (out / "point_000.json").write_text('{"square_dva": 1.0}')   # parameters not recorded
    df = run_sweep(spec, out_dir=out, n_workers=1, progress=False)
    assert (df.attrs["n_run"], df.attrs["n_reused"]) == (2, 1)
    assert list(df["status"]) == ["ok", "failed", "ok"]
    assert list(df["square_dva"].iloc[[0, 2]]) == [1.0, 9.0]
    assert (out / "point_002.json").stat().st_mtime_ns == kept


@pytest.mark.parametrize(("function", "error"), [
    ("writes_nothing", "the function did not write results_path"),
    ("claims_the_sweeps_key", "wrote the key 'sweep_parameters'"),
])
def test_a_function_without_proper_results_fails_its_point(write_spec, tmp_path, function,
                                                           error):
    spec = write_spec(tmp_path, f'function = "sweep_tasks:{function}"\n[vary]\nx = [1.0]\n')
    df = run_sweep(spec, out_dir=tmp_path / "out", n_workers=1, progress=False)
    assert list(df["status"]) == ["failed"]
    assert error in df.loc[0, "error"]
    assert not (tmp_path / "out" / "point_000.json").exists()
    assert error in (tmp_path / "out" / "point_000.failed.txt").read_text()


@pytest.fixture(scope="module")
def two_point_run(tmp_path_factory, square_spec):
    """A 2-point sweep of squares, run once for the module (kernel starts cost seconds)."""
    folder = tmp_path_factory.mktemp("two_points")
    spec = square_spec(folder, "x = [1.0, 2.0]")
    df = run_sweep(spec, out_dir=folder / "out", n_workers=2, progress=False)
    assert df.attrs["n_run"] == 2 and list(df["status"]) == ["ok", "ok"]
    return folder


def _two_point_sweep(two_point_run: Path, folder: Path) -> tuple[Path, Path]:
    """A copy of the finished 2-point sweep in ``folder``: its specification and output."""
    shutil.copytree(two_point_run, folder, dirs_exist_ok=True)
    spec, out = folder / "test.toml", folder / "out"
    assert sorted(p.name for p in out.glob("point_*")) == [
        "point_000.ipynb", "point_000.json", "point_001.ipynb", "point_001.json"]
    return spec, out


def test_a_point_whose_json_was_cut_short_is_rerun(two_point_run, tmp_path):
    spec, out = _two_point_sweep(two_point_run, tmp_path)
    # What a full disk or a copy that stopped half-way leaves: half a JSON object, next
    # to an intact notebook.
    whole = (out / "point_000.json").read_text(encoding="utf-8")
    (out / "point_000.json").write_text(whole[: len(whole) // 2], encoding="utf-8")
    kept = (out / "point_001.ipynb").stat().st_mtime_ns
    df = run_sweep(spec, out_dir=out, n_workers=1, progress=False)
    assert (df.attrs["n_run"], df.attrs["n_reused"]) == (1, 1)
    assert list(df["status"]) == ["ok", "ok"]
    assert list(df["square_dva"]) == [1.0, 4.0]   # x², not the NaN of a torn file
    assert json.loads((out / "point_000.json").read_text())["square_ndva"] == 1.0
    assert (out / "point_001.ipynb").stat().st_mtime_ns == kept


def test_a_point_whose_parameters_an_edited_spec_changed_is_rerun(two_point_run, square_spec,
                                                                  tmp_path):
    spec, out = _two_point_sweep(two_point_run, tmp_path)
    kept = (out / "point_000.ipynb").stat().st_mtime_ns
    square_spec(tmp_path, "x = [1.0, 5.0]")          # the second point edited, in place
    df = run_sweep(spec, out_dir=out, n_workers=1, progress=False)
    assert (df.attrs["n_run"], df.attrs["n_reused"]) == (1, 1)
    assert list(df["x"]) == [1.0, 5.0]
    assert list(df["square_dva"]) == [1.0, 25.0]
    assert list(df["square_ndva"]) == [1.0, 125.0]
    assert (out / "point_000.ipynb").stat().st_mtime_ns == kept


def test_a_point_json_holding_another_points_results_is_rerun(two_point_run, tmp_path):
    # Whole, parseable, next to an intact notebook of the right parameters, but written by
    # the other point (a file copied over, an edit undone after a partial rerun).
    spec, out = _two_point_sweep(two_point_run, tmp_path)
    (out / "point_001.json").write_bytes((out / "point_000.json").read_bytes())
    df = run_sweep(spec, out_dir=out, n_workers=1, progress=False)
    assert (df.attrs["n_run"], df.attrs["n_reused"]) == (1, 1)
    assert list(df["square_dva"]) == [1.0, 4.0]


def test_every_output_of_a_sweep_gets_the_mode_of_any_new_file(square_spec, tmp_path):
    # On a cluster's shared filesystem the others must read the results: under umask 027
    # a plain open() makes 0640, mkstemp 0600. The workers inherit the umask at spawn.
    spec = square_spec(tmp_path, "x = [1.0, 2.0]", fixed="fail_at = 2.0")
    old = os.umask(0o027)
    try:
        plain = tmp_path / "plain.txt"
        plain.write_text("x", encoding="utf-8")
        run_sweep(spec, out_dir=tmp_path / "out", n_workers=2, progress=False)
    finally:
        os.umask(old)
    mode = stat.S_IMODE(plain.stat().st_mode)
    assert mode == 0o640
    out = tmp_path / "out"
    written = ["point_000.ipynb", "point_000.json", "point_001.failed.ipynb", "summary.csv",
               "summary.png"]
    assert sorted(p.name for p in out.iterdir()) == sorted(written)
    assert {name: oct(stat.S_IMODE((out / name).stat().st_mode)) for name in written} == {
        name: oct(mode) for name in written}


@pytest.fixture
def loopback_cluster(tmp_path):
    """A Dask cluster started the ordinary way: ``dask scheduler`` and two ``dask worker``
    processes of one thread each, on 127.0.0.1; stopped (and waited for) afterwards."""
    from dask.distributed import Client

    dask = str(Path(sys.executable).with_name("dask"))
    info = tmp_path / "scheduler.json"
    procs = [subprocess.Popen([dask, "scheduler", "--host", "127.0.0.1", "--port", "0",
                               "--no-dashboard", "--scheduler-file", str(info)],
                              stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        for _ in range(600):
            if info.is_file() and info.stat().st_size:
                break
            time.sleep(0.1)
        address = json.loads(info.read_text(encoding="utf-8"))["address"]
        # As the README starts them: one numba thread, passive OpenMP waits; and
        # tests/sweep_tasks.py importable.
        env = {**os.environ, "NUMBA_NUM_THREADS": "1", "OMP_WAIT_POLICY": "PASSIVE",
               "PYTHONPATH": os.pathsep.join(filter(None, [TASKS_PATH,
                                                           os.environ.get("PYTHONPATH")]))}
        procs += [subprocess.Popen([dask, "worker", address, "--nworkers", "1",
                                    "--nthreads", "1", "--no-dashboard", "--host", "127.0.0.1"],
                                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env)
                  for _ in range(2)]
        with Client(address, timeout="30s") as client:
            client.wait_for_workers(2, timeout=120)
        yield address
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in procs:
            try:
                p.wait(timeout=30)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()


def test_a_sweep_on_a_scheduler_and_two_worker_processes_gives_the_same_summary(
        local_run, function_run, loopback_cluster, tmp_path, monkeypatch):
    from dask.distributed import Client

    # A sweep of a function on the same cluster (one cluster for both: each costs seconds).
    fn_spec, fn_out, _ = function_run
    fn = run_sweep(fn_spec, out_dir=tmp_path / "dask_function", scheduler=loopback_cluster,
                   progress=False)
    assert fn.attrs["scheduler"] == loopback_cluster
    here = pd.read_csv(fn_out / "summary.csv")
    there = pd.read_csv(tmp_path / "dask_function" / "summary.csv")
    assert list(there["label"].dropna()) == [str(tmp_path / "dask_function" / "point_000"),
                                             str(tmp_path / "dask_function" / "point_002")]
    same = [c for c in here.columns if c not in ("duration_s", "label")]
    pd.testing.assert_frame_equal(here[same], there[same])
    assert json.loads((tmp_path / "dask_function" / "point_002.json").read_text())[
        "numba_threads"] == "1"

    spec, out, _ = local_run
    # The environment variable alone sends the sweep to the cluster.
    monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", loopback_cluster)
    df = run_sweep(spec, out_dir=tmp_path / "dask", progress=False)
    assert df.attrs["scheduler"] == loopback_cluster
    with Client(loopback_cluster, timeout="30s") as client:
        assert len(client.scheduler_info()["workers"]) == 2
    local = pd.read_csv(out / "summary.csv")
    distributed = pd.read_csv(tmp_path / "dask" / "summary.csv")
    assert list(distributed["label"].dropna()) == [
        str(tmp_path / "dask" / "point_000"), str(tmp_path / "dask" / "point_002")]
    same = [c for c in local.columns if c not in ("duration_s", "label")]
    pd.testing.assert_frame_equal(local[same], distributed[same])
    assert (tmp_path / "dask" / "point_002.ipynb").is_file()


def test_interrupted_sweep_resumes_without_redoing_finished_points(write_spec, tmp_path):
    counter = tmp_path / "counter.txt"
    spec = write_spec(tmp_path, f'notebook = "{SLOW}"\n[fixed]\ndelay = 1.0\n'
                                f'counter_path = "{counter}"\n[vary]\nx = [0.0, 1.0, 2.0]\n')
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "ndva_study.pipeline.sweep", str(spec), "--out", str(out),
           "--workers", "1", "--no-progress"]
    # A session of its own, so that the SIGINT reaches the sweep and its workers as a
    # Ctrl-C in a terminal does, and nothing else.
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 120
        while not (out / "point_000.ipynb").exists() and proc.poll() is None:
            assert time.monotonic() < deadline, "no point completed in 120 s"
            time.sleep(0.1)
        os.killpg(proc.pid, signal.SIGINT)
        status = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert status != 0
    done = sorted(p.stem for p in out.glob("point_*.ipynb"))
    assert "point_000" in done
    assert len(done) < 3, "the sweep finished before the interrupt: nothing was tested"
    # Nothing partial: no temporary file, no results without their notebook.
    assert not list(out.glob(".*"))
    assert sorted(p.stem for p in out.glob("point_*.json")) == done
    mtimes = {label: (out / f"{label}.ipynb").stat().st_mtime_ns for label in done}
    # What a SIGKILL would leave: a temporary notebook and results without a notebook.
    (out / ".point_002.abc123.tmp.ipynb").write_text("{")
    (out / "point_002.json").write_text('{"twice_x": -1.0}')

    assert main([str(spec), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    runs = [float(line) for line in counter.read_text().split()]
    assert sorted(set(runs)) == [0.0, 1.0, 2.0]
    for label in done:
        assert runs.count(float(label[-3:])) == 1, label
        assert (out / f"{label}.ipynb").stat().st_mtime_ns == mtimes[label]
    df = pd.read_csv(out / "summary.csv")
    assert list(df["status"]) == ["ok"] * 3
    assert list(df["twice_x"]) == [0.0, 2.0, 4.0]
    assert not list(out.glob(".*"))
    assert not any(math.isnan(d) for d in df["duration_s"])
    assert not [p for p in out.iterdir() if p.is_dir()]   # no {point_dir} used, none made


def test_an_interrupted_function_sweep_resumes_without_redoing_finished_points(write_spec,
                                                                             tmp_path):
    counter = tmp_path / "counter.txt"
    spec = write_spec(tmp_path, 'function = "sweep_tasks:slow"\n[fixed]\ndelay = 1.0\n'
                                f'counter_path = "{counter}"\n[vary]\nx = [0.0, 1.0, 2.0]\n')
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "ndva_study.pipeline.sweep", str(spec), "--out", str(out),
           "--workers", "1", "--no-progress"]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join(
        filter(None, [TASKS_PATH, os.environ.get("PYTHONPATH")]))}
    proc = subprocess.Popen(cmd, start_new_session=True, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL, env=env)
    try:
        deadline = time.monotonic() + 120
        while not counter.exists() and proc.poll() is None:
            assert time.monotonic() < deadline, "no point completed in 120 s"
            time.sleep(0.05)
        time.sleep(0.3)   # into the next point's sleep
        os.killpg(proc.pid, signal.SIGINT)
        status = proc.wait(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert status != 0
    done = sorted(p.stem for p in out.glob("point_*.json"))
    assert "point_000" in done
    assert len(done) < 3, "the sweep finished before the interrupt: nothing was tested"
    assert not list(out.glob(".*"))
    assert not list(out.glob("*.failed.txt"))   # an interrupt is not a failure
    mtimes = {label: (out / f"{label}.json").stat().st_mtime_ns for label in done}

    assert main([str(spec), "--out", str(out), "--workers", "1", "--no-progress"]) == 0
    runs = [float(line) for line in counter.read_text().split()]
    assert sorted(set(runs)) == [0.0, 1.0, 2.0]
    for label in done:
        assert runs.count(float(label[-3:])) == 1, label
        assert (out / f"{label}.json").stat().st_mtime_ns == mtimes[label]
    df = pd.read_csv(out / "summary.csv")
    assert list(df["status"]) == ["ok"] * 3
    assert list(df["twice_x"]) == [0.0, 2.0, 4.0]
    assert all(d >= 1.0 for d in df["duration_s"])


def test_unreachable_scheduler_is_reported_and_nothing_runs(square_spec, tmp_path, capsys):
    import dask

    spec = _square_sweep_spec(square_spec, tmp_path)
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        status = main([str(spec), "--out", str(tmp_path / "out"), "--no-progress",
                       "--scheduler", "tcp://127.0.0.1:9"])
    assert status == 2
    assert "tcp://127.0.0.1:9" in capsys.readouterr().err
    assert not list((tmp_path / "out").glob("point_*"))
