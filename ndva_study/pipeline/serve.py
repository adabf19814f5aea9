"""Start the study's Jupyter servers: JupyterLab on the notebooks, Voilà on the explorer.

``make lab`` and ``make explore`` call :func:`main`; the browser tests build the same
command lines with :func:`lab_command` and :func:`explore_command`, so what is tested is
what a reader starts. Both servers

* listen on 127.0.0.1 only, and ask for a token (JupyterLab generates one, Voilà with
  ``--token``; both print the URL with it);
* run their kernels over IPC, as every kernel of the study does
  (:data:`ndva_study.pipeline.notebooks.KERNEL_TRANSPORT`);
* fetch nothing from the internet when a page is opened (see ``_CSP`` for Voilà);
* start as root too: JupyterLab refuses root without ``--allow-root``, which is added
  only when the user is root (the usual case inside a container).

Usage: ``python -m ndva_study.pipeline.serve {lab,explore} [extra server arguments ...]``
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence
from pathlib import Path

from ..paths import NOTEBOOKS
from .notebooks import KERNEL_TRANSPORT

__all__ = ["EXPLORER_NOTEBOOK", "LOOPBACK", "NOTEBOOKS_DIR", "explore_command",
           "lab_command", "main"]

LOOPBACK = "127.0.0.1"
NOTEBOOKS_DIR = NOTEBOOKS
EXPLORER_NOTEBOOK = NOTEBOOKS_DIR / "08_explore.ipynb"


# Voila 0.5's page template links FontAwesome's stylesheet from cdn.jsdelivr.net. The
# explorer shows no icon, and a page served on 127.0.0.1 should not reach out to the
# internet when it is opened, so stylesheets may come from the server itself only; the
# browser then refuses that one link without a network request. frame-ancestors is the
# Jupyter server's own default, kept.
_CSP = "frame-ancestors 'self'; style-src 'self' 'unsafe-inline'"


def _is_root() -> bool:
    return hasattr(os, "geteuid") and os.geteuid() == 0


def _common(app: str, port: int | None, open_browser: bool) -> list[str]:
    args = [f"--KernelManager.transport={KERNEL_TRANSPORT}"]
    if port is not None:
        # A test chose this free port: a silent move to another would hide a clash.
        args += [f"--{app}.port={_port(port)}", f"--{app}.port_retries=0"]
    if not open_browser:
        args.append("--no-browser")
    return args


def _port(port: int) -> int:
    if isinstance(port, bool) or not isinstance(port, int) or not 0 < port < 65536:
        raise ValueError(f"port: expected a whole number in 1..65535, got {port!r}")
    return port


def _token(token: str) -> str:
    if not isinstance(token, str) or len(token) < 16 or not token.isalnum():
        raise ValueError(f"token: expected at least 16 letters or digits, got {token!r}")
    return token


def lab_command(notebooks_dir: str | Path = NOTEBOOKS_DIR, *, port: int | None = None,
                token: str | None = None, open_browser: bool = True,
                expose_app: bool = False) -> list[str]:
    """The command line of JupyterLab on ``notebooks_dir``, bound to 127.0.0.1.

    Parameters
    ----------
    notebooks_dir : str or Path
        The folder JupyterLab opens (its root: nothing above it is served).
    port : int, optional
        A fixed port with no retries; default JupyterLab's own choice (8888 or the next
        free one).
    token : str, optional
        A fixed token (at least 16 letters or digits); default a random one that
        JupyterLab generates and prints in the URL.
    open_browser : bool
        Whether JupyterLab opens a browser on the URL.
    expose_app : bool
        Expose the application as ``window.jupyterapp`` (the browser tests read the
        notebook model through it).

    Returns
    -------
    list of str
    """
    root = Path(notebooks_dir).resolve()
    if not root.is_dir():
        raise ValueError(f"notebooks_dir: expected an existing folder, got {str(root)!r}")
    cmd = [sys.executable, "-m", "jupyterlab", f"--ServerApp.ip={LOOPBACK}",
           f"--ServerApp.root_dir={root}", *_common("ServerApp", port, open_browser)]
    if token is not None:
        cmd.append(f"--IdentityProvider.token={_token(token)}")
    if expose_app:
        cmd.append("--LabApp.expose_app_in_browser=True")
    if _is_root():
        cmd.append("--allow-root")
    return cmd


def explore_command(notebook: str | Path = EXPLORER_NOTEBOOK, *, port: int | None = None,
                    token: str | None = None, open_browser: bool = True) -> list[str]:
    """The command line of Voilà serving ``notebook`` as a standalone page on 127.0.0.1.

    Parameters
    ----------
    notebook : str or Path
        The notebook to serve (default ``notebooks/08_explore.ipynb``); its kernel runs in
        the notebook's folder.
    port : int, optional
        A fixed port with no retries; default Voilà's 8866 or the next free one.
    token : str, optional
        A fixed token (at least 16 letters or digits); default a random one that Voilà
        generates and prints in the URL.
    open_browser : bool
        Whether Voilà opens a browser on the URL.

    Returns
    -------
    list of str
    """
    path = Path(notebook).resolve()
    if not path.is_file() or path.suffix != ".ipynb":
        raise ValueError(f"notebook: expected an existing .ipynb file, got {str(path)!r}")
    cmd = [sys.executable, "-m", "voila", str(path), f"--Voila.ip={LOOPBACK}",
           *_common("Voila", port, open_browser),
           f"--Voila.tornado_settings={{'headers': {{'Content-Security-Policy': {_CSP!r}}}}}"]
    cmd.append("--token" if token is None else f"--token={_token(token)}")
    return cmd


def main(argv: Sequence[str] | None = None) -> int:
    """Replace this process by JupyterLab (``lab``) or Voilà (``explore``).

    Parameters
    ----------
    argv : sequence of str, optional
        ``lab`` or ``explore``, then arguments for the server (default ``sys.argv[1:]``).

    Returns
    -------
    int
        2 for a usage error; otherwise the process is replaced and nothing returns.
    """
    args = list(sys.argv[1:] if argv is None else argv)
    if not args or args[0] not in ("lab", "explore"):
        print("usage: python -m ndva_study.pipeline.serve {lab,explore} [server arguments ...]",
              file=sys.stderr)
        return 2
    cmd = lab_command() if args[0] == "lab" else explore_command()
    cmd += args[1:]
    print(" ".join(cmd), flush=True)
    os.execv(cmd[0], cmd)
    return 0  # pragma: no cover (execv does not return)


if __name__ == "__main__":
    raise SystemExit(main())
