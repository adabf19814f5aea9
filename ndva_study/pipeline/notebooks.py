"""Execute the study's notebooks in order with papermill (``make figures``).

Each notebook is executed in its own folder with the ``python3`` kernel, written to a
temporary file and renamed over itself only when it ran through, so a failed run never
leaves a half-executed notebook behind. Timestamps papermill and nbclient add to the
metadata are removed afterwards: a rerun of unchanged code then changes no byte of the
committed notebooks except where an output really changed.

With ``--jobs N`` up to N notebooks run at once, each kernel with an equal share of the
cores for numba (``NUMBA_NUM_THREADS``, passive OpenMP waits), in the order given except
that a notebook waits for those its metadata names under ``ndva_study.after``
(:func:`notebook_after`: notebook 03 writes the GA results that 04, 05, 06 and 08 read).
No result depends on the thread count (the kernels' split is bit for bit neutral), so the
notebooks come out the same as run one by one.

Usage: ``python -m ndva_study.pipeline.notebooks notebooks/01_model.ipynb [...] [-p name value]
[--jobs N]``
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import multiprocessing
import os
import sys
import time
import uuid
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import nbformat
import papermill as pm
from traitlets.config import Config

from ..io import write_text_atomic

__all__ = ["METADATA_KEY", "execute_notebook", "local_kernel_config", "main", "next_ready",
           "notebook_after", "notebook_parameters", "strip_volatile_metadata"]

#: The notebook metadata key of the study's own entries (``after``: a list of notebook
#: file names, in the same folder, whose outputs this one reads).
METADATA_KEY = "ndva_study"

_VOLATILE_CELL_KEYS = ("execution", "papermill")
# Widget models get fresh random ids on every run; their saved state is no result.
_VOLATILE_NOTEBOOK_KEYS = ("papermill", "widgets")
#: How the study's kernels talk to their client. Every kernel it starts (make figures,
#: sweeps, nbval) runs on the machine of the process that starts it, so Unix-domain
#: sockets in Jupyter's runtime folder replace TCP ports: nothing listens on the network,
#: and ipykernel's warning about unencrypted TCP has no cause.
KERNEL_TRANSPORT = "ipc"


_MAX_SOCKET_PATH = 100   # Unix-domain socket paths are limited to 107 bytes on Linux


def local_kernel_config() -> Config:
    """Traitlets configuration for one kernel started on this machine (IPC transport).

    Pass it as ``config=`` to :func:`papermill.execute_notebook` (it reaches nbclient's
    kernel manager) or to a :class:`jupyter_client.KernelManager`; use a new one for each
    kernel. The sockets get an absolute, unique path prefix in Jupyter's runtime folder:
    jupyter_client's default prefix is relative, and a kernel started in another working
    folder than its client would then listen where the client does not look.

    Raises
    ------
    ValueError
        If Jupyter's runtime folder (``JUPYTER_RUNTIME_DIR``) is too long a path for a
        Unix-domain socket.
    """
    from jupyter_core.paths import jupyter_runtime_dir
    from jupyter_core.utils import ensure_dir_exists

    runtime = jupyter_runtime_dir()
    prefix = os.path.join(runtime, f"ndva-{uuid.uuid4().hex}")
    if len(prefix) + 3 > _MAX_SOCKET_PATH:
        raise ValueError(f"JUPYTER_RUNTIME_DIR: {runtime!r} is too long for kernel sockets; "
                         f"expected a folder path of at most {_MAX_SOCKET_PATH - 41} characters")
    ensure_dir_exists(runtime, mode=0o700)
    return Config({"KernelManager": {"transport": KERNEL_TRANSPORT, "ip": prefix}})


def strip_volatile_metadata(nb: nbformat.NotebookNode) -> nbformat.NotebookNode:
    """Remove run timestamps, durations and widget state from a notebook (in place; returned).

    Parameters
    ----------
    nb : nbformat.NotebookNode
        The notebook; its ``papermill`` and ``widgets`` metadata and each cell's
        ``execution`` and ``papermill`` metadata are removed.

    Returns
    -------
    nbformat.NotebookNode
        ``nb``.
    """
    for key in _VOLATILE_NOTEBOOK_KEYS:
        nb.metadata.pop(key, None)
    for cell in nb.cells:
        for key in _VOLATILE_CELL_KEYS:
            cell.metadata.pop(key, None)
    return nb


def notebook_parameters(path: str | Path) -> dict[str, Any]:
    """The parameters of a notebook's ``parameters`` cell, by papermill's inspection.

    Parameters
    ----------
    path : str or pathlib.Path
        The notebook.

    Returns
    -------
    dict
        By name, papermill's description of each parameter (``name``, ``default``,
        ``inferred_type_name``, ``help``).
    """
    return dict(pm.inspect_notebook(str(path)))


def notebook_after(path: str | Path) -> tuple[Path, ...]:
    """The notebooks whose outputs a notebook reads: its ``ndva_study.after`` metadata.

    Parameters
    ----------
    path : str or pathlib.Path
        The notebook.

    Returns
    -------
    tuple of pathlib.Path
        Absolute paths, in the notebook's folder; empty without the entry.

    Raises
    ------
    ValueError
        If the entry is not a list of notebook file names.
    """
    path = Path(path).resolve()
    entry = nbformat.read(path, as_version=4).metadata.get(METADATA_KEY, {}).get("after", [])
    if not isinstance(entry, list) or not all(
            isinstance(n, str) and n.endswith(".ipynb") and "/" not in n for n in entry):
        raise ValueError(f"{path.name}: metadata {METADATA_KEY}.after = {entry!r}; expected a "
                         f"list of notebook file names in its folder")
    return tuple(path.parent / n for n in entry)


def next_ready(pending: Sequence[Path], done: set[Path],
               after: Mapping[Path, Sequence[Path]]) -> Path | None:
    """The first pending notebook whose ``after`` notebooks are all done, or None.

    Only the notebooks of the run count: one named in ``after`` that is neither pending nor
    done is not waited for (its committed outputs are read).

    Parameters
    ----------
    pending : sequence of pathlib.Path
        The notebooks not started yet, in the run's order.
    done : set of pathlib.Path
        The notebooks that ran through.
    after : mapping of pathlib.Path to sequence of pathlib.Path
        Per notebook of the run (pending, running or done), :func:`notebook_after`.

    Returns
    -------
    pathlib.Path or None
    """
    for nb in pending:
        # ``after`` has every notebook of the run: one not in it is not waited for.
        if all(d in done or d not in after for d in after.get(nb, ())):
            return nb
    return None


def _threads_env(jobs: int) -> dict[str, str]:
    """numba's threads and OpenMP's waits for one of ``jobs`` kernels run at once."""
    if jobs <= 1:
        return {}
    return {"NUMBA_NUM_THREADS": str(max(1, (os.cpu_count() or 1) // jobs)),
            "OMP_WAIT_POLICY": "PASSIVE"}


def _run_one(path: Path, parameters: dict[str, Any], env: dict[str, str]) -> float:
    """Run one notebook in a worker process with ``env`` for its kernel; seconds taken."""
    os.environ.update(env)
    t = time.perf_counter()
    execute_notebook(path, parameters)
    return time.perf_counter() - t


def execute_notebook(path: str | Path, parameters: dict[str, Any] | None = None,
                     output: str | Path | None = None, progress: bool = False) -> Path:
    """Run one notebook with papermill; the result replaces ``output`` (default: itself).

    The notebook runs in its own folder with the ``python3`` kernel; run timestamps are
    removed from the result (:func:`strip_volatile_metadata`).

    Parameters
    ----------
    path : str or pathlib.Path
        The notebook.
    parameters : dict, optional
        Values for names of its ``parameters`` cell.
    output : str or pathlib.Path, optional
        Where the executed notebook goes; default ``path`` itself. It is replaced only
        when the notebook ran through.
    progress : bool
        Show papermill's progress bar.

    Returns
    -------
    pathlib.Path
        The executed notebook's absolute path.

    Raises
    ------
    ValueError
        For a parameter the notebook's ``parameters`` cell does not define (papermill
        itself would only warn and run the notebook with its defaults).
    papermill.PapermillExecutionError
        If a cell raises; ``output`` is then left as it was.
    """
    path = Path(path).resolve()
    known = notebook_parameters(path)
    for key, value in (parameters or {}).items():
        if key not in known:
            raise ValueError(f"{path.name}: unknown parameter {key}={value!r}; expected one "
                             f"of {sorted(known)}")
    output = path if output is None else Path(output).resolve()
    tmp = output.with_name(f".{output.stem}.running.ipynb")
    try:
        pm.execute_notebook(str(path), str(tmp), parameters=parameters or {},
                            kernel_name="python3", cwd=str(path.parent),
                            progress_bar=progress, log_output=False,
                            config=local_kernel_config())
        nb = strip_volatile_metadata(nbformat.read(tmp, as_version=4))
        write_text_atomic(output, nbformat.writes(nb) + "\n")
    finally:
        tmp.unlink(missing_ok=True)
    return output


def main(argv: list[str] | None = None) -> int:
    """``python -m ndva_study.pipeline.notebooks NOTEBOOK [...] [-p NAME VALUE] [--jobs N]``.

    Runs the notebooks in the order given, each with the ``-p`` parameters it defines, up
    to ``N`` at once, each after the notebooks its metadata names (:func:`next_ready`); the
    first failure starts no other notebook, and those running finish.

    Parameters
    ----------
    argv : list of str, optional
        Command-line arguments without the program name; None reads ``sys.argv[1:]``.

    Returns
    -------
    int
        Exit status: 0 every notebook ran, 1 a cell raised, 2 a parameter that no
        notebook defines (nothing ran).
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("notebooks", nargs="+", type=Path)
    parser.add_argument("-p", "--parameter", nargs=2, action="append", default=[],
                        metavar=("NAME", "VALUE"),
                        help="papermill parameter for every notebook (value parsed as YAML)")
    parser.add_argument("-j", "--jobs", type=int, default=1,
                        help="notebooks run at once (default 1), each waiting for the "
                             f"notebooks its {METADATA_KEY}.after metadata names")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs: expected a positive whole number, got {args.jobs}")
    import yaml

    params = {k: yaml.safe_load(v) for k, v in args.parameter}
    notebooks = [nb.resolve() for nb in args.notebooks]
    # A parameter goes to the notebooks that define it; one that none defines is an error.
    known = {nb: notebook_parameters(nb) for nb in notebooks}
    for key, value in params.items():
        if not any(key in k for k in known.values()):
            print(f"unknown parameter {key}={value!r}: no notebook among "
                  f"{[str(nb) for nb in args.notebooks]} defines it", file=sys.stderr)
            return 2
    after = {nb: notebook_after(nb) for nb in notebooks}
    label = {nb: str(arg) for nb, arg in zip(notebooks, args.notebooks, strict=True)}
    env = _threads_env(args.jobs)
    t0 = time.perf_counter()
    pending, done, failed = list(notebooks), set(), False
    # Processes, not threads: each notebook's client and kernel start apart, with the
    # environment its kernel inherits.
    with cf.ProcessPoolExecutor(args.jobs, mp_context=multiprocessing.get_context("spawn")) \
            as pool:
        running: dict[cf.Future, Path] = {}
        while pending or running:
            while not failed and len(running) < args.jobs:
                nb = next_ready(pending, done, after)
                if nb is None:
                    break
                pending.remove(nb)
                print(f"[{len(done) + len(running) + 1}/{len(notebooks)}] {label[nb]} ...",
                      flush=True)
                running[pool.submit(_run_one, nb, {k: v for k, v in params.items()
                                                   if k in known[nb]}, env)] = nb
            if not running:
                break
            finished, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
            for fut in finished:
                nb = running.pop(fut)
                try:
                    seconds = fut.result()
                except pm.PapermillExecutionError as exc:
                    print(f"{label[nb]}: failed in cell {exc.exec_count}: {exc.ename}: "
                          f"{exc.evalue}", file=sys.stderr)
                    failed = True
                    continue
                done.add(nb)
                print(f"[{len(done)}/{len(notebooks)}] {label[nb]} done in {seconds:.0f} s",
                      flush=True)
    if failed or pending:
        return 1
    print(f"all {len(notebooks)} notebooks in {time.perf_counter() - t0:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
