"""The rendered report (``make report``) as a reader's browser shows it, offline.

Every page of ``build/report/`` is opened from disk (file://, as a reader opens it):
each image must have loaded, each equation must have been typeset by the bundled
MathJax, no resource may come from anywhere but the report itself, no script may log an
error, and every internal link must reach an existing file and, for ``#anchor`` links,
an element with that id. The landing page's screenshot is saved as
``build/report_landing.png``. On a 1280 px window every table must fit its page without a
horizontal scroll bar, and a column that wraps its text must give it at least 200 px.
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


@pytest.mark.parametrize(("page", "n_figures"), [
    ("index.html", 4), ("notebooks/04_figures.html", 4),
    # chapter 07: the verdict matrix and the verdicts over the sampled readings
    ("notebooks/07_readings.html", 2)])
def test_pages_show_the_stored_figures(page, n_figures):
    _pages()
    html = (REPORT / page).read_text(encoding="utf-8")
    assert html.count("<img") >= n_figures, f"{page}: expected the study's figures"


#: The window a reader on a laptop has (px): tables must fit its content column.
READER_WINDOW = (1280, 900)
#: Narrowest a column may be once its text wraps (px): narrower, a row grows to a tower.
MIN_TEXT_COLUMN = 200

_TABLE_LAYOUT = """
const canvas = document.createElement('canvas').getContext('2d');
function natural(cell) {
  // The cell's width (px) if its text ran on one line per explicit line break.
  const cs = getComputedStyle(cell);
  canvas.font = cs.font;
  const lines = cell.innerText.split('\\n');
  const text = Math.max(0, ...lines.map(l => canvas.measureText(l.trim()).width));
  return text + parseFloat(cs.paddingLeft) + parseFloat(cs.paddingRight);
}
const article = document.querySelector('article') || document.body;
return Array.from(article.querySelectorAll('table')).filter(t => t.offsetParent).map((t, k) => {
  const box = t.getBoundingClientRect();
  const hidden = [];
  for (let e = t.parentElement; e && e !== article.parentElement; e = e.parentElement) {
    if (e.scrollWidth > e.clientWidth + 1) hidden.push(
        `${e.tagName.toLowerCase()}.${e.className} scrolls ${e.scrollWidth}/${e.clientWidth} px`);
  }
  const art = article.getBoundingClientRect();
  const squeezed = [];
  const rows = Array.from(t.tBodies).flatMap(b => Array.from(b.rows));
  const heads = Array.from(t.tHead ? t.tHead.rows[t.tHead.rows.length - 1].cells : []);
  const columns = new Map();
  for (const row of rows) {
    let x = 0;
    for (const cell of row.cells) {
      const c = columns.get(x) || {width: 0, need: 0, sample: ''};
      const need = natural(cell);
      c.width = Math.max(c.width, cell.getBoundingClientRect().width);
      if (need > c.need) { c.need = need; c.sample = cell.innerText.slice(0, 40); }
      columns.set(x, c);
      x += cell.colSpan;
    }
  }
  for (const [x, c] of columns) {
    // A column may be narrower than its text only if it still gives the text 200 px.
    if (c.width + 1 < Math.min(c.need, MIN_TEXT_COLUMN)) squeezed.push(
        `column ${x} (${heads[x] ? heads[x].innerText.trim() : ''}) ${Math.round(c.width)} px `
        + `for text of ${Math.round(c.need)} px, e.g. "${c.sample}"`);
  }
  return {index: k, width: Math.round(box.width), right: Math.round(box.right),
          limit: Math.round(art.right), hidden: hidden, squeezed: squeezed,
          head: heads.map(h => h.innerText.trim()).join(' | ').slice(0, 80)};
});
""".replace("MIN_TEXT_COLUMN", str(MIN_TEXT_COLUMN))


def test_tables_fit_the_page_and_give_text_columns_room(chrome):
    """On a 1280 px window no table is cut off at the right or hidden behind a
    horizontal scroll bar, and no column wraps its text into less than 200 px."""
    pages = _pages()
    chrome.set_window_size(*READER_WINDOW)
    problems: list[str] = []
    n_tables = 0
    for page in pages:
        name = page.relative_to(REPORT)
        chrome.get(page.as_uri())
        for t in chrome.execute_script(_TABLE_LAYOUT):
            n_tables += 1
            where = f"{name}: table {t['index']} [{t['head']}]"
            if t["right"] > t["limit"] + 1:
                problems.append(f"{where}: {t['width']} px wide, its right edge at "
                                f"{t['right']} px, past the page's {t['limit']} px")
            problems += [f"{where}: {h}" for h in t["hidden"]]
            problems += [f"{where}: {s}" for s in t["squeezed"]]
    assert n_tables >= 10, f"expected the chapters' tables, found {n_tables}"
    assert not problems, "\n".join(problems)
