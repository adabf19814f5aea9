"""The command lines of make lab and make explore: loopback, token, IPC, root."""

from __future__ import annotations

import pytest

from ndva_study.pipeline import serve
from ndva_study.pipeline.notebooks import KERNEL_TRANSPORT


@pytest.mark.parametrize(("uid", "allow_root"), [(0, True), (1000, False)])
def test_lab_allows_root_only_for_root(monkeypatch, uid, allow_root):
    monkeypatch.setattr(serve.os, "geteuid", lambda: uid)
    cmd = serve.lab_command()
    assert ("--allow-root" in cmd) is allow_root
    assert cmd[1:3] == ["-m", "jupyterlab"]
    assert "--ServerApp.ip=127.0.0.1" in cmd
    assert f"--ServerApp.root_dir={serve.NOTEBOOKS_DIR}" in cmd
    assert f"--KernelManager.transport={KERNEL_TRANSPORT}" in cmd
    # No token given: JupyterLab makes a random one and prints it in the URL.
    assert not any("token" in a for a in cmd)


def test_lab_with_a_fixed_port_and_token(tmp_path):
    cmd = serve.lab_command(tmp_path, port=8123, token="0123456789abcdef", open_browser=False,
                            expose_app=True)
    for arg in ("--ServerApp.port=8123", "--ServerApp.port_retries=0", "--no-browser",
                "--IdentityProvider.token=0123456789abcdef",
                "--LabApp.expose_app_in_browser=True", f"--ServerApp.root_dir={tmp_path}"):
        assert arg in cmd


def test_explore_serves_the_explorer_on_loopback_with_a_token():
    cmd = serve.explore_command()
    assert cmd[1:4] == ["-m", "voila", str(serve.EXPLORER_NOTEBOOK)]
    assert serve.EXPLORER_NOTEBOOK.name == "08_explore.ipynb"
    assert "--Voila.ip=127.0.0.1" in cmd and "--token" in cmd
    assert f"--KernelManager.transport={KERNEL_TRANSPORT}" in cmd
    csp = [a for a in cmd if "Content-Security-Policy" in a]
    assert len(csp) == 1 and "style-src 'self'" in csp[0]
    assert "--token=0123456789abcdef" in serve.explore_command(token="0123456789abcdef")


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"port": 0}, r"port: expected a whole number in 1..65535, got 0"),
    ({"port": "8888"}, r"port: expected a whole number in 1..65535, got '8888'"),
    ({"token": "short"}, r"token: expected at least 16 letters or digits, got 'short'"),
    ({"token": "x" * 15 + "!"}, r"token: expected at least 16 letters or digits"),
])
def test_bad_ports_and_tokens_are_refused(kwargs, message):
    with pytest.raises(ValueError, match=message):
        serve.lab_command(**kwargs)
    with pytest.raises(ValueError, match=message):
        serve.explore_command(**kwargs)


def test_missing_folders_and_notebooks_are_refused(tmp_path):
    with pytest.raises(ValueError, match=r"notebooks_dir: expected an existing folder, got"):
        serve.lab_command(tmp_path / "nope")
    (tmp_path / "a.txt").write_text("x")
    with pytest.raises(ValueError, match=r"notebook: expected an existing .ipynb file, got"):
        serve.explore_command(tmp_path / "a.txt")


def test_main_needs_lab_or_explore(capsys):
    assert serve.main([]) == 2
    assert serve.main(["report"]) == 2
    assert "usage: python -m ndva_study.pipeline.serve {lab,explore}" in capsys.readouterr().err
