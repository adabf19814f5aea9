"""Display tables (ndva_study.plots.tables): values written as a reader reads them, human
headings, text columns marked to wrap, the same HTML on every run."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from ndva_study.plots import tables
from ndva_study.plots.tables import MISSING, display_table, format_value


@pytest.mark.parametrize(("value", "kwargs", "text"), [
    # Significant figures, counted by hand.
    (0.123456, {}, "0.1235"),
    (123456.0, {}, "1.235×10⁵"),
    (12345.6, {}, "1.235×10⁴"),
    (1.0, {}, "1.000"),
    (0.001, {}, "0.001000"),
    (47.528, {"sig": 3}, "47.5"),
    (373489.87, {"sig": 3}, "3.73×10⁵"),
    (373.4, {"sig": 3}, "373"),
    (1234.5, {}, "1234"),
    # Rounding up to the next power of ten keeps sig figures, not sig decimals.
    (9.9996, {}, "10.00"),
    # Outside 1e-3 .. 10**sig: mantissa times a power of ten, with a real minus sign.
    (-2.44e9, {"sig": 3}, "−2.44×10⁹"),
    (2.77e17, {"sig": 3}, "2.77×10¹⁷"),
    (0.00099, {"sig": 2}, "9.9×10⁻⁴"),
    (1e6, {"sig": 1}, "1×10⁶"),
    # Fixed decimals; a value that rounds to zero loses its sign.
    (52.0472, {"decimals": 1}, "52.0"),
    (-0.04, {"decimals": 1}, "0.0"),
    (-1.04, {"decimals": 1}, "−1.0"),
    (0.0, {}, "0"),
    (-3.6839, {"decimals": 2}, "−3.68"),
    # Gaps and words.
    (math.nan, {}, MISSING),
    (None, {}, MISSING),
    (np.float64("nan"), {"decimals": 3}, MISSING),
    (math.inf, {}, "∞"),
    (True, {}, "yes"),
    (np.bool_(False), {}, "no"),
    (533, {}, "533"),
    (np.int64(-7), {}, "−7"),
    ("not periodic", {}, "not periodic"),
    # Pairs are ranges, other sequences lists; empty or all-missing is a gap.
    ((0.9975, 1.0275), {"decimals": 4}, "0.9975 – 1.0275"),
    ((math.nan, math.nan), {"decimals": 4}, MISSING),
    ([(0.935, 0.9775), (1.0, 1.0)], {"decimals": 4}, "0.9350 – 0.9775; 1.0000 – 1.0000"),
    ([], {}, MISSING),
    (("a", "b", "c"), {}, "a; b; c"),
])
def test_format_value_by_hand(value, kwargs, text):
    assert format_value(value, **kwargs) == text


def test_format_value_rejects_bad_figures():
    with pytest.raises(ValueError, match=r"sig: expected a whole number .* got 0"):
        format_value(1.0, sig=0)
    with pytest.raises(ValueError, match=r"decimals: expected a whole number .* got -1"):
        format_value(1.0, decimals=-1)
    with pytest.raises(ValueError, match=r"sig: .* got True"):
        format_value(1.0, sig=True)


def _bands() -> pd.DataFrame:
    return pd.DataFrame(
        {"att_bpf_nominal": [52.0472, -3.6839], "bpf_lo": [0.9975, math.nan],
         "note": ["tuned to the BPF, so it detunes as soon as the rotor speed moves", "x"],
         "periodic": [True, False], "n": [0, 3]},
        index=pd.Index(["DVA", "GA NDVA"], name="absorber"))


def test_display_table_renames_picks_and_formats_without_touching_the_values():
    df = _bands()
    before = df.copy()
    t = display_table(df, {"absorber": "absorber", "bpf_lo": "from (× nominal speed)",
                           "att_bpf_nominal": "at the BPF (%)", "note": "why",
                           "periodic": "periodic"},
                      decimals={"att_bpf_nominal": 1, "bpf_lo": 4})
    pd.testing.assert_frame_equal(df, before)
    assert list(t.frame.columns) == ["absorber", "from (× nominal speed)", "at the BPF (%)",
                                     "why", "periodic"]
    assert t.frame.to_dict("list") == {
        "absorber": ["DVA", "GA NDVA"], "from (× nominal speed)": ["0.9975", MISSING],
        "at the BPF (%)": ["52.0", "−3.7"],
        "why": ["tuned to the BPF, so it detunes as soon as the rotor speed moves", "x"],
        "periodic": ["yes", "no"]}
    assert t.kinds == {"absorber": "word", "from (× nominal speed)": "number",
                       "at the BPF (%)": "number", "why": "text", "periodic": "word"}
    assert "nan" not in repr(t).lower()


def test_display_table_defaults_keep_every_column_and_a_plain_index_is_dropped():
    df = pd.DataFrame({"x": [1.5, 2.25], "y": ["a", "b"]})
    t = display_table(df)
    assert list(t.frame.columns) == ["x", "y"]
    assert t.frame["x"].tolist() == ["1.500", "2.250"]
    named = display_table(_bands(), index=False)
    assert "absorber" not in named.frame.columns


def test_display_table_html_has_classes_by_kind_no_index_and_is_the_same_every_run():
    t = display_table(_bands(), {"absorber": "absorber", "note": "why", "n": "count"},
                      caption="Bands")
    html = t.to_html()
    assert html == display_table(_bands(), {"absorber": "absorber", "note": "why",
                                            "n": "count"}, caption="Bands").to_html()
    assert 'class="ndva-table"' in html and "<caption>Bands</caption>" in html
    assert html.count("ndva-text") == 2 and html.count("ndva-number") == 2
    assert html.count("ndva-word") == 2
    assert "row_heading" not in html  # no index column
    assert t._repr_html_() == html
    assert repr(t).startswith("Bands\n")


def test_display_table_escapes_html_in_the_cells():
    t = display_table(pd.DataFrame({"a": ["k_eff <= 0 & <b>"]}))
    assert "k_eff &lt;= 0 &amp; &lt;b&gt;" in t.to_html()


def test_display_table_names_a_bad_column_heading_or_width():
    df = _bands()
    with pytest.raises(ValueError, match=r"columns: 'bpf_hi' is not a column .* expected one "
                                         r"of \['absorber', 'att_bpf_nominal'"):
        display_table(df, {"bpf_hi": "to"})
    with pytest.raises(ValueError, match="decimals: 'nope' is not a column"):
        display_table(df, decimals={"nope": 1})
    with pytest.raises(ValueError, match="columns: expected a distinct heading"):
        display_table(df, {"bpf_lo": "band", "n": "band"})
    with pytest.raises(ValueError, match=r"wrap_at: expected a whole number .* got 0"):
        display_table(df, wrap_at=0)
    with pytest.raises(ValueError, match="df: expected a pandas DataFrame, got list"):
        display_table([1, 2])


def test_text_columns_are_those_longer_than_wrap_at():
    df = pd.DataFrame({"a": ["x" * tables.WRAP_AT], "b": ["x" * (tables.WRAP_AT + 1)]})
    assert display_table(df).kinds == {"a": "word", "b": "text"}
    assert display_table(df, wrap_at=100).kinds == {"a": "word", "b": "word"}
