"""Sphinx configuration of the study's report (``make report`` -> ``build/report/``).

The report is built from what is committed: the README is the landing page, each
notebook a chapter with its stored outputs (never re-executed here), the API reference
from the package's docstrings (autodoc, numpydoc), and the verdicts, licence and citation
their own pages. Nothing is fetched at build or view time: MathJax
comes from the pinned ``sphinx-mathjax-offline`` package and is copied into the site, and
no widget or theme script is loaded from a CDN.
"""

from __future__ import annotations

import filecmp
import shutil
from pathlib import Path

project = "NDVA helicopter study"
author = "The NDVA study contributors"
# No year: with SOURCE_DATE_EPOCH set (the Makefile sets 0), Sphinx would rewrite this
# year's number into 1970.
copyright = "The NDVA study contributors, MIT License"
version = release = "0.1.0"

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "numpydoc",
    "sphinx.ext.mathjax",
    "sphinx-mathjax-offline",
]



def _copy_chapters(src: Path, dst: Path) -> None:
    """Copy the study's notebooks (``NN_*.ipynb`` and the reading-chain template) into
    ``dst``, byte for byte.

    Sphinx reads documents only from its source folder (and resolves symbolic links out
    of it), so the chapters are copies of the committed notebooks, refreshed at every
    build; a copy whose notebook is gone is removed. Unchanged copies are not rewritten,
    so an incremental build rereads only what changed.
    """
    dst.mkdir(exist_ok=True)
    wanted = {p.name: p for p in sorted([*src.glob("[0-9][0-9]_*.ipynb"),
                                         src / "reading_chain.ipynb"])}
    for old in dst.glob("*.ipynb"):
        if old.name not in wanted:
            old.unlink()
    for name, path in wanted.items():
        if not (dst / name).is_file() or not filecmp.cmp(path, dst / name, shallow=False):
            shutil.copyfile(path, dst / name)


def _link_data(link: Path, target: Path) -> None:
    """Make ``link`` a symbolic link to the repository's ``data/`` folder.

    The chapters link to data files as ``../data/...``, which is right from
    ``notebooks/`` (JupyterLab, GitHub) and, through this link, from the copies in
    ``docs/notebooks/`` too: Sphinx then copies each linked file into the site as a
    download instead of reporting a missing reference.
    """
    if link.is_symlink() and link.resolve() == target.resolve():
        return
    if link.is_symlink():
        link.unlink()
    link.symlink_to(Path("..") / target.name, target_is_directory=True)


_DOCS = Path(__file__).resolve().parent
_copy_chapters(_DOCS.parent / "notebooks", _DOCS / "notebooks")
_link_data(_DOCS / "data", _DOCS.parent / "data")

root_doc = "index"
exclude_patterns = ["**/.ipynb_checkpoints", "data"]

# Stored outputs only: the report shows what make figures computed and nbval checked.
nb_execution_mode = "off"
# An empty mapping: no ipywidgets JavaScript from a CDN (the explorer's live widget
# needs a kernel anyway; its chapter hides that output).
nb_ipywidgets_js: dict[str, dict[str, str]] = {}
nb_merge_streams = True
# The computed prose of the chapters is Markdown output (IPython.display.Markdown): parsed
# as MyST, like the notebooks' own Markdown, its links to other chapters and to data files
# resolve in the site instead of pointing at the .ipynb and ../data paths of the repository.
nb_render_markdown_format = "myst"
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3
myst_dmath_double_inline = True

# The API reference (api.md): autodoc reads the package's numpydoc docstrings, whose types
# are written out there, so the signatures need not repeat the annotations. Each class's
# members are documented under it; numpydoc's summary tables of them would list them twice.
autodoc_typehints = "none"
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

html_theme = "sphinx_book_theme"
html_title = "NDVA helicopter study"
html_theme_options = {
    "home_page_in_toc": True,
    "show_navbar_depth": 1,
    "use_download_button": False,
    "use_fullscreen_button": False,
    "use_repository_button": False,
    "use_source_button": False,
    "use_issues_button": False,
    "use_edit_page_button": False,
    "navigation_with_keys": False,
}
# The study's own stylesheet: the display tables of ndva_study.plots.tables (docs/_static).
html_static_path = ["_static"]
html_css_files = ["ndva.css"]
html_copy_source = False
html_show_sourcelink = False
html_last_updated_fmt = None
# The theme's colour mode before a reader picks one; unset, its script logs an error on
# a first visit.
html_context = {"default_mode": "auto"}
