"""How a claim's rule turns its conditions into an outcome, a margin and an uncertainty.

A claim's thresholds give it one or more conditions (:class:`Condition`), each a signed
margin of the measured value from a threshold (positive on the passing side, in the
claim's unit) and the same margin under choices without physics (the median seed instead
of the best, the paper's whole-record measurement instead of the steady state, the edge of
the GA's box). A rule maps the conditions' passed flags to an :class:`~.outcome.Outcome`;
the claims use three shapes of rule (:func:`all_or_some`, :func:`close_or_near`,
:func:`passes`), and most of their conditions are one of two shapes, a value at least or
at most a threshold (:meth:`Condition.at_least`, :meth:`Condition.at_most`), or the pair
of "within close, partly within near" (:func:`band`). :func:`settle` applies the rule,
picks the condition that decides it and calls the verdict
:attr:`~.outcome.Outcome.UNDECIDED` when that condition's margin is smaller than its
uncertainty.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from .outcome import Outcome

__all__ = ["Condition", "all_or_some", "band", "close_or_near", "passes", "settle"]


def all_or_some(flags: Sequence[bool]) -> Outcome:
    """Reproduced when every condition holds, partly when some do, else not reproduced.

    Parameters
    ----------
    flags : sequence of bool
        The conditions' ``passed`` flags.
    """
    return (Outcome.REPRODUCED if all(flags) else Outcome.PARTLY if any(flags)
            else Outcome.NOT_REPRODUCED)


def close_or_near(flags: Sequence[bool]) -> Outcome:
    """The rule of a (within close, within near) pair of conditions (:func:`band`).

    Parameters
    ----------
    flags : sequence of bool
        ``(within close, within near)``: reproduced on the first, partly on the second.
    """
    return (Outcome.REPRODUCED if flags[0] else Outcome.PARTLY if flags[1]
            else Outcome.NOT_REPRODUCED)


def passes(flags: Sequence[bool]) -> Outcome:
    """The rule of one condition: reproduced when it holds, else not reproduced.

    Parameters
    ----------
    flags : sequence of bool
        The one condition's ``passed`` flag (one element).
    """
    return close_or_near((flags[0], False))


@dataclass(frozen=True)
class Condition:
    """One condition of a claim's rule, as a signed margin and its alternatives.

    Parameters
    ----------
    margin : float
        Signed distance of the measured value from the condition's threshold, positive
        on the passing side (the claim's unit); NaN when it cannot be measured (the
        condition then fails).
    passed : bool
        Whether the condition holds (kept apart from the margin's sign so that a
        threshold itself can count as passed or not, as the criterion says).
    alternatives : tuple of float
        The same margin under choices without physics (the median seed, the paper's
        whole-record measurement, the box edge); NaN entries are ignored.
    """

    margin: float
    passed: bool
    alternatives: tuple[float, ...] = ()

    @classmethod
    def of(cls, margin: float, alternatives: Sequence[float] = (), strict: bool = False
           ) -> Condition:
        """A condition that passes when ``margin >= 0`` (``> 0`` when ``strict``).

        Parameters
        ----------
        margin : float
            Signed margin (the claim's unit).
        alternatives : sequence of float
            The margin under other choices.
        strict : bool
            Whether the threshold itself fails.
        """
        m = float(margin)
        ok = math.isfinite(m) and (m > 0 if strict else m >= 0)
        return cls(m, ok, tuple(float(a) for a in alternatives))

    @classmethod
    def at_least(cls, value: float, threshold: float, alternatives: Sequence[float] = (),
                 strict: bool = False) -> Condition:
        """``value >= threshold`` (``>`` when ``strict``): the margin ``value - threshold``.

        Parameters
        ----------
        value : float
            The measured value (the claim's unit).
        threshold : float
            The least value that passes, same unit.
        alternatives : sequence of float
            The value under other choices; each gives the margin ``a - threshold``.
        strict : bool
            Whether the threshold itself fails.
        """
        return cls.of(value - threshold, [a - threshold for a in alternatives], strict)

    @classmethod
    def at_most(cls, value: float, threshold: float, alternatives: Sequence[float] = (),
                strict: bool = False) -> Condition:
        """``value <= threshold`` (``<`` when ``strict``): the margin ``threshold - value``.

        Parameters
        ----------
        value : float
            The measured value (the claim's unit).
        threshold : float
            The largest value that passes, same unit.
        alternatives : sequence of float
            The value under other choices; each gives the margin ``threshold - a``.
        strict : bool
            Whether the threshold itself fails.
        """
        return cls.of(threshold - value, [threshold - a for a in alternatives], strict)

    @property
    def uncertainty(self) -> float:
        """How far the alternatives move the margin toward the threshold (≥ 0; NaN without
        alternatives): the largest fall of a passing margin, or rise of a failing one."""
        alts = [a for a in self.alternatives if math.isfinite(a)]
        if not alts or not math.isfinite(self.margin):
            return math.nan
        sign = 1.0 if self.passed else -1.0
        return max(0.0, *(sign * (self.margin - a) for a in alts))


def settle(rule: Callable[[tuple[bool, ...]], Outcome], conditions: Sequence[Condition]
           ) -> tuple[Outcome, float, float]:
    """A rule's outcome on its conditions, the margin that decides it, and "undecided".

    The deciding condition is, among those whose flip alone would change the outcome, the one
    with the least margin left over its uncertainty. When that margin is smaller than its
    uncertainty a choice without physics can flip the verdict, and it is "undecided".

    Parameters
    ----------
    rule : callable
        Tuple of the conditions' ``passed`` flags -> :class:`Outcome`.
    conditions : sequence of Condition
        In the order the rule expects.

    Returns
    -------
    (Outcome, float, float)
        The outcome, and the deciding condition's margin and uncertainty (NaN when no single
        condition can change the outcome).
    """
    flags = tuple(t.passed for t in conditions)
    outcome = rule(flags)

    def flips(k: int) -> bool:
        return rule((*flags[:k], not flags[k], *flags[k + 1:])) != outcome

    relevant = [t for k, t in enumerate(conditions) if math.isfinite(t.margin) and flips(k)]
    if not relevant:
        return outcome, math.nan, math.nan

    def slack(t: Condition) -> float:
        u = t.uncertainty
        return abs(t.margin) - (u if math.isfinite(u) else 0.0)

    weakest = min(relevant, key=slack)
    if slack(weakest) < 0:
        outcome = Outcome.UNDECIDED
    return outcome, weakest.margin, weakest.uncertainty


def band(gap: float, alternatives: Sequence[float], close: float, near: float
         ) -> list[Condition]:
    """The two conditions of "within close, partly within near" on a gap from the paper.

    For the rule :func:`close_or_near`.

    Parameters
    ----------
    gap : float
        How far the measured value is from the paper's (≥ 0, the claim's unit).
    alternatives : sequence of float
        The gap under other choices.
    close, near : float
        The largest gaps that are "reproduced" and "partly", same unit.
    """
    return [Condition.at_most(gap, close, alternatives), Condition.at_most(gap, near, alternatives)]
