"""Scenarios: every number the study uses, with its provenance.

A scenario file is TOML. Each key is a table with a ``value`` (SI units, the paper's
notation), a ``unit`` and a ``provenance`` that is one of

* ``"paper"``   — stated in the paper; ``source`` names where (Table 1, Eq. (7), ...);
* ``"derived"`` — computed from other entries; ``formula`` says how;
* ``"assumed"`` — the paper is silent; ``reason`` says why this value, ``source`` a public
  reference where one exists.

The file's keys are flat, in the paper's notation; :func:`load_scenario` reads them into a
frozen :class:`Scenario` of three parts and the paper's two absorbers:

* :class:`~ndva_study.system.System`: the primary (``m1, k1, zeta1``) and the
  excitation (``f, F0, n_blades``, with the rotor frequency they share);
* :class:`~ndva_study.model.Absorber`: the DVA (``m2, zeta2`` and ``k2``) and the NDVA
  (``m2, zeta2`` and ``a1, a3, a5``), of one mass and one damping ratio;
* :class:`~ndva_study.settings.SolverSettings`: the record length and the solver.

The same checks run on a :class:`Scenario` built in code, so no change made through
:meth:`Scenario.with_values` or ``dataclasses.replace`` can produce an inconsistent one.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ._kernels import OMEGA_DT_LIMIT
from .errors import ScenarioError, ScenarioWarning
from .io import read_toml
from .model import CONFIGURATIONS, Absorber
from .paths import REFERENCE_SCENARIO, repo_relative
from .settings import SolverSettings
from .system import System, rotor_frequency

__all__ = [
    "PROVENANCES",
    "SCENARIO_KEYS",
    "Scenario",
    "absorber_for",
    "as_absorbers",
    "load_scenario",
    "min_steps_per_period",
    "provenance_table",
    "reference_scenario_path",
    "scenario_from_dict",
    "scenario_from_values",
]

PROVENANCES = ("paper", "derived", "assumed")
_PROVENANCE_FIELD = {"paper": "source", "derived": "formula", "assumed": "reason"}

_SYSTEM_UNITS = {"m1": "kg", "k1": "N/m", "zeta1": "-", "f": "Hz", "F0": "N", "n_blades": "-"}
_ABSORBER_UNITS = {"m2": "kg", "k2": "N/m", "zeta2": "-", "a1": "N/m", "a3": "N/m^3",
                   "a5": "N/m^5"}
_SETTINGS_KEYS = tuple(fl.name for fl in dataclasses.fields(SolverSettings))
_UNITS = {**_SYSTEM_UNITS, **_ABSORBER_UNITS,
          **{k: SolverSettings.unit(k) for k in _SETTINGS_KEYS}}
#: The keys of a scenario file, each with its SI unit.
SCENARIO_KEYS: Mapping[str, str] = _UNITS
_REQUIRED = ("m1", "k1", "zeta1", "m2", "k2", "zeta2", "a1", "a3", "a5", "f", "F0")
_INT_KEYS = ("n_blades", "steps_per_period", "window_periods", "max_windows")


def reference_scenario_path() -> Path:
    """Path of ``data/scenarios/reference.toml`` in the source tree."""
    return REFERENCE_SCENARIO


@dataclass(frozen=True, kw_only=True)
class Scenario:
    """One reading of the paper: the system, its two absorbers and the solver settings.

    Parameters
    ----------
    system : System
        The primary and the rotor excitation, Eq. (2), (9), (10).
    dva : Absorber
        The linear DVA of Eq. (4): ``a1`` is its ``k2``, ``a3 = a5 = 0``.
    ndva : Absorber
        The Table 1 NDVA of Eq. (5)–(8), of the DVA's mass ``m2`` and damping ratio
        ``zeta2`` (the paper compares the two at equal mass).
    settings : SolverSettings
        The record length and the solver.
    name : str
        A label for tables and plots.
    statement : str
        What the reading behind this scenario assumes, in a sentence (``[scenario]`` table).
    provenance : dict
        Per-key provenance records as read from the file (empty for scenarios built in code).

    Raises
    ------
    ScenarioError
        If the parts do not fit together: an NDVA of another mass or damping ratio than the
        DVA, a DVA with a nonlinear spring, a record shorter than one rotor period, or too
        few steps per period for the fastest harmonic or linear mode.
    """

    system: System
    dva: Absorber
    ndva: Absorber
    settings: SolverSettings = field(default_factory=SolverSettings)
    # Two scenarios are equal when their values are: labels and records do not count.
    name: str = field(default="scenario", compare=False)
    statement: str = field(default="", repr=False, compare=False)
    provenance: dict[str, dict[str, Any]] = field(default_factory=dict, repr=False,
                                                  compare=False)

    def __post_init__(self) -> None:
        for key, kind in (("system", System), ("dva", Absorber), ("ndva", Absorber),
                          ("settings", SolverSettings)):
            if not isinstance(getattr(self, key), kind):
                raise ScenarioError(f"{key}: expected a {kind.__name__}, got "
                                    f"{getattr(self, key)!r}")
        _validate(self)

    __hash__ = None  # type: ignore[assignment]

    # -- derived values that need two parts -------------------------------------
    @property
    def mu(self) -> float:
        """Mass ratio ``m2/m1`` (-), Table 1."""
        return self.dva.m2 / self.system.m1

    @property
    def dt(self) -> float:
        """Fixed time step and sampling interval (s)."""
        return 1.0 / (self.system.f_rot * self.settings.steps_per_period)

    # -- the flat keys of a scenario file ---------------------------------------
    def value(self, key: str) -> Any:
        """The value of the scenario-file key ``key`` (see :data:`SCENARIO_KEYS`).

        Parameters
        ----------
        key : str
            A key of a scenario file: ``k2`` is the DVA's ``a1``; ``m2`` and ``zeta2`` are
            the absorbers' shared mass and damping ratio; ``a1, a3, a5`` the NDVA's.

        Returns
        -------
        float, int or numpy.ndarray

        Raises
        ------
        KeyError
            For a key that a scenario file does not have.
        """
        if key in _SYSTEM_UNITS:
            return getattr(self.system, key)
        if key == "k2":
            return self.dva.a1
        if key in _ABSORBER_UNITS:
            return getattr(self.ndva, key)
        if key in _SETTINGS_KEYS:
            return getattr(self.settings, key)
        raise KeyError(f"{key!r} is not a scenario key; expected one of {sorted(_UNITS)}")

    def values(self) -> dict[str, Any]:
        """Every scenario-file key with its value, as :meth:`with_values` takes them."""
        return {key: self.value(key) for key in _UNITS}

    def with_values(self, **changes: Any) -> Scenario:
        """The same scenario with some scenario-file keys changed.

        Parameters
        ----------
        **changes
            Keys of a scenario file (:data:`SCENARIO_KEYS`) and their new values; a new
            ``f`` gives a new rotor frequency, its harmonics' common divisor.

        Returns
        -------
        Scenario
            Named as this one, with its provenance records (which describe the file it was
            read from, not the changes).

        Raises
        ------
        ScenarioError
            For an unknown key or any value that the parts reject.
        """
        unknown = sorted(set(changes) - set(_UNITS))
        if unknown:
            raise ScenarioError(f"unknown key {unknown[0]!r}; expected one of {sorted(_UNITS)}")
        if not changes:
            return self
        values = self.values()
        values.update(changes)
        f_rot = self.system.f_rot if "f" not in changes else None
        return scenario_from_values(values, name=self.name, statement=self.statement,
                                    provenance=self.provenance, f_rot=f_rot)

    def with_rotor_speed(self, factor: float) -> Scenario:
        """The same scenario with every excitation frequency scaled by ``factor``.

        The absorbers are hardware: ``k2`` and ``a1, a3, a5`` are kept, so a factor other
        than 1 detunes the BPF-tuned DVA.

        Parameters
        ----------
        factor : float
            Ratio of the new rotor speed to the present one (-).

        Returns
        -------
        Scenario

        Raises
        ------
        ScenarioError
            Unless ``factor`` is a positive finite number, or if the scaled scenario fails
            validation: the linear modes do not scale, so below some speed
            ``steps_per_period`` no longer resolves them.
        """
        return dataclasses.replace(self, system=self.system.with_rotor_speed(factor))

    def with_force_scale(self, factor: float) -> Scenario:
        """The same scenario with every force amplitude ``F0`` scaled by ``factor``.

        Parameters
        ----------
        factor : float
            Ratio of the new force amplitudes to the present ones (-).

        Returns
        -------
        Scenario

        Raises
        ------
        ScenarioError
            Unless ``factor`` is a positive finite number.
        """
        return dataclasses.replace(self, system=self.system.with_force_scale(factor))


def scenario_from_values(values: Mapping[str, Any], *, name: str = "scenario",
                         statement: str = "",
                         provenance: Mapping[str, dict[str, Any]] | None = None,
                         f_rot: float | None = None) -> Scenario:
    """A :class:`Scenario` from the flat keys of a scenario file (no provenance checks).

    Parameters
    ----------
    values : mapping of str to value
        Every required key of :data:`SCENARIO_KEYS`; the settings and ``n_blades`` may be
        left to their defaults.
    name, statement : str
        As in :class:`Scenario`.
    provenance : mapping, optional
        Per-key provenance records.
    f_rot : float, optional
        The rotor frequency (Hz); default the common divisor of ``values["f"]``
        (:func:`ndva_study.system.rotor_frequency`).

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        For a missing or unknown key, or any value that the parts reject, naming the key.
    """
    unknown = sorted(set(values) - set(_UNITS))
    if unknown:
        raise ScenarioError(f"unknown key {unknown[0]!r}; expected one of {sorted(_UNITS)}")
    missing = [k for k in _REQUIRED if k not in values]
    if missing:
        raise ScenarioError(f"missing key {missing[0]!r} ({_UNITS[missing[0]]})")
    v = dict(values)
    _check_number("k2", v["k2"], "N/m")
    if not v["k2"] > 0:
        raise ScenarioError(f"k2: expected a positive value (N/m), got {v['k2']!r}")
    system = System(m1=v["m1"], k1=v["k1"], zeta1=v["zeta1"],
                    f_rot=rotor_frequency(v["f"]) if f_rot is None else f_rot,
                    f=v["f"], F0=v["F0"], n_blades=v.get("n_blades", 4))
    dva = Absorber(v["m2"], v["zeta2"], v["k2"])
    ndva = Absorber(v["m2"], v["zeta2"], v["a1"], v["a3"], v["a5"])
    settings = SolverSettings(**{k: v[k] for k in _SETTINGS_KEYS if k in v})
    return Scenario(system=system, dva=dva, ndva=ndva, settings=settings, name=name,
                    statement=statement, provenance=dict(provenance or {}))


def _check_number(key: str, v: Any, unit: str) -> None:
    if isinstance(v, bool) or not isinstance(v, (int, float, np.floating, np.integer)):
        raise ScenarioError(f"{key}: expected a number ({unit}), got {v!r}")
    if not math.isfinite(v):
        raise ScenarioError(f"{key}: expected a finite number, got {v!r}")


def _validate(s: Scenario) -> None:
    dva, ndva = s.dva, s.ndva
    if not dva.is_linear:
        raise ScenarioError(
            f"dva: expected a linear spring (a3 = a5 = 0), the DVA of Eq. (4); got "
            f"a3={dva.a3!r}, a5={dva.a5!r}"
        )
    for key in ("m2", "zeta2"):
        if getattr(dva, key) != getattr(ndva, key):
            raise ScenarioError(
                f"{key}: the DVA has {getattr(dva, key)!r} and the NDVA "
                f"{getattr(ndva, key)!r}; expected one value for both (the paper compares "
                f"its absorbers at equal mass and damping ratio)"
            )
    n = _record_periods(s)
    if n < 1.0:
        harmonics = s.system.harmonics
        dc = np.rint(harmonics * n) == 0
        where = ("; every harmonic reads the DC bin" if dc.all() else
                 f"; harmonics {harmonics[dc].tolist()} read the DC bin" if dc.any() else "")
        raise ScenarioError(
            f"t_end: expected a record of at least one rotor period (1/f_rot = "
            f"{1.0 / s.system.f_rot:.6g} s), got {s.settings.t_end!r} s ({n:.3g} periods): "
            f"the FFT bins of a shorter record are more than f_rot apart and cannot resolve "
            f"the harmonics{where}"
        )
    need = min_steps_per_period(s)
    if s.settings.steps_per_period < need:
        raise ScenarioError(
            f"steps_per_period: {s.settings.steps_per_period} puts omega*dt above "
            f"{OMEGA_DT_LIMIT} for the highest harmonic or a linear mode of the primary with "
            f"the DVA; expected at least {need}"
        )


def _record_periods(s: Scenario) -> float:
    """Rotor periods in the record of ``t_end`` as it is sampled (-).

    The record has ``round(t_end / dt)`` samples (:func:`ndva_study.simulate.record_batch`);
    its FFT puts every harmonic on a bin exactly when this is a whole number.
    """
    return round(s.settings.t_end / s.dt) / s.settings.steps_per_period


def min_steps_per_period(s: Scenario) -> int:
    """Fewest RK4 steps per rotor period with ``ω dt <= OMEGA_DT_LIMIT`` (-).

    ω is the larger of the highest excitation harmonic and the fastest undamped mode of
    the primary carrying the linear DVA (Eq. (2)–(4)); the fast integrator applies the
    same limit to the NDVA's stiffest tangent stiffness as it runs.

    Parameters
    ----------
    s : Scenario
        Supplies the excitation frequencies and the primary with its linear DVA
        (m1, k1, m2, k2).

    Returns
    -------
    int
        The smallest admissible ``steps_per_period``.
    """
    sy = s.system
    m1, k1, m2, k2 = sy.m1, sy.k1, s.dva.m2, s.dva.a1
    w_harm = 2.0 * math.pi * float(sy.f.max())
    # Undamped 2-DOF modes: the larger root of m1 m2 w^4 - (m1 k2 + m2 (k1 + k2)) w^2 + k1 k2.
    b = m1 * k2 + m2 * (k1 + k2)
    w_mode = math.sqrt((b + math.sqrt(b * b - 4.0 * m1 * m2 * k1 * k2)) / (2.0 * m1 * m2))
    return math.ceil(max(w_harm, w_mode) / (sy.f_rot * OMEGA_DT_LIMIT) - 1e-9)


def absorber_for(scenario: Scenario, configuration: str | Absorber | None) -> Absorber | None:
    """The absorber of a named configuration of ``scenario``.

    Parameters
    ----------
    scenario : Scenario
    configuration : {"none", "linear", "nonlinear"} or Absorber or None
        ``"linear"`` gives ``scenario.dva``, Eq. (4); ``"nonlinear"`` gives
        ``scenario.ndva``, Eq. (5)–(8); ``"none"`` and None give None.
        An :class:`Absorber` is returned as is.
    """
    if configuration is None or isinstance(configuration, Absorber):
        return configuration
    if configuration == "none":
        return None
    if configuration == "linear":
        return scenario.dva
    if configuration == "nonlinear":
        return scenario.ndva
    raise ValueError(
        f"absorber: unknown configuration {configuration!r}; expected one of "
        f"{list(CONFIGURATIONS)} or an Absorber"
    )


def as_absorbers(scenario: Scenario, absorbers: Mapping[str, Any]) -> dict[str, Absorber]:
    """Named absorbers, each given as an Absorber, a configuration name or a design row.

    Parameters
    ----------
    scenario : Scenario
        Resolves configuration names (:func:`absorber_for`) and supplies ``zeta2`` for
        design rows.
    absorbers : mapping of str to Absorber, str or array_like
        An :class:`Absorber`; ``"linear"`` or ``"nonlinear"``; or a design
        ``(m2, a1, a3, a5)`` (kg, N/m, N/m³, N/m⁵).

    Returns
    -------
    dict of str to Absorber

    Raises
    ------
    ValueError
        For an empty mapping, ``"none"`` (no absorber) or a row of another length.
    """
    if not isinstance(absorbers, Mapping) or len(absorbers) == 0:
        raise ValueError(f"absorbers: expected a non-empty mapping of names to Absorber, "
                         f"got {absorbers!r}")
    out = {}
    for name, ab in absorbers.items():
        if isinstance(ab, Absorber):
            out[str(name)] = ab
        elif isinstance(ab, str):
            a = absorber_for(scenario, ab)
            if a is None:
                raise ValueError(f"absorbers[{name!r}]: expected an absorber, got {ab!r}")
            out[str(name)] = a
        else:
            row = np.asarray(ab, dtype=float).ravel()
            if row.size != 4:
                raise ValueError(f"absorbers[{name!r}]: expected an Absorber, a configuration "
                                 f"name or a design (m2, a1, a3, a5), got {ab!r}")
            out[str(name)] = Absorber.from_design_row(row, scenario.ndva.zeta2)
    return out


# -- file reading ---------------------------------------------------------------

_ALLOWED_RECORD_KEYS = {"value", "unit", "provenance", "source", "formula", "reason"}


def load_scenario(path: str | Path) -> Scenario:
    """Read a scenario TOML file.

    Parameters
    ----------
    path : str or pathlib.Path
        The file; see the module docstring for its layout.

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        On a missing file, invalid TOML, a missing or unknown key, a record without its
        provenance, or any value that :class:`Scenario` rejects.

    Warns
    -----
    ScenarioWarning
        When the record ``t_end``, as sampled, is not a whole number of rotor periods: its
        FFT bins (the paper's measurement, :func:`ndva_study.spectrum.record_amplitudes`)
        then miss the harmonics, and each leaks into its neighbouring bins. Scenarios
        built in code (:func:`scenario_from_dict`, :meth:`Scenario.with_values`) are
        not warned about: a search or a sweep may vary the record's periods on purpose.

    Examples
    --------
    The reference reading: four blades at 4.3 Hz rotor speed, so the BPF is 17.2 Hz.

    >>> from ndva_study import load_scenario, reference_scenario_path
    >>> s = load_scenario(reference_scenario_path())
    >>> s.name, s.system.n_blades, s.system.f_rot, s.system.BPF
    ('reference', 4, 4.3, 17.2)
    """
    doc = read_toml(path, ScenarioError, "scenario file")
    s = scenario_from_dict(doc, origin=str(path))
    n = _record_periods(s)
    if n != round(n):
        k = max(1, math.floor(n))
        warnings.warn(
            f"t_end: {s.settings.t_end!r} s in {repo_relative(path)} is {n:.6g} rotor periods "
            f"(f_rot = {s.system.f_rot:.6g} Hz), not a whole number: the FFT bins of the record "
            f"(the paper's measurement) miss the harmonics, and each one's amplitude leaks "
            f"into its neighbouring bins; expected a whole number of periods, e.g. "
            f"{k / s.system.f_rot:.6g} s ({k} periods) or {(k + 1) / s.system.f_rot:.6g} s "
            f"({k + 1} periods)",
            ScenarioWarning, stacklevel=2,
        )
    return s


def scenario_from_dict(doc: dict[str, Any], origin: str = "<dict>") -> Scenario:
    """Build a :class:`Scenario` from a parsed scenario document (see :func:`load_scenario`).

    Parameters
    ----------
    doc : dict
        The parsed TOML: one table per key with ``value``, ``unit`` and ``provenance``,
        and an optional ``[scenario]`` table whose ``name`` labels the result.
    origin : str
        Where ``doc`` came from, for error messages; its stem names the scenario when
        ``[scenario]`` gives no ``name``.

    Returns
    -------
    Scenario

    Raises
    ------
    ScenarioError
        On a missing or unknown key, a record without its provenance or with the wrong
        unit, or any value that :class:`Scenario` rejects.
    """
    doc = dict(doc)
    meta = doc.pop("scenario", {})
    if not isinstance(meta, dict):
        raise ScenarioError(f"{origin}: [scenario] must be a table, got {meta!r}")
    unknown = sorted(set(doc) - set(_UNITS))
    if unknown:
        raise ScenarioError(
            f"{origin}: unknown key {unknown[0]!r}; expected one of {sorted(_UNITS)}"
        )
    missing = [k for k in _REQUIRED if k not in doc]
    if missing:
        raise ScenarioError(f"{origin}: missing key {missing[0]!r} ({_UNITS[missing[0]]})")
    values: dict[str, Any] = {}
    prov: dict[str, dict[str, Any]] = {}
    for key, rec in doc.items():
        if not isinstance(rec, dict) or "value" not in rec:
            raise ScenarioError(
                f"{key}: expected a table with 'value', 'unit' and 'provenance', got {rec!r}"
            )
        extra = sorted(set(rec) - _ALLOWED_RECORD_KEYS)
        if extra:
            raise ScenarioError(
                f"{key}: unknown field {extra[0]!r}; expected {sorted(_ALLOWED_RECORD_KEYS)}"
            )
        p = rec.get("provenance")
        if p not in PROVENANCES:
            raise ScenarioError(
                f"{key}: provenance {p!r}; expected one of {list(PROVENANCES)}"
            )
        need = _PROVENANCE_FIELD[p]
        if not str(rec.get(need, "")).strip():
            raise ScenarioError(f"{key}: provenance {p!r} needs a non-empty {need!r}")
        unit = rec.get("unit")
        if unit != _UNITS[key]:
            raise ScenarioError(f"{key}: unit {unit!r}; expected {_UNITS[key]!r}")
        values[key] = rec["value"]
        prov[key] = {k: v for k, v in rec.items() if k != "value"}
    for key in _INT_KEYS:
        if key in values and isinstance(values[key], float) and values[key].is_integer():
            values[key] = int(values[key])
    unknown = sorted(set(meta) - {"name", "statement"})
    if unknown:
        raise ScenarioError(f"{origin}: [scenario] has an unknown key {unknown[0]!r}; expected "
                            f"'name' and 'statement'")
    return scenario_from_values(values, name=str(meta.get("name", Path(origin).stem)),
                                statement=str(meta.get("statement", "")), provenance=prov)


def provenance_table(scenario: Scenario) -> list[dict[str, str]]:
    """Rows (key, value, unit, provenance, note) for a scenario read from a file.

    Parameters
    ----------
    scenario : Scenario
        A scenario with provenance records; one built in code has none and gives no rows.

    Returns
    -------
    list of dict of str to str
        One row per key in file order. ``note`` is the source, formula or reason that the
        provenance requires; an assumed value's public source follows in brackets.
    """
    rows = []
    for key, rec in scenario.provenance.items():
        v = scenario.value(key)
        value = (
            ", ".join(f"{x:g}" for x in v) if isinstance(v, np.ndarray) else f"{v:g}"
        )
        note = rec.get(_PROVENANCE_FIELD[rec["provenance"]], "")
        if rec["provenance"] == "assumed" and rec.get("source"):
            note = f"{note} [{rec['source']}]"
        rows.append(
            {"key": key, "value": value, "unit": rec["unit"],
             "provenance": rec["provenance"], "note": note}
        )
    return rows
