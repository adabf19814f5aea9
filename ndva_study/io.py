"""Results on disk: written whole or not at all.

Every file the study writes for later use (GA results, sweep summaries, a notebook's
scalar results) goes through :func:`write_json_atomic` or :func:`write_text_atomic`: the
content is written to a temporary file in the same folder, flushed, then renamed over the
target, so an interrupted run never leaves a half-written result. The temporary files come
from :func:`temporary_file`, which gives them the mode of any new file (``0666`` less the
umask), not :func:`tempfile.mkstemp`'s ``0600``: on a shared filesystem the other users
can read the results.
"""

from __future__ import annotations

import json
import math
import os
import platform
import re
import secrets
import tomllib
from collections.abc import Callable
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np

from .errors import DataError

__all__ = ["dump_toml", "package_versions", "read_json", "read_toml", "temporary_file",
           "to_jsonable", "update_marked_block", "write_json_atomic", "write_text_atomic"]

_PACKAGES = ("ndva_study", "numpy", "scipy", "numba", "pymoo", "pandas", "matplotlib")


def package_versions(packages: tuple[str, ...] = _PACKAGES) -> dict[str, str]:
    """Installed versions of the packages a result depends on, plus Python's.

    Parameters
    ----------
    packages : tuple of str
        Distribution names to look up.

    Returns
    -------
    dict of str to str
        ``"python"`` and each name, mapped to its version or ``"not installed"``.
    """
    out = {"python": platform.python_version()}
    for name in packages:
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def to_jsonable(obj: Any) -> Any:
    """Numpy scalars and arrays to plain Python; non-finite floats to None.

    Parameters
    ----------
    obj : object
        Any nesting of dicts, lists, tuples, numpy values, floats and paths; dict keys
        become strings, tuples lists and paths strings.

    Returns
    -------
    object
        The same content, which :func:`json.dumps` accepts with ``allow_nan=False``.
    """
    if isinstance(obj, dict):
        return {str(k): to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [to_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_jsonable(obj.tolist())
    if isinstance(obj, np.generic):
        return to_jsonable(obj.item())
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    if isinstance(obj, Path):
        return str(obj)
    return obj


def temporary_file(folder: str | Path, prefix: str = "", suffix: str = "") -> tuple[int, str]:
    """Create a new file with a name of its own in ``folder``, as :func:`tempfile.mkstemp`.

    Unlike :func:`tempfile.mkstemp`, which makes the file ``0600`` (readable by its owner
    only), the file is created with the mode of any new file, ``0666`` less the umask
    (``0644`` under the usual umask ``022``), so that a result renamed from it stays
    readable by the other users of a shared filesystem. The umask applies as the kernel
    creates the file: nothing reads or changes the process's umask, which threads share.

    Parameters
    ----------
    folder : str or pathlib.Path
        An existing folder, where the file is created.
    prefix, suffix : str
        The start and the end of the file's name; a random part goes between them.

    Returns
    -------
    fd : int
        A descriptor of the file, open for reading and writing; the caller closes it.
    name : str
        The file's path.

    Raises
    ------
    FileExistsError
        If 100 random names in a row were taken (never in practice).
    OSError
        If the folder does not exist or is not writable.
    """
    flags = os.O_RDWR | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0)
    for _ in range(100):
        name = os.path.join(folder, f"{prefix}{secrets.token_hex(8)}{suffix}")
        try:
            return os.open(name, flags, 0o666), name
        except FileExistsError:
            continue
    raise FileExistsError(f"folder = {str(folder)!r}: 100 temporary names in a row were "
                          "taken; expected a free one")


def write_text_atomic(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temporary file and a rename.

    The file gets the mode of any new file, ``0666`` less the umask (see
    :func:`temporary_file`).

    Parameters
    ----------
    path : str or pathlib.Path
        The target; missing parent folders are created.
    text : str
        The content, written as UTF-8.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = temporary_file(path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def update_marked_block(path: str | Path, start: str, end: str,
                        content: str | Callable[[], str], check: bool = False) -> bool:
    """Rewrite (or, with ``check``, compare) the text between two marker lines of a file.

    The README's generated tables live between such markers; everything outside them is
    left as it is.

    Parameters
    ----------
    path : str or pathlib.Path
        The file, which holds ``start`` and, after it, ``end``.
    start, end : str
        The markers, kept in place.
    content : str or callable
        What goes between them (without the markers' newlines), or a function that makes
        it, called only once the markers are found.
    check : bool
        Write nothing; only say whether the file is up to date.

    Returns
    -------
    bool
        Whether the file was (with ``check``: is) up to date.

    Raises
    ------
    DataError
        If the file lacks the markers.
    """
    path = Path(path)
    text = path.read_text(encoding="utf-8")
    pattern = re.compile(re.escape(start) + r".*?" + re.escape(end), re.DOTALL)
    if not pattern.search(text):
        raise DataError(f"{path}: no generated block; expected {start!r} ... {end!r}")
    body = content() if callable(content) else content
    new = pattern.sub(lambda _: f"{start}\n{body}\n{end}", text)
    if new == text:
        return True
    if not check:
        write_text_atomic(path, new)
    return False


def write_json_atomic(path: str | Path, obj: Any) -> Path:
    """Write ``obj`` as indented, key-sorted JSON to ``path`` atomically.

    Parameters
    ----------
    path : str or pathlib.Path
        The target; missing parent folders are created.
    obj : object
        The content, passed through :func:`to_jsonable` first.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    text = json.dumps(to_jsonable(obj), indent=2, sort_keys=True, allow_nan=False) + "\n"
    return write_text_atomic(path, text)


def read_json(path: str | Path) -> Any:
    """Read a JSON file written by :func:`write_json_atomic`.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.

    Returns
    -------
    object
        The parsed content; non-finite floats come back as None.
    """
    return json.loads(Path(path).read_text(encoding="utf-8"))


def read_toml(path: str | Path, error: type[Exception], what: str) -> dict[str, Any]:
    """Parse a TOML input file; an unreadable or invalid file raises ``error`` naming it.

    Parameters
    ----------
    path : str or pathlib.Path
        The file.
    error : type of Exception
        The exception class to raise, e.g. :class:`~ndva_study.errors.ScenarioError`.
    what : str
        What the file is, for the message ("scenario file", "bounds file", ...).

    Returns
    -------
    dict
        The parsed document.

    Raises
    ------
    error
        If the file cannot be read or is not valid TOML.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise error(f"{path}: cannot read {what} ({exc.strerror})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{path}: not valid TOML ({exc})") from None


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return json.dumps(v, ensure_ascii=False)
    if isinstance(v, (int, np.integer)):
        return str(int(v))
    if isinstance(v, (float, np.floating)):
        if not math.isfinite(v):
            raise ValueError(f"dump_toml: expected finite numbers, got {v!r}")
        return repr(float(v))
    if isinstance(v, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise TypeError(f"dump_toml: cannot write {type(v).__name__} {v!r} as TOML")


def dump_toml(doc: dict[str, Any], header: str = "") -> str:
    """TOML text of a document of tables of scalars, strings and lists (one level deep).

    Parameters
    ----------
    doc : dict
        ``{table: {key: value}}``; values are bools, numbers, strings or lists of them.
    header : str
        Comment lines written first (each prefixed with ``#``).

    Returns
    -------
    str
        Text that :func:`tomllib.loads` reads back to ``doc``.
    """
    out = [f"# {line}".rstrip() for line in header.splitlines()]
    if out:
        out.append("")
    for table, rec in doc.items():
        out.append(f"[{table}]")
        out.extend(f"{k} = {_toml_value(v)}" for k, v in rec.items())
        out.append("")
    return "\n".join(out)
