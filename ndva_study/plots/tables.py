"""Tables for a reader: a DataFrame shown with human headings, words for gaps, and
significant figures.

:func:`display_table` turns a result table into a :class:`DisplayTable`: its headings
renamed (units in them), every value formatted (:func:`format_value`: numbers to
significant figures or fixed decimals, a missing value as an em dash, ``True``/``False``
as yes/no), and its long text columns marked to wrap. In a notebook it shows as a pandas
``Styler`` table whose cells carry the classes ``ndva-number``, ``ndva-word`` and
``ndva-text``, which the report's stylesheet (``docs/_static/ndva.css``) lays out: numbers
right-aligned on one line, text columns wrapped at no less than 200 px. The values
themselves are never changed: only how they are written.
"""

from __future__ import annotations

import hashlib
import math
import numbers
import re
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from pandas.io.formats.style import Styler

__all__ = [
    "MISSING",
    "DisplayTable",
    "display_table",
    "format_value",
]

#: How a missing value (NaN, None) is written: an em dash.
MISSING = "—"

#: Formatted entries longer than this (characters) make a column a text column, which
#: wraps; shorter ones stay on one line.
WRAP_AT = 30

_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
_MINUS = "\N{MINUS SIGN}"


def _number(v: float, sig: int, decimals: int | None) -> str:
    if decimals is not None:
        text = f"{v:.{decimals}f}"
    elif v == 0.0:
        text = "0"
    else:
        # The exponent after rounding to sig figures: 9.9996 to 4 figures is 10.00.
        mantissa, exp = f"{v:.{sig - 1}e}".split("e")
        e = int(exp)
        # Plain only while every digit shown is significant: 373490 to 3 figures is
        # 3.73×10⁵, not 373490.
        if -3 <= e < sig:
            text = f"{v:.{sig - 1 - e}f}"
        else:
            text = f"{mantissa}×10{str(e).translate(_SUPERSCRIPT)}"
    if re.fullmatch(r"-[0.]+", text):
        text = text[1:]  # a value that rounds to zero has no sign
    return text.replace("-", _MINUS, 1) if text.startswith("-") else text


def format_value(value: Any, sig: int = 4, decimals: int | None = None, *,
                 missing: str = MISSING) -> str:
    """A value as a reader reads it.

    A real number to ``sig`` significant figures, in plain notation from 0.001 to below
    ``10**sig`` and as ``m×10ᵉ`` outside (or to ``decimals`` fixed decimals); negative numbers
    with a minus sign (U+2212); integers whole; NaN and None as ``missing``; booleans as
    ``"yes"`` / ``"no"``; a pair of numbers as ``"lo – hi"``; other sequences as their
    formatted items joined by ``"; "`` (``missing`` when empty or every item is missing);
    anything else as ``str``.

    Parameters
    ----------
    value : object
        The value.
    sig : int
        Significant figures of a real number, at least 1.
    decimals : int, optional
        Fixed decimals of a real number instead (at least 0).
    missing : str
        The text of a missing value.

    Returns
    -------
    str

    Raises
    ------
    ValueError
        For ``sig`` below 1 or ``decimals`` below 0.

    Examples
    --------
    >>> format_value(0.123456), format_value(-2.44e9, 3), format_value(float("nan"))
    ('0.1235', '−2.44×10⁹', '—')
    >>> format_value(True), format_value((0.935, 1.0275), 3), format_value(42)
    ('yes', '0.935 – 1.03', '42')
    """
    if isinstance(sig, bool) or not isinstance(sig, numbers.Integral) or sig < 1:
        raise ValueError(f"sig: expected a whole number of significant figures >= 1, "
                         f"got {sig!r}")
    if decimals is not None and (isinstance(decimals, bool)
                                 or not isinstance(decimals, numbers.Integral) or decimals < 0):
        raise ValueError(f"decimals: expected a whole number of decimals >= 0 or None, "
                         f"got {decimals!r}")
    if value is None or value is pd.NA or value is pd.NaT:
        return missing
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, numbers.Integral):
        text = str(int(value))
        return text.replace("-", _MINUS) if text.startswith("-") else text
    if isinstance(value, numbers.Real):
        v = float(value)
        if math.isnan(v):
            return missing
        if math.isinf(v):
            return "∞" if v > 0 else f"{_MINUS}∞"
        return _number(v, int(sig), decimals)
    if isinstance(value, tuple | list | np.ndarray):
        items = list(value)
        if all(x is None or (isinstance(x, numbers.Real) and math.isnan(x)) for x in items):
            return missing
        parts = [format_value(x, sig, decimals, missing=missing) for x in items]
        if len(items) == 2 and all(isinstance(x, numbers.Real) for x in items):
            return f"{parts[0]} – {parts[1]}"
        return "; ".join(parts)
    return str(value)


@dataclass(frozen=True, eq=False, kw_only=True)
class DisplayTable:
    """A table formatted for reading, with the kind of each column.

    In a notebook it renders as :attr:`styler` (HTML) and prints as :attr:`frame`.

    Attributes
    ----------
    frame : pandas.DataFrame
        The formatted entries (str), under their human headings, with a default index.
    kinds : dict of str to str
        Each heading's kind: ``"number"`` (right-aligned, one line), ``"word"`` (short
        text, one line) or ``"text"`` (wraps, at least 200 px wide in the report).
    caption : str or None
        A caption above the table.
    """

    frame: pd.DataFrame
    kinds: dict[str, str]
    caption: str | None = None

    @property
    def styler(self) -> Styler:
        """The table as a pandas ``Styler``: no index, a class per cell by its column's
        kind, ``ndva-table`` on the table, and ids fixed by the content (a rerun gives
        the same HTML)."""
        digest = hashlib.blake2b(self.frame.to_json().encode(), digest_size=5).hexdigest()
        classes = pd.DataFrame({c: [f"ndva-{self.kinds[c]}"] * len(self.frame)
                                for c in self.frame.columns}, index=self.frame.index)
        st = Styler(self.frame, uuid=digest, cell_ids=False).format(escape="html")
        st = st.hide(axis="index").set_td_classes(classes)
        st = st.set_table_attributes('class="ndva-table"')
        return st.set_caption(self.caption) if self.caption else st

    def to_html(self) -> str:
        """The table as an HTML fragment (:attr:`styler`'s).

        Returns
        -------
        str
        """
        return self.styler.to_html()

    def _repr_html_(self) -> str:
        return self.to_html()

    def __repr__(self) -> str:
        text = self.frame.to_string(index=False)
        return f"{self.caption}\n{text}" if self.caption else text


def display_table(df: pd.DataFrame, columns: Mapping[str, str] | None = None, *,
                  sig: int = 4, decimals: Mapping[str, int] | None = None,
                  index: bool = True, caption: str | None = None,
                  missing: str = MISSING, wrap_at: int = WRAP_AT) -> DisplayTable:
    """``df`` as a table a reader reads: human headings, words for gaps, figures that matter.

    The index, unless it is a plain 0, 1, 2, ... (or ``index`` is False), becomes the
    first column(s). ``columns`` picks the columns to show, in its order, and names each;
    every value is written by :func:`format_value`. A column whose longest entry is
    longer than ``wrap_at`` characters is a text column and wraps; other columns stay on
    one line, numbers right-aligned.

    Parameters
    ----------
    df : pandas.DataFrame
        The table, with values in the units its headings will give.
    columns : mapping of str to str, optional
        Raw column (or index) name to heading, e.g. ``{"bpf_lo": "from (× nominal
        speed)"}``; default every column under its own name.
    sig : int
        Significant figures of real numbers (at least 1).
    decimals : mapping of str to int, optional
        Raw column name to fixed decimals, for columns such as percentages.
    index : bool
        Whether a named or non-default index is shown as the first column(s).
    caption : str, optional
        A caption above the table.
    missing : str
        The text of a missing value (NaN, None): an em dash by default.
    wrap_at : int
        Characters above which a column wraps (at least 1).

    Returns
    -------
    DisplayTable

    Raises
    ------
    ValueError
        For a name in ``columns`` or ``decimals`` that is not a column of ``df`` (naming
        it and the columns there are), two columns given one heading, or a bad ``sig``,
        decimal count or ``wrap_at``.

    Examples
    --------
    >>> df = pd.DataFrame({"att_bpf": [67.123, float("nan")], "on": [True, False]},
    ...                   index=pd.Index(["DVA", "NDVA"], name="absorber"))
    >>> display_table(df, {"absorber": "absorber", "att_bpf": "at the BPF (%)"},
    ...               decimals={"att_bpf": 1})
    absorber at the BPF (%)
         DVA           67.1
        NDVA              —
    """
    if not isinstance(df, pd.DataFrame):
        raise ValueError(f"df: expected a pandas DataFrame, got {type(df).__name__}")
    if isinstance(wrap_at, bool) or not isinstance(wrap_at, numbers.Integral) or wrap_at < 1:
        raise ValueError(f"wrap_at: expected a whole number of characters >= 1, got {wrap_at!r}")
    plain = isinstance(df.index, pd.RangeIndex) and df.index.name is None
    table = df.reset_index() if index and not plain else df.reset_index(drop=True)
    names = [str(c) for c in table.columns]
    if len(set(names)) != len(names):
        raise ValueError(f"df: expected distinct column names, got {names}")
    table.columns = names
    chosen = dict(columns) if columns is not None else {c: c for c in names}
    for field, given in (("columns", chosen), ("decimals", decimals or {})):
        unknown = [c for c in given if c not in names]
        if unknown:
            raise ValueError(f"{field}: {unknown[0]!r} is not a column of the table; "
                             f"expected one of {names}")
    headings = list(chosen.values())
    if len(set(headings)) != len(headings):
        raise ValueError(f"columns: expected a distinct heading per column, got {headings}")
    decimals = dict(decimals or {})
    out, kinds = {}, {}
    for raw, heading in chosen.items():
        values = table[raw].tolist()
        cells = [format_value(v, sig, decimals.get(raw), missing=missing) for v in values]
        numeric = all(v is None or (isinstance(v, numbers.Number)
                                    and not isinstance(v, bool | np.bool_)) for v in values)
        longest = max((len(c) for c in cells), default=0)
        kinds[heading] = "text" if longest > wrap_at else "number" if numeric else "word"
        out[heading] = cells
    return DisplayTable(frame=pd.DataFrame(out, columns=headings), kinds=kinds,
                        caption=caption)
