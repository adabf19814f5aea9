"""Readings of the paper: what each assumes where the paper is silent, as scenario files.

The paper leaves out m1, k1, the rotor speed, the blade count, the force amplitudes, the
damping convention and the record length. ``data/readings.toml`` lists the readings the
study keeps side by side; each starts from the reference scenario and changes a few
assumptions, each with its reason. :func:`scenario_document` turns a reading into a
scenario document (every value with its provenance), re-deriving what follows from the
changes by the reference's own chain: the Table 1 NDVA's small-amplitude frequency on
the BPF fixes ``m2 = a1 / (2π BPF)²``, Table 1's mass ratio ``m1 = m2 / μ``, its
frequency ratio ``k1 = m1 (2π BPF / r)²``, the DVA on the BPF ``k2 = m2 (2π BPF)²``.
``python -m ndva_study.readings`` writes ``data/scenarios/<name>.toml``;
``--check`` says whether the committed files are what the readings give.

Each reading also carries a plausibility ``weight`` (≥ 0, relative to the others' and
dimensionless) with its ``weight_reason``: a rotorcraft engineer's judgement of how
likely the reading is to be the paper's own set-up. :func:`plausibility_weights` collects
them for :mod:`ndva_study.studies.ensemble`, which weighs each claim's verdicts with them.
"""

from __future__ import annotations

import argparse
import copy
import math
import sys
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np

from .errors import DataError, ScenarioWarning
from .frf import receptance_1dof
from .io import dump_toml, read_json, read_toml, write_text_atomic
from .paper import TABLE1
from .paths import READINGS, REFERENCE_SCENARIO, ROOT, SCENARIOS
from .scenario import Scenario, load_scenario, scenario_from_dict

__all__ = [
    "CHANGES",
    "CONVENTIONS",
    "REFERENCE",
    "Change",
    "Reading",
    "load_readings",
    "main",
    "plausibility_weights",
    "reading_scenario",
    "scenario_document",
    "write_scenario_files",
]

#: The name of the reading every other starts from.
REFERENCE = "reference"
#: What a reading may change, and its unit.
CHANGES = MappingProxyType({
    "f_rot": "Hz", "n_blades": "-", "frequency_ratio": "-", "zeta1": "-",
    "damping_convention": "-", "F0": "N", "F0_2bpf": "-", "t_end": "s",
})
#: How the absorber's damping ratio zeta of Table 1 can be read (see ``data/readings.toml``).
CONVENTIONS = ("ratio", "primary", "loss_factor")

_HEADER = """Scenario of the reading {name!r} of the paper, written by
`python -m ndva_study.readings` from data/readings.toml and data/scenarios/reference.toml:
edit those, not this file.

{statement}

Every value says where it comes from: provenance = "paper" (with `source`), "derived"
(with `formula`) or "assumed" (with `reason`). Values the reading does not change are the
reference's, with the reference's reasons."""


@dataclass(frozen=True)
class Change:
    """One assumption a reading changes: its value and why.

    Parameters
    ----------
    value : object
        The new value, in the unit of :data:`CHANGES`.
    reason : str
        Why this value is a defensible reading of the paper.
    """

    value: Any
    reason: str


@dataclass(frozen=True)
class Reading:
    """A reading of the paper: a name, what it assumes, and its changes to the reference.

    Parameters
    ----------
    name : str
        The reading's name, also its scenario file's stem.
    statement : str
        What it assumes, in a sentence or two.
    changes : mapping of str to Change
        The assumptions it changes (keys of :data:`CHANGES`); empty for the reference.
    weight : float or None
        Its plausibility weight (-, ≥ 0, relative to the other readings' weights; 0 leaves
        it out of the ensemble), None when the file gives none.
    weight_reason : str
        Why it weighs what it does (empty without a weight).
    """

    name: str
    statement: str
    changes: Mapping[str, Change] = field(default_factory=dict)
    weight: float | None = None
    weight_reason: str = ""

    @property
    def scenario_path(self) -> Path:
        """``data/scenarios/<name>.toml``."""
        return SCENARIOS / f"{self.name}.toml"


def load_readings(path: str | Path = READINGS) -> dict[str, Reading]:
    """The readings of ``data/readings.toml``, in file order, the reference first.

    Parameters
    ----------
    path : str or pathlib.Path
        The readings file.

    Raises
    ------
    DataError
        Naming the reading and the key for a missing statement, an unknown change, a
        change without a reason, a weight that is not a finite number ≥ 0 or that comes
        without its reason (or a reason without a weight), or a file whose first reading
        is not the reference.
    """
    doc = read_toml(path, DataError, "readings file")
    out: dict[str, Reading] = {}
    for name, rec in doc.items():
        if not isinstance(rec, dict) or not str(rec.get("statement", "")).strip():
            raise DataError(f"{path}: [{name}] needs a 'statement'")
        extra = sorted(set(rec) - {"statement", "changes", "search", "weight",
                                   "weight_reason"})
        if extra:
            raise DataError(f"{path}: [{name}] has an unknown key {extra[0]!r}; expected "
                            f"'statement', 'changes', 'search', 'weight' and "
                            f"'weight_reason'")
        weight, weight_reason = _weight(path, name, rec)
        raw = dict(rec.get("changes", {}))
        if "search" in rec:
            raw.update(_searched_changes(Path(path), name, str(rec["search"])))
        changes = {}
        for key, ch in raw.items():
            if key not in CHANGES:
                raise DataError(f"{path}: [{name}.changes.{key}]: unknown change; expected one "
                                f"of {sorted(CHANGES)}")
            if not isinstance(ch, dict) or "value" not in ch or not str(ch.get("reason", "")):
                raise DataError(f"{path}: [{name}.changes.{key}] needs 'value' and 'reason'")
            changes[key] = Change(ch["value"], str(ch["reason"]))
        out[name] = Reading(name, str(rec["statement"]), MappingProxyType(changes), weight,
                            weight_reason)
    if next(iter(out), None) != REFERENCE or out[REFERENCE].changes:
        raise DataError(f"{path}: expected [{REFERENCE}] first, with no changes")
    return out


def _weight(path: str | Path, name: str, rec: Mapping[str, Any]) -> tuple[float | None, str]:
    """A reading's plausibility weight and its reason, checked; (None, "") without one."""
    if "weight" not in rec:
        if "weight_reason" in rec:
            raise DataError(f"{path}: [{name}] has a 'weight_reason' but no 'weight'; "
                            "expected both or neither")
        return None, ""
    w = rec["weight"]
    if (isinstance(w, bool) or not isinstance(w, (int, float)) or not math.isfinite(w)
            or w < 0):
        raise DataError(f"{path}: [{name}] weight = {w!r}; expected a finite number >= 0 "
                        "(the reading's plausibility relative to the others')")
    why = rec.get("weight_reason")
    if not isinstance(why, str) or not why.strip():
        raise DataError(f"{path}: [{name}] weight = {w!r} needs a 'weight_reason' (a "
                        f"non-empty string), got {why!r}")
    return float(w), why


def plausibility_weights(readings: Mapping[str, Reading]) -> dict[str, float]:
    """Every reading's plausibility weight (-), in the readings' order.

    Parameters
    ----------
    readings : mapping of str to Reading
        As :func:`load_readings` gives them.

    Returns
    -------
    dict of str to float
        By reading name; relative weights, not normalised.

    Raises
    ------
    DataError
        Naming the first reading without a weight, or when every weight is 0 (nothing
        to weigh the verdicts with).
    """
    out = {}
    for name, r in readings.items():
        if r.weight is None:
            raise DataError(f"reading {name!r} has no 'weight'; expected a plausibility "
                            "weight >= 0 with its 'weight_reason' (data/readings.toml)")
        out[name] = r.weight
    if out and not any(out.values()):
        raise DataError(f"every weight is 0 (readings {list(out)}); expected at least one "
                        "reading with a positive weight")
    return out


def _searched_changes(path: Path, name: str, search: str) -> dict[str, Any]:
    """The changes a search wrote (``search``: its JSON file, relative to the repository)."""
    found = ROOT / search
    if not found.is_file():
        raise DataError(f"{path}: [{name}] search = {search!r}: no such file; expected the "
                        "result of `python -m ndva_study.studies.consistency` (make readings)")
    doc = read_json(found)
    if not isinstance(doc, dict) or not isinstance(doc.get("changes"), dict):
        raise DataError(f"{found}: expected a 'changes' table for the reading {name!r}")
    return doc["changes"]


def _blade_count(name: str, value: Any, n_harmonics: int) -> int:
    """A reading's blade count: a whole number from 1 to the number of harmonics."""
    if (isinstance(value, bool) or not isinstance(value, (int, float))
            or not float(value).is_integer() or not 1 <= value <= n_harmonics):
        raise DataError(f"{name}: n_blades = {value!r}; expected a whole number of blades "
                        f"from 1 to {n_harmonics} (the BPF must be one of the harmonics)")
    return int(value)


def _record(value: Any, unit: str, provenance: str, note: str) -> dict[str, Any]:
    key = {"paper": "source", "derived": "formula", "assumed": "reason"}[provenance]
    return {"value": value, "unit": unit, "provenance": provenance, key: note}


def scenario_document(reading: Reading, reference: Mapping[str, Any] | None = None
                      ) -> dict[str, Any]:
    """The scenario document (as :func:`ndva_study.scenario.load_scenario` reads) of a reading.

    Parameters
    ----------
    reading : Reading
        The reading; its changes replace the reference's assumptions.
    reference : mapping, optional
        The reference scenario document; default ``data/scenarios/reference.toml``.

    Returns
    -------
    dict
        ``{"scenario": {"name", "statement"}, "m2": {...}, ...}``: every key of the
        reference, changed or re-derived where the reading's changes reach it.

    Raises
    ------
    DataError
        For a change of the wrong kind (a non-positive frequency, an unknown damping
        convention, a force list of the wrong length).
    """
    ref = copy.deepcopy(dict(reference if reference is not None
                             else read_toml(REFERENCE_SCENARIO, DataError, "scenario file")))
    ref.pop("scenario", None)
    doc = ref
    ch = reading.changes
    name = reading.name

    def num(key: str) -> float:
        v = ch[key].value
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not (v > 0):
            raise DataError(f"{name}: {key} = {v!r}; expected a positive number "
                            f"({CHANGES[key]})")
        return float(v)

    harmonics = np.rint(np.asarray(doc["f"]["value"]) / min(doc["f"]["value"])).astype(int)
    f_rot = num("f_rot") if "f_rot" in ch else float(min(doc["f"]["value"]))
    n_blades = (_blade_count(name, ch["n_blades"].value, int(harmonics.max())) if "n_blades" in ch
                else int(doc["n_blades"]["value"]))
    r = num("frequency_ratio") if "frequency_ratio" in ch else TABLE1["freq_ratio"]
    mu, a1 = TABLE1["mu"], float(doc["a1"]["value"])
    bpf = n_blades * f_rot
    w_bpf = 2.0 * math.pi * bpf
    if "f_rot" in ch:
        doc["f"] = _record([float(h * f_rot) for h in harmonics], "Hz", "assumed",
                           f"f_i = i f_rot, i = 1..{harmonics.max()} (Eq. (9)) with f_rot = "
                           f"{f_rot:.6g} Hz: {ch['f_rot'].reason}")
    if "n_blades" in ch:
        doc["n_blades"] = _record(n_blades, "-", "assumed", ch["n_blades"].reason)
    if "f_rot" in ch or "n_blades" in ch:
        m2 = a1 / w_bpf**2
        doc["m2"] = _record(m2, "kg", "derived",
                            f"a1 / (2 pi BPF)^2 = {a1:g} / (2 pi {bpf:.6g})^2: the Table 1 "
                            "NDVA's small-amplitude frequency sqrt(a1/m2) put on the BPF")
        doc["m1"] = _record(m2 / mu, "kg", "derived",
                            f"m2 / {mu:g} (Table 1 mass ratio m2/m1 = {mu:g})")
        doc["k2"] = _record(m2 * w_bpf**2, "N/m", "derived",
                            "m2 (2 pi BPF)^2: the DVA tuned to the BPF; equals a1")
    m1 = float(doc["m1"]["value"])
    if "f_rot" in ch or "n_blades" in ch or "frequency_ratio" in ch:
        k1 = m1 * (w_bpf / r) ** 2
        why = (f" (Table 1's {TABLE1['freq_ratio']:g} read as {r:g}: "
               f"{ch['frequency_ratio'].reason})" if "frequency_ratio" in ch else
               f" (Table 1 frequency ratio {r:g})")
        doc["k1"] = _record(k1, "N/m", "derived",
                            f"m1 omega_n^2 with omega_n = 2 pi BPF / {r:g}{why}; omega_n / 2 pi"
                            f" = {bpf / r:.4g} Hz = {bpf / r / f_rot:.3g}/rev")
    if "zeta1" in ch:
        doc["zeta1"] = _record(num("zeta1"), "-", "assumed", ch["zeta1"].reason)
    if "damping_convention" in ch:
        conv = ch["damping_convention"].value
        zeta = TABLE1["zeta"]
        if conv == "primary":
            doc["zeta2"] = _record(zeta / r, "-", "derived",
                                   f"zeta omega_n / omega_DVA = {zeta:g} / {r:g}: c2 = 2 zeta m2 "
                                   f"omega_n written as c2 = 2 zeta2 sqrt(k2 m2). "
                                   f"{ch['damping_convention'].reason}")
        elif conv == "loss_factor":
            doc["zeta2"] = _record(zeta / 2.0, "-", "derived",
                                   f"eta / 2 = {zeta:g} / 2: the viscous damping ratio that "
                                   f"dissipates per cycle what a loss factor eta = {zeta:g} "
                                   f"does at the absorber's natural frequency. "
                                   f"{ch['damping_convention'].reason}")
        elif conv != "ratio":
            raise DataError(f"{name}: damping_convention = {conv!r}; expected one of "
                            f"{list(CONVENTIONS)}")
    if "F0" in ch:
        F0 = ch["F0"].value
        if not (isinstance(F0, list) and len(F0) == harmonics.size
                and all(isinstance(v, (int, float)) and v >= 0 for v in F0)):
            raise DataError(f"{name}: F0 = {F0!r}; expected {harmonics.size} non-negative "
                            f"amplitudes (N)")
        doc["F0"] = _record([float(v) for v in F0], "N", "assumed", ch["F0"].reason)
    if "F0_2bpf" in ch:
        if ch["F0_2bpf"].value != "equal_acceleration":
            raise DataError(f"{name}: F0_2bpf = {ch['F0_2bpf'].value!r}; expected "
                            "'equal_acceleration'")
        F0 = [float(v) for v in doc["F0"]["value"]]
        k1 = float(doc["k1"]["value"])
        zeta1 = float(doc["zeta1"]["value"])
        c1 = 2.0 * zeta1 * math.sqrt(k1 * m1)
        if 2 * n_blades > harmonics.max():
            raise DataError(f"{name}: F0_2bpf needs a harmonic at twice the BPF, "
                            f"{2 * n_blades}/rev; expected a blade count of at most "
                            f"{harmonics.max() // 2} with {harmonics.max()} harmonics")
        ib, i2 = int(np.flatnonzero(harmonics == n_blades)[0]), int(
            np.flatnonzero(harmonics == 2 * n_blades)[0])
        accel = [abs(w**2 * receptance_1dof(w, m1, k1, c1)) for w in
                 (w_bpf, 2.0 * w_bpf)]
        F0[i2] = F0[ib] * accel[0] / accel[1]
        # An F0 of the reading's own keeps its reason in the record that replaces it.
        forces = (f"{ch['F0'].reason} These forces" if "F0" in ch else
                  "the reference's forces")
        doc["F0"] = _record(F0, "N", "derived",
                            f"{forces} with F0 at {2 * n_blades}/rev = F0_BPF "
                            f"|w^2 H(w_BPF)| / |w^2 H(2 w_BPF)| = {F0[i2]:.4g} N (H the bare "
                            f"primary's receptance): {ch['F0_2bpf'].reason}")
    if "t_end" in ch:
        doc["t_end"] = _record(num("t_end"), "s", "assumed", ch["t_end"].reason)
    elif "f_rot" in ch:
        # The reference's record is a whole number of its rotor periods; at another rotor
        # speed the same seconds would not be, and the record's FFT would leak.
        t_ref = float(doc["t_end"]["value"])
        periods = max(1, round(t_ref * f_rot))
        doc["t_end"] = _record(periods / f_rot, "s", "derived",
                               f"round({t_ref:g} s x f_rot) / f_rot = {periods} rotor periods "
                               f"of {f_rot:.6g} Hz: the whole number of periods nearest the "
                               f"reference's record length")
    return {"scenario": {"name": name, "statement": reading.statement}, **doc}


def reading_scenario(name: str) -> Scenario:
    """The scenario of the reading ``name``, from its file in ``data/scenarios/``.

    Parameters
    ----------
    name : str
        A reading of ``data/readings.toml``.
    """
    # A reading's record length is part of what it reads into the paper, and its file
    # says why (the consistency search chose paper_consistent's, leakage and all): the
    # leakage warning of load_scenario is for files a user writes.
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", ScenarioWarning)
        return load_scenario(SCENARIOS / f"{name}.toml")


def _text(reading: Reading, reference: Mapping[str, Any]) -> str:
    doc = scenario_document(reading, reference)
    scenario_from_dict(copy.deepcopy(doc), origin=reading.name)   # it must load
    return dump_toml(doc, _HEADER.format(name=reading.name, statement=reading.statement))


def write_scenario_files(readings: Mapping[str, Reading] | None = None,
                         out_dir: str | Path = SCENARIOS, check: bool = False) -> list[Path]:
    """Write (or, with ``check``, compare) the scenario file of every reading but the reference.

    Parameters
    ----------
    readings : mapping, optional
        Default :func:`load_readings`.
    out_dir : str or pathlib.Path
        Where the files go.
    check : bool
        Write nothing; return the files that differ from what the readings give.

    Returns
    -------
    list of pathlib.Path
        The files written, or with ``check`` the ones out of date.
    """
    readings = load_readings() if readings is None else readings
    reference = read_toml(REFERENCE_SCENARIO, DataError, "scenario file")
    out = []
    for reading in readings.values():
        if reading.name == REFERENCE:
            continue
        path = Path(out_dir) / f"{reading.name}.toml"
        text = _text(reading, reference)
        if check:
            if not path.is_file() or path.read_text(encoding="utf-8") != text:
                out.append(path)
        else:
            out.append(write_text_atomic(path, text))
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m ndva_study.readings [--check]``: write the readings' scenario files.

    Parameters
    ----------
    argv : sequence of str, optional
        Command-line arguments (default ``sys.argv[1:]``).

    Returns
    -------
    int
        0, or 1 when ``--check`` finds a file out of date.
    """
    p = argparse.ArgumentParser(prog="python -m ndva_study.readings",
                                description="Write data/scenarios/<reading>.toml from "
                                            "data/readings.toml.")
    p.add_argument("--check", action="store_true", help="compare only; exit 1 if out of date")
    a = p.parse_args(argv)
    paths = write_scenario_files(check=a.check)
    for path in paths:
        print(f"{'out of date' if a.check else 'wrote'} {path}", file=sys.stderr)
    return 1 if a.check and paths else 0


if __name__ == "__main__":
    raise SystemExit(main())
