"""The rules (ndva_study.studies.verdicts.rules): a condition's margin and uncertainty, the
three shapes of rule, and "undecided" where a choice without physics (the median seed, the
whole-record measurement, the box edge) moves the value across a threshold."""

from __future__ import annotations

import math

from ndva_study.studies import verdicts
from ndva_study.studies.verdicts import Condition


def _band_rule(flags):
    return "reproduced" if flags[0] else "partly" if flags[1] else "not reproduced"


def test_a_tests_uncertainty_is_how_far_its_alternatives_move_it_toward_the_threshold():
    t = Condition.of(3.0, [1.0, 5.0])
    assert t.passed and t.uncertainty == 2.0            # 1.0 is 2 closer; 5.0 moves away
    t = Condition.of(-2.0, [1.0])
    assert not t.passed and t.uncertainty == 3.0
    assert Condition.of(-2.0, [-5.0]).uncertainty == 0.0     # further from passing
    assert math.isnan(Condition.of(1.0).uncertainty)         # no alternative in the evidence
    assert math.isnan(Condition.of(1.0, [math.nan]).uncertainty)
    assert Condition.of(0.0).passed and not Condition.of(0.0, strict=True).passed
    assert not Condition.of(math.nan).passed


def test_settle_is_undecided_when_the_deciding_margin_is_below_its_uncertainty():
    # Partly by 1 point, but the alternative is reproduced: 1.5 points move it across.
    out, m, u = verdicts.settle(_band_rule, [Condition.of(-1.0, [0.5]), Condition.of(7.0, [8.5])])
    assert (out, m, u) == ("undecided", -1.0, 1.5)
    # Far from both thresholds: the nearer decides (near: 3 left, the alternative moves
    # away), and it stands.
    out, m, u = verdicts.settle(_band_rule, [Condition.of(-5.0, [-4.0]), Condition.of(3.0, [4.0])])
    assert (out, m, u) == ("partly", 3.0, 0.0)
    # A test whose flip alone changes nothing does not decide: reproduced by 4, whatever
    # the "near" test says (its tiny margin and large uncertainty do not count).
    out, m, u = verdicts.settle(_band_rule, [Condition.of(4.0), Condition.of(0.01, [-9.0])])
    assert (out, m) == ("reproduced", 4.0) and math.isnan(u)
    # No checkable test: the outcome, without a margin.
    out, m, u = verdicts.settle(_band_rule, [Condition.of(math.nan), Condition.of(math.nan)])
    assert out == "not reproduced" and math.isnan(m) and math.isnan(u)


# -- the shapes the claims share -------------------------------------------------------------


def test_at_least_and_at_most_give_the_margin_on_the_passing_side():
    # 5 against a threshold of 3: 2 over it, and the alternatives 2 and 4.5 likewise.
    assert Condition.at_least(5.0, 3.0, [2.0, 4.5]) == Condition(2.0, True, (-1.0, 1.5))
    assert Condition.at_most(5.0, 3.0, [2.0, 4.5]) == Condition(-2.0, False, (1.0, -1.5))
    for shape in (Condition.at_least, Condition.at_most):
        assert shape(3.0, 3.0).passed and not shape(3.0, 3.0, strict=True).passed
        assert not shape(math.nan, 3.0).passed


def test_band_is_the_pair_within_close_and_within_near():
    # 3 points off the paper, the alternative 1 point off: outside 2, inside 10.
    close, near = verdicts.band(3.0, [1.0], 2.0, 10.0)
    assert close == Condition(-1.0, False, (1.0,)) and near == Condition(7.0, True, (9.0,))
    assert verdicts.close_or_near((close.passed, near.passed)) == "partly"
    assert verdicts.settle(verdicts.close_or_near, [close, near]) == ("undecided", -1.0, 2.0)


def test_the_three_shapes_of_rule():
    assert [verdicts.all_or_some(f) for f in ((True, True), (False, True), (False, False))] == [
        "reproduced", "partly", "not reproduced"]
    assert [verdicts.close_or_near(f) for f in ((True, False), (False, True), (False, False))] == [
        "reproduced", "partly", "not reproduced"]
    assert [verdicts.passes((f,)) for f in (True, False)] == ["reproduced", "not reproduced"]
