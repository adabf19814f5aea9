"""Every exception and warning of the study, in one place.

Each error names the field, the value given and what was expected.
"""

from __future__ import annotations

__all__ = [
    "BoundsError",
    "DataError",
    "ScenarioError",
    "ScenarioWarning",
    "SimulationError",
    "SteadyStateWarning",
    "SweepError",
]


class ScenarioError(ValueError):
    """A scenario value is missing, malformed or outside physics.

    The message names the key, the value given and what was expected.
    """


class ScenarioWarning(UserWarning):
    """A scenario file loads, but one of its values costs the study accuracy: a record
    (``t_end``) that is not a whole number of rotor periods, whose FFT leaks every harmonic
    into its neighbouring bins.

    The message names the key, the value given and what was expected.
    """


class DataError(ValueError):
    """A study input file (the paper's numbers, claims, readings, rejected designs) is
    missing or malformed; the message names the file, the entry and what was expected."""


class BoundsError(ValueError):
    """A GA bounds file or value is missing, malformed or inconsistent."""


class SweepError(ValueError):
    """A sweep specification is malformed or does not fit its notebook.

    The message names the specification file, the key, the value given and what was
    expected.
    """


class SimulationError(RuntimeError):
    """A simulation diverged, met a non-positive stiffness, or could not be resolved."""


class SteadyStateWarning(UserWarning):
    """The response is not a T-periodic steady state: not periodic, sensitive to its
    start, not converged, or its settling was cut at the cap before the transient could
    decay."""
