"""Sweeps: specification checks before anything runs, local and Dask runs, failures, resume.

The runs execute the tiny notebooks in ``tests/data/`` (``sweep_square.ipynb``: squares
and cubes, raises on demand; ``sweep_slow.ipynb``: sleeps, counts its runs), so what each
point must write is known in closed form. Kernel starts cost seconds: 3 points a run.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from ndva_study.errors import SweepError
from ndva_study.pipeline.sweep import main, run_sweep
from ndva_study.pipeline.sweep_spec import load_sweep

DATA = Path(__file__).resolve().parent / "data"
ROOT = Path(__file__).resolve().parent.parent
SQUARE = DATA / "sweep_square.ipynb"
SLOW = DATA / "sweep_slow.ipynb"


def write_spec(folder: Path, text: str, name: str = "test") -> Path:
    path = folder / f"{name}.toml"
    path.write_text(text, encoding="utf-8")
    return path


def square_spec(folder: Path, vary: str, fixed: str = "", extra: str = "") -> Path:
    return write_spec(folder, f'notebook = "{SQUARE}"\n{extra}\n[fixed]\n{fixed}\n'
                              f"[vary]\n{vary}\n")


# --------------------------------------------------------------------------- validation

BAD_SPECS = {
    "unknown parameter": ("x = [1.0]", "colour = 'red'", "", ["fixed.colour", "'colour'",
                                                               "parameter of the notebook"]),
    "unknown varied parameter": ("y = [1.0, 2.0]", "", "", ["vary.y", "'y'", "'x'"]),
    "empty list": ("x = []", "", "", ["vary.x", "[]", "non-empty list"]),
    "string for a float": ('x = [1.0, "fast"]', "", "", ["vary.x[1]", "'fast'", "float"]),
    "non-finite value": ("x = [1.0, nan]", "", "", ["vary.x[1]", "nan", "finite"]),
    "infinite fixed value": ("x = [1.0]", "fail_at = inf", "", ["fixed.fail_at", "inf",
                                                                 "finite"]),
    "float for an int": ("n = [1, 2.5]", "", "", ["vary.n[1]", "2.5", "int"]),
    "bad list element": ('seeds = [[0, "one"]]', "", "", ["vary.seeds[0][1]", "'one'",
                                                          "int"]),
    "zipped lengths differ": ("x = [1.0, 2.0]\nn = [1, 2, 3]", "", "", ["vary", "'x': 2",
                                                                         "'n': 3", "zip"]),
    "results_path is the sweep's": ("x = [1.0]", "results_path = 'a.json'", "",
                                    ["fixed.results_path", "sweep sets it"]),
    "log range through zero": ('x = { start = 0.0, stop = 4.0, num = 3, spacing = "log" }',
                               "", "", ["vary.x", "start > 0"]),
    "range without num": ("x = { start = 1.0, stop = 4.0 }", "", "", ["vary.x", "'num'"]),
    "bad mode": ("x = [1.0]", "", 'mode = "zipped"', ["mode", "'zipped'", "grid"]),
    "unknown top-level key": ("x = [1.0]", "", 'notbook = "a.ipynb"', ["notbook"]),
}


@pytest.mark.parametrize("case", sorted(BAD_SPECS))
def test_bad_spec_is_refused_before_any_point_runs(tmp_path, case):
    vary, fixed, extra, fragments = BAD_SPECS[case]
    spec = square_spec(tmp_path, vary, fixed, extra)
    with pytest.raises(SweepError) as info:
        load_sweep(spec)
    message = str(info.value)
    assert str(spec) in message
    for fragment in fragments:
        assert fragment in message, (fragment, message)
    out = tmp_path / "out"
    assert main([str(spec), "--out", str(out), "--no-progress"]) == 2
    assert not out.exists()


def test_unknown_notebook_is_named(tmp_path):
    spec = write_spec(tmp_path, 'notebook = "notebooks/no_such.ipynb"\n[vary]\nx = [1.0]\n')
    with pytest.raises(SweepError, match=r"notebook = 'notebooks/no_such.ipynb'.*existing"):
        load_sweep(spec)


def test_notebook_without_results_path_is_refused(tmp_path):
    nb = json.loads(SQUARE.read_text())
    params = next(c for c in nb["cells"] if "parameters" in c["metadata"].get("tags", []))
    params["source"] = [line for line in params["source"] if "results_path" not in line]
    (tmp_path / "no_results.ipynb").write_text(json.dumps(nb))
    spec = write_spec(tmp_path, f'notebook = "{tmp_path / "no_results.ipynb"}"\n'
                                "[vary]\nx = [1.0]\n")
    with pytest.raises(SweepError, match="results_path"):
        load_sweep(spec)


def test_ranges_grid_and_placeholders(tmp_path):
    spec = load_sweep(square_spec(
        tmp_path, 'x = { start = 0.25, stop = 4.0, num = 5, spacing = "log" }\nn = [1, 2]',
        fixed='label = "{point_dir}/a"', extra='mode = "grid"'))
    assert spec.vary["x"] == (0.25, 0.5, 1.0, 2.0, 4.0)
    assert spec.n_points == 10
    # The first key varies slowest.
    assert [(p["x"], p["n"]) for p in spec.points[:3]] == [(0.25, 1), (0.25, 2), (0.5, 1)]
    assert spec.logx
    params = spec.parameters(3, tmp_path / "out")
    assert params["label"] == str((tmp_path / "out" / "point_003").resolve()) + "/a"
    assert params["results_path"] == str((tmp_path / "out" / "point_003.json").resolve())

    linear = load_sweep(square_spec(tmp_path, "x = { start = 0.9, stop = 1.1, num = 21 }"))
    assert linear.vary["x"][:3] == (0.9, 0.91, 0.92)
    assert linear.vary["x"][10] == 1.0
    assert linear.vary["x"][-1] == 1.1
    # An int given where the notebook's default is a float becomes a float.
    assert load_sweep(square_spec(tmp_path, "x = [1, 2]")).vary["x"] == (1.0, 2.0)


SHIPPED = {
    "rotor_speed": ("04_figures", "rotor_speed_factor", 21, 0.9, 1.1),
    "force_scale": ("04_figures", "force_scale", None, 0.25, 4.0),
    "mass_ratio": ("03_ga_optimisation", "mass_ratio", None, 0.02, 0.10),
    "seed": ("03_ga_optimisation", "seeds", 10, [0], [9]),
}


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_spec_fits_its_notebook(name):
    notebook, key, num, first, last = SHIPPED[name]
    if not (ROOT / "notebooks" / f"{notebook}.ipynb").is_file():
        pytest.skip(f"notebooks/{notebook}.ipynb not written yet")
    spec = load_sweep(ROOT / "data" / "sweeps" / f"{name}.toml")
    assert spec.notebook.name == f"{notebook}.ipynb"
    values = spec.vary[key]
    assert values[0] == first
    assert values[-1] == last
    if num is not None:
        assert len(values) == num
    if name == "force_scale":
        ratios = [b / a for a, b in itertools.pairwise(values)]
        assert max(ratios) == pytest.approx(min(ratios), rel=1e-9)   # log-spaced
    if name == "rotor_speed":
        assert 1.0 in values


# --------------------------------------------------------------------------- runs

POINTS = [(1.0, [0]), (2.0, [1, 2]), (3.0, [3])]


def _square_sweep_spec(folder: Path) -> Path:
    xs = ", ".join(str(x) for x, _ in POINTS)
    seeds = ", ".join(str(s) for _, s in POINTS)
    return square_spec(folder, f"x = [{xs}]\nseeds = [{seeds}]",
                       fixed='label = "{point_dir}"\nfail_at = 2.0', extra='[plot]\nx = "x"')


@pytest.fixture(scope="module")
def local_run(tmp_path_factory):
    """A 3-point sweep on 2 local processes whose middle point raises."""
    folder = tmp_path_factory.mktemp("local")
    spec = _square_sweep_spec(folder)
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


def test_dask_local_cluster_gives_the_same_summary(local_run, tmp_path, monkeypatch):
    from dask.distributed import LocalCluster

    spec, out, _ = local_run
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=False, protocol="tcp",
                      host="127.0.0.1", scheduler_port=0, dashboard_address=None) as cluster:
        # The environment variable alone sends the sweep to the cluster.
        monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", cluster.scheduler_address)
        df = run_sweep(spec, out_dir=tmp_path / "dask", progress=False)
        assert df.attrs["scheduler"] == cluster.scheduler_address
    local = pd.read_csv(out / "summary.csv")
    distributed = pd.read_csv(tmp_path / "dask" / "summary.csv")
    assert list(distributed["label"].dropna()) == [
        str(tmp_path / "dask" / "point_000"), str(tmp_path / "dask" / "point_002")]
    same = [c for c in local.columns if c not in ("duration_s", "label")]
    pd.testing.assert_frame_equal(local[same], distributed[same])
    assert (tmp_path / "dask" / "point_002.ipynb").is_file()


def test_interrupted_sweep_resumes_without_redoing_finished_points(tmp_path):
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


def test_unreachable_scheduler_is_reported_and_nothing_runs(tmp_path, capsys):
    import dask

    spec = _square_sweep_spec(tmp_path)
    with dask.config.set({"distributed.comm.timeouts.connect": "1s"}):
        status = main([str(spec), "--out", str(tmp_path / "out"), "--no-progress",
                       "--scheduler", "tcp://127.0.0.1:9"])
    assert status == 2
    assert "tcp://127.0.0.1:9" in capsys.readouterr().err
    assert not list((tmp_path / "out").glob("point_*"))


def test_annotated_parameters_are_known_and_typed(tmp_path):
    nb = json.loads(SQUARE.read_text())
    params = next(c for c in nb["cells"] if "parameters" in c["metadata"].get("tags", []))
    # papermill's inspection does not parse a "float | None" annotation; the name is
    # still a parameter.
    params["source"] = ["mass_ratio: float | None = None\n", "pop_size: int = 40\n",
                        "seeds: list[int] = []\n", 'results_path: str = ""\n']
    notebook = tmp_path / "annotated.ipynb"
    notebook.write_text(json.dumps(nb))
    head = f'notebook = "{notebook}"\n[vary]\n'
    spec = load_sweep(write_spec(tmp_path, head + "mass_ratio = [0.02, 0.1]\n"
                                                  "seeds = [[0], [1]]\n"))
    assert spec.vary["mass_ratio"] == (0.02, 0.1)
    with pytest.raises(SweepError, match=r"vary\.pop_size\[0\] = 40\.5: expected int"):
        load_sweep(write_spec(tmp_path, head + "pop_size = [40.5]\n"))
    with pytest.raises(SweepError, match=r"vary\.seeds\[0\]\[0\] = 0\.5: expected int"):
        load_sweep(write_spec(tmp_path, head + "seeds = [[0.5]]\n"))
