"""Parameter sweeps of the study notebooks: one papermill execution per point.

A sweep asks "what if" of a notebook: another rotor speed, another excitation level,
another mass ratio, another GA seed. It is data, a TOML file in ``data/sweeps/``::

    # data/sweeps/rotor_speed.toml
    notebook = "notebooks/04_figures.ipynb"   # relative to the repository root
    description = "Rotor speed -10 % to +10 % of nominal"
    mode = "zip"                              # "zip" (default) or "grid"

    [fixed]                                   # the same for every point
    figures_dir = ""

    [vary]                                    # one entry per point
    rotor_speed_factor = { start = 0.9, stop = 1.1, num = 21 }   # spacing = "linear"

    [plot]                                    # optional
    x = "rotor_speed_factor"                  # default: the first [vary] key
    y = ["att_bpf", "att_mean", "fitness"]    # default: every numeric result

Every ``[vary]`` entry is either a list of values (``seeds = [[0], [1], [2]]``) or a range
``{ start, stop, num, spacing = "linear" | "log" }`` (``num`` points, both ends included;
values rounded to 12 significant digits). With ``mode = "zip"`` the lists are taken
together, point *i* gets the *i*-th value of each (they must have one length); with
``mode = "grid"`` every combination runs (the first key varies slowest). In string values
``{point_dir}`` (a folder for the point's own extra outputs, ``OUT/point_007``),
``{sweep_dir}`` (``OUT``) and ``{root}`` (the repository root) are replaced by absolute
paths; other relative paths are read by the notebook from its own folder, where it runs.

:func:`load_sweep` checks a specification against the notebook's ``parameters`` cell
(:func:`papermill.inspect_notebook`) before anything runs: an unknown notebook or
parameter, an empty list, a value of another type than the notebook's default or a
non-finite number raises :class:`SweepError` naming the file, the key and the value.

:func:`run_sweep` executes the points (``kernel_name="python3"``, ``MPLBACKEND=Agg``) in
parallel on the local cores (processes) or, given a scheduler address (``--scheduler`` or
``DASK_SCHEDULER_ADDRESS``), on a Dask distributed cluster. Each point passes
``results_path``; the notebook writes its scalar results there as a flat JSON dict
(:func:`ndva_study.results.write_json_atomic`). Outputs, under ``build/sweeps/NAME/``:

* ``point_007.ipynb`` — the executed notebook, ``point_007.json`` — its scalar results;
  a point counts as done only when both exist (each is written to a temporary file and
  renamed), so a rerun resumes where an interrupted one stopped;
* ``point_007.failed.ipynb`` — the executed notebook of a point that raised (rerun next time);
* ``summary.csv`` — one row per point: ``point``, the varied parameters, ``status``
  (``ok`` / ``failed``), ``error``, ``duration_s`` and the scalar results;
* ``summary.png`` — the results against the swept parameter, the ``X_dva`` and ``X_ndva``
  (and ``X_table1``, ...) results of one quantity ``X`` on one panel.

On a cluster, every worker must see the repository and the output folder at the same
absolute paths as the client (a shared filesystem: NFS, a cluster home directory, or one
machine) and must run the same environment (``ndva_study`` importable, a ``python3``
kernel). Results travel through the filesystem, not through Dask.
"""

from __future__ import annotations

import argparse
import ast
import concurrent.futures as cf
import contextlib
import dataclasses
import itertools
import json
import math
import multiprocessing
import os
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from .results import read_json, read_toml, write_text_atomic

__all__ = [
    "SweepError",
    "SweepSpec",
    "load_sweep",
    "main",
    "plot_summary",
    "run_point",
    "run_sweep",
]

KERNEL_NAME = "python3"
RESULTS_PARAMETER = "results_path"
SCHEDULER_ENV = "DASK_SCHEDULER_ADDRESS"
MODES = ("zip", "grid")
SPACINGS = ("linear", "log")
_TOP_KEYS = {"notebook", "description", "mode", "fixed", "vary", "plot"}
_RANGE_KEYS = {"start", "stop", "num", "spacing"}
_PLOT_KEYS = {"x", "y", "logx"}
_SUMMARY_COLUMNS = ("point", "status", "error", "duration_s")
_MAX_PANELS = 12
_STYLES = ("o-", "s--", "^:", "d-.", "v-")
_EXIT_FAILED, _EXIT_SPEC, _EXIT_INTERRUPTED = 1, 2, 130


def _repo_root() -> Path:
    return Path(__file__).resolve().parent.parent


class SweepError(ValueError):
    """A sweep specification is malformed or does not fit its notebook.

    The message names the specification file, the key, the value given and what was
    expected.
    """


# --------------------------------------------------------------------------- the spec


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: a notebook, fixed parameters and the points to run.

    Parameters
    ----------
    name : str
        The sweep's name (the specification file's stem); outputs go to
        ``build/sweeps/NAME/`` by default.
    path : pathlib.Path
        The specification file.
    notebook : pathlib.Path
        Absolute path of the notebook to execute.
    root : pathlib.Path
        Repository root (relative notebook paths and ``{root}`` are resolved against it).
    mode : str
        ``"zip"`` or ``"grid"``.
    fixed : dict
        Parameters passed unchanged to every point.
    vary : dict
        Each varied parameter's values, in specification order (tuples).
    plot_x : str
        The varied parameter on the summary plot's abscissa.
    plot_y : tuple of str
        Results to plot (a stem ``att_bpf`` stands for ``att_bpf_dva``,
        ``att_bpf_ndva`` and any other ``att_bpf_WORD``); empty: every numeric result.
    logx : bool
        Logarithmic abscissa (default: when ``plot_x`` is a log-spaced range).
    description : str
        Free text.
    """

    name: str
    path: Path
    notebook: Path
    root: Path
    mode: str
    fixed: dict[str, Any]
    vary: dict[str, tuple[Any, ...]]
    plot_x: str
    plot_y: tuple[str, ...] = ()
    logx: bool = False
    description: str = ""
    points: tuple[dict[str, Any], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        names = list(self.vary)
        columns = [self.vary[k] for k in names]
        combos = zip(*columns, strict=True) if self.mode == "zip" else itertools.product(*columns)
        object.__setattr__(self, "points", tuple(dict(zip(names, c, strict=True))
                                                 for c in combos))

    @property
    def n_points(self) -> int:
        """Number of points (notebook executions)."""
        return len(self.points)

    def default_out_dir(self) -> Path:
        """``ROOT/build/sweeps/NAME``."""
        return self.root / "build" / "sweeps" / self.name

    def label(self, index: int) -> str:
        """File stem of point ``index``: ``point_007``."""
        width = max(3, len(str(self.n_points - 1)))
        return f"point_{index:0{width}d}"

    def parameters(self, index: int, out_dir: str | Path) -> dict[str, Any]:
        """Every parameter passed to the notebook for point ``index``.

        The fixed and varied parameters with their placeholders filled in, and
        ``results_path``, the absolute path of the point's JSON.
        """
        out_dir = Path(out_dir).resolve()
        label = self.label(index)
        subs = {"{point_dir}": str(out_dir / label), "{sweep_dir}": str(out_dir),
                "{root}": str(self.root)}
        params = {**self.fixed, **self.points[index]}
        params = {k: _substitute(v, subs) for k, v in params.items()}
        params[RESULTS_PARAMETER] = str(out_dir / f"{label}.json")
        return params


def _substitute(value: Any, subs: Mapping[str, str]) -> Any:
    if isinstance(value, str):
        for key, text in subs.items():
            value = value.replace(key, text)
        return value
    if isinstance(value, list):
        return [_substitute(v, subs) for v in value]
    if isinstance(value, dict):
        return {k: _substitute(v, subs) for k, v in value.items()}
    return value


def _fail(path: Path, key: str, value: Any, expected: str) -> SweepError:
    return SweepError(f"{path}: {key} = {value!r}: expected {expected}")


# A parameter's expected type, from papermill's inspection: a tuple of allowed "kinds"
# ("int", "float", "str", "bool", "none", "list", "dict") plus, for lists, the element type.
@dataclass(frozen=True)
class _Expected:
    kinds: frozenset[str]
    item: _Expected | None = None

    def describe(self) -> str:
        names = sorted(self.kinds - {"none"})
        text = " or ".join(names) or "any value"
        if "list" in self.kinds and self.item is not None:
            text = text.replace("list", f"list of {self.item.describe()}")
        if "none" in self.kinds and names:
            text += " (or absent)"
        return text


_ANY = _Expected(frozenset())
_KIND_OF = {bool: "bool", int: "int", float: "float", str: "str", list: "list", dict: "dict",
            type(None): "none"}


def _expected_from_default(default: Any) -> _Expected:
    kind = _KIND_OF.get(type(default))
    if kind is None or kind == "none":
        return _ANY
    if kind == "list":
        items = {_KIND_OF.get(type(v)) for v in default}
        item = _expected_from_default(default[0]) if len(items) == 1 else _ANY
        return _Expected(frozenset({"list"}), item)
    return _Expected(frozenset({kind}))


def _expected_from_annotation(text: str) -> _Expected | None:
    text = text.replace(" ", "")
    if text in ("", "None", "Any"):
        return None
    if text.startswith("Optional[") and text.endswith("]"):
        inner = _expected_from_annotation(text[9:-1])
        return None if inner is None else dataclasses.replace(inner,
                                                              kinds=inner.kinds | {"none"})
    for prefix in ("list[", "List["):
        if text.startswith(prefix) and text.endswith("]"):
            return _Expected(frozenset({"list"}), _expected_from_annotation(text[5:-1]))
    if text in ("list", "List"):
        return _Expected(frozenset({"list"}))
    if text in ("int", "float", "str", "bool", "dict"):
        return _Expected(frozenset({text}))
    return None


def _expected_type(info: Mapping[str, Any]) -> _Expected:
    """The type a parameter takes: from its annotation, else from its literal default."""
    annotated = _expected_from_annotation(str(info.get("inferred_type_name", "None")))
    try:
        default = ast.literal_eval(str(info.get("default", "")))
    except (ValueError, SyntaxError, TypeError, MemoryError, RecursionError):
        return annotated or _ANY
    from_default = _expected_from_default(default)
    if annotated is None:
        return from_default
    if default is None:
        return dataclasses.replace(annotated, kinds=annotated.kinds | {"none"})
    return annotated


def _check_value(path: Path, key: str, value: Any, expected: _Expected) -> Any:
    """``value`` checked against ``expected`` (ints become floats where floats are due)."""
    if isinstance(value, float) and not math.isfinite(value):
        raise _fail(path, key, value, "a finite number")
    if isinstance(value, list):
        bad = [v for v in _flatten(value) if isinstance(v, float) and not math.isfinite(v)]
        if bad:
            raise _fail(path, key, value, "finite numbers only")
    if isinstance(value, dict) and "dict" not in expected.kinds:
        raise _fail(path, key, value, expected.describe() if expected.kinds
                    else "a number, a string, a boolean or a list")
    if not isinstance(value, (bool, int, float, str, list, dict)):
        raise _fail(path, key, value, "a number, a string, a boolean or a list (TOML dates "
                    "are not parameters)")
    if not expected.kinds:
        return value
    kind = _KIND_OF[type(value)]
    if kind == "int" and "float" in expected.kinds and "int" not in expected.kinds:
        return float(value)
    if kind not in expected.kinds:
        raise _fail(path, key, value, f"{expected.describe()}, like the notebook's default")
    if kind == "list" and expected.item is not None:
        return [_check_value(path, f"{key}[{i}]", v, expected.item)
                for i, v in enumerate(value)]
    return value


def _flatten(values: Sequence[Any]) -> Iterator[Any]:
    for v in values:
        if isinstance(v, list):
            yield from _flatten(v)
        else:
            yield v


def _expand_range(path: Path, key: str, spec: Mapping[str, Any]) -> list[float]:
    """The values of a ``{start, stop, num, spacing}`` range."""
    unknown = set(spec) - _RANGE_KEYS
    if unknown:
        raise _fail(path, f"vary.{key}", dict(spec), "a list of values or a range with keys "
                    f"start, stop, num and optionally spacing (unknown: {sorted(unknown)})")
    for k in ("start", "stop", "num"):
        if k not in spec:
            raise _fail(path, f"vary.{key}", dict(spec), f"a range with '{k}'")
    start, stop, num = spec["start"], spec["stop"], spec["num"]
    spacing = spec.get("spacing", "linear")
    for k, v in (("start", start), ("stop", stop)):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise _fail(path, f"vary.{key}.{k}", v, "a finite number")
    if isinstance(num, bool) or not isinstance(num, int) or num < 1:
        raise _fail(path, f"vary.{key}.num", num, "a whole number of points >= 1")
    if spacing not in SPACINGS:
        raise _fail(path, f"vary.{key}.spacing", spacing, f"one of {SPACINGS}")
    if spacing == "log":
        if start <= 0 or stop <= 0:
            raise _fail(path, f"vary.{key}", dict(spec), "start > 0 and stop > 0 for a log "
                        "spacing")
        values = np.geomspace(start, stop, num)
    else:
        values = np.linspace(start, stop, num)
    # 12 significant digits: 0.9500000000000001 becomes 0.95 in the notebook and the CSV.
    return [float(f"{v:.12g}") for v in values]


def _parameters_cell_names(notebook: Path) -> set[str]:
    """Names assigned in the cell tagged ``parameters``.

    papermill's inspection skips annotated assignments it cannot parse, such as
    ``x: float | None = None``; those names are still parameters it injects over.
    """
    import nbformat

    nb = nbformat.read(notebook, as_version=4)
    names: set[str] = set()
    for cell in nb.cells:
        if cell.cell_type == "code" and "parameters" in cell.metadata.get("tags", []):
            try:
                tree = ast.parse(cell.source)
            except SyntaxError:
                continue
            for node in tree.body:
                if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
                    names.add(node.target.id)
                elif isinstance(node, ast.Assign):
                    names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names


def _inspect(path: Path, notebook: Path) -> dict[str, _Expected]:
    import papermill

    try:
        infos = papermill.inspect_notebook(str(notebook))
    except Exception as exc:
        raise _fail(path, "notebook", str(notebook), f"a readable notebook ({exc})") from exc
    expected = {name: _expected_type(info) for name, info in infos.items()}
    for name in _parameters_cell_names(notebook) - set(expected):
        expected[name] = _ANY
    if not expected:
        raise _fail(path, "notebook", str(notebook), "a notebook with a code cell tagged "
                    "'parameters'")
    if RESULTS_PARAMETER not in expected:
        raise _fail(path, "notebook", str(notebook), f"a notebook with a '{RESULTS_PARAMETER}' "
                    "parameter, where it writes its scalar results as JSON")
    return expected


def _parameter_expected(path: Path, table: str, key: str,
                        known: Mapping[str, _Expected]) -> _Expected:
    if key == RESULTS_PARAMETER:
        raise _fail(path, f"{table}.{key}", key, "no results_path: the sweep sets it for "
                    "every point")
    if key not in known:
        raise _fail(path, f"{table}.{key}", key, "a parameter of the notebook's 'parameters' "
                    f"cell: one of {sorted(set(known) - {RESULTS_PARAMETER})}")
    return known[key]


def load_sweep(path: str | Path, root: str | Path | None = None) -> SweepSpec:
    """Read and check a sweep specification (TOML).

    Parameters
    ----------
    path : str or pathlib.Path
        The specification file (format: see the module docstring).
    root : str or pathlib.Path, optional
        Folder that relative notebook paths are resolved against; default the repository
        root.

    Returns
    -------
    SweepSpec

    Raises
    ------
    SweepError
        Unreadable TOML, an unknown key or notebook, a parameter the notebook does not
        have, an empty list, zipped lists of unequal lengths, a value of another type than
        the notebook's default, a non-finite number. Nothing has run.
    """
    path = Path(path)
    root = Path(root).resolve() if root is not None else _repo_root()
    data = read_toml(path, SweepError, "the sweep specification")

    unknown = set(data) - _TOP_KEYS
    if unknown:
        key = sorted(unknown)[0]
        raise _fail(path, key, data[key], f"one of the keys {sorted(_TOP_KEYS)}")
    if "notebook" not in data:
        raise _fail(path, "notebook", None, "the path of the notebook to run")
    nb_text = data["notebook"]
    if not isinstance(nb_text, str) or not nb_text.endswith(".ipynb"):
        raise _fail(path, "notebook", nb_text, "a path to an .ipynb file")
    notebook = (root / nb_text).resolve()
    if not notebook.is_file():
        raise _fail(path, "notebook", nb_text, f"an existing notebook (looked for {notebook})")
    mode = data.get("mode", "zip")
    if mode not in MODES:
        raise _fail(path, "mode", mode, f"one of {MODES}")
    description = data.get("description", "")
    if not isinstance(description, str):
        raise _fail(path, "description", description, "a string")
    for table in ("fixed", "vary", "plot"):
        if not isinstance(data.get(table, {}), dict):
            raise _fail(path, table, data[table], f"a table [{table}]")
    raw_fixed, raw_vary = data.get("fixed", {}), data.get("vary", {})
    if not raw_vary:
        raise _fail(path, "vary", raw_vary, "at least one parameter to vary")

    known = _inspect(path, notebook)
    fixed = {}
    for key, value in raw_fixed.items():
        expected = _parameter_expected(path, "fixed", key, known)
        fixed[key] = _check_value(path, f"fixed.{key}", value, expected)

    vary: dict[str, tuple[Any, ...]] = {}
    log_keys = set()
    for key, value in raw_vary.items():
        expected = _parameter_expected(path, "vary", key, known)
        if key in fixed:
            raise _fail(path, f"vary.{key}", value, f"a parameter not also in [fixed] "
                        f"(fixed.{key} = {fixed[key]!r})")
        if isinstance(value, dict):
            values: list[Any] = _expand_range(path, key, value)
            if value.get("spacing") == "log":
                log_keys.add(key)
            if expected.kinds == frozenset({"int"}):
                if not all(v.is_integer() for v in values):
                    raise _fail(path, f"vary.{key}", value, "a range of whole numbers (the "
                                "notebook's default is an int)")
                values = [int(v) for v in values]
        elif isinstance(value, list):
            values = value
        else:
            raise _fail(path, f"vary.{key}", value, "a list of values or a range "
                        "{start, stop, num, spacing}")
        if not values:
            raise _fail(path, f"vary.{key}", value, "a non-empty list of values")
        vary[key] = tuple(_check_value(path, f"vary.{key}[{i}]", v, expected)
                          for i, v in enumerate(values))
    if mode == "zip":
        lengths = {k: len(v) for k, v in vary.items()}
        if len(set(lengths.values())) > 1:
            raise _fail(path, "vary", lengths, 'lists of one length for mode = "zip" '
                        '(or mode = "grid" for every combination)')

    plot = data.get("plot", {})
    unknown = set(plot) - _PLOT_KEYS
    if unknown:
        key = sorted(unknown)[0]
        raise _fail(path, f"plot.{key}", plot[key], f"one of the keys {sorted(_PLOT_KEYS)}")
    plot_x = plot.get("x", next(iter(vary)))
    if plot_x not in vary:
        raise _fail(path, "plot.x", plot_x, f"one of the varied parameters {list(vary)}")
    plot_y = plot.get("y", [])
    if not isinstance(plot_y, list) or not all(isinstance(y, str) for y in plot_y):
        raise _fail(path, "plot.y", plot_y, "a list of result names")
    logx = plot.get("logx", plot_x in log_keys)
    if not isinstance(logx, bool):
        raise _fail(path, "plot.logx", logx, "true or false")
    return SweepSpec(name=path.stem, path=path.resolve(), notebook=notebook, root=root,
                     mode=mode, fixed=fixed, vary=vary, plot_x=plot_x, plot_y=tuple(plot_y),
                     logx=logx, description=description)


# --------------------------------------------------------------------------- one point


def _normalised(obj: Any) -> str:
    return json.dumps(obj, sort_keys=True, default=str)


def _is_complete(out_dir: Path, label: str, parameters: Mapping[str, Any]) -> bool:
    """Both outputs exist and the executed notebook ran with these parameters.

    A point whose parameters changed since (an edited specification) is not complete.
    """
    nb_path, json_path = out_dir / f"{label}.ipynb", out_dir / f"{label}.json"
    if not (nb_path.is_file() and json_path.is_file()):
        return False
    try:
        meta = read_json(nb_path).get("metadata", {}).get("papermill", {})
    except (OSError, ValueError):
        return False
    # results_path names this folder; a folder moved whole keeps its points.
    ran = dict(meta.get("parameters") or {})
    ran.pop(RESULTS_PARAMETER, None)
    due = {k: v for k, v in parameters.items() if k != RESULTS_PARAMETER}
    return _normalised(ran) == _normalised(due)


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
    renamed to ``LABEL.ipynb`` once it has run through and written
    ``parameters["results_path"]``; a notebook that raises is kept as
    ``LABEL.failed.ipynb``. An interruption removes the temporary file and the results.

    Returns
    -------
    dict
        ``{"label", "status": "ok" | "failed", "error"}``.
    """
    import papermill
    from papermill.exceptions import PapermillExecutionError

    from .run_notebooks import local_kernel_config

    os.environ.setdefault("MPLBACKEND", "Agg")
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    final, failed = out / f"{label}.ipynb", out / f"{label}.failed.ipynb"
    results = Path(parameters[RESULTS_PARAMETER])
    results.unlink(missing_ok=True)   # a stale file from an interrupted run proves nothing
    point_dir = str(out / label)
    if any(_mentions(v, point_dir) for k, v in parameters.items() if k != RESULTS_PARAMETER):
        Path(point_dir).mkdir(exist_ok=True)   # {point_dir} was used
    fd, tmp_name = tempfile.mkstemp(prefix=f".{label}.", suffix=".tmp.ipynb", dir=out)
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
        if error:
            results.unlink(missing_ok=True)
            if tmp.is_file() and tmp.stat().st_size > 0:
                os.replace(tmp, failed)
            return {"label": label, "status": "failed", "error": error}
        os.replace(tmp, final)
        failed.unlink(missing_ok=True)
        return {"label": label, "status": "ok", "error": ""}
    except BaseException:
        results.unlink(missing_ok=True)
        raise
    finally:
        tmp.unlink(missing_ok=True)


# --------------------------------------------------------------------------- local pool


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
    signal.signal(signal.SIGINT, _on_worker_sigint)
    threading.Thread(target=_watch_parent, args=(os.getppid(),), daemon=True).start()


def _watch_parent(parent: int, every: float = 1.0) -> None:
    # A sweep killed outright (SIGKILL) would leave its workers running points nobody
    # collects: stop like on a Ctrl-C once the parent has gone.
    while os.getppid() == parent:
        time.sleep(every)
    os.kill(os.getpid(), signal.SIGINT)


def _pool_point(*args: Any) -> dict[str, Any]:
    global _busy
    _busy = True
    try:
        outcome = run_point(*args)
    except _Interrupted:
        outcome = None
    finally:
        _busy = False
    if _interrupted:
        # The interrupt may surface inside the kernel client as an ordinary error: then
        # run_point kept a failed notebook that says nothing about the point. Leave at once
        # rather than return to the pool's loop and start another point.
        if outcome is not None and outcome["status"] != "ok":
            (Path(args[1]) / f"{args[2]}.failed.ipynb").unlink(missing_ok=True)
        os._exit(_EXIT_INTERRUPTED)
    return outcome


def _run_local(tasks: Sequence[tuple[Any, ...]], n_workers: int,
               on_done: Callable[[dict[str, Any]], None]) -> None:
    # spawn: a fresh interpreter per worker, so no thread of this process (tqdm's monitor,
    # a Dask client) is forked half-way.
    ctx = multiprocessing.get_context("spawn")
    pool = cf.ProcessPoolExecutor(max_workers=n_workers, mp_context=ctx,
                                  initializer=_init_worker)
    futures = {pool.submit(_pool_point, *t): t[2] for t in tasks}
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
        return {"label": label, "status": "failed",
                "error": _one_line(f"worker lost: {type(exc).__name__}: {exc}")}


def _sees(*paths: str) -> bool:
    return all(os.path.exists(p) for p in paths)


def _check_shared_filesystem(client: Any, notebook: str, out_dir: str) -> None:
    """Every worker must see the notebook and the output folder at the client's paths."""
    # Workers joining later (an adaptive cluster) are not checked; a point that cannot
    # read its notebook there fails with its error in the summary.
    seen = client.run(_sees, notebook, out_dir)
    blind = sorted(w for w, ok in seen.items() if not ok)
    if blind:
        raise FileNotFoundError(f"workers {blind} do not see {notebook} or {out_dir}: a sweep "
                                "on a cluster needs a filesystem shared at the same paths")


def _run_dask(tasks: Sequence[tuple[Any, ...]], address: str,
              on_done: Callable[[dict[str, Any]], None]) -> None:
    from dask.distributed import Client, as_completed

    try:
        client = Client(address, set_as_default=False)
    except OSError as exc:
        raise ConnectionError(f"scheduler = {address!r}: cannot reach the Dask scheduler "
                              f"({exc}); expected tcp://host:port of a running one") from exc
    with client:
        _check_shared_filesystem(client, tasks[0][0], tasks[0][1])
        futures = {}
        for t in tasks:
            fut = client.submit(run_point, *t, pure=False,
                                key=f"ndva-sweep-{t[2]}-{os.getpid()}-{time.time_ns()}")
            futures[fut] = t[2]
        try:
            for fut in as_completed(list(futures), loop=client.loop):
                on_done(_result_of(fut, futures[fut]))
        except BaseException:
            # A point already running finishes on its worker (and its outputs are whole);
            # the queued ones are dropped.
            client.cancel(list(futures))
            raise


# --------------------------------------------------------------------------- summary


def _scalars(path: Path) -> dict[str, Any]:
    try:
        data = read_json(path)
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict):
        return {}
    return {k: v for k, v in data.items()
            if v is None or isinstance(v, (bool, int, float, str))}


def _cell(value: Any) -> Any:
    return json.dumps(value) if isinstance(value, (list, dict)) else value


def _duration(nb_path: Path) -> float:
    try:
        seconds = read_json(nb_path)["metadata"]["papermill"]["duration"]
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
        if outcome["status"] == "ok":
            row["duration_s"] = _duration(out_dir / f"{label}.ipynb")
            scalars = _scalars(out_dir / f"{label}.json")
            for key, value in scalars.items():
                if key in point and _same(value, point[key]):
                    continue   # the notebook echoes a varied parameter
                column = f"result_{key}" if key in row or key in _SUMMARY_COLUMNS else key
                row[column] = value
                if column not in result_keys:
                    result_keys.append(column)
        rows.append(row)
    columns = ["point", *spec.vary, "status", "error", "duration_s", *sorted(result_keys)]
    return pd.DataFrame(rows).reindex(columns=columns)


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-9, abs_tol=0.0)
    return _normalised(a) == _normalised(b)


def _x_values(series: pd.Series) -> pd.Series:
    """Abscissa: one-element lists (``seeds = [3]``) as their element."""
    def scalar(v: Any) -> Any:
        if isinstance(v, str) and v.startswith("["):
            items = json.loads(v)
            return items[0] if len(items) == 1 else v
        return v
    return series.map(scalar)


# Lines of one quantity: QUANTITY_dva, QUANTITY_ndva, then any other QUANTITY_word.
_LINE_LABELS = {"dva": "DVA", "ndva": "NDVA", "table1": "NDVA (Table 1)",
                "none": "no absorber"}


def _lines(stem: str, numeric: Sequence[str]) -> list[tuple[str, str]]:
    words = [c[len(stem) + 1:] for c in numeric if c.startswith(stem + "_")]
    words = [w for w in words if w and "_" not in w]
    order = sorted(words, key=lambda w: (w not in ("dva", "ndva"), w != "dva", w))
    return [(f"{stem}_{w}", _LINE_LABELS.get(w, w)) for w in order]


def _panels(df: pd.DataFrame, spec: SweepSpec) -> list[tuple[str, list[tuple[str, str]]]]:
    """Panels of the summary plot: (title, [(column, label), ...]).

    ``spec.plot_y`` names the quantities; by default every ``X`` with both ``X_dva`` and
    ``X_ndva`` results, then every other numeric result on its own.
    """
    reserved = {*_SUMMARY_COLUMNS, *spec.vary}
    numeric = [c for c in df.columns if c not in reserved
               and pd.api.types.is_numeric_dtype(df[c]) and not pd.api.types.is_bool_dtype(df[c])
               and df[c].notna().any()]
    stems = list(spec.plot_y)
    if not stems:
        paired = sorted(c[:-5] for c in numeric
                        if c.endswith("_ndva") and c[:-5] + "_dva" in numeric)
        covered = {col for st in paired for col, _ in _lines(st, numeric)}
        stems = paired + [c for c in numeric if c not in covered]
    panels = []
    for stem in stems:
        lines = _lines(stem, numeric)
        if stem in numeric:
            lines = [(stem, stem), *lines] if lines else [(stem, stem)]
        if lines:
            panels.append((stem, lines))
    return panels[:_MAX_PANELS]


def _log_axis(ax: Any, x: pd.Series, max_ticks: int = 7) -> None:
    """Log abscissa ticked at the swept values (0.25, 0.5, 1, 2, 4), not at powers of ten."""
    from matplotlib.ticker import FixedLocator, FuncFormatter, NullFormatter

    ax.set_xscale("log")
    values = np.unique(x[x > 0].to_numpy(dtype=float))
    if len(values):
        step = math.ceil(len(values) / max_ticks)
        ax.xaxis.set_major_locator(FixedLocator(values[::step]))
        ax.xaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:.3g}"))
        ax.xaxis.set_minor_formatter(NullFormatter())


def plot_summary(df: pd.DataFrame, spec: SweepSpec, path: str | Path) -> Path:
    """Plot the sweep's results against ``spec.plot_x`` to ``path`` (PNG), atomically.

    One panel per quantity; the ``X_dva``, ``X_ndva`` (and ``X_table1``, ...) results of
    one quantity ``X`` share a panel. In a grid sweep the other varied parameters give one
    line each. Failed points are gaps, marked by a dotted line.
    """
    from matplotlib.figure import Figure

    path = Path(path)
    ok = df[df["status"] == "ok"].copy()
    panels = _panels(ok, spec) if len(ok) else []
    n = max(len(panels), 1)
    ncols = min(n, 3)
    nrows = math.ceil(n / ncols)
    fig = Figure(figsize=(4.2 * ncols, 3.2 * nrows), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    x_name = spec.plot_x
    df = df.copy()
    df["_x"] = _x_values(df[x_name])
    others = [k for k in spec.vary if k != x_name] if spec.mode == "grid" else []
    groups = list(df.groupby(others, sort=False)) if others else [((), df)]
    failed_x = pd.to_numeric(df.loc[df["status"] != "ok", "_x"], errors="coerce").dropna()
    for ax, (title, lines) in zip(axes, panels, strict=False):
        for i, xf in enumerate(failed_x):
            ax.axvline(xf, color="tab:red", ls=":", lw=1, label="failed" if i == 0 else None)
        for (column, label), style in zip(lines, itertools.cycle(_STYLES), strict=False):
            for key, group in groups:
                key = key if isinstance(key, tuple) else (key,)
                suffix = ", ".join(f"{k}={v}" for k, v in zip(others, key, strict=True))
                y = group[column].where(group["status"] == "ok")
                ax.plot(group["_x"], y, style, ms=4,
                        label=f"{label}, {suffix}" if suffix else label)
        ax.set_title(title)
        ax.set_xlabel(x_name)
        if spec.logx:
            _log_axis(ax, pd.to_numeric(df["_x"], errors="coerce").dropna())
        ax.grid(True, alpha=0.3)
        if len(lines) > 1 or others or len(failed_x):
            ax.legend(fontsize="small")
    for ax in axes[len(panels):]:
        ax.set_axis_off()
    if not panels:
        axes[0].text(0.5, 0.5, "no numeric results", ha="center", va="center")
    n_failed = int((df["status"] != "ok").sum())
    fig.suptitle(f"sweep {spec.name}: {len(df) - n_failed} ok, {n_failed} failed")
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format="png", dpi=120)
        os.replace(tmp, path)
    finally:
        Path(tmp).unlink(missing_ok=True)
    return path


# --------------------------------------------------------------------------- the sweep


def _remove_stale_temporaries(out_dir: Path) -> None:
    # Left by a run killed with SIGKILL; never under a final name, removed here.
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
    tasks = []
    for i in range(spec.n_points):
        label, params = spec.label(i), spec.parameters(i, out)
        if _is_complete(out, label, params):
            outcomes[label] = {"label": label, "status": "ok", "error": ""}
        else:
            tasks.append((str(spec.notebook), str(out), label, params, KERNEL_NAME))
    n_reused = len(outcomes)
    start = time.perf_counter()
    bar = tqdm(total=spec.n_points, initial=n_reused, desc=spec.name, unit="point",
               disable=not progress, file=sys.stderr)

    def on_done(outcome: dict[str, Any]) -> None:
        outcomes[outcome["label"]] = outcome
        bar.update(1)
        if outcome["status"] != "ok":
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
    plot_summary(df, spec, out / "summary.png")
    df.attrs.update(n_run=len(tasks), n_reused=n_reused, out_dir=str(out),
                    seconds=round(time.perf_counter() - start, 1),
                    scheduler=address or f"local processes ({n_workers or os.cpu_count()})")
    return df


# --------------------------------------------------------------------------- CLI


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.sweep SPEC.toml [--scheduler ADDR] [--workers N] [--out DIR]``.

    Exit status: 0 every point ok, 1 some point failed, 2 nothing ran (a bad
    specification, an unreachable scheduler), 130 interrupted.
    """
    parser = argparse.ArgumentParser(
        prog="python -m ndva_study.sweep",
        description="Run a parameter sweep of a study notebook (one papermill execution "
                    "per point, resumable). Outputs: build/sweeps/NAME/.")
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
    except OSError as exc:   # an unreachable scheduler, workers without the shared files
        print(f"error: {exc}", file=sys.stderr)
        return _EXIT_SPEC
    failed = df[df["status"] != "ok"]
    out = Path(df.attrs["out_dir"])
    print(f"{spec.name}: {len(df)} points, {len(df) - len(failed)} ok, {len(failed)} failed "
          f"({df.attrs['n_run']} run, {df.attrs['n_reused']} done before) in "
          f"{df.attrs['seconds']} s on {df.attrs['scheduler']} -> {out / 'summary.csv'}")
    for _, row in failed.iterrows():
        print(f"  point {row['point']}: {row['error']}", file=sys.stderr)
    return _EXIT_FAILED if len(failed) else 0


if __name__ == "__main__":
    from ndva_study.sweep import main as _main

    sys.exit(_main())
