"""The live explorer as ``make explore`` serves it, in headless Chromium.

Voilà is started as ``make explore`` starts it (``python -m ndva_study.pipeline.serve
explore``, :func:`ndva_study.pipeline.serve.serve_command`) on a free loopback port with a
token. The tests

* start it with an empty numba cache (a reader who skipped ``make env``'s warm-up): the
  controls must show while numba compiles, before the first result, the status must say
  that it compiles and count, and once the first result is there a move of the
  rotor-speed slider must redraw the bars within :data:`REDRAW_SECONDS`;
* start it with the cache as ``make explore`` leaves it on a fresh clone (``make env``
  fills it): the controls must show within :data:`CONTROLS_SECONDS` of opening the page;
  then type every kind of bad value into the fields and expect the answer beside the
  field, the old bars gone, and no "nan" anywhere;
* check that the page refers to no other host and logs no console error, and that Ctrl-C
  leaves no runtime file behind.

The page after the first result is saved as ``build/explorer.png``.
"""

from __future__ import annotations

import os
import signal
import statistics
import time
import urllib.request
from urllib.parse import urlsplit

import pytest

from ndva_study.pipeline.serve import serve_command

from .conftest import ROOT

#: The issue's bounds (on the 2-core build machine): controls after opening the page, and
#: a redraw after a control is released.
CONTROLS_SECONDS = 10.0
REDRAW_SECONDS = 0.5
#: A cold numba cache compiles for 10-35 s on 2 idle cores; a loaded machine takes longer.
FIRST_RESULT_SECONDS = 240.0

_STATE = """
const q = s => document.querySelector(s);
const visible = e => !!e && e.getClientRects().length > 0;
const svg = q('.ndva-figure svg.ndva-bars');
const readout = q('.ndva-rotor-speed-factor .widget-readout');
const messages = {};
for (const e of document.querySelectorAll('[class*="ndva-message-"]')) {
  const key = Array.from(e.classList).find(c => c.startsWith('ndva-message-'));
  messages[key.slice('ndva-message-'.length)] = e.textContent;
}
const fields = {};
for (const e of document.querySelectorAll('.ndva-explorer input[type="text"]')) {
  const box = e.closest('[class*="ndva-"]');
  const key = Array.from(box.classList).find(c => c.startsWith('ndva-') && c !== 'ndva-explorer');
  fields[key.slice('ndva-'.length)] = e.value;
}
return {
  controls: visible(q('.ndva-zeta1 input')) && visible(q('.ndva-rotor-speed-factor')),
  status: q('.ndva-status') ? q('.ndva-status').textContent : null,
  compiling: !!q('.ndva-status .ndva-compiling'),
  bpf: q('.ndva-bpf-attenuation') ? q('.ndva-bpf-attenuation').textContent : null,
  figure: visible(svg) ? svg.outerHTML : null,
  readout: readout ? (readout.value || readout.textContent) : null,
  messages: messages,
  fields: fields,
  widgetErrors: document.querySelectorAll('.ndva-error').length,
  stderr: Array.from(document.querySelectorAll(
      '[data-mime-type="application/vnd.jupyter.stderr"]')).map(e => e.textContent),
  text: document.body.innerText,
};
"""

# Every address the page refers to: what it loaded, what its elements point at, what its
# inline scripts would import, what its styles would fetch, and the URLs of its
# configuration. (Comments in the bundled styles name other sites too: not references.)
_ADDRESSES = r"""
const urls = performance.getEntriesByType('resource').map(r => r.name);
for (const e of document.querySelectorAll('[href], [src]')) {
  urls.push(e.getAttribute('href') || e.getAttribute('src'));
}
const grab = (text, re) => { for (const m of text.matchAll(re)) urls.push(m[1]); };
for (const s of document.querySelectorAll('script')) {
  grab(s.textContent, /(?:import\s*\(\s*|from\s+)["'`](https?:\/\/[^"'`]+)/g);
}
for (const s of document.querySelectorAll('style')) {
  grab(s.textContent, /(?:url\(\s*["']?|@import\s+["'])(https?:\/\/[^"')\s]+)/g);
}
const config = document.getElementById('jupyter-config-data');
if (config) grab(config.textContent, /"(https?:\/\/[^"]+)"/g);
return urls;
"""


def _explorer(serve, **env: str):
    return serve(lambda port, token: serve_command(
        "explore", "--no-browser", f"--port={port}", "--Voila.port_retries=0",
        f"--token={token}"), "/login", env=env)


def _wait(driver, predicate, timeout: float, what: str, every: float = 0.05,
          server=None) -> dict:
    end = time.monotonic() + timeout
    state: dict = {}
    while time.monotonic() < end:
        state = driver.execute_script(_STATE)
        if predicate(state):
            return state
        time.sleep(every)
    pytest.fail(f"explorer: {what} within {timeout:.0f} s; last state "
                f"{ {k: v for k, v in state.items() if k not in ('figure', 'text')} }"
                + (f"\nserver log:\n{server.log_tail()}" if server else ""), pytrace=False)


def _problems(state: dict) -> list[str]:
    problems = [f"stderr output: {t[:300]}" for t in state["stderr"]]
    for word in ("Traceback", "There was an error when executing cell", "nan"):
        if word in state["text"]:
            problems.append(f"the page shows {word!r}")
    return problems


def _outside(server, driver) -> list[str]:
    """Addresses of the page (:data:`_ADDRESSES`) anywhere but on its own server."""
    return sorted({u for u in driver.execute_script(_ADDRESSES)
                   if urlsplit(u).scheme not in ("", "data", "blob")
                   and not u.startswith(server.base)})


def _open(chrome, server) -> float:
    # Without the token the page sends a reader to the login form, and runs no kernel.
    with urllib.request.urlopen(f"{server.base}/", timeout=10) as r:
        assert "/login" in r.geturl()
    t = time.monotonic()
    chrome.get(f"{server.base}/?token={server.token}")
    return t


def _drag(chrome, offset: int) -> None:
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By

    handle = chrome.find_element(By.CSS_SELECTOR, ".ndva-rotor-speed-factor .noUi-handle")
    ActionChains(chrome).click_and_hold(handle).move_by_offset(offset, 0).release().perform()


def test_a_cold_start_shows_the_controls_at_once_then_redraws_quickly(chrome, serve,
                                                                      console_errors,
                                                                      tmp_path):
    t_command = time.monotonic()
    server = _explorer(serve, NUMBA_CACHE_DIR=str(tmp_path / "empty-numba-cache"))
    url_seconds = time.monotonic() - t_command
    t_open = _open(chrome, server)
    shown = _wait(chrome, lambda s: s["controls"], 60, "the controls did not appear",
                  server=server)
    controls_seconds = time.monotonic() - t_open
    # While numba compiles, not after: the controls come before the first result.
    assert shown["figure"] is None, "the controls appeared only with the first result"
    # The first steady state compiles; meanwhile the page says so and counts.
    compiling = _wait(chrome, lambda s: bool(s["figure"]) or (
        s["compiling"] and "functions compiled" in s["status"]), 60,
        "the status did not say that numba compiles")
    assert compiling["figure"] is None and "Compiling the fast path" in compiling["status"], (
        compiling["status"])
    ready = _wait(chrome, lambda s: s["figure"] and s["bpf"], FIRST_RESULT_SECONDS,
                  "the first result did not arrive", every=0.5)
    first_seconds = time.monotonic() - t_open
    assert not _problems(ready), _problems(ready)
    assert "periodic" in ready["status"] and not ready["widgetErrors"]
    (ROOT / "build").mkdir(exist_ok=True)
    chrome.save_screenshot(str(ROOT / "build" / "explorer.png"))

    # Each release of the slider: the time until the bars and the number change.
    redraws, state = [], ready
    for offset in (-40, 40, -20):
        before = state
        _drag(chrome, offset)
        t0 = time.monotonic()
        state = _wait(chrome, lambda s, b=before: s["bpf"] != b["bpf"]
                      and s["figure"] not in (None, b["figure"]), 30,
                      "the attenuation at the BPF and the bars did not change")
        redraws.append(time.monotonic() - t0)
        assert float(state["readout"]) != float(before["readout"])
        assert not _problems(state), _problems(state)
    assert statistics.median(redraws) <= REDRAW_SECONDS, f"redraws took {redraws} s"

    assert console_errors(chrome) == []
    assert _outside(server, chrome) == []
    print(f"explorer: URL {url_seconds:.1f} s after the command, controls "
          f"{controls_seconds:.1f} s and the first (cold) result {first_seconds:.1f} s after "
          f"the page was opened; redraws {', '.join(f'{t:.2f}' for t in redraws)} s")


# (field, text typed, words expected beside it)
_BAD_SETTINGS = [
    ("zeta1", "-0.1", "-0.1 is out of range; expected 0 ≤ ζ1 < 1"),
    ("zeta1", "5", "5 is out of range; expected 0 ≤ ζ1 < 1"),
    ("zeta1", "abc", "'abc' is not a number"),
    ("F-bpf", "1e9", "1e9 is out of range; expected 0 ≤ F0 ≤ 1e7 N"),
    ("F-bpf", "NaN", "'NaN' is not a finite number"),
    ("F-8rev", "inf", "'inf' is not a finite number"),
]


def _type(chrome, field: str, text: str) -> None:
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.webdriver.support import expected_conditions as EC
    from selenium.webdriver.support.ui import WebDriverWait

    # A field is enabled by the kernel (typed-in absorber): wait for that, not for luck.
    box = WebDriverWait(chrome, 15).until(EC.element_to_be_clickable(
        (By.CSS_SELECTOR, f".ndva-{field} input")))
    box.send_keys(Keys.CONTROL, "a")
    box.send_keys(text, Keys.ENTER)


def _beside(chrome, field: str) -> bool:
    """Whether the field's message sits on the field's row, to its right."""
    return chrome.execute_script(f"""
        const f = document.querySelector('.ndva-{field} input').getBoundingClientRect();
        const m = document.querySelector('.ndva-message-{field}').getBoundingClientRect();
        return m.width > 0 && m.left >= f.right - 1 && m.top < f.bottom && m.bottom > f.top;
    """)


def _choose(chrome, label: str) -> None:
    from selenium.webdriver.common.by import By
    from selenium.webdriver.support.ui import Select

    Select(chrome.find_element(By.CSS_SELECTOR, ".ndva-absorber select")).select_by_visible_text(
        label)


def test_bad_values_are_answered_beside_their_fields(chrome, serve, console_errors):
    from ndva_study import explorer as ex

    server = _explorer(serve)
    t_open = _open(chrome, server)
    _wait(chrome, lambda s: s["controls"], 60, "the controls did not appear", server=server)
    controls_seconds = time.monotonic() - t_open
    assert controls_seconds <= CONTROLS_SECONDS, (
        f"the controls took {controls_seconds:.1f} s after the page was opened")
    good = _wait(chrome, lambda s: s["figure"] and s["bpf"], FIRST_RESULT_SECONDS,
                 "the first result did not arrive", every=0.25)
    # Typed values are shown to 4 significant figures.
    assert good["fields"]["m2"] == "18.92" and good["fields"]["zeta1"] == "0.005"

    def answered(field: str, text: str, words: str) -> dict:
        _type(chrome, field, text)
        key = field.replace("-", "_")
        state = _wait(chrome, lambda s: words in s["messages"].get(field, "")
                      and s["figure"] is None, 15,
                      f"{key} = {text!r}: no message {words!r} beside the field, or the old "
                      f"bars still shown")
        assert _beside(chrome, field), f"{key}: the message is not beside the field"
        assert state["fields"][field] == text, "the typed text was changed (clamped?)"
        assert not _problems(state), _problems(state)
        return state

    for field, text, words in _BAD_SETTINGS:
        old = good["fields"][field]
        answered(field, text, words)
        _type(chrome, field, old)
        _wait(chrome, lambda s, f=field: s["figure"] and not s["messages"][f], 15,
              f"{field}: the bars did not come back with the old value")

    # An absorber typed in: Eq. (8) names the coefficient at fault.
    _choose(chrome, ex.TYPED_IN)
    state = answered("a5", "-1e20", "a5 = -1e20 < 0 makes k_eff")
    assert state["messages"]["a3"] == "", "a3 is blamed for a5"
    _type(chrome, "a5", "2.45e14")
    answered("a3", "-1e12", "a3 = -1e12 softens the spring")
    _type(chrome, "a3", "-8.1e9")
    answered("m2", "-1", "-1 is out of range; expected m2 > 0 kg")
    answered("a1", "0", "0 is out of range; expected a1 > 0 N/m")
    _type(chrome, "a1", "2.21e5")
    # Values that cannot be computed: no bars, the reason in words.
    for field, text, words in (("m2", "1e30", "the response diverged"),
                               ("a5", "1e30", "the fast path cannot follow")):
        _type(chrome, field, text)
        state = _wait(chrome, lambda s, w=words: w in (s["status"] or ""), 30,
                      f"{field} = {text}: no reason given in words")
        assert state["figure"] is None and not _problems(state), _problems(state)
        _type(chrome, field, {"m2": "18.92", "a5": "2.45e14"}[field])
    _wait(chrome, lambda s: s["figure"] and "periodic" in s["status"], 30,
          "the typed-in Table 1 NDVA gave no result")

    # A saved GA design is shown to 4 significant figures too.
    label = next(iter(ex.ga_designs()))
    _choose(chrome, label)
    state = _wait(chrome, lambda s: s["fields"]["a1"] != "2.21e5", 15, "the design did not show")
    for key in ("m2", "a1", "a3", "a5"):
        digits = state["fields"][key].lstrip("-").split("e")[0].replace(".", "").lstrip("0")
        assert len(digits) <= 4, (key, state["fields"][key])

    assert console_errors(chrome) == []
    assert _outside(server, chrome) == []

    # Ctrl-C: the terminal signals the whole process group; nothing is left behind.
    runtime = server.own_runtime_dir()
    assert any(runtime.iterdir()), f"expected Voila's files in {runtime}"
    os.killpg(server.process.pid, signal.SIGINT)
    server.process.wait(timeout=60)
    assert not runtime.exists(), sorted(p.name for p in runtime.rglob("*"))
