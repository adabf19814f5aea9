"""The rendered report (``make report``) as a reader's browser shows it, offline.

Every page of ``build/report/`` is opened from disk (file://, as a reader opens it):
each image must have loaded, each equation must have been typeset by the bundled
MathJax, no resource may come from anywhere but the report itself, no script may log an
error, and every internal link must reach an existing file and, for ``#anchor`` links,
an element with that id. The landing page's screenshot is saved as
``build/report_landing.png``.
"""

from __future__ import annotations

import os
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

from .conftest import ROOT, missing

REPORT = Path(os.environ.get("NDVA_REPORT_DIR", ROOT / "build" / "report")).resolve()
SCREENSHOT = ROOT / "build" / "report_landing.png"

_PAGE_STATE = """
const done = arguments[arguments.length - 1];
const ready = (window.MathJax && MathJax.startup && MathJax.startup.promise)
    ? MathJax.startup.promise : Promise.resolve();
ready.then(() => {
  const imgs = Array.from(document.images).map(i => ({
      src: i.currentSrc || i.src, complete: i.complete, width: i.naturalWidth}));
  const maths = Array.from(document.querySelectorAll('.math'));
  done({
    imgs: imgs,
    math: maths.length,
    typeset: maths.filter(m => m.querySelector('mjx-container')).length,
    mathErrors: document.querySelectorAll('mjx-merror').length,
    links: Array.from(document.querySelectorAll('a[href]')).map(a => a.href),
    ids: Array.from(document.querySelectorAll('[id], a[name]')).map(e => e.id || e.name),
    resources: performance.getEntriesByType('resource').map(r => r.name),
  });
});
"""


def _pages() -> list[Path]:
    if not (REPORT / "index.html").is_file():
        missing(f"{REPORT / 'index.html'} not found: run `make report` first")
    return sorted(p for p in REPORT.rglob("*.html") if "_static" not in p.relative_to(REPORT).parts)


def _scroll_through(driver) -> None:
    """Scroll each image into view, as a reader would, so none is left unrequested."""
    driver.execute_script("for (const i of document.images) i.scrollIntoView();"
                          "window.scrollTo(0, 0);")


def test_every_page_renders_with_its_images_equations_and_links(chrome, console_errors):
    pages = _pages()
    assert len(pages) >= 10, f"expected the landing page, chapters and reference pages, got {pages}"
    chrome.set_script_timeout(60)
    ids: dict[Path, set[str]] = {}
    links: list[tuple[Path, str]] = []
    problems: list[str] = []
    chapters_with_math = 0
    for page in pages:
        name = page.relative_to(REPORT)
        chrome.get(page.as_uri())
        _scroll_through(chrome)
        state = chrome.execute_async_script(_PAGE_STATE)
        if page == REPORT / "index.html":
            SCREENSHOT.parent.mkdir(parents=True, exist_ok=True)
            chrome.save_screenshot(str(SCREENSHOT))
        for img in state["imgs"]:
            if not (img["complete"] and img["width"] > 0):
                problems.append(f"{name}: image not loaded: {img['src']}")
        if state["math"] != state["typeset"] or state["mathErrors"]:
            problems.append(f"{name}: {state['typeset']} of {state['math']} equations typeset, "
                            f"{state['mathErrors']} MathJax errors")
        chapters_with_math += bool(state["math"]) and name.parts[0] == "notebooks"
        for url in state["resources"]:
            if not url.startswith(("file://", "data:", "blob:")):
                problems.append(f"{name}: fetched from outside the report: {url}")
        problems += [f"{name}: console error: {m}" for m in console_errors(chrome)]
        ids[page] = set(state["ids"])
        links += [(page, url) for url in state["links"]]
    internal = 0
    for page, url in links:
        parts = urlsplit(url)
        if parts.scheme in ("http", "https", "mailto"):
            continue
        if parts.scheme != "file":
            problems.append(f"{page.relative_to(REPORT)}: unexpected link {url}")
            continue
        internal += 1
        target = Path(unquote(parts.path))
        if not target.is_file():
            problems.append(f"{page.relative_to(REPORT)}: broken link {url}")
        elif parts.fragment and target.suffix == ".html":
            anchors = ids.get(target)
            if anchors is not None and unquote(parts.fragment) not in anchors:
                problems.append(f"{page.relative_to(REPORT)}: no anchor #{parts.fragment} "
                                f"in {target.relative_to(REPORT)}")
    assert not problems, "\n".join(problems)
    assert internal > 50, f"expected the navigation's links between chapters, found {internal}"
    assert chapters_with_math >= 3, "expected typeset equations in several chapters"
    assert SCREENSHOT.stat().st_size > 10_000


def test_every_notebook_is_a_chapter_and_the_record_pages_exist():
    _pages()
    notebooks = sorted([*(p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb")),
                        "reading_chain"])
    chapters = sorted(p.stem for p in (REPORT / "notebooks").glob("*.html"))
    assert chapters == notebooks
    for page, text in (("verdicts.html", "not reproduced"), ("license.html", "MIT License"),
                       ("citation.html", "cff-version")):
        assert text in (REPORT / page).read_text(encoding="utf-8"), page
    index = (REPORT / "index.html").read_text(encoding="utf-8")
    assert "What the study finds" in index
    assert "notebooks/05_replication.html" in index


@pytest.mark.parametrize("page", ["index.html", "notebooks/04_figures.html"])
def test_pages_show_the_stored_figures(page):
    _pages()
    html = (REPORT / page).read_text(encoding="utf-8")
    assert html.count("<img") >= 4, f"{page}: expected the study's figures"
