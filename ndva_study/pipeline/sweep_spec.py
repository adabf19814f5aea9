"""Parameter sweeps of the study notebooks or functions: one execution per point.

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

Instead of ``notebook``, a specification may name a Python function, exactly one of the
two keys: ``function = "package.module:callable"``. Its keyword parameters play the role
of the notebook's ``parameters`` cell (their defaults and annotations give the types), it
receives ``results_path`` and writes its scalar results there as a JSON object, and it
runs in the worker process itself, without a kernel's start-up: the form for many short
tasks, such as one GA run per reading, variant and seed (``data/sweeps/readings_ga.toml``).

Every ``[vary]`` entry is either a list of values (``seeds = [[0], [1], [2]]``) or a range
``{ start, stop, num, spacing = "linear" | "log" }`` (``num`` points, both ends included;
values rounded to 12 significant digits). With ``mode = "zip"`` the lists are taken
together, point *i* gets the *i*-th value of each (they must have one length); with
``mode = "grid"`` every combination runs (the first key varies slowest). In string values
``{point_dir}`` (a folder for the point's own extra outputs, ``OUT/point_007``),
``{sweep_dir}`` (``OUT``) and ``{root}`` (the repository root) are replaced by absolute
paths; other relative paths are read by the notebook from its own folder, where it runs.

:func:`load_sweep` checks a specification against the notebook's ``parameters`` cell
(:func:`papermill.inspect_notebook`), or the function's signature
(:func:`inspect.signature`), before anything runs: an unknown notebook, function or
parameter, a required parameter of the function left out, an empty list, a value of another
type than the default or a non-finite number raises :class:`SweepError` naming the file,
the key and the value.
"""

from __future__ import annotations

import ast
import dataclasses
import importlib
import inspect
import itertools
import math
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import SweepError
from ..io import read_toml
from ..paths import ROOT

__all__ = [
    "KERNEL_NAME",
    "MODES",
    "RESULTS_PARAMETER",
    "SPACINGS",
    "SUMMARY_COLUMNS",
    "SweepSpec",
    "load_sweep",
    "resolve_function",
]

KERNEL_NAME = "python3"


RESULTS_PARAMETER = "results_path"


MODES = ("zip", "grid")


SPACINGS = ("linear", "log")


_TOP_KEYS = {"notebook", "function", "description", "mode", "fixed", "vary", "plot"}


_RANGE_KEYS = {"start", "stop", "num", "spacing"}


_PLOT_KEYS = {"x", "y", "logx"}


SUMMARY_COLUMNS = ("point", "status", "error", "duration_s")


@dataclass(frozen=True)
class SweepSpec:
    """A validated sweep: a notebook or a function, fixed parameters and the points to run.

    Parameters
    ----------
    name : str
        The sweep's name (the specification file's stem); outputs go to
        ``build/sweeps/NAME/`` by default.
    path : pathlib.Path
        The specification file.
    notebook : pathlib.Path or None
        Absolute path of the notebook to execute; None for a sweep of a function.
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
    function : str
        ``"package.module:callable"`` of a sweep of a function (called with each point's
        parameters as keywords, in the worker process); empty for a sweep of a notebook.
    """

    name: str
    path: Path
    notebook: Path | None
    root: Path
    mode: str
    fixed: dict[str, Any]
    vary: dict[str, tuple[Any, ...]]
    plot_x: str
    plot_y: tuple[str, ...] = ()
    logx: bool = False
    description: str = ""
    function: str = ""
    points: tuple[dict[str, Any], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        names = list(self.vary)
        columns = [self.vary[k] for k in names]
        combos = zip(*columns, strict=True) if self.mode == "zip" else itertools.product(*columns)
        object.__setattr__(self, "points", tuple(dict(zip(names, c, strict=True))
                                                 for c in combos))

    @property
    def n_points(self) -> int:
        """Number of points (notebook executions or function calls)."""
        return len(self.points)

    def default_out_dir(self) -> Path:
        """``ROOT/build/sweeps/NAME``."""
        return self.root / "build" / "sweeps" / self.name

    def label(self, index: int) -> str:
        """File stem of point ``index``: ``point_007``.

        Parameters
        ----------
        index : int
            The point, from 0; zero-padded to at least three digits.

        Returns
        -------
        str
        """
        width = max(3, len(str(self.n_points - 1)))
        return f"point_{index:0{width}d}"

    def parameters(self, index: int, out_dir: str | Path) -> dict[str, Any]:
        """Every parameter passed to the notebook (or function) for point ``index``.

        The fixed and varied parameters with their placeholders filled in, and
        ``results_path``, the absolute path of the point's JSON.

        Parameters
        ----------
        index : int
            The point, from 0.
        out_dir : str or pathlib.Path
            The sweep's output folder, which ``{point_dir}``, ``{sweep_dir}`` and
            ``results_path`` refer to.

        Returns
        -------
        dict
            Parameter values by name, for papermill or as the function's keywords.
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
        raise _fail(path, key, value, f"{expected.describe()}, like the default")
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


def resolve_function(text: str) -> Callable[..., Any]:
    """The callable that ``"package.module:callable"`` names, imported.

    Parameters
    ----------
    text : str
        A module importable where the sweep runs, a colon, and a (dotted) attribute of it.

    Returns
    -------
    callable

    Raises
    ------
    ValueError
        If ``text`` is not of that form, or names something that is not callable.
    ImportError
        If the module cannot be imported.
    AttributeError
        If the module has no such attribute.
    """
    module_name, sep, attribute = text.partition(":") if isinstance(text, str) else ("", "", "")
    if not (sep and module_name and attribute):
        raise ValueError(f"function = {text!r}: expected 'package.module:callable'")
    obj: Any = importlib.import_module(module_name)
    for part in attribute.split("."):
        obj = getattr(obj, part)
    if not callable(obj):
        raise ValueError(f"function = {text!r}: names a {type(obj).__name__}, expected a "
                         "callable")
    return obj


def _inspect_function(path: Path, text: Any) -> tuple[dict[str, _Expected], set[str]]:
    """The function's keyword parameters and their types, and those without a default."""
    if not isinstance(text, str):
        raise _fail(path, "function", text, "'package.module:callable' as a string")
    try:
        signature = inspect.signature(resolve_function(text))
    except (ImportError, AttributeError, ValueError, TypeError) as exc:
        raise _fail(path, "function", text, "an importable 'package.module:callable' "
                    f"({type(exc).__name__}: {exc})") from exc
    expected, required = {}, set()
    for name, p in signature.parameters.items():
        if p.kind is inspect.Parameter.POSITIONAL_ONLY:
            raise _fail(path, "function", text, f"a function of keyword parameters ({name!r} "
                        "is positional-only)")
        if p.kind in (inspect.Parameter.VAR_POSITIONAL, inspect.Parameter.VAR_KEYWORD):
            continue   # a sweep names every parameter it passes
        annotation = p.annotation
        if annotation is inspect.Parameter.empty:
            annotation = "None"
        elif not isinstance(annotation, str):   # a module without postponed annotations
            annotation = inspect.formatannotation(annotation)
        if p.default is inspect.Parameter.empty:
            required.add(name)
        # The same rules as a notebook's parameters: the annotation, else the default.
        expected[name] = _expected_type({"inferred_type_name": annotation,
                                         "default": "" if p.default is inspect.Parameter.empty
                                         else repr(p.default)})
    if RESULTS_PARAMETER not in expected:
        raise _fail(path, "function", text, f"a function with a '{RESULTS_PARAMETER}' "
                    "parameter, where it writes its scalar results as JSON")
    return expected, required - {RESULTS_PARAMETER}


def _parameter_expected(path: Path, table: str, key: str, known: Mapping[str, _Expected],
                        where: str) -> _Expected:
    if key == RESULTS_PARAMETER:
        raise _fail(path, f"{table}.{key}", key, "no results_path: the sweep sets it for "
                    "every point")
    if key not in known:
        raise _fail(path, f"{table}.{key}", key, f"a parameter of {where}: one of "
                    f"{sorted(set(known) - {RESULTS_PARAMETER})}")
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
        Unreadable TOML, an unknown key, notebook or function, both ``notebook`` and
        ``function`` or neither, a parameter the notebook or function does not have, a
        required parameter of the function left out, an empty list, zipped lists of
        unequal lengths, a value of another type than the default, a non-finite number.
        Nothing has run.
    """
    path = Path(path)
    root = Path(root).resolve() if root is not None else ROOT
    data = read_toml(path, SweepError, "the sweep specification")

    unknown = set(data) - _TOP_KEYS
    if unknown:
        key = sorted(unknown)[0]
        raise _fail(path, key, data[key], f"one of the keys {sorted(_TOP_KEYS)}")
    targets = [k for k in ("notebook", "function") if k in data]
    if len(targets) != 1:
        raise _fail(path, " and ".join(targets) or "notebook", [data[k] for k in targets],
                    "exactly one of notebook (the path of the notebook to run) and function "
                    "('package.module:callable')")
    notebook: Path | None = None
    function = ""
    required: set[str] = set()
    if "notebook" in data:
        nb_text = data["notebook"]
        if not isinstance(nb_text, str) or not nb_text.endswith(".ipynb"):
            raise _fail(path, "notebook", nb_text, "a path to an .ipynb file")
        notebook = (root / nb_text).resolve()
        if not notebook.is_file():
            raise _fail(path, "notebook", nb_text,
                        f"an existing notebook (looked for {notebook})")
    else:
        function = data["function"]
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

    if notebook is not None:
        known, where = _inspect(path, notebook), "the notebook's 'parameters' cell"
    else:
        (known, required), where = _inspect_function(path, function), f"the function {function}"
    fixed = {}
    for key, value in raw_fixed.items():
        expected = _parameter_expected(path, "fixed", key, known, where)
        fixed[key] = _check_value(path, f"fixed.{key}", value, expected)

    vary: dict[str, tuple[Any, ...]] = {}
    log_keys = set()
    for key, value in raw_vary.items():
        expected = _parameter_expected(path, "vary", key, known, where)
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
                                "parameter is an int)")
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
    missing = sorted(required - set(fixed) - set(vary))
    if missing:
        raise _fail(path, f"fixed.{missing[0]}", None, f"a value for {function}'s parameter "
                    f"{missing[0]!r}, which has no default (in [fixed] or [vary])")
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
                     logx=logx, description=description, function=function)
