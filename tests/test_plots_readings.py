"""The verdict matrix figure (ndva_study.plots.readings): every cell's colour, code and
initial is its verdict's, "undecided" among them; robust rows are marked."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

from ndva_study.plots.readings import VERDICT_COLORS, verdict_matrix_plot, verdict_probability_plot
from ndva_study.studies.verdicts import VERDICTS

ORDER = ["reproduced", "partly", "undecided", "not reproduced", "not checkable"]
INITIALS = {"reproduced": "R", "partly": "P", "undecided": "U", "not reproduced": "N",
            "not checkable": "–"}


@pytest.fixture
def matrix():
    return pd.DataFrame({"reference": ["reproduced", "partly", "not checkable"],
                         "b": ["reproduced", "not reproduced", "not checkable"],
                         "c": ["reproduced", "undecided", "partly"],
                         "d": ["reproduced", "not checkable", "not reproduced"]},
                        index=["C1", "C2", "C3"])


def test_the_colours_are_the_five_verdicts_in_order():
    assert list(VERDICT_COLORS) == ORDER == [str(v) for v in VERDICTS]
    assert len(set(VERDICT_COLORS.values())) == len(ORDER)          # one colour each


def test_each_cell_shows_its_verdict_by_code_colour_and_initial(matrix):
    fig = verdict_matrix_plot(matrix)
    assert isinstance(fig, Figure)
    ax = fig.axes[0]
    (im,) = ax.images
    codes = np.asarray(im.get_array())
    expected = np.array([[ORDER.index(v) for v in row] for row in matrix.to_numpy()])
    np.testing.assert_array_equal(codes, expected)
    for (i, j), code in np.ndenumerate(codes):
        assert im.cmap(im.norm(code)) == pytest.approx(to_rgba(VERDICT_COLORS[matrix.iat[i, j]]))
    cells = {(round(t.get_position()[1]), round(t.get_position()[0])): t.get_text()
             for t in ax.texts}
    assert len(ax.texts) == matrix.size
    assert cells == {(i, j): INITIALS[matrix.iat[i, j]] for i in range(3) for j in range(4)}
    assert [t.get_text() for t in ax.get_xticklabels()] == list(matrix.columns)
    assert [t.get_text() for t in ax.get_yticklabels()] == ["C1", "C2", "C3"]


def test_robust_rows_get_a_bullet(matrix):
    robust = pd.Series({"C1": True, "C2": False})            # C3 missing: not robust
    ax = verdict_matrix_plot(matrix, robust).axes[0]
    assert [t.get_text() for t in ax.get_yticklabels()] == ["C1 •", "C2", "C3"]
    assert ax.get_legend().get_title().get_text().startswith("•")
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ORDER


def test_rows_carry_the_short_names_given(matrix):
    robust = pd.Series({"C3": True})
    ax = verdict_matrix_plot(matrix, robust, names={"C1": "beats the DVA",
                                                    "C3": "no help below"}).axes[0]
    assert [t.get_text() for t in ax.get_yticklabels()] == [
        "C1 beats the DVA", "C2", "C3 no help below •"]


def test_an_unknown_verdict_is_a_value_error(matrix):
    bad = matrix.copy()
    bad.iat[1, 2] = "maybe"
    with pytest.raises(ValueError, match="verdict 'maybe'"):
        verdict_matrix_plot(bad)


@pytest.fixture
def shares():
    return pd.DataFrame({
        "claim": ["C3", "F6"], "measurement": ["steady", "record"],
        "p_reproduced": [0.75, 0.2], "p_partly": [0.05, 0.0], "p_undecided": [0.0, 0.1],
        "p_not_reproduced": [0.2, 0.7], "p_not_checkable": [0.0, 0.0],
        "p_reproduced_low": [0.7, 0.15], "p_reproduced_high": [0.8, 0.25]})


def test_each_bar_is_its_rows_shares_in_the_verdicts_colours(shares):
    ax = verdict_probability_plot(shares, names={"C3": "no help"}).axes[0]
    bars = [p for p in ax.patches]
    assert len(bars) == 2 * 5
    # barh draws the verdicts one after the other, each over both rows.
    for k, column in enumerate(["p_reproduced", "p_partly", "p_undecided",
                                "p_not_reproduced", "p_not_checkable"]):
        for i in range(2):
            bar = bars[2 * k + i]
            assert bar.get_width() == pytest.approx(100 * shares[column][i])
            assert bar.get_facecolor() == pytest.approx(to_rgba(VERDICT_COLORS[ORDER[k]]))
    # The stacks end at 100 % and the interval brackets the reproduced share.
    assert [bars[8 + i].get_x() + bars[8 + i].get_width() for i in range(2)] == \
        pytest.approx([100.0, 100.0])
    ends = sorted(tuple(np.round(s[:, 0], 9)) for s in ax.collections[0].get_segments())
    assert ends == [(15.0, 25.0), (70.0, 80.0)]
    assert [t.get_text() for t in ax.get_yticklabels()] == ["C3 no help (steady)",
                                                            "F6 (record)"]


def test_shares_that_do_not_sum_to_one_are_a_value_error(shares):
    shares.loc[1, "p_partly"] = 0.3
    with pytest.raises(ValueError, match=r"F6 \(record\) sum to 1.3; expected 1"):
        verdict_probability_plot(shares)
