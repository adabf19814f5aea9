"""The verdict matrix figure (ndva_study.plots.readings): every cell's colour, code and
initial is its verdict's, "undecided" among them; robust rows are marked."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from matplotlib.colors import to_rgba
from matplotlib.figure import Figure

from ndva_study.plots.readings import VERDICT_COLORS, verdict_matrix_plot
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
