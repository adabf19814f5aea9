"""The headline reading: the most plausible of the readings, chosen by stated criteria.

The paper's literal set-up (the ``reference`` reading: Table 1's 0.5 as exact, 250 N at
8/rev on the primary's own resonance) shakes the bare section at several g, some fifty
times cockpit N/rev levels, so it cannot be the reading the study's findings lead with.
The headline reading is the one that meets, in this order:

1. **a vibration level a fuselage has**: the bare section (the primary without absorber,
   in its steady state) at or below the plausibility bound of ``data/prior.toml``
   (``[plausibility] limit_g``, from the rotorcraft vibration specifications cited there)
   at every one of the 11 harmonics;
2. **a rotor's force spectrum** (:func:`rotor_shaped`): the largest force at the
   blade-passing frequency, and where twice it is among the harmonics, the next largest
   there, above every other harmonic;
3. **the largest plausibility weight** among those (``data/readings.toml``, each weight
   with its reason);
4. on a tie, the lower bare-section level, then the reading's name.

The literal reading keeps its place beside it (``data/results/replication.csv`` is its
table). :func:`headline_reading` applies the criteria and says which readings met each.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import DataError
from .reading_result import ReadingResult

__all__ = [
    "LITERAL",
    "Headline",
    "headline_reading",
    "rotor_shaped",
]

#: The reading that takes the paper literally (data/readings.toml).
LITERAL = "reference"


def rotor_shaped(F0: Sequence[float], n_blades: int) -> bool:
    """Whether a force spectrum has a rotor's order: N/rev largest, then 2N/rev.

    Parameters
    ----------
    F0 : sequence of float
        The force amplitudes of Eq. (9) at the harmonics 1, 2, … of the rotor speed (N).
    n_blades : int
        The blade count N: the blade-passing frequency is harmonic N.

    Returns
    -------
    bool
        True when the force at harmonic N is larger than at any other harmonic and, if
        harmonic 2N is among them, the force there is larger than at every harmonic but N.

    Raises
    ------
    DataError
        When harmonic N is not among the forces.

    Examples
    --------
    >>> rotor_shaped([100, 100, 100, 1000, 100, 100, 100, 250, 100, 100, 100], 4)
    True
    >>> rotor_shaped([1000] * 11, 4)
    False
    """
    F = np.asarray(F0, dtype=float)
    n = int(n_blades)
    if not 1 <= n <= F.size:
        raise DataError(f"n_blades = {n}: expected a harmonic among the {F.size} forces")
    others = np.delete(F, n - 1)
    if not F[n - 1] > others.max(initial=-math.inf):
        return False
    if 2 * n > F.size:
        return True
    rest = np.delete(F, [n - 1, 2 * n - 1])
    return bool(F[2 * n - 1] > rest.max(initial=-math.inf))


@dataclass(frozen=True, kw_only=True)
class Headline:
    """The headline reading and the readings each criterion kept.

    Attributes
    ----------
    name : str
        The headline reading.
    limit_g : float
        The plausibility bound applied (g).
    within_bound : tuple of str
        The readings whose bare section stays within ``limit_g`` (criterion 1).
    rotor_shaped : tuple of str
        Of those, the readings with a rotor's force spectrum (criterion 2).
    weight : float
        The headline reading's plausibility weight (-).
    bare_peak_g : float
        Its bare section's largest harmonic (g).
    tied : tuple of str
        The other readings of criterion 2 with the same weight (criterion 4 decided).
    """

    name: str
    limit_g: float
    within_bound: tuple[str, ...]
    rotor_shaped: tuple[str, ...]
    weight: float
    bare_peak_g: float
    tied: tuple[str, ...] = ()


def headline_reading(results: Mapping[str, ReadingResult], weights: Mapping[str, float],
                     limit_g: float) -> Headline:
    """The most plausible reading by the module's four criteria.

    Parameters
    ----------
    results : mapping of str to ReadingResult
        By reading name: each holds its bare section's largest harmonic
        (``signature["bare_peak_g"]``, g) and its forces and blade count (``scenario``).
    weights : mapping of str to float
        The readings' plausibility weights (-, :func:`ndva_study.readings.plausibility_weights`).
    limit_g : float
        The plausibility bound (g, > 0; ``data/prior.toml``).

    Returns
    -------
    Headline

    Raises
    ------
    DataError
        For a bound that is not positive and finite, a reading without a weight, or when
        no reading meets the first two criteria.
    """
    if not (math.isfinite(limit_g) and limit_g > 0):
        raise DataError(f"limit_g = {limit_g!r}: expected a positive finite acceleration (g)")
    missing = [n for n in results if n not in weights]
    if missing:
        raise DataError(f"reading {missing[0]!r} has no plausibility weight; expected one "
                        "in data/readings.toml")
    within = tuple(n for n, r in results.items() if r.signature["bare_peak_g"] <= limit_g)
    shaped = tuple(n for n in within
                   if rotor_shaped(results[n].scenario["F0"], results[n].scenario["n_blades"]))
    if not shaped:
        raise DataError(f"no reading keeps the bare section within {limit_g:g} g with a "
                        f"rotor's force spectrum (within the bound: {list(within)}); expected "
                        "at least one in data/readings.toml")
    name = min(shaped, key=lambda n: (-weights[n], results[n].signature["bare_peak_g"], n))
    return Headline(name=name, limit_g=float(limit_g), within_bound=within,
                    rotor_shaped=shaped, weight=float(weights[name]),
                    bare_peak_g=float(results[name].signature["bare_peak_g"]),
                    tied=tuple(n for n in shaped if n != name and weights[n] == weights[name]))
