"""A prior over the paper's unknowns, and readings sampled from it.

``data/prior.toml`` gives each unknown of the paper (the blade count, the BPF, the force
at the BPF and the shape of the force spectrum, Table 1's frequency ratio within its
rounding, the damping convention, the primary's damping ratio ζ1, the record length in
whole rotor periods) a distribution with its reason, and a plausibility condition a
sampled reading must meet. :func:`load_prior` reads and checks it into a :class:`Prior`;
:func:`sample_readings` draws readings from it with a seeded generator and builds each
one's :class:`~ndva_study.scenario.Scenario` by the readings' own chain
(:func:`ndva_study.readings.scenario_document`): ``m2 = a1 / (2π BPF)²``,
``m1 = m2 / μ``, ``k1 = m1 (2π BPF / r)²``, ``k2 = m2 (2π BPF)²``, ζ2 by the convention.

The force at the i-th harmonic is ``F_i = F_BPF g_i`` with the shape ``g`` of
:class:`ForceProfile`::

    rotor:      g_i = 1 at i = N,  second^(p-1) at i = p N (p >= 2),  other elsewhere   (P1)
    geometric:  g_i = decay^|i - N|                                                     (P2)
    flat:       g_i = 1                                                                 (P3)

(N the blade count, all dimensionless). A reading counts when its bare section, the
primary alone in its steady state, shakes at no harmonic more than the prior's bound::

    a_i = (2π f_i)² |H1(2π f_i)| F_i / g0 <= limit_g,   H1 = 1 / (k1 - m1 ω² + i c1 ω)   (P4)

(g, :func:`bare_peak_g`; the linear primary's steady state is its receptance exactly). The
draws that fail (P4) are kept in :attr:`ReadingSample.draws` with ``accepted = False``, so
that the acceptance rate is reported, not hidden.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from enum import Enum
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
import pandas as pd

from ..errors import DataError
from ..frf import receptance_1dof
from ..io import read_toml
from ..paper import TABLE1
from ..paths import DATA, REFERENCE_SCENARIO
from ..readings import CONVENTIONS, Change, Reading, scenario_document
from ..scenario import Scenario, scenario_from_dict
from ..spectrum import acceleration_g

__all__ = [
    "PRIOR",
    "UNKNOWNS",
    "ForceProfile",
    "ForceShape",
    "Kind",
    "Prior",
    "ReadingSample",
    "Unknown",
    "bare_peak_g",
    "force_amplitudes",
    "load_prior",
    "reading_scenario",
    "sample_readings",
]

#: The prior file.
PRIOR = DATA / "prior.toml"


class Kind(Enum):
    """How an unknown is distributed (``kind`` in ``data/prior.toml``)."""

    CHOICE = "choice"
    UNIFORM = "uniform"
    LOG_UNIFORM = "log_uniform"
    INTEGER = "integer"
    FIXED = "fixed"


class ForceProfile(Enum):
    """The formula of a force shape: (P1), (P2) or (P3) of the module docstring."""

    ROTOR = "rotor"
    GEOMETRIC = "geometric"
    FLAT = "flat"


#: The unknowns a prior must give, with their units, in the order they are drawn.
UNKNOWNS: Mapping[str, str] = MappingProxyType({
    "n_blades": "-", "bpf": "Hz", "force_bpf": "N", "force_shape": "-",
    "frequency_ratio": "-", "damping_convention": "-", "zeta1": "-", "record_periods": "-",
})
#: The parameters of each force profile's formula.
_PROFILE_PARAMETERS = {ForceProfile.ROTOR: ("second", "other"),
                       ForceProfile.GEOMETRIC: ("decay",), ForceProfile.FLAT: ()}
#: Harmonics of the paper's excitation, Eq. (9).
_N_HARMONICS = 11
#: Draws per block of the generator: fixed, so that the stream of draws of a seed does not
#: depend on how many readings are asked for (a smaller sample is the start of a larger).
_BLOCK = 256


@dataclass(frozen=True)
class Unknown:
    """One unknown of the paper and its distribution.

    Parameters
    ----------
    name : str
        Its name (``bpf``, ``zeta1``, ...; a force shape's parameter: ``rotor.second``).
    kind : Kind
        The distribution.
    unit : str
        SI unit of its values, ``"-"`` for none.
    reason : str
        Why this distribution.
    source : str
        A public source, where one exists.
    low, high : float
        The range (uniform, log-uniform, integer: both ends included); NaN otherwise.
    values : tuple
        The choices (choice), or the one value (fixed).
    weights : tuple of float
        The choices' relative probabilities (choice).
    """

    name: str
    kind: Kind
    unit: str
    reason: str
    source: str = ""
    low: float = math.nan
    high: float = math.nan
    values: tuple[Any, ...] = ()
    weights: tuple[float, ...] = ()

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """``n`` independent values.

        Parameters
        ----------
        rng : numpy.random.Generator
            The generator; each kind takes a fixed number of its draws per value, so a
            seed gives the same values every run.
        n : int
            How many values.

        Returns
        -------
        numpy.ndarray
            Shape ``(n,)``, in :attr:`unit`; an object array for text choices.
        """
        if self.kind is Kind.CHOICE:
            p = np.asarray(self.weights, dtype=float)
            k = rng.choice(len(self.values), size=n, p=p / p.sum())
            return np.asarray(self.values, dtype=object)[k]
        if self.kind is Kind.UNIFORM:
            return rng.uniform(self.low, self.high, n)
        if self.kind is Kind.LOG_UNIFORM:
            return np.exp(rng.uniform(math.log(self.low), math.log(self.high), n))
        if self.kind is Kind.INTEGER:
            return rng.integers(int(self.low), int(self.high), n, endpoint=True)
        return np.full(n, self.values[0], dtype=float)


@dataclass(frozen=True)
class ForceShape:
    """A shape of the force spectrum: its formula and the distributions of its parameters.

    Parameters
    ----------
    name : str
        The shape's name in ``data/prior.toml``.
    profile : ForceProfile
        Its formula, (P1)–(P3).
    reason : str
        Why it is a reading of the rotor's loads.
    parameters : mapping of str to Unknown
        By parameter name (``second``, ``other``, ``decay``), each dimensionless.
    """

    name: str
    profile: ForceProfile
    reason: str
    parameters: Mapping[str, Unknown] = field(default_factory=dict)


@dataclass(frozen=True)
class Prior:
    """The prior of ``data/prior.toml``, checked.

    Parameters
    ----------
    unknowns : mapping of str to Unknown
        Every name of :data:`UNKNOWNS`, in that order.
    shapes : mapping of str to ForceShape
        The force shapes, named as the choices of ``unknowns["force_shape"]``.
    limit_g : float
        The plausibility bound (g, > 0) on the bare section's largest harmonic (P4).
    limit_reason : str
        Why that bound.
    """

    unknowns: Mapping[str, Unknown]
    shapes: Mapping[str, ForceShape]
    limit_g: float
    limit_reason: str

    @property
    def parameter_columns(self) -> tuple[str, ...]:
        """The force shapes' parameter names, as columns of the draws (``force_<name>``)."""
        names = dict.fromkeys(p for s in self.shapes.values() for p in s.parameters)
        return tuple(f"force_{p}" for p in names)


def _number(where: str, key: str, value: Any, expected: str = "a finite number") -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise DataError(f"{where} {key} = {value!r}; expected {expected}")
    return float(value)


def _text(where: str, rec: Mapping[str, Any], key: str) -> str:
    v = rec.get(key)
    if not isinstance(v, str) or not v.strip():
        raise DataError(f"{where} {key} = {v!r}; expected a non-empty string")
    return v


def _unknown(where: str, name: str, rec: Any, unit: str | None) -> Unknown:
    """One unknown's record, checked (``unit``: the one expected, None for any)."""
    if not isinstance(rec, dict):
        raise DataError(f"{where}: expected a table with 'kind' (or 'value'), 'unit' and "
                        f"'reason', got {rec!r}")
    kind_name = rec.get("kind", "fixed" if "value" in rec else None)
    try:
        kind = Kind(kind_name)
    except ValueError:
        raise DataError(f"{where} kind = {kind_name!r}; expected one of "
                        f"{[k.value for k in Kind]}") from None
    allowed = {"kind", "unit", "reason", "source",
               *{Kind.CHOICE: ("values", "weights"), Kind.FIXED: ("value",)}.get(
                   kind, ("low", "high"))}
    extra = sorted(set(rec) - allowed)
    if extra:
        raise DataError(f"{where} has an unknown key {extra[0]!r} for kind {kind.value!r}; "
                        f"expected {sorted(allowed)}")
    got_unit = rec.get("unit")
    if unit is not None and got_unit != unit:
        raise DataError(f"{where} unit = {got_unit!r}; expected {unit!r}")
    reason = _text(where, rec, "reason")
    source = str(rec.get("source", ""))
    base = {"name": name, "kind": kind, "unit": str(got_unit), "reason": reason,
            "source": source}
    if kind is Kind.FIXED:
        return Unknown(**base, values=(_number(where, "value", rec.get("value")),))
    if kind is Kind.CHOICE:
        values, weights = rec.get("values"), rec.get("weights")
        if not isinstance(values, list) or not values or len(set(map(repr, values))) != len(values):
            raise DataError(f"{where} values = {values!r}; expected a non-empty list of "
                            "distinct choices")
        if not isinstance(weights, list) or len(weights) != len(values):
            raise DataError(f"{where} weights = {weights!r}; expected one weight per value "
                            f"({len(values)})")
        w = [_number(where, "weights", v, "finite numbers >= 0") for v in weights]
        if min(w) < 0 or not any(w):
            raise DataError(f"{where} weights = {weights!r}; expected numbers >= 0, not all 0")
        return Unknown(**base, values=tuple(values), weights=tuple(w))
    low = _number(where, "low", rec.get("low"))
    high = _number(where, "high", rec.get("high"))
    if not low < high:
        raise DataError(f"{where} low = {low!r}, high = {high!r}; expected low < high")
    if kind is Kind.LOG_UNIFORM and not low > 0:
        raise DataError(f"{where} low = {low!r}; expected a positive number (log-uniform)")
    if kind is Kind.INTEGER and not (low.is_integer() and high.is_integer()):
        raise DataError(f"{where} low = {low!r}, high = {high!r}; expected whole numbers")
    return Unknown(**base, low=low, high=high)


def _range(where: str, u: Unknown, lo: float, hi: float, expected: str) -> None:
    """Every value ``u`` can take within ``[lo, hi]``."""
    vals = ([float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else math.nan
             for v in u.values] if u.values else [u.low, u.high])
    for v in vals:
        if not lo <= v <= hi:
            raise DataError(f"{where}: {v!r} is possible; expected {expected}")


def _check_unknowns(path: Path, u: Mapping[str, Unknown]) -> None:
    """The physical ranges of the unknowns the chain needs."""
    def at(name: str) -> str:
        return f"{path}: [unknowns.{name}]"

    for name, kinds in (("n_blades", (Kind.CHOICE, Kind.INTEGER, Kind.FIXED)),
                        ("record_periods", (Kind.CHOICE, Kind.INTEGER, Kind.FIXED)),
                        ("force_shape", (Kind.CHOICE,)),
                        ("damping_convention", (Kind.CHOICE,))):
        if u[name].kind not in kinds:
            raise DataError(f"{at(name)} kind = {u[name].kind.value!r}; expected one of "
                            f"{[k.value for k in kinds]}")
    for name in ("n_blades", "record_periods"):
        bad = [v for v in (u[name].values or (u[name].low, u[name].high))
               if isinstance(v, bool) or not isinstance(v, (int, float))
               or not float(v).is_integer()]
        if bad:
            raise DataError(f"{at(name)}: {bad[0]!r} is possible; expected whole numbers")
    _range(at("n_blades"), u["n_blades"], 1, _N_HARMONICS,
           f"a blade count from 1 to {_N_HARMONICS} (the BPF must be one of the harmonics)")
    _range(at("record_periods"), u["record_periods"], 1, math.inf,
           "at least one rotor period")
    _range(at("bpf"), u["bpf"], 1e-9, math.inf, "a positive frequency (Hz)")
    _range(at("force_bpf"), u["force_bpf"], 1e-12, math.inf, "a positive force (N)")
    _range(at("frequency_ratio"), u["frequency_ratio"], 1e-9, 1 - 1e-9,
           "a ratio omega_DVA/omega_n between 0 and 1 (the primary's resonance above the BPF)")
    _range(at("zeta1"), u["zeta1"], 1e-9, 1 - 1e-9, "a damping ratio between 0 and 1")
    bad = [c for c in u["damping_convention"].values if c not in CONVENTIONS]
    if bad:
        raise DataError(f"{at('damping_convention')} values: {bad[0]!r}; expected one of "
                        f"{list(CONVENTIONS)}")


def _shape(path: Path, name: str, rec: Any) -> ForceShape:
    where = f"{path}: [force_shapes.{name}]"
    if not isinstance(rec, dict):
        raise DataError(f"{where}: expected a table, got {rec!r}")
    try:
        profile = ForceProfile(rec.get("profile"))
    except ValueError:
        raise DataError(f"{where} profile = {rec.get('profile')!r}; expected one of "
                        f"{[p.value for p in ForceProfile]}") from None
    need = _PROFILE_PARAMETERS[profile]
    extra = sorted(set(rec) - {"profile", "reason", *need})
    if extra:
        raise DataError(f"{where} has an unknown key {extra[0]!r}; expected 'profile', "
                        f"'reason' and the parameters of {profile.value!r}: {list(need)}")
    params = {}
    for p in need:
        if p not in rec:
            raise DataError(f"{where}: missing parameter {p!r} of the profile "
                            f"{profile.value!r}")
        u = _unknown(f"{where}.{p}", f"{name}.{p}", rec[p], "-")
        if u.kind is Kind.CHOICE:
            raise DataError(f"{where}.{p} kind = 'choice'; expected a number or a range")
        _range(f"{where}.{p}", u, 0.0, math.inf, "a ratio >= 0")
        params[p] = u
    return ForceShape(name, profile, _text(where, rec, "reason"), MappingProxyType(params))


def load_prior(path: str | Path = PRIOR) -> Prior:
    """The prior of ``data/prior.toml``, every field checked.

    Parameters
    ----------
    path : str or pathlib.Path
        The prior file.

    Returns
    -------
    Prior

    Raises
    ------
    DataError
        Naming the table, the field and its value for a missing or unknown unknown, a
        wrong unit or kind, a range with ``low >= high``, a value outside what the chain
        accepts (a blade count outside 1–11, a frequency ratio outside (0, 1), an unknown
        damping convention, ...), weights that are negative or all 0, a force shape without
        its parameters or not among the choices, or a bound that is not a positive number.
    """
    path = Path(path)
    doc = read_toml(path, DataError, "prior file")
    extra = sorted(set(doc) - {"unknowns", "force_shapes", "plausibility"})
    if extra:
        raise DataError(f"{path}: unknown table [{extra[0]}]; expected [unknowns], "
                        "[force_shapes] and [plausibility]")
    raw = doc.get("unknowns", {})
    missing = [k for k in UNKNOWNS if k not in raw]
    if missing:
        raise DataError(f"{path}: missing [unknowns.{missing[0]}] ({UNKNOWNS[missing[0]]}); "
                        f"expected all of {list(UNKNOWNS)}")
    extra = sorted(set(raw) - set(UNKNOWNS))
    if extra:
        raise DataError(f"{path}: unknown [unknowns.{extra[0]}]; expected {list(UNKNOWNS)}")
    unknowns = {k: _unknown(f"{path}: [unknowns.{k}]", k, raw[k], unit)
                for k, unit in UNKNOWNS.items()}
    _check_unknowns(path, unknowns)
    shapes = {k: _shape(path, k, v) for k, v in doc.get("force_shapes", {}).items()}
    choices = list(unknowns["force_shape"].values)
    if sorted(map(str, choices)) != sorted(shapes):
        raise DataError(f"{path}: [unknowns.force_shape] values = {choices!r}; expected "
                        f"exactly the shapes of [force_shapes]: {list(shapes)}")
    plaus = doc.get("plausibility")
    if not isinstance(plaus, dict):
        raise DataError(f"{path}: missing [plausibility] (limit_g, unit, reason)")
    extra = sorted(set(plaus) - {"limit_g", "unit", "reason", "source"})
    if extra:
        raise DataError(f"{path}: [plausibility] has an unknown key {extra[0]!r}; expected "
                        "'limit_g', 'unit', 'reason' and 'source'")
    if plaus.get("unit") != "g":
        raise DataError(f"{path}: [plausibility] unit = {plaus.get('unit')!r}; expected 'g'")
    limit = _number(f"{path}: [plausibility]", "limit_g", plaus.get("limit_g"),
                    "a positive acceleration (g)")
    if not limit > 0:
        raise DataError(f"{path}: [plausibility] limit_g = {limit!r}; expected a positive "
                        "acceleration (g)")
    return Prior(MappingProxyType(unknowns), MappingProxyType(shapes), limit,
                 _text(f"{path}: [plausibility]", plaus, "reason"))


def force_amplitudes(shape: ForceShape, harmonics: Sequence[int], n_blades: int,
                     force_bpf: float, parameters: Mapping[str, float]) -> list[float]:
    """The force amplitudes (N) of a shape, (P1)–(P3), with ``F_BPF`` at N/rev.

    Parameters
    ----------
    shape : ForceShape
        The shape.
    harmonics : sequence of int
        The harmonic orders ``i`` (1, 2, ..., 11).
    n_blades : int
        N: the BPF is the N-th harmonic.
    force_bpf : float
        F_BPF (N).
    parameters : mapping of str to float
        The shape's parameters (-).

    Returns
    -------
    list of float
        ``F_i`` (N), one per harmonic.
    """
    out = []
    for i in harmonics:
        if shape.profile is ForceProfile.FLAT or i == n_blades:
            g = 1.0
        elif shape.profile is ForceProfile.GEOMETRIC:
            g = parameters["decay"] ** abs(i - n_blades)
        elif i % n_blades == 0:
            g = parameters["second"] ** (i // n_blades - 1)
        else:
            g = parameters["other"]
        out.append(force_bpf * g)
    return out


def _reference() -> tuple[dict[str, Any], Scenario]:
    doc = read_toml(REFERENCE_SCENARIO, DataError, "scenario file")
    return doc, scenario_from_dict(dict(doc), origin=str(REFERENCE_SCENARIO))


def reading_scenario(prior: Prior, values: Mapping[str, Any], name: str,
                     reference: tuple[dict[str, Any], Scenario] | None = None) -> Scenario:
    """The scenario of one sampled reading, by the readings' chain.

    Only what differs from the reference is a change (so that values equal to the
    reference's give the reference scenario itself): the rotor speed ``BPF / N``, the
    blade count, the frequency ratio, ζ1, the damping convention, the forces and the
    record ``record_periods / f_rot``.

    Parameters
    ----------
    prior : Prior
        Supplies the force shapes and the reasons.
    values : mapping
        One value per name of :data:`UNKNOWNS` and the shape's parameters as
        ``force_<name>`` (a row of :attr:`ReadingSample.draws`).
    name : str
        The scenario's name.
    reference : (dict, Scenario), optional
        The reference scenario's document and scenario (read once by the caller).

    Returns
    -------
    Scenario
    """
    ref_doc, ref = _reference() if reference is None else reference
    n_blades = int(values["n_blades"])
    f_rot = float(values["bpf"]) / n_blades
    shape = prior.shapes[str(values["force_shape"])]
    params = {p: float(values[f"force_{p}"]) for p in shape.parameters}
    F0 = force_amplitudes(shape, [int(h) for h in ref.system.harmonics], n_blades,
                          float(values["force_bpf"]), params)
    u = prior.unknowns
    why = {k: f"sampled from data/prior.toml [unknowns.{k}]: {u[k].reason}" for k in u}
    changes: dict[str, Change] = {}
    if f_rot != ref.system.f_rot:
        changes["f_rot"] = Change(f_rot, f"BPF / N = {float(values['bpf']):.6g} Hz / "
                                         f"{n_blades}; {why['bpf']}")
    if n_blades != ref.system.n_blades:
        changes["n_blades"] = Change(n_blades, why["n_blades"])
    r = float(values["frequency_ratio"])
    if r != TABLE1["freq_ratio"]:
        changes["frequency_ratio"] = Change(r, why["frequency_ratio"])
    if float(values["zeta1"]) != ref.system.zeta1:
        changes["zeta1"] = Change(float(values["zeta1"]), why["zeta1"])
    if values["damping_convention"] != "ratio":
        changes["damping_convention"] = Change(str(values["damping_convention"]),
                                               why["damping_convention"])
    if ref.system.F0.tolist() != F0:
        changes["F0"] = Change(F0, f"shape {shape.name!r} ({shape.reason}) at F_BPF = "
                                   f"{float(values['force_bpf']):.6g} N")
    periods = int(values["record_periods"])
    if "f_rot" in changes or periods != round(ref.settings.t_end * ref.system.f_rot):
        changes["t_end"] = Change(periods / f_rot, f"{periods} rotor periods; "
                                                   f"{why['record_periods']}")
    doc = scenario_document(Reading(name, "A reading sampled from data/prior.toml.",
                                    MappingProxyType(changes)), ref_doc)
    return scenario_from_dict(doc, origin=name)


def bare_peak_g(scenario: Scenario) -> tuple[float, int]:
    """The bare section's largest harmonic acceleration (P4), and its order.

    Parameters
    ----------
    scenario : Scenario
        Supplies the primary (m1, k1, c1) and the excitation.

    Returns
    -------
    (float, int)
        The acceleration amplitude (g) and the harmonic order at which it is reached.
    """
    s = scenario
    sy = s.system
    x = np.abs(receptance_1dof(2.0 * np.pi * sy.f, sy.m1, sy.k1, sy.c1)) * sy.F0
    a = acceleration_g(s.system.f, x)
    k = int(np.argmax(a))
    return float(a[k]), int(s.system.harmonics[k])


@dataclass(frozen=True, eq=False)
class ReadingSample:
    """Readings drawn from a prior: the accepted ones' scenarios and every draw.

    Attributes
    ----------
    scenarios : list of Scenario
        The accepted readings, in the order drawn (named ``sample00000``, ...).
    draws : pandas.DataFrame
        One row per draw, accepted or not, in order: the unknowns (:data:`UNKNOWNS`), the
        shape's parameters (``force_<name>``, NaN for another shape's), ``bare_peak_g``
        (g) and ``bare_peak_per_rev`` (P4), ``accepted``, and ``name`` (the scenario's
        name, ``""`` when rejected).
    limit_g : float
        The bound (g) the draws were held to.
    """

    scenarios: list[Scenario]
    draws: pd.DataFrame
    limit_g: float

    @property
    def n_rejected(self) -> int:
        """Draws that failed the plausibility condition (P4)."""
        return int((~self.draws["accepted"]).sum())

    @property
    def acceptance_rate(self) -> float:
        """Accepted draws over all draws (-)."""
        return len(self.scenarios) / len(self.draws) if len(self.draws) else math.nan


def _draw_block(prior: Prior, rng: np.random.Generator, n: int) -> pd.DataFrame:
    """``n`` draws of every unknown, then of every shape's parameters, in file order."""
    cols: dict[str, Any] = {k: u.draw(rng, n) for k, u in prior.unknowns.items()}
    shape = cols["force_shape"]
    for c in prior.parameter_columns:
        cols[c] = np.full(n, np.nan)
    for s in prior.shapes.values():
        for p, u in s.parameters.items():
            v = u.draw(rng, n)
            here = shape == s.name
            cols[f"force_{p}"][here] = v[here]
    return pd.DataFrame(cols)


def sample_readings(prior: Prior, n: int, seed: int, *, max_draws: int | None = None
                    ) -> ReadingSample:
    """``n`` plausible readings drawn from ``prior``, and the draws that were not.

    Blocks of draws come from ``numpy.random.default_rng(seed)`` until ``n`` pass the
    plausibility condition (P4); the first ``n`` that pass are kept, and every draw up to
    the last of them is recorded. The same seed gives the same bits every run, and the
    sample of a smaller ``n`` is the start of a larger one's.

    Parameters
    ----------
    prior : Prior
        From :func:`load_prior`.
    n : int
        Accepted readings wanted (≥ 1).
    seed : int
        The generator's seed.
    max_draws : int, optional
        Give up after this many draws (default ``1000 n``).

    Returns
    -------
    ReadingSample

    Raises
    ------
    DataError
        For ``n`` below 1, or when ``max_draws`` draws give fewer than ``n`` plausible
        readings (the prior and its bound leave almost nothing).
    """
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise DataError(f"n = {n!r}; expected a whole number of readings >= 1")
    max_draws = 1000 * n if max_draws is None else max_draws
    rng = np.random.default_rng(seed)
    reference = _reference()
    rows: list[pd.DataFrame] = []
    scenarios: list[Scenario] = []
    drawn = 0
    while len(scenarios) < n:
        if drawn >= max_draws:
            raise DataError(f"{drawn} draws gave {len(scenarios)} plausible readings, fewer "
                            f"than n = {n}; expected the bound limit_g = {prior.limit_g:g} g "
                            "to leave more of the prior (or a larger max_draws)")
        block = _draw_block(prior, rng, _BLOCK)
        peak, order, names = [], [], []
        for k, values in enumerate(block.to_dict("records")):
            s = reading_scenario(prior, values, f"sample{drawn + k:05d}", reference)
            g, h = bare_peak_g(s)
            peak.append(g)
            order.append(h)
            names.append(s.name if g <= prior.limit_g else "")
            if g <= prior.limit_g:
                scenarios.append(s)
                if len(scenarios) == n:
                    break
        k = len(peak)
        rows.append(block.iloc[:k].assign(bare_peak_g=peak, bare_peak_per_rev=order,
                                           accepted=[bool(x) for x in names], name=names))
        drawn += k
    draws = pd.concat(rows, ignore_index=True)
    return ReadingSample(scenarios, draws, prior.limit_g)
