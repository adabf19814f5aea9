"""The live explorer as ``make explore`` serves it: move the rotor speed, see Fig. 7 change.

Voilà is started from :func:`ndva_study.pipeline.serve.explore_command` (the command line of
``make explore``) on a free loopback port with a token. The test drags the rotor-speed
slider as a reader would and checks that the attenuation at the BPF, the drawn bars and
the slider's readout all change, and that the page shows no error. The page after the
change is saved as ``build/explorer.png``.
"""

from __future__ import annotations

import time
import urllib.request
from urllib.parse import unquote

import pytest

from ndva_study.pipeline.serve import explore_command

from .conftest import ROOT

NOTEBOOK = ROOT / "notebooks" / "08_explore.ipynb"

_VOILA_CDN_FONTAWESOME = "https://cdn.jsdelivr.net/npm/@fortawesome/fontawesome-free@"
_STATE = """
const q = s => document.querySelector(s);
const img = q('img.ndva-figure');
let pixels = null;
if (img && img.complete && img.naturalWidth > 0) {
  const c = document.createElement('canvas');
  c.width = img.naturalWidth; c.height = img.naturalHeight;
  c.getContext('2d').drawImage(img, 0, 0);
  pixels = c.toDataURL('image/png');
}
const readout = q('.ndva-rotor-speed-factor .widget-readout');
return {
  bpf: q('.ndva-bpf-attenuation') ? q('.ndva-bpf-attenuation').textContent : null,
  status: q('.ndva-status') ? q('.ndva-status').textContent : null,
  readout: readout ? (readout.value || readout.textContent) : null,
  pixels: pixels,
  widgetErrors: document.querySelectorAll('.ndva-error').length,
  stderr: Array.from(document.querySelectorAll(
      '[data-mime-type="application/vnd.jupyter.stderr"]')).map(e => e.textContent),
  text: document.body.innerText,
};
"""


def _wait(driver, predicate, timeout: float, what: str) -> dict:
    end = time.monotonic() + timeout
    state: dict = {}
    while time.monotonic() < end:
        state = driver.execute_script(_STATE)
        if predicate(state):
            return state
        time.sleep(0.25)
    pytest.fail(f"explorer: {what} within {timeout:.0f} s; last state "
                f"{ {k: v for k, v in state.items() if k not in ('pixels', 'text')} }",
                pytrace=False)


def _no_error(state: dict) -> list[str]:
    problems = [f"stderr output: {t[:300]}" for t in state["stderr"]]
    if state["widgetErrors"]:
        problems.append(f"the explorer reports an error: {state['status']}")
    for word in ("Traceback", "There was an error when executing cell"):
        if word in state["text"]:
            problems.append(f"the page shows {word!r}")
    return problems


def test_moving_the_rotor_speed_changes_the_plotted_attenuation(chrome, serve,
                                                                console_errors):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    server = serve(lambda port, token: explore_command(
        NOTEBOOK, port=port, token=token, open_browser=False), "/login")
    # Without the token the page sends a reader to the login form, and runs no kernel.
    with urllib.request.urlopen(f"{server.base}/", timeout=10) as r:
        assert "/login" in r.geturl()

    t_open = time.monotonic()
    chrome.get(f"{server.base}/?token={server.token}")
    before = _wait(chrome, lambda s: s["bpf"] and s["pixels"] and s["readout"], 120,
                   "the explorer did not appear")
    opened = time.monotonic() - t_open
    assert not _no_error(before), _no_error(before)
    assert "periodic" in before["status"]

    handle = chrome.find_element(By.CSS_SELECTOR, ".ndva-rotor-speed-factor .noUi-handle")
    ActionChains(chrome).click_and_hold(handle).move_by_offset(-40, 0).release().perform()
    t0 = time.monotonic()
    after = _wait(chrome, lambda s: s["bpf"] != before["bpf"]
                  and s["pixels"] not in (None, before["pixels"]), 30,
                  "the attenuation at the BPF and the bars did not change")
    seconds = time.monotonic() - t0
    (ROOT / "build").mkdir(exist_ok=True)
    chrome.save_screenshot(str(ROOT / "build" / "explorer.png"))
    assert float(after["readout"]) < float(before["readout"]), (before["readout"],
                                                                after["readout"])
    assert float(after["bpf"]) != float(before["bpf"])
    assert not _no_error(after), _no_error(after)
    # Voila 0.5's "lab" page template links FontAwesome's stylesheet from a CDN; the
    # server's Content-Security-Policy (ndva_study.pipeline.serve) makes the browser refuse it
    # without a request, and says so on the console. Any other console error fails.
    errors = console_errors(chrome)
    refused = [m for m in errors if _VOILA_CDN_FONTAWESOME in m
               and "violates the following Content Security Policy directive" in m
               and "has been blocked" in m]
    assert [m for m in errors if m not in refused] == []
    fetched = chrome.execute_script(
        "return performance.getEntriesByType('resource').map(r => r.name);")
    outside = [u for u in fetched if not u.startswith((server.base, "data:", "blob:"))
               and not any(unquote(u) in m or u in m for m in refused)]
    assert fetched and not outside, outside
    print(f"explorer ready {opened:.1f} s after the page was opened; rotor speed "
          f"{before['readout']} -> {after['readout']}: BPF attenuation {before['bpf']} % -> "
          f"{after['bpf']} %, page updated in {seconds:.2f} s")
