"""Running a sweep: one execution per point, locally or on a Dask cluster.

:func:`run_sweep` executes the points in parallel on the local cores (processes) or, given
a scheduler address (``--scheduler`` or ``DASK_SCHEDULER_ADDRESS``), on a Dask distributed
cluster: a notebook through papermill (:func:`run_point`, ``kernel_name="python3"``,
``MPLBACKEND=Agg``), or a function called in the worker process (:func:`run_call`). Each
point passes ``results_path``; the notebook or function writes its scalar results there as
a flat JSON dict (:func:`ndva_study.io.write_json_atomic`). Every point runs with one numba
thread and passive OpenMP waits (``NUMBA_NUM_THREADS=1``, ``OMP_WAIT_POLICY=PASSIVE``
unless set), since a sweep runs a point per core. Outputs, under ``build/sweeps/NAME/``:

* ``point_007.ipynb`` — the executed notebook, ``point_007.json`` — its scalar results,
  to which the sweep adds the parameters the point ran with (:data:`PARAMETERS_KEY`);
  a point counts as done only when both files parse and both record the point's current
  parameters (each is written to a temporary file and renamed), so a rerun resumes where
  an interrupted one stopped and reruns a point whose file was damaged or whose
  parameters an edited specification changed;
* ``point_007.failed.ipynb`` — the executed notebook of a point that raised (rerun next time);
* for a function, ``point_007.json`` alone (with the call's duration,
  :data:`DURATION_KEY`): the point is done when it parses and records the point's current
  parameters; ``point_007.failed.txt``, the traceback of a call that raised;
* ``summary.csv`` — one row per point: ``point``, the varied parameters, ``status``
  (``ok`` / ``failed``), ``error``, ``duration_s`` and the scalar results;
* ``summary.png`` — the results against the swept parameter, the ``X_dva`` and ``X_ndva``
  (and ``X_table1``, ...) results of one quantity ``X`` on one panel.

On a cluster, every worker must see the repository and the output folder at the same
absolute paths as the client (a shared filesystem: NFS, a cluster home directory, or one
machine) and must run the same environment (``ndva_study`` importable, a ``python3``
kernel, the function importable). Start the workers with one thread each and the
environment above (``NUMBA_NUM_THREADS=1 OMP_WAIT_POLICY=PASSIVE dask worker ADDR
--nthreads 1``): a worker's numba and OpenMP are set up before any point runs. Results
travel through the filesystem, not through Dask.
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import contextlib
import json
import math
import multiprocessing
import os
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pandas as pd

from ..errors import SweepError
from ..io import read_json, temporary_file, to_jsonable, write_json_atomic, write_text_atomic
from ..status import PointStatus
from .sweep_spec import (
    KERNEL_NAME,
    RESULTS_PARAMETER,
    SUMMARY_COLUMNS,
    SweepSpec,
    load_sweep,
    resolve_function,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "DURATION_KEY",
    "PARAMETERS_KEY",
    "SCHEDULER_ENV",
    "main",
    "run_call",
    "run_point",
    "run_sweep",
]

SCHEDULER_ENV = "DASK_SCHEDULER_ADDRESS"

#: The key of a point's JSON under which :func:`run_point` records the parameters the point
#: ran with (all but ``results_path``); a notebook may not write it itself.
PARAMETERS_KEY = "sweep_parameters"

#: The key of a function point's JSON under which :func:`run_call` records the call's
#: duration (s, wall clock), which a notebook's executed file holds otherwise.
DURATION_KEY = "sweep_duration_s"

# What a point's process must see before numba or OpenMP start: one numba thread, and
# OpenMP threads that sleep when idle instead of spinning against the other points'
# (results do not depend on the thread count).
_WORKER_ENV = {"NUMBA_NUM_THREADS": "1", "OMP_WAIT_POLICY": "PASSIVE"}


_EXIT_FAILED, _EXIT_SPEC, _EXIT_INTERRUPTED = 1, 2, 130


def _normalised(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, default=str)


def _recorded(parameters: Mapping[str, Any]) -> dict[str, Any]:
    """The parameters a point's files record: all but ``results_path``, as JSON holds them.

    ``results_path`` names the output folder, so a folder moved whole keeps its points.
    """
    return to_jsonable({k: v for k, v in parameters.items() if k != RESULTS_PARAMETER})


def _is_complete(out_dir: Path, label: str, parameters: Mapping[str, Any],
                 notebook: bool = True) -> bool:
    """Every output of the point is whole and records these parameters.

    The point's JSON must parse as an object that records them under
    :data:`PARAMETERS_KEY`, and for a notebook the executed notebook must parse and have
    run with ``parameters`` too. A file cut short, results left by another point or a
    point whose parameters changed since (an edited specification) is not complete.
    """
    nb_path, json_path = out_dir / f"{label}.ipynb", out_dir / f"{label}.json"
    if not json_path.is_file() or (notebook and not nb_path.is_file()):
        return False
    try:
        meta = read_json(nb_path).get("metadata", {}).get("papermill", {}) if notebook else {}
        results = read_json(json_path)
    except (OSError, ValueError, AttributeError):
        return False
    if not isinstance(results, dict):
        return False
    due = _normalised(_recorded(parameters))
    if notebook and _normalised(_recorded(dict(meta.get("parameters") or {}))) != due:
        return False
    return _normalised(results.get(PARAMETERS_KEY)) == due


def _record_parameters(results: Path, parameters: Mapping[str, Any],
                       extra: Mapping[str, Any] | None = None) -> str:
    """Add the point's parameters (and ``extra``) to the JSON its notebook or function wrote.

    Returns an error, or ``""``.
    """
    try:
        data = read_json(results)
    except (OSError, ValueError) as exc:
        return _one_line(f"{RESULTS_PARAMETER} = {str(results)!r}: not a readable JSON file "
                         f"({exc}); expected the point's scalar results as a JSON object")
    if not isinstance(data, dict):
        return (f"{RESULTS_PARAMETER} = {str(results)!r}: holds a JSON "
                f"{type(data).__name__}; expected an object of scalar results")
    extra = dict(extra or {})
    for key in (*extra, PARAMETERS_KEY):
        if key in data:
            return (f"{RESULTS_PARAMETER} = {str(results)!r}: the point wrote the key "
                    f"{key!r}; expected it left to the sweep, which records the point's "
                    f"{'parameters' if key == PARAMETERS_KEY else 'duration'} there")
    data.update(extra)
    data[PARAMETERS_KEY] = _recorded(parameters)
    write_json_atomic(results, data)
    return ""


def _one_line(text: str, limit: int = 300) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _mentions(value: Any, folder: str) -> bool:
    if isinstance(value, str):
        return value == folder or value.startswith(folder + os.sep)
    if isinstance(value, list):
        return any(_mentions(v, folder) for v in value)
    if isinstance(value, dict):
        return any(_mentions(v, folder) for v in value.values())
    return False


def run_point(notebook: str, out_dir: str, label: str, parameters: dict[str, Any],
              kernel_name: str = KERNEL_NAME) -> dict[str, Any]:
    """Execute one point of a sweep; runs in a worker process or on a Dask worker.

    The notebook is executed with papermill into a temporary file in ``out_dir`` and
    renamed to ``LABEL.ipynb`` once it has run through and written a JSON object to
    ``parameters["results_path"]``, to which the point's parameters are then added under
    :data:`PARAMETERS_KEY`; a notebook that raises, or whose results are not such an
    object, is kept as ``LABEL.failed.ipynb``. An interruption removes the temporary file
    and the results. The kernel runs with one numba thread and passive OpenMP waits
    (``NUMBA_NUM_THREADS=1``, ``OMP_WAIT_POLICY=PASSIVE`` unless already set), since a
    sweep runs a point per core.

    Parameters
    ----------
    notebook : str
        Path of the notebook to execute.
    out_dir : str
        The sweep's output folder, created if missing.
    label : str
        The point's file stem (:meth:`SweepSpec.label`).
    parameters : dict
        Every parameter of the point (:meth:`SweepSpec.parameters`), ``results_path``
        included.
    kernel_name : str
        Jupyter kernel to run the notebook with.

    Returns
    -------
    dict
        ``{"label", "status": PointStatus, "error"}``; a notebook that raises or
        writes no results is reported here, not raised.

    Raises
    ------
    KeyError
        If ``parameters`` has no ``results_path``.
    """
    import papermill
    from papermill.exceptions import PapermillExecutionError

    from .notebooks import local_kernel_config

    os.environ.setdefault("MPLBACKEND", "Agg")
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    _set_worker_env()   # the kernel inherits it
    out, results = _prepare(out_dir, label, parameters)
    final, failed = out / f"{label}.ipynb", out / f"{label}.failed.ipynb"
    fd, tmp_name = temporary_file(out, prefix=f".{label}.", suffix=".tmp.ipynb")
    os.close(fd)
    tmp = Path(tmp_name)
    error = ""
    try:
        try:
            # The kernel's working folder goes through nbclient's resources rather than
            # papermill's cwd=, which os.chdir()s the whole process: unsafe when a Dask
            # worker runs several points in threads.
            papermill.execute_notebook(
                str(notebook), str(tmp), parameters=parameters, kernel_name=kernel_name,
                progress_bar=False, log_output=False,
                resources={"metadata": {"path": str(Path(notebook).parent)}},
                config=local_kernel_config())
        except PapermillExecutionError as exc:
            error = _one_line(f"{exc.ename}: {exc.evalue} (In [{exc.exec_count}])")
        except Exception as exc:
            error = _one_line(f"{type(exc).__name__}: {exc}")
        if not error and not results.is_file():
            error = f"the notebook did not write {RESULTS_PARAMETER} ({results})"
        if not error:
            error = _record_parameters(results, parameters)
        if error:
            results.unlink(missing_ok=True)
            if tmp.is_file() and tmp.stat().st_size > 0:
                os.replace(tmp, failed)
            return {"label": label, "status": PointStatus.FAILED, "error": error}
        os.replace(tmp, final)
        failed.unlink(missing_ok=True)
        return {"label": label, "status": PointStatus.OK, "error": ""}
    except BaseException:
        results.unlink(missing_ok=True)
        raise
    finally:
        tmp.unlink(missing_ok=True)


def _set_worker_env() -> None:
    for key, value in _WORKER_ENV.items():
        os.environ.setdefault(key, value)


def _prepare(out_dir: str, label: str, parameters: Mapping[str, Any]) -> tuple[Path, Path]:
    """The output folder (made), and the point's results file (removed: a stale one from
    an interrupted run proves nothing); the point's own folder if ``{point_dir}`` is used."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results = Path(parameters[RESULTS_PARAMETER])
    results.unlink(missing_ok=True)
    point_dir = str(out / label)
    if any(_mentions(v, point_dir) for k, v in parameters.items() if k != RESULTS_PARAMETER):
        Path(point_dir).mkdir(exist_ok=True)
    return out, results


def _one_numba_thread() -> None:
    # A worker that imported numba before NUMBA_NUM_THREADS was set (a Dask worker started
    # without it) still runs this point on one thread: numba's setting is per calling thread.
    numba = sys.modules.get("numba")
    if numba is not None:
        limit = int(os.environ.get("NUMBA_NUM_THREADS", "1"))
        numba.set_num_threads(max(1, min(limit, numba.get_num_threads())))


def run_call(function: str, out_dir: str, label: str, parameters: dict[str, Any]
             ) -> dict[str, Any]:
    """Execute one point of a sweep of a function; runs in a worker process or on a Dask worker.

    The function (``"package.module:callable"``) is called with the point's parameters as
    keywords, in this process, and must write a JSON object of scalar results to
    ``parameters["results_path"]``; the sweep adds the point's parameters under
    :data:`PARAMETERS_KEY` and the call's duration (s) under :data:`DURATION_KEY`. A call
    that raises, or whose results are not such an object, leaves its traceback (or the
    error) in ``LABEL.failed.txt`` and no results. An interruption removes the results.
    Numba runs this point on one thread, OpenMP waits passively (as :func:`run_point`).

    Parameters
    ----------
    function : str
        ``"package.module:callable"`` (:func:`~ndva_study.pipeline.sweep_spec.resolve_function`).
    out_dir : str
        The sweep's output folder, created if missing.
    label : str
        The point's file stem (:meth:`SweepSpec.label`).
    parameters : dict
        Every parameter of the point (:meth:`SweepSpec.parameters`), ``results_path``
        included.

    Returns
    -------
    dict
        ``{"label", "status": PointStatus, "error"}``; a function that raises or writes
        no results is reported here, not raised.

    Raises
    ------
    KeyError
        If ``parameters`` has no ``results_path``.
    """
    _set_worker_env()
    out, results = _prepare(out_dir, label, parameters)
    failed = out / f"{label}.failed.txt"
    error = trace = ""
    try:
        start = time.perf_counter()
        try:
            call = resolve_function(function)
            _one_numba_thread()
            call(**parameters)
        except Exception as exc:
            error = _one_line(f"{type(exc).__name__}: {exc}")
            trace = traceback.format_exc()
        seconds = round(time.perf_counter() - start, 1)
        if not error and not results.is_file():
            error = f"the function did not write {RESULTS_PARAMETER} ({results})"
        if not error:
            error = _record_parameters(results, parameters, {DURATION_KEY: seconds})
        if error:
            results.unlink(missing_ok=True)
            write_text_atomic(failed, trace or error + "\n")
            return {"label": label, "status": PointStatus.FAILED, "error": error}
        failed.unlink(missing_ok=True)
        return {"label": label, "status": PointStatus.OK, "error": ""}
    except BaseException:
        results.unlink(missing_ok=True)
        raise


class _Interrupted(BaseException):
    """SIGINT in a pool worker while a point runs."""


# Pool-worker state: a point is running; a SIGINT has arrived.
_busy = False


_interrupted = False


def _on_worker_sigint(signum: int, frame: Any) -> None:
    global _interrupted
    if not _busy:
        os._exit(_EXIT_INTERRUPTED)   # idle: nothing to clean up, leave without a traceback
    if _interrupted:
        return   # a Ctrl-C reaches a worker twice (terminal, then parent): clean up once
    _interrupted = True
    raise _Interrupted


def _init_worker() -> None:
    # Before any point imports numba (this module does not).
    _set_worker_env()
    signal.signal(signal.SIGINT, _on_worker_sigint)
    threading.Thread(target=_watch_parent, args=(os.getppid(),), daemon=True).start()


def _watch_parent(parent: int, every: float = 1.0) -> None:
    # A sweep killed outright (SIGKILL) would leave its workers running points nobody
    # collects: stop like on a Ctrl-C once the parent has gone.
    while os.getppid() == parent:
        time.sleep(every)
    os.kill(os.getpid(), signal.SIGINT)


def _pool_point(runner: Callable[..., dict[str, Any]], *args: Any) -> dict[str, Any]:
    global _busy
    _busy = True
    try:
        outcome = runner(*args)
    except _Interrupted:
        outcome = None
    finally:
        _busy = False
    if _interrupted:
        # The interrupt may surface inside the kernel client (or the function) as an
        # ordinary error: then the point kept a failed file that says nothing about it.
        # Leave at once rather than return to the pool's loop and start another point.
        if outcome is not None and outcome["status"] != PointStatus.OK:
            for suffix in (".failed.ipynb", ".failed.txt"):
                (Path(args[1]) / f"{args[2]}{suffix}").unlink(missing_ok=True)
        os._exit(_EXIT_INTERRUPTED)
    return outcome


# A task: the runner (run_point or run_call) and its arguments, (target, out_dir, label,
# parameters, ...), the target a notebook's path or a function's "module:callable".
_Task = tuple[Callable[..., dict[str, Any]], tuple[Any, ...]]


def _run_local(tasks: Sequence[_Task], n_workers: int,
               on_done: Callable[[dict[str, Any]], None]) -> None:
    # spawn: a fresh interpreter per worker, so no thread of this process (tqdm's monitor,
    # a Dask client) is forked half-way.
    ctx = multiprocessing.get_context("spawn")
    pool = cf.ProcessPoolExecutor(max_workers=n_workers, mp_context=ctx,
                                  initializer=_init_worker)
    futures = {pool.submit(_pool_point, runner, *args): args[2] for runner, args in tasks}
    try:
        for fut in cf.as_completed(futures):
            on_done(_result_of(fut, futures[fut]))
    except BaseException:
        # Ctrl-C in a terminal reaches the workers too; a SIGINT sent to this process
        # alone does not: pass it on so that each worker removes its partial files.
        for proc in list(getattr(pool, "_processes", {}).values()):
            with contextlib.suppress(OSError, ValueError):
                if proc.is_alive():
                    os.kill(proc.pid, signal.SIGINT)
        pool.shutdown(wait=True, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


def _result_of(fut: Any, label: str) -> dict[str, Any]:
    try:
        return fut.result()
    except Exception as exc:   # the worker itself died (killed, out of memory)
        return {"label": label, "status": PointStatus.FAILED,
                "error": _one_line(f"worker lost: {type(exc).__name__}: {exc}")}


def _sees(*paths: str) -> bool:
    return all(os.path.exists(p) for p in paths)


def _imports(function: str) -> str:
    try:
        resolve_function(function)
    except Exception as exc:
        return f"{type(exc).__name__}: {exc}"
    return ""


def _check_shared_filesystem(client: Any, task: _Task) -> None:
    """Every worker must see the notebook (or import the function) and the output folder
    at the client's paths."""
    # Workers joining later (an adaptive cluster) are not checked; a point that cannot
    # read its notebook there fails with its error in the summary.
    runner, (target, out_dir, *_) = task
    if runner is run_call:
        failures = {w: e for w, e in client.run(_imports, target).items() if e}
        if failures:
            worker, error = sorted(failures.items())[0]
            raise ImportError(f"workers {sorted(failures)} cannot import function = "
                              f"{target!r} ({worker}: {error}); expected the same "
                              "environment on every worker")
        target = out_dir
    seen = client.run(_sees, target, out_dir)
    blind = sorted(w for w, ok in seen.items() if not ok)
    if blind:
        raise FileNotFoundError(f"workers {blind} do not see {target} or {out_dir}: a sweep "
                                "on a cluster needs a filesystem shared at the same paths")


def _run_dask(tasks: Sequence[_Task], address: str,
              on_done: Callable[[dict[str, Any]], None]) -> None:
    from dask.distributed import Client, as_completed

    try:
        client = Client(address, set_as_default=False)
    except OSError as exc:
        raise ConnectionError(f"scheduler = {address!r}: cannot reach the Dask scheduler "
                              f"({exc}); expected tcp://host:port of a running one") from exc
    with client:
        _check_shared_filesystem(client, tasks[0])
        futures = {}
        for runner, args in tasks:
            fut = client.submit(runner, *args, pure=False,
                                key=f"ndva-sweep-{args[2]}-{os.getpid()}-{time.time_ns()}")
            futures[fut] = args[2]
        try:
            for fut in as_completed(list(futures), loop=client.loop):
                on_done(_result_of(fut, futures[fut]))
        except BaseException:
            # A point already running finishes on its worker (and its outputs are whole);
            # the queued ones are dropped.
            client.cancel(list(futures))
            raise


def _scalars(path: Path) -> dict[str, Any]:
    try:
        data = read_json(path)
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {k: v for k, v in data.items()
            if k != DURATION_KEY and (v is None or isinstance(v, (bool, int, float, str)))}


def _cell(value: Any) -> Any:
    return json.dumps(value) if isinstance(value, (list, dict)) else value


def _duration(out_dir: Path, label: str, notebook: bool) -> float:
    """A point's duration (s): papermill's in the executed notebook, or the sweep's in the
    function's JSON."""
    try:
        if notebook:
            seconds = read_json(out_dir / f"{label}.ipynb")["metadata"]["papermill"]["duration"]
        else:
            seconds = read_json(out_dir / f"{label}.json")[DURATION_KEY]
        return round(float(seconds), 1)
    except (OSError, ValueError, KeyError, TypeError):
        return math.nan


def _summary(spec: SweepSpec, out_dir: Path, outcomes: Mapping[str, dict[str, Any]]
             ) -> pd.DataFrame:
    rows, result_keys = [], []
    for i, point in enumerate(spec.points):
        label = spec.label(i)
        outcome = outcomes[label]
        row: dict[str, Any] = {"point": i}
        row.update({k: _cell(v) for k, v in point.items()})
        row.update(status=outcome["status"], error=outcome["error"])
        if outcome["status"] == PointStatus.OK:
            row["duration_s"] = _duration(out_dir, label, spec.notebook is not None)
            scalars = _scalars(out_dir / f"{label}.json")
            for key, value in scalars.items():
                if key in point and _same(value, point[key]):
                    continue   # the notebook echoes a varied parameter
                column = f"result_{key}" if key in row or key in SUMMARY_COLUMNS else key
                row[column] = value
                if column not in result_keys:
                    result_keys.append(column)
        rows.append(row)
    columns = ["point", *spec.vary, "status", "error", "duration_s", *sorted(result_keys)]
    return pd.DataFrame(rows).reindex(columns=columns)


def _summary_plot(df: pd.DataFrame, spec: SweepSpec) -> Figure:
    """:func:`ndva_study.plots.sweeps.sweep_summary_plot` of the summary, as ``spec`` asks."""
    # Imported here, in the process that draws: every worker process imports this module,
    # and the plots package (with matplotlib and the studies it draws) costs seconds each.
    from ..plots.sweeps import sweep_summary_plot

    fixed = {*SUMMARY_COLUMNS, *spec.vary}
    others = [k for k in spec.vary if k != spec.plot_x] if spec.mode == "grid" else []
    return sweep_summary_plot(df, spec.plot_x, [c for c in df.columns if c not in fixed],
                              others=others, y=spec.plot_y, logx=spec.logx, name=spec.name)


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=0.0)
    return _normalised(a) == _normalised(b)


def _write_png(fig: Figure, path: Path) -> Path:
    """Save ``fig`` as a PNG at ``path`` through a temporary file and a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = temporary_file(path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format="png", dpi=120)
        os.replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)
    return path


def _remove_stale_temporaries(out_dir: Path) -> None:
    # Left by a run killed with SIGKILL (notebooks, and write_json_atomic's temporaries);
    # never under a final name, removed here.
    for pattern in (".point_*.tmp.ipynb", ".*.tmp"):
        for p in out_dir.glob(pattern):
            p.unlink(missing_ok=True)


def run_sweep(spec: SweepSpec | str | Path, out_dir: str | Path | None = None,
              scheduler: str | None = None, n_workers: int | None = None,
              progress: bool = True) -> pd.DataFrame:
    """Run every point of a sweep not already done, and write its summary.

    Parameters
    ----------
    spec : SweepSpec or path
        The sweep (a path is read with :func:`load_sweep`).
    out_dir : str or pathlib.Path, optional
        Output folder; default ``build/sweeps/NAME`` under the repository root.
    scheduler : str, optional
        Address of a Dask scheduler (``tcp://host:port``); default the environment
        variable ``DASK_SCHEDULER_ADDRESS``; neither: local processes.
    n_workers : int, optional
        Local worker processes (default: the number of CPUs); ignored on a cluster.
    progress : bool
        Show a tqdm bar counting points (done ones included).

    Returns
    -------
    pandas.DataFrame
        The summary (also in ``OUT/summary.csv``), one row per point. ``attrs`` holds
        ``n_run`` (points executed now), ``n_reused`` (done before), ``seconds`` and
        ``scheduler``.
    """
    from tqdm.auto import tqdm

    if not isinstance(spec, SweepSpec):
        spec = load_sweep(spec)
    out = Path(out_dir).resolve() if out_dir is not None else spec.default_out_dir()
    out.mkdir(parents=True, exist_ok=True)
    _remove_stale_temporaries(out)
    address = scheduler or os.environ.get(SCHEDULER_ENV) or None

    outcomes: dict[str, dict[str, Any]] = {}
    tasks: list[_Task] = []
    for i in range(spec.n_points):
        label, params = spec.label(i), spec.parameters(i, out)
        if _is_complete(out, label, params, notebook=spec.notebook is not None):
            outcomes[label] = {"label": label, "status": PointStatus.OK, "error": ""}
        elif spec.notebook is not None:
            tasks.append((run_point, (str(spec.notebook), str(out), label, params,
                                      KERNEL_NAME)))
        else:
            tasks.append((run_call, (spec.function, str(out), label, params)))
    n_reused = len(outcomes)
    start = time.perf_counter()
    bar = tqdm(total=spec.n_points, initial=n_reused, desc=spec.name, unit="point",
               disable=not progress, file=sys.stderr)

    def on_done(outcome: dict[str, Any]) -> None:
        outcomes[outcome["label"]] = outcome
        bar.update(1)
        if outcome["status"] != PointStatus.OK:
            bar.write(f"{spec.name}: {outcome['label']} failed: {outcome['error']}",
                      file=sys.stderr)

    try:
        if tasks and address:
            _run_dask(tasks, address, on_done)
        elif tasks:
            workers = n_workers or os.cpu_count() or 1
            if workers < 1:
                raise ValueError(f"n_workers = {n_workers!r}: expected a whole number >= 1")
            _run_local(tasks, min(workers, len(tasks)), on_done)
    finally:
        bar.close()
    df = _summary(spec, out, outcomes)
    write_text_atomic(out / "summary.csv", df.to_csv(index=False))
    _write_png(_summary_plot(df, spec), out / "summary.png")
    df.attrs.update(n_run=len(tasks), n_reused=n_reused, out_dir=str(out),
                    seconds=round(time.perf_counter() - start, 1),
                    scheduler=address or f"local processes ({n_workers or os.cpu_count()})")
    return df


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.pipeline.sweep SPEC.toml [options]``: :func:`run_sweep`.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments without the program name: the specification and
        ``--scheduler ADDR``, ``--workers N``, ``--out DIR``, ``--no-progress``; None
        reads ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0 every point ok, 1 some point failed, 2 nothing ran (a bad
        specification, an unreachable scheduler), 130 interrupted.

    Raises
    ------
    SystemExit
        On bad arguments (status 2) or ``--help`` (status 0), from :mod:`argparse`.
    """
    parser = argparse.ArgumentParser(
        prog="python -m ndva_study.pipeline.sweep",
        description="Run a parameter sweep of a study notebook or function (one papermill "
                    "execution or call per point, resumable). Outputs: build/sweeps/NAME/.")
    parser.add_argument("spec", help="sweep specification, e.g. data/sweeps/rotor_speed.toml")
    parser.add_argument("--scheduler", default=None,
                        help=f"Dask scheduler address tcp://host:port (default: ${SCHEDULER_ENV}"
                             "; neither: local processes)")
    parser.add_argument("--workers", type=int, default=None,
                        help="local worker processes (default: number of CPUs)")
    parser.add_argument("--out", default=None, help="output folder (default build/sweeps/NAME)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    if args.workers is not None and args.workers < 1:
        parser.error(f"--workers {args.workers}: expected a whole number >= 1")
    try:
        spec = load_sweep(args.spec)
    except SweepError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return _EXIT_SPEC
    try:
        df = run_sweep(spec, out_dir=args.out, scheduler=args.scheduler,
                       n_workers=args.workers, progress=not args.no_progress)
    except KeyboardInterrupt:
        print(f"{spec.name}: interrupted; completed points are kept, rerun to resume",
              file=sys.stderr)
        return _EXIT_INTERRUPTED
    except (OSError, ImportError) as exc:   # an unreachable scheduler, workers without the
        # shared files or the function
        print(f"error: {exc}", file=sys.stderr)
        return _EXIT_SPEC
    failed = df[df["status"] != PointStatus.OK]
    out = Path(df.attrs["out_dir"])
    print(f"{spec.name}: {len(df)} points, {len(df) - len(failed)} ok, {len(failed)} failed "
          f"({df.attrs['n_run']} run, {df.attrs['n_reused']} done before) in "
          f"{df.attrs['seconds']} s on {df.attrs['scheduler']} -> {out / 'summary.csv'}")
    for _, row in failed.iterrows():
        print(f"  point {row['point']}: {row['error']}", file=sys.stderr)
    return _EXIT_FAILED if len(failed) else 0


if __name__ == "__main__":
    # Through the package path, so that the pool's spawned workers import the same module.
    from ndva_study.pipeline.sweep import main as _main

    sys.exit(_main())
