"""JupyterLab as ``make lab`` starts it: open notebook 01, run every cell, no error.

The notebook runs in a copy (its figures go to the copy's folder, not to figures/), with
the repository's data beside it; the server is started from
:func:`ndva_study.pipeline.serve.lab_command`, the same command line as ``make lab``, on a free
loopback port with a token, and shut down through its API.
"""

from __future__ import annotations

import shutil
import time
import urllib.request

import pytest

from ndva_study.pipeline.serve import lab_command

from .conftest import ROOT

NOTEBOOK = "01_model.ipynb"
RUN_TIMEOUT = 300

# The notebook's state from JupyterLab's own model (window.jupyterapp): the kernel's
# status, each code cell's execution count and its error outputs.
_STATE = """
const app = window.jupyterapp;
const panel = app && app.shell.currentWidget;
if (!panel || !panel.content || !panel.content.model || !panel.sessionContext) return null;
const kernel = panel.sessionContext.session && panel.sessionContext.session.kernel;
const cells = panel.content.model.cells;
const out = {kernel: kernel ? kernel.status : 'none', counts: [], errors: [],
             path: panel.context.path};
for (let i = 0; i < cells.length; i++) {
  const c = cells.get(i);
  if (c.type !== 'code') continue;
  out.counts.push(c.executionCount);
  for (let j = 0; j < c.outputs.length; j++) {
    const o = c.outputs.get(j).toJSON();
    if (o.output_type === 'error') out.errors.push(`cell ${i}: ${o.ename}: ${o.evalue}`);
  }
}
return out;
"""


def _menu(driver, top: str, item: str) -> None:
    """Click ``top`` in JupyterLab's menu bar, then ``item`` in the menu it opens."""
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support import expected_conditions as EC
    from selenium.webdriver.support.ui import WebDriverWait

    wait = WebDriverWait(driver, 30)
    wait.until(EC.element_to_be_clickable(
        (By.XPATH, f"//li[contains(@class,'lm-MenuBar-item')]"
                   f"[.//div[contains(@class,'lm-MenuBar-itemLabel')][text()='{top}']]"))).click()
    wait.until(EC.element_to_be_clickable(
        (By.XPATH, f"//li[contains(@class,'lm-Menu-item')]"
                   f"[.//div[contains(@class,'lm-Menu-itemLabel')][text()='{item}']]"))).click()


def _wait_for(driver, predicate, timeout: float, what: str):
    end = time.monotonic() + timeout
    state = None
    while time.monotonic() < end:
        state = driver.execute_script(_STATE)
        if state is not None and predicate(state):
            return state
        time.sleep(0.5)
    pytest.fail(f"JupyterLab: {what} within {timeout:.0f} s; last state {state}", pytrace=False)


def test_jupyterlab_runs_notebook_01_without_an_error(chrome, serve, tmp_path):
    work = tmp_path / "study"
    (work / "notebooks").mkdir(parents=True)
    shutil.copy(ROOT / "notebooks" / NOTEBOOK, work / "notebooks" / NOTEBOOK)
    (work / "data").symlink_to(ROOT / "data", target_is_directory=True)
    server = serve(lambda port, token: [
        *lab_command(work / "notebooks", port=port, token=token, open_browser=False,
                     expose_app=True),
        # Nothing to fetch from the network: no news, no update check.
        "--LabApp.news_url=None", "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate",
    ], "/api/status", cwd=work)
    assert f"http://127.0.0.1:{server.port}/lab" in server.log.read_text(errors="replace")

    chrome.get(f"{server.base}/lab/tree/{NOTEBOOK}?token={server.token}")
    _wait_for(chrome, lambda s: s["kernel"] == "idle" and s["path"] == NOTEBOOK, 120,
              "the notebook did not open with an idle kernel")
    _menu(chrome, "Edit", "Clear Outputs of All Cells")
    cleared = _wait_for(chrome, lambda s: all(c is None for c in s["counts"]), 30,
                        "clearing the outputs did not reset the execution counts")
    assert len(cleared["counts"]) >= 5, cleared
    _menu(chrome, "Run", "Run All Cells")
    # Run All stops at a failing cell, so an error also ends the wait.
    state = _wait_for(
        chrome, lambda s: s["kernel"] == "idle"
        and (all(c is not None for c in s["counts"]) or s["errors"]),
        RUN_TIMEOUT, "Run All Cells did not finish")
    state = _wait_for(chrome, lambda s: s["kernel"] == "idle", 30, "the kernel stayed busy")
    assert state["errors"] == [], "cells failed in JupyterLab:\n" + "\n".join(state["errors"])
    assert state["counts"] == sorted(state["counts"]) and None not in state["counts"], state
    # The figures the new run drew, as the page shows them.
    widths = chrome.execute_script(
        "return Array.from(document.querySelectorAll('.jp-OutputArea-output img'))"
        ".map(i => i.naturalWidth);")
    assert widths and all(w > 0 for w in widths), widths

    req = urllib.request.Request(f"{server.base}/api/shutdown", method="POST",
                                 headers={"Authorization": f"token {server.token}"})
    with urllib.request.urlopen(req, timeout=30) as r:
        assert r.status in (200, 202, 204)
    assert server.process.wait(timeout=60) == 0, server.log_tail()
